"""The paper's plots from the simulator (matplotlib, drawn off-screen with the Agg canvas).

- :func:`takeoff_history` runs the scripted take-off (``wise_gym.takeoff(..., history=True)``)
  and adds the force breakdown at every sample; :func:`rollout_history` does the same for a
  :class:`~wise_gym.Simulator` rollout, :func:`history_from_states` for any state trajectory.
- :func:`time_history_figures` draws the time histories of the paper's Figs. 18-30 (path, speed,
  angle of attack, attitude, aerodynamic axial/normal force and moment, hydrodynamic axial/normal
  force and moment, thrust), one figure each, and :func:`time_history_grid` all of them in one.
- :func:`hydrostatic_figures` draws Figs. 5-7 (buoyant force in kg and the x, z of its centre
  against the CG height for pitch angles -10 to 10 deg) with :func:`hydrostatic_grid`.
- :func:`resistance_figure` draws resistance over weight against C_v on the water before lift-off,
  R/W = -(F_hx cos(theta) + F_hz sin(theta)) / (m g) (the horizontal water force, body axes to Earth).
- :func:`takeoff_frames` tiles rendered frames of a take-off (``wise_gym.rendering``, needs pygame).
- :func:`write_takeoff` writes the figures of one take-off as PNG files (``python -m wise_gym plot``).

No pyplot: every figure is a :class:`matplotlib.figure.Figure`, so the caller's backend is untouched.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ._core import Simulator, buoyancy, takeoff

__all__ = [
    "G",
    "PITCHES_DEG",
    "SCHEDULE",
    "elevator_schedule_deg",
    "history_from_states",
    "hydrostatic_curves",
    "hydrostatic_figures",
    "hydrostatic_grid",
    "resistance_figure",
    "resistance_over_weight",
    "rollout_history",
    "save",
    "save_image",
    "takeoff_frames",
    "takeoff_history",
    "time_history_figures",
    "time_history_grid",
    "write_hydrostatics",
    "write_readme_figures",
    "write_takeoff",
]

G = 9.81
#: Pitch angles of the hydrostatic curves (the paper's Figs. 5-7), deg.
PITCHES_DEG = tuple(range(-10, 11, 2))
#: The paper's elevator program: held at 5 deg (nose down) to 16 s, then to -14 deg by 20 s.
SCHEDULE = {"initial_deg": 5.0, "rotate_at_s": 16.0, "rotate_deg": -14.0, "ramp_s": 4.0}
_LABEL = {"hydrostatic": "method 1 (hydrostatic)", "planing": "method 2 (planing)"}


def elevator_schedule_deg(t: float | np.ndarray, schedule: dict[str, float] | None = None):
    """The scripted elevator command (deg) at time ``t``: a smoothstep ramp, as in the core."""
    s = SCHEDULE if schedule is None else schedule
    r = np.clip((np.asarray(t, dtype=float) - s["rotate_at_s"]) / s["ramp_s"], 0.0, 1.0)
    return s["initial_deg"] + (s["rotate_deg"] - s["initial_deg"]) * (3.0 * r * r - 2.0 * r**3)


# -- histories -----------------------------------------------------------------------------------------


def history_from_states(
    t: np.ndarray,
    states: np.ndarray,
    *,
    craft: str = "wise18",
    hydro: str = "planing",
    sim: Simulator | None = None,
    mass_kg: float | None = None,
) -> dict[str, Any]:
    """Forces along a state trajectory: ``t`` (K,), ``states`` (K, 8) in, a history dict out.

    The forces are those of ``Simulator.forces()`` at each state (they depend on the state only); a
    one-craft simulator of ``craft`` and ``hydro`` is built for it unless ``sim`` is given (its state
    is overwritten). The dict holds ``t``, ``states``, ``forces`` (K, F), ``force_names``, each state
    and force column by name, and ``speed`` (m/s), ``theta_deg``, ``alpha_deg``, ``rw`` (R/W),
    ``clearance`` is not included (see ``wise_gym.rendering.CraftGeometry.hull_clearance``).
    """
    t = np.asarray(t, dtype=np.float64)
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or states.shape[1] != 8 or t.shape != (states.shape[0],):
        raise ValueError(f"states must be (K, 8) and t (K,), got {states.shape} and {t.shape}")
    if sim is None:
        sim = Simulator(craft=craft, num_craft=1, hydro=hydro, num_threads=1)
    forces = np.empty((len(states), len(sim.force_names)))
    row = np.empty((1, 8))
    for k, state in enumerate(states):
        row[0] = state
        sim.reset(state=row)
        forces[k] = sim.forces()[0]
    if mass_kg is None:
        from .rendering import CraftGeometry  # tomllib only, no pygame needed for this

        mass_kg = CraftGeometry.load(craft).mass_kg
    out: dict[str, Any] = {
        "craft": craft,
        "hydro": sim.hydro,
        "mass_kg": float(mass_kg),
        "t": t,
        "states": states,
        "forces": forces,
        "force_names": list(sim.force_names),
    }
    for i, name in enumerate(sim.state_names):
        out[name] = states[:, i]
    for i, name in enumerate(sim.force_names):
        out[name] = forces[:, i]
    out["speed"] = np.hypot(states[:, 2], states[:, 3])
    out["theta_deg"] = np.degrees(states[:, 4])
    out["alpha_deg"] = np.degrees(out["alpha"])
    out["rw"] = resistance_over_weight(out["hydro_fx"], out["hydro_fz"], states[:, 4], mass_kg)
    return out


def resistance_over_weight(hydro_fx, hydro_fz, theta, mass_kg: float = 7200.0):
    """Water resistance over weight: R/W = -(F_x cos(theta) + F_z sin(theta)) / (m g)."""
    theta = np.asarray(theta)
    return -(np.asarray(hydro_fx) * np.cos(theta) + np.asarray(hydro_fz) * np.sin(theta)) / (mass_kg * G)


def takeoff_history(hydro: str = "planing", craft: str = "wise18", substeps: int = 2) -> dict[str, Any]:
    """The paper's scripted take-off with its force breakdown at every physics step.

    The summary of ``wise_gym.takeoff`` is under ``"summary"`` (lift-off time, distance, ...), the
    elevator and throttle commands of each control step under ``"commands"``.
    """
    run = takeoff(craft=craft, hydro=hydro, substeps=substeps, history=True)
    sim = Simulator(craft=craft, num_craft=1, hydro=hydro, dt=run["dt_s"], substeps=substeps, num_threads=1)
    out = history_from_states(run["t"], run["states"], craft=craft, hydro=hydro, sim=sim)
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
    out = history_from_states(t, states, craft=name, hydro=sim.hydro, sim=probe)
    out["commands"] = controls[:, craft_index, :]
    return out


def _liftoff_index(hist: dict[str, Any]) -> int | None:
    """First sample with the CG at 1 m or more (the paper's lift-off)."""
    above = np.flatnonzero(hist["h"] >= 1.0)
    return int(above[0]) if above.size else None


def _liftoff_time(hist: dict[str, Any]) -> float | None:
    summary = hist.get("summary", {})
    if summary.get("liftoff_time_s") is not None:
        return float(summary["liftoff_time_s"])
    k = _liftoff_index(hist)
    return None if k is None else float(hist["t"][k])


# -- figures -------------------------------------------------------------------------------------------


def _series(hist: dict[str, Any]) -> list[dict[str, Any]]:
    """The time-history panels: key, paper figure(s), title, y label, curves (label, values, style)."""
    planing = hist["hydro"] == "planing"

    def parts(axis: str) -> list[tuple[str, np.ndarray, dict]]:
        curves = [("total", hist[f"hydro_{axis}"], {"lw": 1.6, "color": "C0"})]
        for k, part in enumerate(("hydrostatic", "planing", "friction", "damping")):
            values = hist[f"{part}_{axis}"]
            if np.nanmax(np.abs(values)) > 1e-6:
                curves.append((part, values, {"lw": 0.9, "ls": "--", "color": f"C{k + 1}"}))
        return curves

    return [
        {"key": "fig18_path", "fig": "18", "title": "Motion path", "ylabel": "height h (m)", "xkey": "x"},
        {"key": "fig19_speed", "fig": "19", "title": "Velocity", "ylabel": "speed V (m/s)", "y": "speed"},
        {
            "key": "fig20_alpha",
            "fig": "20",
            "title": "Angle of attack",
            "ylabel": "alpha (deg)",
            "y": "alpha_deg",
        },
        {"key": "fig21_theta", "fig": "21", "title": "Attitude", "ylabel": "theta (deg)", "y": "theta_deg"},
        {
            "key": "fig22_aero_axial",
            "fig": "22",
            "title": "Aerodynamic axial force",
            "ylabel": "Fx aero (N)",
            "y": "aero_fx",
        },
        {
            "key": "fig23_aero_normal",
            "fig": "23",
            "title": "Aerodynamic normal force",
            "ylabel": "Fz aero (N)",
            "y": "aero_fz",
        },
        {
            "key": "fig24_aero_moment",
            "fig": "24",
            "title": "Aerodynamic moment",
            "ylabel": "M aero (N m)",
            "y": "aero_m",
        },
        {
            "key": "fig25_hydro_axial",
            "loc": "lower right",
            "fig": "25",
            "title": "Hydrodynamic axial force",
            "ylabel": "Fx hydro (N)",
            "curves": parts("fx"),
        },
        {
            "key": "fig26_hydro_normal",
            "loc": "lower right",
            "fig": "26, 29" if planing else "26",
            "title": "Hydrodynamic (planing) normal force" if planing else "Hydrodynamic normal force",
            "ylabel": "Fz hydro (N)",
            "curves": parts("fz"),
        },
        {
            "key": "fig27_hydro_moment",
            "loc": "lower right",
            "fig": "27, 30" if planing else "27",
            "title": "Hydrodynamic (planing) moment" if planing else "Hydrodynamic moment",
            "ylabel": "M hydro (N m)",
            "curves": parts("m"),
        },
        {"key": "fig28_thrust", "fig": "28", "title": "Thrust", "ylabel": "thrust (N)", "y": "thrust_fx"},
    ]


def _draw_panel(ax: Any, hist: dict[str, Any], panel: dict[str, Any], small: bool = False) -> None:
    t = hist["t"]
    liftoff = _liftoff_time(hist)
    fs = 8 if small else 10
    if panel.get("xkey") == "x":
        ax.plot(hist["x"], hist["h"], color="C0", lw=1.6, label="CG path")
        ax.axhline(0.0, color="0.3", lw=0.8)
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":", label="lift-off height 1 m")
        k = _liftoff_index(hist)
        if k is not None:
            ax.plot(
                hist["x"][k], hist["h"][k], "o", color="C3", ms=5, label=f"lift-off, {hist['x'][k]:.0f} m"
            )
        if hist["hydro"] == "hydrostatic":
            ax.plot(400.0, 1.0, "s", color="k", mfc="none", ms=6, label="paper: lift-off at 400 m")
        ax.set_xlabel("distance x (m)", fontsize=fs)
    else:
        curves = panel.get("curves") or [(None, hist[panel["y"]], {"lw": 1.6, "color": "C0"})]
        for label, values, style in curves:
            ax.plot(t, values, label=label, **style)
        if liftoff is not None:
            ax.axvline(liftoff, color="C3", lw=0.8, ls=":", label=f"lift-off {liftoff:.1f} s")
        if panel["key"] == "fig27_hydro_moment" and hist["hydro"] == "planing":
            ax.plot(8.0, -2.7e5, "x", color="k", ms=7, label="paper's failure: -270 kN m at 8 s")
        ax.set_xlabel("time t (s)", fontsize=fs)
        ax.set_xlim(t[0], t[-1])
    ax.set_ylabel(panel["ylabel"], fontsize=fs)
    ax.set_title(f"{panel['title']} (paper Fig. {panel['fig']})", fontsize=fs + 1)
    ax.grid(True, alpha=0.3)
    ax.tick_params(labelsize=fs - 1)
    handles, _ = ax.get_legend_handles_labels()
    if len(handles) > 1:
        ax.legend(fontsize=fs - 2, loc=panel.get("loc", "upper left"))


