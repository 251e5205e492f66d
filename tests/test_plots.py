"""The paper's plots: the force histories agree with the core's take-off summary, the hydrostatic
curves have the paper's shape, and ``python -m wise_gym plot`` writes PNG files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import wise_gym
from wise_gym import plots
from wise_gym.__main__ import main
from wise_gym.rendering import CraftGeometry

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def planing() -> dict:
    return plots.takeoff_history(hydro="planing")


def test_force_history_reproduces_the_core_summary(planing: dict) -> None:
    summary = planing["summary"]
    assert planing["forces"].shape == (len(planing["t"]), len(planing["force_names"]))
    assert np.isfinite(planing["forces"]).all()
    on_water = planing["t"] <= summary["liftoff_time_s"]
    k = int(np.argmax(planing["rw"][on_water]))
    assert planing["rw"][on_water][k] == pytest.approx(summary["hump_resistance_over_weight"], rel=1e-9)
    assert planing["cv"][on_water][k] == pytest.approx(summary["hump_cv"], rel=1e-9)
    assert np.abs(planing["hydro_m"]).max() == pytest.approx(summary["max_abs_hydro_moment_nm"], rel=1e-9)
    assert planing["theta_deg"].max() == pytest.approx(summary["max_pitch_deg"], rel=1e-9)
    # C_v is the ground speed over sqrt(g b), b = 2 m, as the renderer's readout shows it.
    geometry = CraftGeometry.load("wise18")
    readout = [geometry.cv(u, w, theta) for u, w, theta in planing["states"][:, [2, 3, 4]]]
    np.testing.assert_allclose(planing["cv"], readout, rtol=1e-12, atol=1e-12)
    # The forces are those of a simulator stepped with the same commands.
    sim = wise_gym.Simulator(num_craft=1, hydro="planing", num_threads=1)
    sim.reset(state=planing["states"][:1].copy())
    for step, command in enumerate(planing["commands"][:200], start=1):
        sim.step(command[None, :].copy())
        np.testing.assert_allclose(sim.forces()[0], planing["forces"][2 * step], rtol=1e-12, atol=1e-9)


def test_rollout_history_follows_one_craft() -> None:
    sim = wise_gym.Simulator(num_craft=2, hydro="planing", num_threads=1, seed=3)
    sim.reset()
    controls = np.zeros((40, 2))
    controls[:, 0] = 1.0
    hist = plots.rollout_history(sim, controls, craft_index=1)
    assert hist["t"].shape == (41,) and hist["t"][-1] == pytest.approx(40 * sim.control_dt)
    np.testing.assert_array_equal(hist["states"][-1], sim.state[1])
    assert (hist["thrust_fx"][1:] > 0).all() and np.isfinite(hist["forces"]).all()
    assert hist["speed"][-1] > hist["speed"][0]


def test_hydrostatic_curves_have_the_papers_shape() -> None:
    curves = plots.hydrostatic_curves(heights=np.linspace(-0.75, 1.5, 46))
    force = curves["force_kg"]
    assert force.shape == (11, 46) and list(curves["pitch_deg"]) == list(range(-10, 11, 2))
    assert (np.diff(force, axis=1) <= 1e-6).all()  # buoyancy falls as the craft rises
    assert (force[:, -1] == 0).all() and (force[:, 0] > 20_000).all()  # clear of the water / deep in it
    assert np.isnan(curves["x"][:, -1]).all() and np.isfinite(curves["x"][:, 0]).all()
    # Nose up moves the centre aft (Fig. 6).
    assert (np.diff(curves["x"][:, 0]) < 0).all()
    # At the static float the buoyancy carries the weight.
    h0, theta0 = wise_gym.Simulator(num_craft=1).static_float
    at_float = plots.hydrostatic_curves(heights=np.array([h0]), pitches_deg=[math.degrees(theta0)])
    assert at_float["force_kg"][0, 0] == pytest.approx(7200.0, rel=1e-3)


def test_time_history_figures_are_the_papers() -> None:
    hist = plots.takeoff_history(hydro="hydrostatic")
    figures = plots.time_history_figures(hist)
    assert list(figures) == [
        "fig18_path",
        "fig19_speed",
        "fig20_alpha",
        "fig21_theta",
        "fig22_aero_axial",
        "fig23_aero_normal",
        "fig24_aero_moment",
        "fig25_hydro_axial",
        "fig26_hydro_normal",
        "fig27_hydro_moment",
        "fig28_thrust",
    ]
    for fig in figures.values():
        (ax,) = fig.axes
        assert "paper Fig." in ax.get_title() and ax.lines
    assert len(plots.time_history_grid(hist).axes) == 12


def test_takeoff_frames_tile_four_rendered_frames() -> None:
    image, captions = plots.takeoff_frames(hydro="hydrostatic")
    assert image.shape == (800, 1200, 3) and image.dtype == np.uint8
    assert len(captions) == 4 and "at rest" in captions[0] and "airborne" in captions[3]
    assert plots.elevator_schedule_deg(0.0) == 5.0 and plots.elevator_schedule_deg(20.0) == -14.0


def test_plot_command_writes_png_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plot", "takeoff", "--hydro", "planing", "--out", str(tmp_path), "--dpi", "60"]) == 0
    printed = capsys.readouterr().out.split()
    names = {Path(p).name for p in printed}
    assert {
        "takeoff_planing_fig18_path.png",
        "takeoff_planing_fig28_thrust.png",
        "takeoff_planing_grid.png",
        "resistance_planing.png",
        "hydrostatics_fig05_buoyant_force.png",
        "hydrostatics_fig06_buoyancy_centre_x.png",
        "hydrostatics_fig07_buoyancy_centre_z.png",
        "hydrostatics_grid.png",
    } <= names
    assert len(printed) == 17
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)
    for path in printed:
        data = Path(path).read_bytes()
        assert data[:8] == PNG and len(data) > 5000, path
