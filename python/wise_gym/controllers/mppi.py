"""MPPI (model-predictive path integral control, Williams et al. 2017) as a baseline: the sampling,
the rollouts on the batch engine, the task's reward as the cost and the importance-weighted update all
run in the core (``wise_gym._core.Mppi``, GIL released); this class binds it to the environment it
controls."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._core import Mppi
from .base import Controller

__all__ = ["MPPIController"]


class MPPIController(Controller):
    """MPPI for every craft of ``env`` (a ``WiseEnv`` or ``WiseVectorEnv``, wrapped or not).

    A model-based controller: at each call it reads the state of the craft from ``env`` itself (the
    snapshot of each craft: physics, episode, weather, random stream), not from the observation, so
    it sees through the sensors' noise and latency. Each craft's ``samples`` action sequences over
    ``horizon`` control steps are flown from that snapshot by the task's own step and scored by the
    task's own reward, so it optimises what the task rewards.

    Args (each one not given is the core's default, ``wise_gym._core.Mppi.defaults()``):
        env: the environment the actions are for (the harness passes it).
        samples: sequences per craft and control step, K (default 256).
        horizon: control steps per sequence, H (default 30: 1.5 s at 20 Hz).
        temperature: λ of the weights exp(−(S − min S)/λ), in units of return (default 0.05).
        noise: standard deviations of the (throttle, elevator) action perturbations (default 0.03 each).
        model: ``"true"`` (the craft as the task drew it, its weather and its random stream: perfect
            knowledge) or ``"nominal"`` (the task file's craft, without the randomisation, and a fresh
            random stream for each sample: what a controller would have in practice).
        seed: seed of the perturbations (default 0).
        num_threads: threads of the rollouts (default: all cores).
    """

    #: Model-based: the harness builds it with the environment it controls.
    needs_env = True

    def __init__(
        self,
        env: Any,
        samples: int | None = None,
        horizon: int | None = None,
        temperature: float | None = None,
        noise: tuple[float, float] | None = None,
        model: str | None = None,
        seed: int | None = None,
        num_threads: int | None = None,
    ) -> None:
        batch = getattr(getattr(env, "unwrapped", env), "_batch", None)
        if batch is None:
            raise TypeError(f"env: expected a WiseEnv or WiseVectorEnv, got {type(env).__name__}")
        super().__init__(batch.num_envs, control_dt=batch.control_dt)
        self._batch = batch
        self._mppi = Mppi(batch, samples, horizon, temperature, noise, model, seed, num_threads)

    @property
    def samples(self) -> int:
        return self._mppi.samples

    @property
    def horizon(self) -> int:
        return self._mppi.horizon

    def reset(self, mask: np.ndarray | None = None) -> None:
        self._mppi.reset(None if mask is None else np.asarray(mask, dtype=bool))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self._mppi.act(self._batch)
