"""LQR about trimmed ground-effect flight, from the engine's ``trim`` and ``linearize``: with
integral action on the height and speed errors (so a constant disturbance leaves no steady error)
and gains scheduled over speed (each design point a trim of the core)."""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_continuous_are

from .._core import DEFAULTS, Simulator, craft_info
from .base import Controller, actions, decode
from .pid import PIDController

#: States used by the regulator (indices into the simulator state): h, u, w, theta, q,
#: throttle, elevator (x is ignorable).
STATES = [1, 2, 3, 4, 5, 6, 7]
#: Bryson's rule: the largest acceptable deviation of each state and input.
STATE_SCALES = np.array([0.05, 2.0, 1.0, np.radians(2.0), np.radians(10.0), 0.5, np.radians(10.0)])
INPUT_SCALES = np.array([0.2, np.radians(2.0)])
#: ... and of the integrals of the height error (m s) and of the speed error (m).
INTEGRAL_SCALES = np.array([0.3, 10.0])
#: Design speeds of the gain schedule, m/s. One point: scheduling over 34/38/42 m/s (the
#: ground-effect task's start speeds) was measured and did not pay (256 episodes: success 91.0 %
#: against 89.1 %, but mean return 24.7 against 25.9 and 1.2 % crashes against none).
SCHEDULE_SPEEDS = (38.0,)


def _design(sim: Simulator, speed: float, height: float, integral: bool) -> dict[str, np.ndarray]:
    """Trim, linearisation and LQR gain at one design point; the gain acts on the deviation from
    trim, followed by the integrals of the height and ground-speed errors when ``integral``."""
    trim = sim.trim(speed, height)
    a, b = sim.linearize(trim["state"], trim["controls"])
    a, b = a[np.ix_(STATES, STATES)], b[STATES, :]
    q = np.diag(1.0 / STATE_SCALES**2)
    if integral:
        # The outputs integrated: h, and the ground speed dx/dt = u cos(theta) + w sin(theta)
        # (MODEL.md section 1), linearised about the trim.
        u0, w0, th0 = trim["state"][[2, 3, 4]]
        c = np.zeros((2, len(STATES)))
        c[0, 0] = 1.0
        c[1, 1], c[1, 2], c[1, 3] = np.cos(th0), np.sin(th0), -u0 * np.sin(th0) + w0 * np.cos(th0)
        a = np.block([[a, np.zeros((len(STATES), 2))], [c, np.zeros((2, 2))]])
        b = np.vstack([b, np.zeros((2, 2))])
        q = np.diag(np.concatenate([1.0 / STATE_SCALES**2, 1.0 / INTEGRAL_SCALES**2]))
    r = np.diag(1.0 / INPUT_SCALES**2)
    p = solve_continuous_are(a, b, q, r)
    gain = np.linalg.solve(r, b.T @ p)
    closed = np.linalg.eigvals(a - b @ gain)
    if not np.all(closed.real < 0):
        raise RuntimeError(f"LQR: closed loop not stable at {speed} m/s, {height} m: {closed}")
    return {"gain": gain, "x": trim["state"][STATES], "u": trim["controls"], "poles": closed, "speed": speed}


