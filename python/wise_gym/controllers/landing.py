"""The landing sequence of the baselines: a ground-effect controller (PID or LQR) flies a height
reference that descends at a steady sink rate from the start height, and from touchdown (the hull's
observed clearance at or below zero) the engine idles and a PD on the elevator holds the landing
pitch while the water slows the craft to taxi speed. The approach is the inner controller's; the
run-out after touchdown is the same for both."""

from __future__ import annotations

import numpy as np

from .._core import DEFAULTS, Simulator
from .base import OBS_INDEX, OBS_SCALES, Controller, actions, decode
from .pid import TRIM_HEIGHT

#: The speed of the level trim the run-out's elevator acts about, m/s.
LEVEL_TRIM_SPEED = 38.0


class LandingSequence(Controller):
    """Batched landing sequence around ``inner``, a ground-effect controller.

    Args:
        inner: the approach controller (``PIDController`` or ``LQRController`` of the
            ``ground_effect`` task), called with the height reference in place of the observed target.
        num_envs: craft per call.
        sink_rate: the approach's descent rate, m/s (default 0.3: a soft touchdown well inside 1 m/s).
        floor: the lowest height reference, m (default 0.6: below the CG height at which a level
            hull touches, 1 m, so that the descent carries on into the water).
        pitch_deg: the pitch held from touchdown, deg (default 2.5: below the touchdown attitude, so
            that the wing's lift falls and the hull stays on the water; held at 3.5 deg, the calm
            landings bounce).
        pitch_p, pitch_d: the elevator's PD gains about ``elevator_trim`` (rad per rad, rad per rad/s).
        elevator_trim: elevator about which the PD acts, rad (default: the core's level trim at
            38 m/s and the PID's trim height; the inner PID's own when it trims there).
        craft, control_dt: as for every controller; hydro: the model the trim comes from.
    """

    def __init__(
        self,
        inner: Controller,
        num_envs: int,
        sink_rate: float = 0.3,
        floor: float = 0.6,
        pitch_deg: float = 2.5,
        pitch_p: float = 2.0,
        pitch_d: float = 0.8,
        elevator_trim: float | None = None,
        hydro: str = DEFAULTS["hydro"],
        **kwargs,
    ) -> None:
        super().__init__(num_envs, **kwargs)
        if elevator_trim is None and getattr(inner, "target_speed", None) == LEVEL_TRIM_SPEED:
            elevator_trim = getattr(inner, "trim_elevator", None)  # the PID's: the same trim
        if elevator_trim is None:
            elevator_trim = float(
                Simulator(craft=self.craft, hydro=hydro).trim(LEVEL_TRIM_SPEED, TRIM_HEIGHT)["controls"][1]
            )
        self.inner = inner
        self.sink_rate = sink_rate
        self.floor = floor
        self.pitch = np.radians(pitch_deg)
        self.pitch_p, self.pitch_d, self.elevator_trim = pitch_p, pitch_d, elevator_trim
        self.start_height = np.full(num_envs, np.nan)
        self.t = np.zeros(num_envs)
        self.touched = np.zeros(num_envs, dtype=bool)

    def reset(self, mask: np.ndarray | None = None) -> None:
        m = slice(None) if mask is None else mask
        self.inner.reset(mask)
        self.start_height[m] = np.nan
        self.t[m] = 0.0
        self.touched[m] = False

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        s = decode(obs)
        fresh = np.isnan(self.start_height)
        self.start_height[fresh] = s["height"][fresh]
        reference = np.maximum(self.start_height - self.sink_rate * self.t, self.floor)
        self.t += self.dt
        approach_obs = np.array(obs, dtype=np.float32, copy=True)
        approach_obs[:, OBS_INDEX["target_height"]] = reference / OBS_SCALES[OBS_INDEX["target_height"]]
        approach_obs[:, OBS_INDEX["height_error"]] = (s["height"] - reference) / OBS_SCALES[
            OBS_INDEX["height_error"]
        ]
        approach = self.inner(approach_obs)
        self.touched |= s["hull_clearance"] <= 0.0
        elevator = self.elevator_trim + self.pitch_p * (s["theta"] - self.pitch) + self.pitch_d * s["q"]
        run_out = actions(np.zeros(len(obs)), elevator, self.craft)
        return np.where(self.touched[:, None], run_out, approach)