def time_history_figures(hist: dict[str, Any]) -> dict[str, Figure]:
    """One figure per time history of the paper's Figs. 18-30, keyed ``fig18_path`` ... ``fig28_thrust``."""
    figures = {}
    for panel in _series(hist):
        fig = Figure(figsize=(6.4, 4.0))
        fig.subplots_adjust(left=0.14, right=0.97, bottom=0.12, top=0.88)
        ax = fig.add_subplot()
        _draw_panel(ax, hist, panel)
        fig.suptitle(f"{hist['craft']}, {_LABEL.get(hist['hydro'], hist['hydro'])}", fontsize=9)
        figures[panel["key"]] = fig
    return figures


def time_history_grid(hist: dict[str, Any]) -> Figure:
    """All the time histories in one 4 x 3 grid, with C_v in the last panel."""
    fig = Figure(figsize=(15.0, 13.0))
    fig.subplots_adjust(left=0.06, right=0.985, bottom=0.04, top=0.95, wspace=0.25, hspace=0.32)
    axes = fig.subplots(4, 3).ravel()
    for ax, panel in zip(axes, _series(hist), strict=False):
        _draw_panel(ax, hist, panel, small=True)
    ax = axes[-1]
    ax.plot(hist["t"], hist["cv"], color="C0", lw=1.6)
    ax.axhline(3.0, color="0.4", lw=0.8, ls="--", label="critical C_v = 3")
    liftoff = _liftoff_time(hist)
    if liftoff is not None:
        ax.axvline(liftoff, color="C3", lw=0.8, ls=":", label=f"lift-off {liftoff:.1f} s")
    ax.set_xlim(hist["t"][0], hist["t"][-1])
    ax.set_xlabel("time t (s)", fontsize=8)
    ax.set_ylabel("C_v = V / sqrt(g b)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title("Speed coefficient", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6)
    summary = hist.get("summary", {})
    extra = ""
    if summary.get("liftoff_time_s") is not None:
        extra = (
            f": lift-off at {summary['liftoff_time_s']:.1f} s, {summary['liftoff_distance_m']:.0f} m, "
            f"{summary['liftoff_speed_ms']:.1f} m/s"
        )
    fig.suptitle(
        f"Take-off of {hist['craft']}, {_LABEL.get(hist['hydro'], hist['hydro'])}{extra}", fontsize=13
    )
    return fig


def hydrostatic_curves(
    craft: str = "wise18",
    heights: np.ndarray | None = None,
    pitches_deg: Sequence[float] = PITCHES_DEG,
) -> dict[str, np.ndarray]:
    """Buoyant force (kg), its centre x, z (m, body axes) over CG heights (m) and pitch angles (deg),
    from ``wise_gym.physics.buoyancy``; the centre is NaN where the hull is clear of the water."""
    h = np.linspace(-0.75, 1.25, 81) if heights is None else np.asarray(heights, dtype=float)
    p = np.asarray(pitches_deg, dtype=float)
    force = np.zeros((len(p), len(h)))
    x = np.full_like(force, np.nan)
    z = np.full_like(force, np.nan)
    for i, pitch in enumerate(p):
        for j, height in enumerate(h):
            b = buoyancy(craft, float(height), math.radians(pitch))
            force[i, j] = b["force"] / G
            if b["force"] > 1e-6:
                x[i, j], z[i, j] = b["x"], b["z"]
    return {"height": h, "pitch_deg": p, "force_kg": force, "x": x, "z": z}


_HYDROSTATIC_PANELS = [
    ("fig05_buoyant_force", "5", "Buoyant force", "buoyant force (kg)", "force_kg"),
    ("fig06_buoyancy_centre_x", "6", "Centre of buoyant force, x", "x_fb (m, forward of the CG)", "x"),
    ("fig07_buoyancy_centre_z", "7", "Centre of buoyant force, z", "z_fb (m, below the CG)", "z"),
]


def _draw_hydrostatic(ax: Any, curves: dict[str, np.ndarray], panel: tuple, mass_kg: float, small=False):
    key, fig_no, title, ylabel, column = panel
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    n = len(curves["pitch_deg"])
    colors = [cmap(k / max(n - 1, 1)) for k in range(n)]
    for k, pitch in enumerate(curves["pitch_deg"]):
        ax.plot(curves["height"], curves[column][k], color=colors[k], lw=1.2, label=f"theta = {pitch:g} deg")
    if column == "force_kg":
        ax.axhline(mass_kg, color="k", lw=0.8, ls="--", label=f"weight {mass_kg:.0f} kg")
    fs = 8 if small else 10
    ax.set_xlabel("height of the CG above the water, H (m)", fontsize=fs)
    ax.set_ylabel(ylabel, fontsize=fs)
    ax.set_title(f"{title} (paper Fig. {fig_no})", fontsize=fs + 1)
    ax.grid(True, alpha=0.3)
    ax.tick_params(labelsize=fs - 1)
    ax.legend(fontsize=fs - 3, ncols=2)


def hydrostatic_figures(
    curves: dict[str, np.ndarray] | None = None, craft: str = "wise18"
) -> dict[str, Figure]:
    """Figs. 5-7: buoyant force and its centre against height, one curve per pitch angle."""
    from .rendering import CraftGeometry

    curves = hydrostatic_curves(craft) if curves is None else curves
    mass = CraftGeometry.load(craft).mass_kg
    figures = {}
    for panel in _HYDROSTATIC_PANELS:
        fig = Figure(figsize=(6.4, 4.4))
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.12, top=0.92)
        _draw_hydrostatic(fig.add_subplot(), curves, panel, mass)
        figures[panel[0]] = fig
    return figures