class LQRController(Controller):
    """Linear-quadratic regulator about level flight at ``height``; the height reference follows
    the observed target and the speed reference is ``speed``. With ``integral`` (default) the
    integrals of the height and speed errors are states of the regulator (frozen while an actuator
    saturates: anti-windup); ``schedule`` gives the design speeds whose gains and trims are
    interpolated linearly in the current ground speed (one speed: no scheduling). For the take-off
    task, the PID take-off sequence runs until the craft is airborne at speed, then the regulator
    takes over.

    Args:
        task: ``"ground_effect"`` or ``"takeoff"``.
        num_envs: craft per call.
        speed, height: the speed reference (m/s) and the design height (m) (default 38 m/s, 2.1 m).
        integral: integral action on the height and speed errors (default True).
        schedule: design speeds, m/s (default: 38 alone, see ``SCHEDULE_SPEEDS``).
        craft, hydro: the model linearised (default: the core's).
        control_dt: the control step, s (the integrators' step).
        airspeed: schedule on, integrate and hold the airspeed rather than the ground speed (a task
            whose `target.speed_reference` is "air"; default False).
    """

    def __init__(
        self,
        task: str = "ground_effect",
        num_envs: int = 1,
        speed: float = 38.0,
        height: float = 2.1,
        integral: bool = True,
        schedule: tuple[float, ...] = SCHEDULE_SPEEDS,
        craft: str = DEFAULTS["craft"],
        hydro: str = DEFAULTS["hydro"],
        control_dt: float = DEFAULTS["control_dt"],
        airspeed: bool = False,
    ) -> None:
        super().__init__(num_envs, craft=craft, control_dt=control_dt)
        self.airspeed = airspeed
        sim = Simulator(craft=craft, hydro=hydro)
        self.designs = [_design(sim, v, height, integral) for v in sorted(schedule)]
        self.speeds = np.array([d["speed"] for d in self.designs])
        self.integral = integral
        self.speed_ref = speed
        self.elevator_limits = craft_info(craft)["elevator_limits_rad"]
        self.z = np.zeros((num_envs, 2))
        self.task = task
        self.takeoff = (
            PIDController(task="takeoff", num_envs=num_envs, craft=craft, hydro=hydro, control_dt=control_dt)
            if task == "takeoff"
            else None
        )
        self.engaged = np.zeros(num_envs, dtype=bool) if task == "takeoff" else np.ones(num_envs, dtype=bool)

    @property
    def closed_loop_poles(self) -> np.ndarray:
        """Closed-loop poles at the design speed nearest the reference."""
        return self.designs[int(np.argmin(np.abs(self.speeds - self.speed_ref)))]["poles"]

    def reset(self, mask: np.ndarray | None = None) -> None:
        m = slice(None) if mask is None else mask
        self.z[m] = 0.0
        if self.takeoff is not None:
            self.takeoff.reset(mask)
            self.engaged[m] = False

    def _scheduled(self, speed: np.ndarray, key: str) -> np.ndarray:
        """A design quantity interpolated linearly in speed (held beyond the schedule's ends)."""
        values = np.stack([d[key] for d in self.designs])
        if len(self.designs) == 1:
            return np.broadcast_to(values[0], (len(speed), *values.shape[1:]))
        k = np.clip(np.searchsorted(self.speeds, speed) - 1, 0, len(self.speeds) - 2)
        lo, hi = self.speeds[k], self.speeds[k + 1]
        f = np.clip((speed - lo) / (hi - lo), 0.0, 1.0).reshape(-1, *([1] * (values.ndim - 1)))
        return values[k] * (1.0 - f) + values[k + 1] * f

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        s = decode(obs)
        x = np.stack([s["height"], s["u"], s["w"], s["theta"], s["q"], s["throttle"], s["elevator"]], axis=1)
        speed = s["u"] * np.cos(s["theta"]) + s["w"] * np.sin(s["theta"])
        if self.airspeed:
            # Through the wind: the trim's u is the air's, which differs from the ground's by
            # about the wind along the track (airspeed - ground speed).
            x[:, 1] += s["airspeed"] - speed
            speed = s["airspeed"]
        gain = self._scheduled(speed, "gain")
        ref = self._scheduled(speed, "x").copy()
        ref[:, 0] = s["target_height"]
        dev = x - ref
        if self.integral:
            dev = np.concatenate([dev, self.z], axis=1)
        u = self._scheduled(speed, "u") - np.einsum("nij,nj->ni", gain, dev)
        lo, hi = self.elevator_limits
        saturated = (u[:, 0] <= 0.0) | (u[:, 0] >= 1.0) | (u[:, 1] <= lo) | (u[:, 1] >= hi)
        active = self.engaged & ~saturated
        errors = np.stack([s["height"] - s["target_height"], speed - self.speed_ref], axis=1)
        self.z += np.where(active[:, None], errors * self.dt, 0.0)
        action = actions(np.clip(u[:, 0], 0.0, 1.0), u[:, 1], self.craft)
        if self.takeoff is None:
            return action
        fallback = self.takeoff(obs)
        self.engaged |= (s["height"] > 1.6) & (s["hull_clearance"] > 0.2) & (s["u"] > 30.0)
        return np.where(self.engaged[:, None], action, fallback)
