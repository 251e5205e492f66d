"""What every controller shares: the observation layout and the action mapping."""

from __future__ import annotations

import numpy as np

from .._core import OBS_NAMES
from .._core import OBS_SCALES as _OBS_SCALES
from ..envs import OBS_BOUND

__all__ = ["Controller", "OBS_INDEX", "OBS_SCALES", "decode", "elevator_action", "throttle_action"]

#: Observation entries (see the README's observation table) and their scales, from the core.
OBS_INDEX = {name: i for i, name in enumerate(OBS_NAMES)}
OBS_SCALES = np.array(_OBS_SCALES)
#: Elevator limits of wise18, rad (the action maps linearly onto them).
ELEVATOR_LIMITS = (np.radians(-25.0), np.radians(20.0))


def decode(obs: np.ndarray) -> dict[str, np.ndarray]:
    """Physical quantities (SI, rad) from a batch of observations (N, 14)."""
    obs = np.asarray(obs, dtype=np.float64)
    if obs.ndim != 2 or obs.shape[1] != len(OBS_SCALES):
        raise ValueError(f"obs: expected shape (N, {len(OBS_SCALES)}), got {obs.shape}")
    values = np.clip(obs, -OBS_BOUND, OBS_BOUND) * OBS_SCALES
    return {name: values[:, i] for name, i in OBS_INDEX.items()}


def elevator_action(elevator_rad: np.ndarray) -> np.ndarray:
    """Action for an elevator command (rad, + nose down)."""
    lo, hi = ELEVATOR_LIMITS
    return np.clip(2.0 * (np.asarray(elevator_rad) - lo) / (hi - lo) - 1.0, -1.0, 1.0)


def throttle_action(throttle: np.ndarray) -> np.ndarray:
    """Action for a throttle command in [0, 1]."""
    return np.clip(2.0 * np.asarray(throttle) - 1.0, -1.0, 1.0)


class Controller:
    """Base class: batched, with per-craft state reset by mask."""

    def __init__(self, num_envs: int) -> None:
        self.num_envs = num_envs

    def reset(self, mask: np.ndarray | None = None) -> None:
        """Forget the state of the craft selected by ``mask`` (all if None)."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        raise NotImplementedError
