"""Shared fixtures of the wise_gym test suites.

``takeoff_run(hydro, substeps=2)`` runs the paper's scripted take-off once per session and
argument pair (``wise_gym.takeoff(..., history=True)``) and hands out the same result to every
test; its arrays are made read-only so that no test can change what another one sees.

``make_sim(...)`` hands out cached simulators that behave as new ones: building a ``Simulator``
loads and tabulates the craft (about 0.7 s), which would otherwise dominate the suite's runtime.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import wise_gym

TakeoffRun = Callable[..., dict[str, Any]]


@pytest.fixture(scope="session")
def takeoff_run() -> TakeoffRun:
    cache: dict[tuple[str, int], dict[str, Any]] = {}

    def get(hydro: str, substeps: int = 2) -> dict[str, Any]:
        key = (hydro, substeps)
        if key not in cache:
            run = wise_gym.takeoff(hydro=hydro, substeps=substeps, history=True)
            for value in run.values():
                if isinstance(value, np.ndarray):
                    value.flags.writeable = False
            cache[key] = run
        return cache[key]

    return get


@pytest.fixture(scope="session")
def make_sim() -> Callable[..., wise_gym.Simulator]:
    """Simulators cached by configuration (building one loads the craft: ~0.7 s).

    ``make_sim(num_craft=..., hydro=..., seed=..., tag=...)`` returns a simulator that behaves as
    a new one: streams restarted from ``seed`` (``reseed``) and every craft back at the static float
    at rest with its fault flag cleared (``reset(state=...)``). Pass a different ``tag`` to get a
    second, independent simulator of the same configuration.
    """
    cache: dict[tuple, wise_gym.Simulator] = {}

    def get(
        num_craft: int = 1,
        hydro: str = "planing",
        dt: float = 0.025,
        substeps: int = 2,
        num_threads: int | None = None,
        seed: int = 0,
        tag: str = "",
    ) -> wise_gym.Simulator:
        key = (num_craft, hydro, dt, substeps, num_threads, tag)
        sim = cache.get(key)
        if sim is None:
            sim = wise_gym.Simulator(
                num_craft=num_craft, hydro=hydro, dt=dt, substeps=substeps, num_threads=num_threads, seed=seed
            )
            cache[key] = sim
        sim.reseed(seed)
        h0, theta0 = sim.static_float
        sim.reset(state=np.tile([0.0, h0, 0.0, 0.0, theta0, 0.0, 0.0, 0.0], (num_craft, 1)))
        return sim

    return get
