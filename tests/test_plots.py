"""The paper's plots: the force histories agree with the core's take-off summary, the hydrostatic
curves have the paper's shape and carry the craft's weight, the figures and frames work for any
craft, and ``python -m wise_gym plot`` writes PNG files."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wise_gym
from wise_gym import plots
from wise_gym.__main__ import main
from wise_gym._core import DEFAULTS, LIFTOFF_HEIGHT_M, TAKEOFF_SCHEDULE, craft_info
from wise_gym.envs import WiseEnv

PNG = b"\x89PNG\r\n\x1a\n"
#: A test craft: wise18 Froude-scaled by 0.85 (see its header).
WISE12 = str(Path(__file__).resolve().parent / "data/wise12.toml")


@pytest.fixture(scope="module")
def planing() -> dict:
    return plots.takeoff_history(hydro="planing")


def test_force_history_reproduces_the_core_summary(planing: dict) -> None:
    summary = planing["summary"]
    assert np.isfinite(planing["forces"]).all()
    on_water = planing["t"] <= summary["liftoff_time_s"]
    k = int(np.argmax(planing["rw"][on_water]))
    assert planing["rw"][on_water][k] == pytest.approx(summary["hump_resistance_over_weight"], rel=1e-9)
    assert planing["cv"][on_water][k] == pytest.approx(summary["hump_cv"], rel=1e-9)
    assert np.abs(planing["hydro_m"]).max() == pytest.approx(summary["max_abs_hydro_moment_nm"], rel=1e-9)
    assert planing["theta_deg"].max() == pytest.approx(summary["max_pitch_deg"], rel=1e-9)
    # The lift-off is the core's: its time is the summary's and the CG first reaches the height there.
    j = plots.liftoff_index(planing)
    assert planing["h"][j] >= LIFTOFF_HEIGHT_M > planing["h"][j - 1]
    assert plots.liftoff_time(planing) == summary["liftoff_time_s"]
    # The forces are those of a simulator stepped with the same commands.
    sim = wise_gym.Simulator(num_craft=1, hydro="planing", num_threads=1)
    sim.reset(state=planing["states"][:1].copy())
    # (The history has a row per RK4 step, one or two per control step: the rows at the control
    # instants are the simulator's.)
    t = planing["t"]
    for step, command in enumerate(planing["commands"][:200], start=1):
        sim.step(command[None, :].copy())
        (row,) = np.flatnonzero(np.abs(t - step * sim.control_dt) < 1e-9)
        np.testing.assert_allclose(sim.forces()[0], planing["forces"][row], rtol=1e-12, atol=1e-9)


def test_rollout_history_follows_one_craft() -> None:
    sim = wise_gym.Simulator(num_craft=2, hydro="planing", num_threads=1, seed=3)
    sim.reset()
    controls = np.zeros((40, 2))
    controls[:, 0] = 1.0
    hist = plots.rollout_history(sim, controls, craft_index=1)
    assert hist["t"].shape == (41,)
    np.testing.assert_array_equal(hist["states"][-1], sim.state[1])
    assert (hist["thrust_fx"][1:] > 0).all() and np.isfinite(hist["forces"]).all()
    assert hist["speed"][-1] > hist["speed"][0]


def test_hydrostatic_curves_have_the_papers_shape() -> None:
    mass = craft_info("wise18")["mass_kg"]
    curves = plots.hydrostatic_curves(heights=np.linspace(-0.75, 1.5, 46))
    force = curves["force_kg"]
    assert force.shape == (len(plots.PITCHES_DEG), 46)
    assert list(curves["pitch_deg"]) == list(plots.PITCHES_DEG)
    assert (np.diff(force, axis=1) <= 1e-6).all()  # buoyancy falls as the craft rises
    assert (force[:, -1] == 0).all() and (force[:, 0] > 2.5 * mass).all()  # clear of the water / deep in it
    assert np.isnan(curves["x"][:, -1]).all() and np.isfinite(curves["x"][:, 0]).all()
    # Nose up moves the centre aft (Fig. 6).
    assert (np.diff(curves["x"][:, 0]) < 0).all()


@pytest.mark.parametrize("craft", ["wise18", WISE12])
def test_at_the_static_float_the_buoyancy_carries_the_crafts_weight(craft: str) -> None:
    info = craft_info(craft)
    h0, theta0 = info["static_float"]
    at_float = plots.hydrostatic_curves(craft, heights=np.array([h0]), pitches_deg=[math.degrees(theta0)])
    assert at_float["force_kg"][0, 0] == pytest.approx(info["mass_kg"], rel=1e-3)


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
    # The third frame is where the core's elevator program starts the rotation.
    assert f"t = {TAKEOFF_SCHEDULE['rotate_at_s']:.2f} s" in captions[2]


def test_takeoff_frames_step_at_the_environments_control_rate() -> None:
    substeps = 2 * DEFAULTS["substeps"]  # a control step twice the default
    control_dt = WiseEnv(task="takeoff", substeps=substeps)._batch.control_dt
    _, default = plots.takeoff_frames(hydro="hydrostatic")
    _, coarse = plots.takeoff_frames(hydro="hydrostatic", substeps=substeps)

    def times(captions: list[str]) -> np.ndarray:
        return np.array([float(re.search(r"t = ([0-9.]+) s", c).group(1)) for c in captions])

    # Every frame is at a step of the environment, and the run keeps the schedule's clock: the
    # craft is airborne at the same time (to a coarse step) whatever the control step.
    steps = times(coarse) / control_dt
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)
    assert "airborne" in coarse[3]
    assert times(coarse)[3] == pytest.approx(times(default)[3], abs=2 * control_dt)


def test_another_craft_is_plotted_with_its_own_data(tmp_path: Path) -> None:
    info = craft_info(WISE12)
    hist = plots.takeoff_history(hydro="hydrostatic", craft=WISE12)
    summary = wise_gym.takeoff(craft=WISE12, hydro="hydrostatic")
    assert hist["craft_name"] == "wise12" and hist["mass_kg"] == info["mass_kg"]
    assert hist["weight_n"] == info["weight_n"]
    assert plots.liftoff_time(hist) == summary["liftoff_time_s"]
    assert hist["theta_deg"].max() == pytest.approx(summary["max_pitch_deg"], rel=1e-9)
    figures = plots.time_history_figures(hist)
    assert all("wise12" in fig.texts[0].get_text() for fig in figures.values())
    grid = plots.time_history_grid(hist)
    assert "wise12" in grid.texts[0].get_text()
    path = plots.save(plots.resistance_figure([hist]), tmp_path / "rw.png", dpi=50)
    assert path.read_bytes()[:8] == PNG
    curves = plots.hydrostatic_curves(WISE12, heights=np.linspace(-0.5, 1.0, 3), pitches_deg=[-4, 4])
    fig = plots.hydrostatic_grid(curves, WISE12)
    assert "wise12" in fig.texts[0].get_text()
    weight = [line for line in fig.axes[0].lines if line.get_label().startswith("weight")]
    assert weight and weight[0].get_ydata()[0] == pytest.approx(info["mass_kg"])
    image, captions = plots.takeoff_frames(hydro="hydrostatic", craft=WISE12)
    assert image.shape == (800, 1200, 3) and len(captions) == 4


def test_a_missing_matplotlib_names_the_extra() -> None:
    # In a fresh interpreter where matplotlib cannot be imported (None in sys.modules).
    code = (
        "import sys\n"
        "sys.modules['matplotlib'] = None\n"
        "import gymnasium\n"
        "from wise_gym import plots\n"  # the histories need no matplotlib
        "hist = plots.takeoff_history(hydro='hydrostatic')\n"
        "try:\n"
        "    plots.time_history_figures(hist)\n"
        "except gymnasium.error.DependencyNotInstalled as e:\n"
        "    print('raised:', e)\n"
        "else:\n"
        "    print('no error')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    line = out.stdout.strip()
    assert line.startswith("raised:") and 'pip install "wise-gym[render]"' in line, out.stdout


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
