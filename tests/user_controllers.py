"""Controllers written as a user outside the project would write them (tests/test_suite.py names them
by dotted path, ``user_controllers:...``): nothing here is imported by wise_gym itself."""

from __future__ import annotations

import numpy as np

from wise_gym.controllers import make_controller


def full_throttle(obs: np.ndarray) -> np.ndarray:
    """A policy: a function of the batched observations, full throttle and neutral elevator."""
    return np.tile(np.array([1.0, 0.0], dtype=np.float32), (len(obs), 1))


class WrappedPID:
    """A controller class: built with the arguments it declares, reset by mask, called on
    observations. It flies the project's PID, so it must score exactly as ``pid`` does."""

    def __init__(self, num_envs: int, task: str, control_dt: float) -> None:
        self.pid = make_controller("pid", task, num_envs, control_dt=control_dt)
        self.resets: list[object] = []

    def reset(self, mask: np.ndarray | None) -> None:
        self.resets.append(mask)
        self.pid.reset(mask)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.pid(obs)


class SnapshotHold:
    """A model-based controller (it declares ``env``): it reads the craft's state through the
    environment's snapshot, restores it untouched, and holds full throttle."""

    def __init__(self, env) -> None:
        self.env = env
        self.snapshots = 0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        data = self.env.snapshot()
        self.env.restore(data)
        self.snapshots += 1
        return full_throttle(obs)


#: Not a controller: naming it must give a clear error.
NOT_CALLABLE = 3
