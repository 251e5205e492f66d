"""Histories for the plots: the state trajectory of a run with the core's force breakdown and its
description (hull clearance, h/c, regime) at every sample. numpy and the core only, no matplotlib.

- :func:`takeoff_history`: the paper's scripted take-off (``wise_gym.takeoff(..., history=True)``);
- :func:`rollout_history`: one craft of a :class:`~wise_gym.Simulator` rollout;
- :func:`history_from_states`: any state trajectory.

R/W is the water resistance over the craft's weight, both from the core (the weight is the craft's
mass times the core's gravity, ``craft_info(craft)["weight_n"]``).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .._core import DEFAULTS, LIFTOFF_HEIGHT_M, Simulator, craft_info, describe, takeoff

__all__ = [
    "history_from_states",
    "liftoff_index",
    "liftoff_time",
    "resistance_over_weight",
    "rollout_history",
    "takeoff_history",
]

#: What ``describe`` adds to a history (its ``cv`` and ``airspeed`` are force columns already).
_DESCRIBED = ("hull_clearance", "wing_height_over_chord", "ground_speed", "climb_rate", "regime")


def _given(**kwargs: Any) -> dict[str, Any]:
    """The keyword arguments that were given (``None`` leaves the core's default)."""
    return {k: v for k, v in kwargs.items() if v is not None}


def resistance_over_weight(hydro_fx, hydro_fz, theta, weight_n: float) -> np.ndarray:
    """Water resistance over weight: R/W = -(F_x cos(theta) + F_z sin(theta)) / W, the horizontal
    water force (body axes to Earth) over the craft's weight ``weight_n`` (N)."""
    theta = np.asarray(theta)
    return -(np.asarray(hydro_fx) * np.cos(theta) + np.asarray(hydro_fz) * np.sin(theta)) / weight_n


def history_from_states(
    t: np.ndarray,
    states: np.ndarray,
    *,
    craft: str | os.PathLike[str] | None = None,
    hydro: str | None = None,
    sim: Simulator | None = None,
) -> dict[str, Any]:
    """Forces along a state trajectory: ``t`` (K,), ``states`` (K, S) in, a history dict out.

    The forces are those of ``Simulator.forces()`` at each state (they depend on the state only); a
    one-craft simulator of ``craft`` and ``hydro`` (the core's defaults if ``None``) is built for it
    unless ``sim`` is given (its state is overwritten; its craft and hydro method are then used).
    The dict holds ``craft`` (as given), ``craft_name``, ``hydro``, ``mass_kg``, ``weight_n``,
    ``t``, ``states``, ``forces`` (K, F), ``force_names``, each state and force column by name,
    the core's ``describe`` columns (``hull_clearance``, ``wing_height_over_chord``,
    ``ground_speed``, ``climb_rate``, ``regime``; NaN, and regime 255, at non-finite states), and
    ``speed`` (the airspeed, m/s), ``theta_deg``, ``alpha_deg`` and ``rw`` (R/W).
    """
    if sim is None:
        kwargs = _given(craft=None if craft is None else os.fspath(craft), hydro=hydro)
        sim = Simulator(num_craft=1, num_threads=1, **kwargs)
    craft = sim.craft if craft is None else os.fspath(craft)
    names = list(sim.state_names)
    t = np.asarray(t, dtype=np.float64)
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or states.shape[1] != len(names) or t.shape != (states.shape[0],):
        raise ValueError(f"states must be (K, {len(names)}) and t (K,), got {states.shape} and {t.shape}")
    forces = np.empty((len(states), len(sim.force_names)))
    row = np.empty((1, len(names)))
    for k, state in enumerate(states):
        row[0] = state
        sim.reset(state=row)
        forces[k] = sim.forces()[0]
    info = craft_info(craft)
    out: dict[str, Any] = {
        "craft": craft,
        "craft_name": info["name"],
        "hydro": sim.hydro,
        "mass_kg": float(info["mass_kg"]),
        "weight_n": float(info["weight_n"]),
        "t": t,
        "states": states,
        "forces": forces,
        "force_names": list(sim.force_names),
    }
    for i, name in enumerate(names):
        out[name] = states[:, i]
    for i, name in enumerate(sim.force_names):
        out[name] = forces[:, i]
    finite = np.isfinite(states).all(axis=1)
    described = describe(states[finite], craft, sim.hydro) if finite.any() else {}
    for name in _DESCRIBED:
        column = np.full(len(states), 255 if name == "regime" else np.nan)
        if name in described:
            column[finite] = described[name]
        out[name] = column.astype(np.uint8) if name == "regime" else column
    theta = out["theta"]
    out["speed"] = out["airspeed"]
    out["theta_deg"] = np.degrees(theta)
    out["alpha_deg"] = np.degrees(out["alpha"])
    out["rw"] = resistance_over_weight(out["hydro_fx"], out["hydro_fz"], theta, out["weight_n"])
    return out


def takeoff_history(
    hydro: str | None = None, craft: str | os.PathLike[str] | None = None, substeps: int | None = None
) -> dict[str, Any]:
    """The paper's scripted take-off with its force breakdown at every RK4 step of the engine (every
    control instant, and between two where the control step was flown in its physics steps).

    The summary of ``wise_gym.takeoff`` is under ``"summary"`` (lift-off time, distance, ...), the
    throttle and elevator commands of each control step under ``"commands"``. ``None`` arguments
    are the core's defaults.
    """
    craft = DEFAULTS["craft"] if craft is None else os.fspath(craft)
    run = takeoff(history=True, **_given(craft=craft, hydro=hydro, substeps=substeps))
    sim = Simulator(
        num_craft=1,
        dt=run["dt_s"],
        num_threads=1,
        **_given(craft=craft, hydro=run["hydro"], substeps=substeps),
    )
    out = history_from_states(run["t"], run["states"], craft=craft, sim=sim)
    out["commands"] = run["commands"]
    out["summary"] = {k: v for k, v in run.items() if not isinstance(v, np.ndarray)}
    return out


def rollout_history(
    sim: Simulator, controls: np.ndarray, craft_index: int = 0, *, craft: str | None = None
) -> dict[str, Any]:
    """Roll ``sim`` out from its current state with ``controls`` (T, N, 2) (or (T, 2) for every craft)
    and return the history of craft ``craft_index`` (see :func:`history_from_states`)."""
    controls = np.asarray(controls, dtype=np.float64)
    if controls.ndim == 2:
        controls = np.repeat(controls[:, None, :], sim.num_craft, axis=1)
    states = sim.rollout(np.ascontiguousarray(controls))[:, craft_index, :].copy()
    t = np.arange(len(states)) * sim.control_dt
    name = sim.craft if craft is None else craft
    probe = Simulator(
        craft=name, num_craft=1, hydro=sim.hydro, dt=sim.dt, substeps=sim.substeps, num_threads=1
    )
    out = history_from_states(t, states, craft=name, sim=probe)
    out["commands"] = controls[:, craft_index, :]
    return out


def liftoff_index(hist: dict[str, Any]) -> int | None:
    """First sample with the CG at the core's lift-off height or above (the paper's lift-off)."""
    above = np.flatnonzero(hist["h"] >= LIFTOFF_HEIGHT_M)
    return int(above[0]) if above.size else None


def liftoff_time(hist: dict[str, Any]) -> float | None:
    """The lift-off time: the core's summary's if there is one, else the first sample at the height."""
    summary = hist.get("summary", {})
    if summary.get("liftoff_time_s") is not None:
        return float(summary["liftoff_time_s"])
    k = liftoff_index(hist)
    return None if k is None else float(hist["t"][k])