def hydrostatic_grid(curves: dict[str, np.ndarray] | None = None, craft: str = "wise18") -> Figure:
    """Figs. 5-7 side by side."""
    from .rendering import CraftGeometry

    curves = hydrostatic_curves(craft) if curves is None else curves
    mass = CraftGeometry.load(craft).mass_kg
    fig = Figure(figsize=(16.0, 5.0))
    fig.subplots_adjust(left=0.05, right=0.99, bottom=0.11, top=0.87, wspace=0.2)
    for ax, panel in zip(fig.subplots(1, 3), _HYDROSTATIC_PANELS, strict=True):
        _draw_hydrostatic(ax, curves, panel, mass, small=True)
    fig.suptitle(f"Hydrostatics of the {craft} hull (section integration)", fontsize=12)
    return fig


def resistance_figure(histories: Sequence[dict[str, Any]]) -> Figure:
    """R/W against C_v on the water before lift-off, one curve per history (e.g. both hydro methods)."""
    fig = Figure(figsize=(6.8, 4.4))
    fig.subplots_adjust(left=0.11, right=0.97, bottom=0.12, top=0.92)
    ax = fig.add_subplot()
    top = 0.0
    for k, hist in enumerate(histories):
        liftoff = _liftoff_time(hist)
        on_water = hist["t"] <= (liftoff if liftoff is not None else np.inf)
        cv, rw = hist["cv"][on_water], hist["rw"][on_water]
        top = max(top, float(np.nanmax(rw, initial=0.0)))
        label = _LABEL.get(hist["hydro"], hist["hydro"])
        if rw.size and np.nanmax(np.abs(rw)) < 1e-6:
            label += ": no water resistance"
        ax.plot(cv, rw, color=f"C{k}", lw=1.5, label=label)
        if rw.size and np.nanmax(rw) > 0.02:
            j = int(np.nanargmax(rw))
            ax.plot(cv[j], rw[j], "o", color=f"C{k}", ms=5)
            ax.annotate(
                f"hump R/W {rw[j]:.3f} at C_v {cv[j]:.2f}",
                (cv[j], rw[j]),
                textcoords="offset points",
                xytext=(8, 8),
                fontsize=8,
            )
    if top > 0.02:
        ax.set_ylim(top=1.18 * top)
    ax.axvline(3.0, color="0.4", lw=0.8, ls="--", label="critical C_v = 3 (paper)")
    ax.axvspan(2.5, 3.5, color="0.85", alpha=0.5, label="hydrostatic-planing blend")
    ax.set_xlabel("C_v = V / sqrt(g b)")
    ax.set_ylabel("resistance / weight R/W")
    ax.set_title("Water resistance on the take-off run, up to lift-off")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right", bbox_to_anchor=(1.0, 0.07))
    return fig


