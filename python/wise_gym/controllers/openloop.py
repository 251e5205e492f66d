"""The paper's open-loop take-off: full throttle and a scheduled elevator."""

from __future__ import annotations

import numpy as np

from .base import Controller, elevator_action


class OpenLoopTakeoff(Controller):
    """Full throttle; elevator ``initial_deg`` until ``rotate_at_s``, then a smoothstep to
    ``rotate_deg`` over ``ramp_s`` (the scripted take-off of the core: 5 deg, 16 s, -14 deg, 4 s)."""

    def __init__(
        self,
        num_envs: int,
        initial_deg: float = 5.0,
        rotate_at_s: float = 16.0,
        rotate_deg: float = -14.0,
        ramp_s: float = 4.0,
        control_dt: float = 0.05,
    ) -> None:
        super().__init__(num_envs)
        self.initial, self.rotate_at, self.rotate, self.ramp = initial_deg, rotate_at_s, rotate_deg, ramp_s
        self.dt = control_dt
        self.steps = np.zeros(num_envs, dtype=np.int64)

    def reset(self, mask: np.ndarray | None = None) -> None:
        if mask is None:
            self.steps[:] = 0
        else:
            self.steps[mask] = 0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        t = self.steps * self.dt
        k = np.clip((t - self.rotate_at) / self.ramp, 0.0, 1.0)
        k = k * k * (3.0 - 2.0 * k)
        elevator = np.radians(self.initial + (self.rotate - self.initial) * k)
        self.steps += 1
        return np.stack([np.ones(len(t)), elevator_action(elevator)], axis=1).astype(np.float32)
