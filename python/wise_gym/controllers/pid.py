"""A PID cascade: speed to throttle; height to pitch to elevator, with anti-windup and a
take-off sequence (hold the attitude on the water, rotate at a set speed, capture the band)."""

from __future__ import annotations

import numpy as np

from .._core import DEFAULTS, LIFTOFF_HEIGHT_M, Simulator
from .base import Controller, actions, decode

#: The loops act about the level-flight trim at ``target_speed`` and this CG height, m.
TRIM_HEIGHT = 2.1


class PIDController(Controller):
    """Batched PID cascade.

    Args:
        task: ``"takeoff"`` (full throttle through the take-off sequence, then the loops) or
            ``"ground_effect"`` (the loops from the start).
        num_envs: craft per call.
        target_speed: m/s held by the throttle loop.
        rotate_speed: m/s at which the take-off rotates from the water attitude.
        water_pitch_deg: pitch held on the water, deg.
        gains: overrides of the default gains (keys of ``PIDController.GAINS``).
        craft, hydro: the craft flown and its model (the trim the loops act about comes from it).
        control_dt: the control step, s (default: the core's).
        airspeed: hold the airspeed rather than the ground speed (a task whose
            `target.speed_reference` is "air"; default False).
    """

    GAINS = {
        "speed_p": 0.08,  # throttle per m/s
        "speed_i": 0.02,  # throttle per m/s/s
        "height_p": 0.06,  # rad of pitch per m
        "height_i": 0.01,  # rad of pitch per m/s
        "climb_d": 0.08,  # rad of pitch per m/s of climb rate
        "pitch_p": 2.0,  # rad of elevator per rad of pitch error
        "pitch_d": 0.8,  # rad of elevator per rad/s of pitch rate
        "pitch_min": np.radians(-3.0),
        "pitch_max": np.radians(8.0),
    }

    def __init__(
        self,
        task: str = "ground_effect",
        num_envs: int = 1,
        target_speed: float = 38.0,
        rotate_speed: float = 24.0,
        water_pitch_deg: float = -1.0,
        gains: dict[str, float] | None = None,
        craft: str = DEFAULTS["craft"],
        hydro: str = DEFAULTS["hydro"],
        control_dt: float = DEFAULTS["control_dt"],
        airspeed: bool = False,
    ) -> None:
        super().__init__(num_envs, craft=craft, control_dt=control_dt)
        self.airspeed = airspeed
        if task not in ("takeoff", "ground_effect"):
            raise ValueError(f"task: expected 'takeoff' or 'ground_effect', got {task!r}")
        self.task = task
        self.g = {**self.GAINS, **(gains or {})}
        self.target_speed = target_speed
        self.rotate_speed = rotate_speed
        self.water_pitch = np.radians(water_pitch_deg)
        # The trim the loops act about, from the core, for this craft.
        trim = Simulator(craft=craft, hydro=hydro).trim(target_speed, TRIM_HEIGHT)
        self.trim_pitch = float(trim["state"][4])
        self.trim_throttle, self.trim_elevator = (float(v) for v in trim["controls"])
        self.speed_int = np.zeros(num_envs)
        self.height_int = np.zeros(num_envs)
        self.rotated = np.zeros(num_envs, dtype=bool)

    def reset(self, mask: np.ndarray | None = None) -> None:
        m = slice(None) if mask is None else mask
        self.speed_int[m] = 0.0
        self.height_int[m] = 0.0
        self.rotated[m] = False

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        s = decode(obs)
        g = self.g
        theta, q, h = s["theta"], s["q"], s["height"]
        speed = s["airspeed"] if self.airspeed else s["u"] * np.cos(theta) + s["w"] * np.sin(theta)
        if self.task == "takeoff":
            self.rotated |= (speed >= self.rotate_speed) | (h >= LIFTOFF_HEIGHT_M)
        else:
            self.rotated[:] = True
        # Height to pitch (integrator frozen while the pitch demand is saturated: anti-windup).
        h_err = s["target_height"] - h
        pitch_ref = (
            self.trim_pitch
            + g["height_p"] * h_err
            + g["height_i"] * self.height_int
            - g["climb_d"] * s["climb_rate"]
        )
        saturated = (pitch_ref <= g["pitch_min"]) | (pitch_ref >= g["pitch_max"])
        self.height_int += np.where(self.rotated & ~saturated, h_err * self.dt, 0.0)
        pitch_ref = np.clip(pitch_ref, g["pitch_min"], g["pitch_max"])
        pitch_ref = np.where(self.rotated, pitch_ref, self.water_pitch)
        # Pitch to elevator (positive elevator pitches the nose down).
        elevator = self.trim_elevator + g["pitch_p"] * (theta - pitch_ref) + g["pitch_d"] * q
        # Speed to throttle, with the same anti-windup; full throttle until the target speed.
        v_err = self.target_speed - speed
        throttle = self.trim_throttle + g["speed_p"] * v_err + g["speed_i"] * self.speed_int
        sat_t = (throttle <= 0.0) | (throttle >= 1.0)
        self.speed_int += np.where(~sat_t, v_err * self.dt, 0.0)
        if self.task == "takeoff":
            throttle = np.where(speed < self.target_speed - 1.0, 1.0, throttle)
        return actions(np.clip(throttle, 0.0, 1.0), elevator, self.craft)