# -- take-off frames -----------------------------------------------------------------------------------


def takeoff_frames(
    hydro: str = "planing", seed: int = 0, craft: str = "wise18"
) -> tuple[np.ndarray, list[str]]:
    """Four rendered frames of a scripted take-off in ``WiSE-TakeOff-v0``, tiled 2 x 2 into one image.

    Throttle action 1, elevator action 2 (deg + 25) / 45 - 1 with the paper's program (5 deg to 16 s,
    smoothly to -14 deg by 20 s). Frames: at rest; on the hump (largest R/W before lift-off, or
    C_v = 3 when the method has no resistance hump); planing at 16 s, before the rotation; airborne
    (hull clear of the water by 0.1 m), or the paper's lift-off (CG at 1 m) if it never clears.
    Returns the (2 H, 2 W, 3) uint8 image and the captions of the frames.
    """
    from .envs import WiseEnv
    from .rendering import CraftGeometry

    geometry = CraftGeometry.load(craft)

    def run(picks: set[int] | None) -> tuple[np.ndarray, dict[int, np.ndarray]]:
        """Drive the episode; keep the frames of the steps in ``picks`` (None: none, record states)."""
        env = WiseEnv(task="takeoff", craft=craft, hydro=hydro, render_mode="rgb_array")
        env.reset(seed=seed)
        dt = env._batch.control_dt
        states, frames, k, done = [env.state.copy()], {}, 0, False
        if picks is not None and 0 in picks:
            frames[0] = env.render()
        while not done and (picks is None or k < max(picks)):
            deg = float(elevator_schedule_deg(k * dt))
            action = np.array([1.0, 2.0 * (deg + 25.0) / 45.0 - 1.0], dtype=np.float32)
            _, _, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
            k += 1
            states.append(env.state.copy())
            if picks is not None and k in picks:
                frames[k] = env.render()
            if picks is None and geometry.hull_clearance(states[-1][1], states[-1][4]) > 0.6:
                break  # well airborne: enough
        env.close()
        return np.array(states), frames

    states_arr, _ = run(None)
    t_arr = np.arange(len(states_arr)) * 0.05
    hist = history_from_states(t_arr, states_arr, craft=craft, hydro=hydro, mass_kg=geometry.mass_kg)
    clearance = np.array([geometry.hull_clearance(s[1], s[4]) for s in states_arr])
    lift = _liftoff_index(hist)
    end = lift if lift is not None else len(t_arr) - 1
    rw = hist["rw"][: end + 1]
    if np.nanmax(rw) > 0.02:
        hump, hump_text = int(np.nanargmax(rw)), f"on the hump, R/W {np.nanmax(rw):.3f}"
    else:
        hump = int(np.argmax(hist["cv"] >= 3.0))
        hump_text = "C_v = 3, the paper's critical (no resistance hump)"
    planing = int(np.argmin(np.abs(t_arr - SCHEDULE["rotate_at_s"])))
    clear = np.flatnonzero(clearance > 0.1)
    if clear.size:
        last, last_text = int(clear[0]), "airborne, hull clear of the water"
    elif lift is not None:
        last, last_text = lift, f"lift-off (CG at 1 m), hull {clearance[lift]:+.2f} m: skimming"
    else:
        last, last_text = len(t_arr) - 1, "end of the run"
    fast = "planing" if hydro == "planing" else "on the water at speed"
    picks = [(0, "at rest"), (hump, hump_text), (planing, f"{fast}, before the rotation"), (last, last_text)]
    _, rendered = run({i for i, _ in picks})
    captions = [f"{n + 1}  t = {t_arr[i]:.2f} s: {text}" for n, (i, text) in enumerate(picks)]
    tiles = [_caption(rendered[i], captions[n]) for n, (i, _) in enumerate(picks)]
    image = np.vstack([np.hstack(tiles[:2]), np.hstack(tiles[2:])])
    return image, captions


def _caption(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with a caption bar at its bottom and a thin border."""
    from .rendering import pygame

    h, w, _ = frame.shape
    surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.transpose(1, 0, 2)))
    if not pygame.font.get_init():
        pygame.font.init()
    font = pygame.font.Font(None, 22)
    bar = pygame.Surface((w, 24), pygame.SRCALPHA)
    bar.fill((255, 255, 255, 215))
    surface.blit(bar, (0, h - 24))
    surface.blit(font.render(text, True, (20, 24, 30)), (8, h - 20))
    pygame.draw.rect(surface, (60, 60, 60), pygame.Rect(0, 0, w, h), 1)
    return np.ascontiguousarray(np.transpose(np.array(pygame.surfarray.pixels3d(surface)), (1, 0, 2)))


def save_image(image: np.ndarray, path: str | os.PathLike[str]) -> Path:
    """Write an (H, W, 3) uint8 image as PNG (with matplotlib's image writer)."""
    from matplotlib.image import imsave

    path = Path(path)
    imsave(path, image, format="png")
    return path


# -- writing -------------------------------------------------------------------------------------------


def save(fig: Figure, path: str | os.PathLike[str], dpi: int = 100) -> Path:
    """Save a figure as PNG and release it."""
    path = Path(path)
    fig.savefig(path, dpi=dpi, format="png")
    fig.clear()
    return path


def write_hydrostatics(out: str | os.PathLike[str], craft: str = "wise18", dpi: int = 100) -> list[Path]:
    """Figs. 5-7 (one file each) and their grid, ``hydrostatics_*.png``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    curves = hydrostatic_curves(craft)
    paths = [
        save(fig, out / f"hydrostatics_{key}.png", dpi)
        for key, fig in hydrostatic_figures(curves, craft).items()
    ]
    paths.append(save(hydrostatic_grid(curves, craft), out / "hydrostatics_grid.png", dpi))
    return paths


def write_takeoff(
    out: str | os.PathLike[str],
    hydro: str = "planing",
    craft: str = "wise18",
    dpi: int = 100,
    hydrostatics: bool = True,
) -> list[Path]:
    """The figures of one scripted take-off as PNG files in ``out``: the time histories
    (``takeoff_<hydro>_fig18_path.png`` ... ``_fig28_thrust.png``), their grid
    (``takeoff_<hydro>_grid.png``), R/W against C_v (``resistance_<hydro>.png``) and, with
    ``hydrostatics``, Figs. 5-7 (``hydrostatics_*.png``). Returns the paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    hist = takeoff_history(hydro=hydro, craft=craft)
    paths = [
        save(fig, out / f"takeoff_{hydro}_{key}.png", dpi) for key, fig in time_history_figures(hist).items()
    ]
    paths.append(save(time_history_grid(hist), out / f"takeoff_{hydro}_grid.png", dpi))
    paths.append(save(resistance_figure([hist]), out / f"resistance_{hydro}.png", dpi))
    if hydrostatics:
        paths += write_hydrostatics(out, craft, dpi)
    return paths


def write_readme_figures(out: str | os.PathLike[str] = "docs/figures", craft: str = "wise18") -> list[Path]:
    """The README's pictures: take-off frames (both methods), the time-history grids of both methods,
    the hydrostatic curves and R/W against C_v of both methods."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for hydro in ("planing", "hydrostatic"):
        image, _ = takeoff_frames(hydro=hydro, craft=craft)
        paths.append(save_image(image, out / f"takeoff_frames_{hydro}.png"))
    hists = [takeoff_history(hydro=h, craft=craft) for h in ("hydrostatic", "planing")]
    for hist in hists:
        paths.append(save(time_history_grid(hist), out / f"takeoff_{hist['hydro']}_grid.png", 80))
    paths.append(save(hydrostatic_grid(hydrostatic_curves(craft), craft), out / "hydrostatics_grid.png", 90))
    paths.append(save(resistance_figure(hists), out / "resistance_over_weight.png", 110))
    return paths
