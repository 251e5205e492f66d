"""The ``wise_gym.Simulator`` batch engine and ``wise_gym.takeoff`` from Python.

What is checked:

- the scripted take-off from Python is the Rust one: its history has the documented layout, its
  summary agrees with that history and with the ``takeoff`` command-line example (JSON and CSV,
  bitwise), and a ``Simulator`` fed its commands reproduces every recorded state bitwise on the
  scalar path (within 1e-9 through the SIMD kernel);
- ``rollout`` is repeated ``step``, bitwise, in the serial and in the parallel path;
- determinism: results do not depend on the thread count nor on the batch size, a craft's
  random stream is (seed, index), ``reseed`` restarts the streams, masked resets draw only for
  the selected craft;
- ``trim`` gives a steady level flight that the simulator holds, ``NoTrimError`` beyond the
  actuators, and ``linearize`` is the Jacobian of ``derivatives`` (and predicts the nonlinear
  response to small disturbances);
- a craft whose state turns non-finite is flagged and held without touching the others;
- the SIMD kernel agrees with the scalar path it can be switched to;
- ``forces`` columns, their sums and the static float;
- the attributes, the preallocated state buffer and pickling.
"""

from __future__ import annotations

import csv
import json
import os
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.linalg import expm

import wise_gym
from wise_gym import Simulator
from wise_gym._core import TAKEOFF_SCHEDULE

HYDROS = ["hydrostatic", "planing"]
STATE_NAMES = ["x", "h", "u", "w", "theta", "q", "throttle", "elevator"]
X, H, U, W, THETA, Q, THROTTLE, ELEVATOR = range(8)
MASS_KG = 7200.0
GRAVITY = 9.81
REPO = Path(__file__).resolve().parents[1]
TAKEOFF_BIN = Path(os.environ.get("WISE_TAKEOFF_BIN", REPO / "target/release/examples/takeoff"))
SUMMARY_KEYS = {
    "hydro",
    "dt_s",
    "liftoff_time_s",
    "liftoff_distance_m",
    "liftoff_speed_ms",
    "max_pitch_deg",
    "min_pitch_deg",
    "max_abs_hydro_moment_nm",
    "max_hydro_moment_step_nm",
    "hump_resistance_over_weight",
    "hump_cv",
    "all_finite",
    "final_distance_m",
    "final_height_m",
    "final_speed_ms",
    "schedule",
}


def ground_speed(s: np.ndarray) -> np.ndarray:
    """Earth-frame horizontal speed u cos(theta) + w sin(theta) of states (..., 8)."""
    return s[..., U] * np.cos(s[..., THETA]) + s[..., W] * np.sin(s[..., THETA])


def varied_controls(steps: int, n: int, seed: int) -> np.ndarray:
    """Deterministic (steps, n, 2) controls: full throttle, elevator commands in +-0.3 rad."""
    rng = np.random.default_rng(seed)
    c = np.empty((steps, n, 2))
    c[..., 0] = 1.0
    c[..., 1] = rng.uniform(-0.3, 0.3, size=(steps, n))
    return c


def summary_of(run: dict) -> dict:
    return {k: v for k, v in run.items() if k not in {"t", "states", "commands"}}


# --- the scripted take-off ------------------------------------------------------------------


@pytest.mark.parametrize("hydro", HYDROS)
def test_takeoff_history_has_the_documented_layout(takeoff_run, make_sim, hydro: str) -> None:
    run = takeoff_run(hydro)
    assert SUMMARY_KEYS <= run.keys()
    t, states, commands = run["t"], run["states"], run["commands"]
    assert run["hydro"] == hydro and run["dt_s"] == 0.025
    # 600 control steps of 0.05 s over 30 s, a row per RK4 step plus the start: one of 0.05 s per
    # control step that kept its long step (the water step on the water, the flight step clear of
    # it), two of 0.025 s where the physics steps were flown.
    assert commands.shape == (600, 2) and commands.dtype == np.float64
    assert states.dtype == np.float64 and states.shape == (t.size, 8)
    assert 600 + 1 < t.size < 2 * 600 + 1 and t[0] == 0.0
    gaps = np.diff(t)
    long = np.isclose(gaps, 0.05, rtol=0, atol=1e-9)
    physics = np.isclose(gaps, 0.025, rtol=0, atol=1e-9)
    assert np.all(long | physics)
    instants = np.rint(t / 0.05)
    on_instant = np.abs(t - 0.05 * instants) < 1e-9
    assert_array_equal(instants[on_instant], np.arange(601))  # every control instant, once
    # The water run keeps nearly every water step: of the control steps before lift-off (CG at
    # 1 m), over nine in ten are one long step.
    before = t[:-1] < run["liftoff_time_s"] - 0.05
    assert long[before].sum() > 0.9 * np.rint(run["liftoff_time_s"] / 0.05)
    # The scripted program (the core's TAKEOFF_SCHEDULE): full throttle, the initial elevator until
    # the rotation, a monotone ramp, the rotated elevator after it.
    sched = TAKEOFF_SCHEDULE
    t0, t1 = sched["rotate_at_s"], sched["rotate_at_s"] + sched["ramp_s"]
    e0, e1 = np.deg2rad(sched["initial_deg"]), np.deg2rad(sched["rotate_deg"])
    assert e1 < e0  # the rotation is nose-up
    tc = 0.05 * np.arange(600)
    assert np.all(commands[:, 0] == 1.0)
    assert_allclose(commands[tc < t0, 1], e0, rtol=0, atol=1e-15)
    assert_allclose(commands[tc >= t1, 1], e1, rtol=0, atol=1e-15)
    ramp = commands[(tc > t0) & (tc < t1), 1]
    assert np.all(np.diff(ramp) < 0) and np.all((ramp < e0) & (ramp > e1))
    # Start: static float at rest, throttle reached 1, elevator at the first command.
    h0, theta0 = make_sim(hydro=hydro).static_float
    assert_array_equal(states[0], [0.0, h0, 0.0, 0.0, theta0, 0.0, 1.0, commands[0, 1]])
    assert np.isfinite(states).all()


@pytest.mark.parametrize("hydro", HYDROS)
def test_takeoff_summary_agrees_with_its_history(takeoff_run, hydro: str) -> None:
    run = takeoff_run(hydro)
    t, s = run["t"], run["states"]
    assert run["all_finite"] is True
    assert run["final_distance_m"] == s[-1, X]
    assert run["final_height_m"] == s[-1, H]
    assert run["final_speed_ms"] == pytest.approx(ground_speed(s[-1]), rel=1e-14)
    assert run["max_pitch_deg"] == pytest.approx(np.degrees(s[:, THETA].max()), rel=1e-14)
    assert run["min_pitch_deg"] == pytest.approx(np.degrees(s[:, THETA].min()), rel=1e-14)
    # Lift-off: the CG first reaches 1 m, linearly interpolated between physics steps.
    i = int(np.argmax(s[:, H] >= 1.0))
    assert i > 0 and s[i, H] >= 1.0
    f = (1.0 - s[i - 1, H]) / (s[i, H] - s[i - 1, H])
    assert run["liftoff_time_s"] == pytest.approx(t[i - 1] + f * (t[i] - t[i - 1]), rel=1e-12)
    assert run["liftoff_distance_m"] == pytest.approx(s[i - 1, X] + f * (s[i, X] - s[i - 1, X]), rel=1e-12)
    # The README's table.
    expected = {"hydrostatic": (18.48, 447.1, 40.31), "planing": (27.30, 562.5, 33.29)}[hydro]
    got = (run["liftoff_time_s"], run["liftoff_distance_m"], run["liftoff_speed_ms"])
    assert got == pytest.approx(expected, rel=5e-3)


@pytest.mark.parametrize("hydro", HYDROS)
def test_simulator_fed_the_takeoff_commands_reproduces_it_bitwise(takeoff_run, make_sim, hydro: str) -> None:
    run = takeoff_run(hydro)
    states, commands = run["states"], run["commands"]
    # The scripted take-off integrates on the scalar path: bitwise on it, and within 1e-9 through
    # the SIMD kernel (the default; with the planing hull the water run goes through it too).
    sim = make_sim(num_craft=1, hydro=hydro, dt=0.025, substeps=2)
    for kernel in (False, True):
        sim.set_kernel(kernel)
        try:
            sim.reset(state=states[0:1].copy())
            assert_array_equal(sim.state[0], states[0])
            got = np.empty((commands.shape[0], 8))
            for k in range(commands.shape[0]):
                got[k] = sim.step(commands[k : k + 1].copy())[0]
        finally:
            sim.set_kernel(True)
        expected = states[at_control_instants(run)][1:]
        if kernel:
            assert_allclose(got, expected, rtol=1e-9, atol=1e-9)
        else:
            assert_array_equal(got, expected)
        assert not sim.faulted[0]


@pytest.mark.parametrize("hydro", HYDROS)
def test_one_substep_simulator_reproduces_every_physics_step(takeoff_run, make_sim, hydro: str) -> None:
    run = takeoff_run(hydro)
    t, states, commands = run["t"], run["states"], run["commands"]
    # The control steps the take-off flew in its physics steps (two rows 0.025 s apart: the water
    # step refused, as from rest), each started again from its row by a one-substep Simulator
    # under its command held over two of its 0.025 s control steps: bitwise on the scalar path,
    # within 1e-9 through the SIMD kernel.
    gaps = np.diff(t)
    physics = np.isclose(gaps, 0.025, rtol=0, atol=1e-9)
    on_instant = np.abs(t - 0.05 * np.rint(t / 0.05)) < 1e-9
    starts = np.flatnonzero(on_instant[:-2] & physics[:-1] & physics[1:])
    assert starts.size >= 2 and starts[0] == 0
    held = commands[np.rint(t[starts] / 0.05).astype(int)]
    sim = make_sim(num_craft=starts.size, hydro=hydro, dt=0.025, substeps=1)
    assert sim.control_dt == 0.025
    for kernel in (False, True):
        sim.set_kernel(kernel)
        try:
            sim.reset(state=states[starts].copy())
            got = sim.rollout(np.stack([held, held]))
        finally:
            sim.set_kernel(True)
        want = np.stack([states[starts], states[starts + 1], states[starts + 2]])
        if kernel:
            assert_allclose(got, want, rtol=1e-9, atol=1e-9)
        else:
            assert_array_equal(got, want)


@pytest.mark.parametrize("hydro", HYDROS)
def test_python_takeoff_equals_the_command_line_example(
    takeoff_run, make_sim, tmp_path: Path, hydro: str
) -> None:
    if not TAKEOFF_BIN.exists():
        pytest.fail(f"{TAKEOFF_BIN} is missing: build it with `make build`")
    path = tmp_path / "takeoff.csv"
    out = subprocess.run(
        [str(TAKEOFF_BIN), "--hydro", hydro, "--json", "--csv", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    run = takeoff_run(hydro)
    stale = (
        "the takeoff binary and the Python extension disagree: are both built from this tree? (make build)"
    )
    assert json.loads(out.stdout) == summary_of(run), stale
    with path.open() as f:
        rows = list(csv.reader(f))
    sim = make_sim(num_craft=len(rows) - 1, hydro=hydro)
    assert rows[0] == ["t", *sim.state_names, *sim.force_names]
    table = np.array(rows[1:], dtype=np.float64)  # Rust prints shortest round-trip decimals
    assert_array_equal(table[:, 0], run["t"])
    assert_array_equal(table[:, 1:9], run["states"])
    # The force breakdown of the Simulator (1201 craft: the parallel path) is the CLI's.
    sim.reset(state=run["states"].copy())
    assert_array_equal(sim.forces(), table[:, 9:])


# --- rollouts --------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [3, 100])  # below and above the engine's serial threshold (64)
def test_rollout_equals_repeated_step_bitwise(make_sim, n: int) -> None:
    steps = 40
    controls = varied_controls(steps, n, seed=5)
    controls[..., 0] = np.random.default_rng(6).uniform(0.0, 1.0, size=(steps, n))
    sim = make_sim(num_craft=n, seed=3)
    start = sim.reset().copy()
    out = sim.rollout(controls)
    assert out.shape == (steps + 1, n, 8) and out.dtype == np.float64
    assert_array_equal(out[0], start)
    assert_array_equal(sim.state, out[-1])
    assert not sim.faulted.any()
    # The craft did move: this is not a comparison of constants.
    assert np.all(out[-1, :, X] > 1.0)
    sim.reset(state=start)
    for k in range(steps):
        assert_array_equal(sim.step(controls[k]), out[k + 1])


def test_rollout_of_zero_steps_returns_the_current_state(make_sim) -> None:
    sim = make_sim(num_craft=3, seed=1)
    start = sim.reset().copy()
    out = sim.rollout(np.zeros((0, 3, 2)))
    assert out.shape == (1, 3, 8)
    assert_array_equal(out[0], start)
    assert_array_equal(sim.state, start)


# --- determinism -----------------------------------------------------------------------------


def test_thread_count_does_not_change_results(make_sim) -> None:
    n, steps = 300, 300
    controls = varied_controls(steps, n, seed=11)
    finals = []
    for threads in (1, 2):
        sim = make_sim(num_craft=n, num_threads=threads, seed=42)
        assert sim.num_threads == threads
        sim.reset()
        history = [sim.state.copy()]
        for k in range(steps):
            sim.step(controls[k])
            if k % 100 == 99:
                history.append(sim.state.copy())
        assert not sim.faulted.any()
        finals.append(np.stack(history))
    assert_array_equal(finals[0], finals[1])
    # The craft spread apart (different starts and elevators), so the comparison is not trivial.
    assert np.unique(finals[0][-1, :, H]).size == n


def test_a_craft_trajectory_does_not_depend_on_the_batch_size(make_sim) -> None:
    steps = 120
    controls = varied_controls(steps, 1000, seed=12)
    one = make_sim(num_craft=1, seed=9)
    some = make_sim(num_craft=70, seed=9)
    many = make_sim(num_craft=1000, seed=9)
    for sim in (one, some, many):
        sim.reset()
    assert_array_equal(one.state[0], many.state[0])
    assert_array_equal(some.state, many.state[:70])
    for k in range(steps):
        one.step(np.ascontiguousarray(controls[k, :1]))
        some.step(np.ascontiguousarray(controls[k, :70]))
        many.step(controls[k])
        assert_array_equal(one.state[0], many.state[0])
        assert_array_equal(some.state, many.state[:70])
    assert one.state[0, X] > 10.0


def test_sampled_starts_depend_on_the_seed_and_follow_the_documented_distribution(make_sim) -> None:
    n = 100
    sc = make_sim(num_craft=n, seed=2).reset().copy()
    sb = make_sim(num_craft=n, seed=1).reset().copy()
    a = make_sim(num_craft=n, seed=1)
    sa = a.reset().copy()
    assert_array_equal(sa, sb)
    assert np.all(sa[:, H] != sc[:, H]) and np.all(sa[:, THETA] != sc[:, THETA])
    # Craft get different draws, and each reset continues the stream.
    assert np.unique(sa[:, H]).size == n
    again = a.reset().copy()
    assert np.all(again[:, H] != sa[:, H])
    # Uniform perturbations of the static float at rest: 2 cm of height, 0.5 deg of pitch.
    h0, theta0 = a.static_float
    for s in (sa, sc, again):
        assert np.all(np.abs(s[:, H] - h0) <= 0.02)
        assert np.all(np.abs(s[:, THETA] - theta0) <= np.deg2rad(0.5))
        assert np.all(s[:, [X, U, W, Q, THROTTLE, ELEVATOR]] == 0.0)
    spread = np.abs(np.concatenate([sa, sc, again])[:, H] - h0)
    assert spread.max() > 0.018  # the whole band is used, not a constant


def test_reseed_then_reset_reproduces_a_fresh_simulator(make_sim) -> None:
    fresh = Simulator(num_craft=3, seed=77)  # really new, not from the cache (which reseeds)
    first, second = fresh.reset().copy(), fresh.reset().copy()
    sim = make_sim(num_craft=3, seed=5)
    sim.reset()
    sim.step(varied_controls(1, 3, seed=0)[0])
    sim.reseed(77)
    assert sim.seed == 77
    assert_array_equal(sim.reset(), first)
    assert_array_equal(sim.reset(), second)


def test_masked_reset_draws_only_for_the_selected_craft(make_sim) -> None:
    fresh = make_sim(num_craft=3, seed=4)
    first, second = fresh.reset().copy(), fresh.reset().copy()
    sim = make_sim(num_craft=3, seed=4)
    rest = sim.state.copy()
    sim.reset(mask=np.array([False, True, False]))
    assert_array_equal(sim.state[[0, 2]], rest[[0, 2]])
    assert_array_equal(sim.state[1], first[1])
    # Craft 0 and 2 have not consumed their streams; craft 1 has.
    sim.reset()
    assert_array_equal(sim.state[[0, 2]], first[[0, 2]])
    assert_array_equal(sim.state[1], second[1])
    # Masked reset to given rows.
    rows = np.tile(first[0], (3, 1))
    rows[:, X] = [10.0, 20.0, 30.0]
    before = sim.state.copy()
    sim.reset(state=rows, mask=np.array([True, False, True]))
    assert_array_equal(sim.state[[0, 2]], rows[[0, 2]])
    assert_array_equal(sim.state[1], before[1])


def at_control_instants(run: dict) -> np.ndarray:
    """Which rows of a take-off history fall on a 0.05 s control instant (the history has a row per
    RK4 step: one per control step that kept its long step, two where the physics steps were
    flown)."""
    t = run["t"]
    return np.abs(t - 0.05 * np.rint(t / 0.05)) < 1e-9


def test_derivatives_of_a_batch_equal_those_of_its_rows(takeoff_run, make_sim) -> None:
    run = takeoff_run("planing")
    # Every other control instant (0.1 s apart, over 300 rows: the parallel path), with the command
    # held from it (the last instant's: the last command).
    t = run["t"]
    k = np.rint(t / 0.05).astype(int)
    rows = np.flatnonzero((np.abs(t - 0.05 * k) < 1e-9) & (k % 2 == 0))
    states = np.ascontiguousarray(run["states"][rows])
    controls = np.ascontiguousarray(run["commands"][np.minimum(k[rows], len(run["commands"]) - 1)])
    assert states.shape[0] > 300
    sim = make_sim(hydro="planing")
    batch = sim.derivatives(states, controls)
    assert batch.shape == states.shape
    rows = np.vstack(
        [sim.derivatives(states[i : i + 1], controls[i : i + 1]) for i in range(states.shape[0])]
    )
    assert_array_equal(batch, rows)


def test_derivatives_kinematics_and_actuator_rates(make_sim) -> None:
    rng = np.random.default_rng(2)
    m = 50
    s = np.column_stack(
        [
            rng.uniform(0, 500, m),
            rng.uniform(0.1, 3.0, m),
            rng.uniform(0, 40, m),
            rng.uniform(-2, 2, m),
            rng.uniform(-0.1, 0.2, m),
            rng.uniform(-0.2, 0.2, m),
            rng.uniform(0, 1, m),
            rng.uniform(-0.4, 0.3, m),
        ]
    )
    c = np.column_stack([rng.uniform(-0.5, 1.5, m), rng.uniform(-0.6, 0.5, m)])
    d = make_sim().derivatives(s, c)
    assert_allclose(d[:, X], s[:, U] * np.cos(s[:, THETA]) + s[:, W] * np.sin(s[:, THETA]), rtol=1e-14)
    assert_allclose(d[:, H], s[:, U] * np.sin(s[:, THETA]) - s[:, W] * np.cos(s[:, THETA]), atol=1e-12)
    assert_array_equal(d[:, THETA], s[:, Q])
    # wise18.toml: engine lag 0.5 s at most 0.5 /s; servo lag 0.05 s at most 40 deg/s, within
    # -25 .. 20 deg; the commands are clamped first.
    throttle_rate = np.clip((np.clip(c[:, 0], 0, 1) - s[:, THROTTLE]) / 0.5, -0.5, 0.5)
    lim = np.deg2rad([-25.0, 20.0])
    elevator_rate = np.clip((np.clip(c[:, 1], *lim) - s[:, ELEVATOR]) / 0.05, *np.deg2rad([-40.0, 40.0]))
    assert_allclose(d[:, THROTTLE], throttle_rate, rtol=1e-14, atol=1e-15)
    assert_allclose(d[:, ELEVATOR], elevator_rate, rtol=1e-14, atol=1e-15)


# --- trim and linearisation ------------------------------------------------------------------


@pytest.fixture(scope="module")
def cruise(make_sim) -> dict:
    return make_sim().trim(38.0, 1.8)


def test_trim_is_a_steady_level_flight(make_sim, cruise: dict) -> None:
    s, c = cruise["state"], cruise["controls"]
    assert s.shape == (8,) and c.shape == (2,) and s.dtype == c.dtype == np.float64
    assert cruise["residual"] < 1e-6
    assert s[X] == 0.0 and s[H] == 1.8 and s[Q] == 0.0
    assert ground_speed(s) == pytest.approx(38.0, rel=1e-14)
    assert_array_equal(s[[THROTTLE, ELEVATOR]], c)  # actuators sit at their commands
    d = make_sim().derivatives(s[None, :].copy(), c[None, :].copy())[0]
    assert d[X] == pytest.approx(38.0, rel=1e-14)
    assert np.all(np.abs(d[[H, U, W, THETA, Q, THROTTLE, ELEVATOR]]) < 1e-6)
    # The README's cruise table: pitch 5.5 deg, elevator +4.9 deg, throttle 0.61.
    assert np.degrees(s[THETA]) == pytest.approx(5.46, abs=0.05)
    assert np.degrees(c[1]) == pytest.approx(4.93, abs=0.05)
    assert c[0] == pytest.approx(0.612, abs=0.005)


def test_trim_then_step_holds_speed_and_height(make_sim, cruise: dict) -> None:
    sim = make_sim(num_craft=1)
    sim.reset(state=cruise["state"][None, :].copy())
    out = sim.rollout(np.tile(cruise["controls"], (100, 1, 1)))[:, 0]  # 5 s
    speed_err = np.abs(ground_speed(out) - 38.0).max()
    height_err = np.abs(out[:, H] - 1.8).max()
    # Measured: both stay below 1e-12 (the trim residual is ~2e-13); it is an equilibrium.
    assert speed_err <= 1e-9 and height_err <= 1e-9
    assert_allclose(out[:, X], 38.0 * 0.05 * np.arange(101), rtol=1e-12)


def test_trim_beyond_the_actuators_raises_no_trim(make_sim) -> None:
    with pytest.raises(wise_gym.NoTrimError, match="120") as info:
        make_sim().trim(120.0, 2.0)
    assert "full throttle" in str(info.value)


@pytest.mark.parametrize(("speed", "height", "argument"), [(0.0, 1.8, "speed"), (38.0, np.inf, "height")])
def test_trim_rejects_bad_arguments(make_sim, speed: float, height: float, argument: str) -> None:
    with pytest.raises(wise_gym.InvalidArgumentError, match=f"`{argument}`"):
        make_sim().trim(speed, height)


def numeric_jacobians(sim: Simulator, s: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of ``derivatives``, all columns in one batched call."""
    rel = 1e-5
    hs = rel * np.maximum(np.abs(s), 1.0)
    hc = rel * np.maximum(np.abs(c), 1.0)
    states = np.vstack([s + np.diag(hs), s - np.diag(hs), np.tile(s, (4, 1))])
    controls = np.vstack([np.tile(c, (16, 1)), c + np.diag(hc), c - np.diag(hc)])
    d = sim.derivatives(states, controls)
    a = (d[:8] - d[8:16]).T / (2 * hs)
    b = (d[16:18] - d[18:20]).T / (2 * hc)
    return a, b


def test_linearize_matches_central_differences_of_derivatives(make_sim, cruise: dict, takeoff_run) -> None:
    sim = make_sim()
    run = takeoff_run("planing")
    points = [
        (cruise["state"], cruise["controls"]),  # in flight
        (run["states"][400], run["commands"][200]),  # planing at 10 s
    ]
    for s, c in points:
        a, b = sim.linearize(s.copy(), c.copy())
        assert a.shape == (8, 8) and b.shape == (8, 2)
        an, bn = numeric_jacobians(sim, s, c)
        assert_allclose(a, an, rtol=1e-5, atol=1e-6 * np.abs(a).max())
        assert_allclose(b, bn, rtol=1e-5, atol=1e-6 * np.abs(b).max())
    # Kinematic rows at the trim point are known exactly.
    s = cruise["state"]
    a, _ = sim.linearize(s, cruise["controls"])
    assert_allclose(a[X, [U, W]], [np.cos(s[THETA]), np.sin(s[THETA])], rtol=1e-9)
    assert a[H, THETA] == pytest.approx(38.0, rel=1e-8)
    assert a[THETA, Q] == pytest.approx(1.0, rel=1e-12)


def test_linearize_control_columns_act_through_the_actuators(make_sim, cruise: dict) -> None:
    _, b = make_sim().linearize(cruise["state"], cruise["controls"])
    # The commands only drive the actuator states: throttle lag 0.5 s, servo lag 0.05 s.
    assert b[THROTTLE, 0] > 0 and b[ELEVATOR, 1] > 0
    assert b[THROTTLE, 0] == pytest.approx(1 / 0.5, rel=1e-6)
    assert b[ELEVATOR, 1] == pytest.approx(1 / 0.05, rel=1e-6)
    assert np.all(b[:THROTTLE] == 0.0) and b[THROTTLE, 1] == 0.0 and b[ELEVATOR, 0] == 0.0


def test_linear_model_predicts_the_response_to_small_disturbances(make_sim, cruise: dict) -> None:
    s, c = cruise["state"], cruise["controls"]
    sim = make_sim(num_craft=3)
    a, _ = sim.linearize(s, c)
    # Disturb the height by 1 mm, the speed by 1 mm/s, the pitch rate by 1 mrad/s.
    d0 = np.zeros((3, 8))
    d0[[0, 1, 2], [H, U, Q]] = 1e-3
    sim.reset(state=s + d0)
    steps = 40
    out = sim.rollout(np.tile(c, (steps, 3, 1)))
    t = 0.05 * np.arange(steps + 1)
    ref = np.tile(s, (steps + 1, 1))
    ref[:, X] = 38.0 * t
    for i in range(3):
        linear = np.array([expm(a * tk) @ d0[i] for tk in t])
        deviation = out[:, i] - ref
        # Measured: within 0.2 % of the largest excursion.
        assert np.abs(deviation - linear).max() <= 0.01 * np.abs(linear).max()


# --- craft that blow up ----------------------------------------------------------------------


@pytest.mark.parametrize("n", [3, 100])  # serial and parallel paths
def test_a_non_finite_craft_is_flagged_and_held_alone(make_sim, n: int) -> None:
    bad = 1
    good_rows = np.arange(n) != bad
    steps = 30
    controls = varied_controls(steps, n, seed=8)
    ref = make_sim(num_craft=n, seed=2, tag="reference")
    start = ref.reset().copy()
    blown = start.copy()
    blown[bad, U] = 1e200  # finite, but its dynamic pressure overflows: the RK4 step is not finite
    sim = make_sim(num_craft=n, seed=2)
    sim.reset(state=blown)
    assert not sim.faulted.any()
    for k in range(steps):
        sim.step(controls[k])
        ref.step(controls[k])
        assert_array_equal(sim.faulted, ~good_rows)
        assert_array_equal(sim.state[bad], blown[bad])
        assert_array_equal(sim.state[good_rows], ref.state[good_rows])
    assert np.isfinite(sim.state).all()
    assert not ref.faulted.any()
    # A masked reset of that craft clears its flag, and it moves again.
    mask = ~good_rows
    sim.reset(mask=mask)
    assert not sim.faulted.any()
    held = sim.state[bad].copy()
    sim.step(controls[0])
    assert not sim.faulted.any()
    assert not np.array_equal(sim.state[bad], held)


def test_a_rollout_holds_a_faulted_craft_and_leaves_the_others_alone(make_sim) -> None:
    n, steps = 100, 20
    controls = varied_controls(steps, n, seed=9)
    ref = make_sim(num_craft=n, seed=6, tag="reference")
    start = ref.reset().copy()
    blown = start.copy()
    blown[5, U] = 1e200
    sim = make_sim(num_craft=n, seed=6)
    sim.reset(state=blown)
    out, expected = sim.rollout(controls), ref.rollout(controls)
    others = np.arange(n) != 5
    assert_array_equal(out[:, others], expected[:, others])
    assert_array_equal(out[:, 5], np.tile(blown[5], (steps + 1, 1)))
    assert_array_equal(sim.faulted, ~others)
    # Reset to given rows also clears the flag.
    sim.reset(state=start, mask=~others)
    assert not sim.faulted.any()
    assert_array_equal(sim.state[5], start[5])


def test_reset_rejects_non_finite_rows_without_changing_anything(make_sim) -> None:
    sim = make_sim(num_craft=3, seed=3)
    before = sim.reset().copy()
    rows = before.copy()
    rows[0, X] = 5.0
    rows[1, H] = np.nan
    with pytest.raises(wise_gym.InvalidArgumentError, match="`state`.*row 1"):
        sim.reset(state=rows)
    assert_array_equal(sim.state, before)  # row 0 was not applied either


# --- forces ----------------------------------------------------------------------------------


def force_table(sim: Simulator) -> dict[str, np.ndarray]:
    f = sim.forces()
    assert f.shape == (sim.num_craft, len(sim.force_names)) and f.dtype == np.float64
    return dict(zip(sim.force_names, f.T, strict=True))


def test_force_names_are_the_documented_breakdown(make_sim) -> None:
    sim = make_sim()
    names = sim.force_names
    assert len(names) == len(set(names)) == sim.forces().shape[1]
    for part in ("aero", "hydrostatic", "planing", "friction", "damping", "thrust", "hydro"):
        assert {f"{part}_fx", f"{part}_fz", f"{part}_m"} <= set(names)
    expected = {"alpha", "airspeed", "cl", "cd", "wing_height", "cv", "planing_weight"}
    assert expected | {"wetted_area", "dynamic_pressure_ratio"} <= set(names)


def test_wetted_area_at_rest_is_the_hulls_wetted_surface(make_sim) -> None:
    sim = make_sim()
    h, theta = sim.static_float
    f = force_table(sim)
    # At rest: the hydrostatic wetted surface by direct section integration, and no dynamic pressure.
    assert f["wetted_area"][0] == pytest.approx(
        wise_gym.physics.buoyancy("wise18", h, theta)["wetted_area"], rel=1e-2
    )
    assert f["dynamic_pressure_ratio"][0] == 0.0


@pytest.mark.parametrize("hydro", HYDROS)
def test_static_float_hydrostatic_force_carries_the_weight(make_sim, hydro: str) -> None:
    sim = make_sim(hydro=hydro)
    s = sim.state[0]
    f = force_table(sim)
    up = f["hydrostatic_fx"] * np.sin(s[THETA]) - f["hydrostatic_fz"] * np.cos(s[THETA])
    assert up[0] == pytest.approx(MASS_KG * GRAVITY, rel=5e-3)
    # At rest: no air, no thrust at closed throttle, no planing, friction or damping.
    for name in ("aero", "planing", "friction", "damping", "thrust"):
        assert np.all(np.concatenate([f[f"{name}_{k}"] for k in ("fx", "fz", "m")]) == 0.0)
    assert f["airspeed"][0] == 0.0 and f["planing_weight"][0] == 0.0


@pytest.mark.parametrize("hydro", HYDROS)
def test_hydro_forces_are_the_sums_of_their_parts(takeoff_run, make_sim, hydro: str) -> None:
    states = takeoff_run(hydro)["states"]
    sim = make_sim(num_craft=states.shape[0], hydro=hydro)
    sim.reset(state=states.copy())
    f = force_table(sim)
    assert np.isfinite(sim.forces()).all()
    for k in ("fx", "fz", "m"):
        parts = f[f"hydrostatic_{k}"] + f[f"planing_{k}"] + f[f"friction_{k}"] + f[f"damping_{k}"]
        assert_allclose(f[f"hydro_{k}"], parts, rtol=1e-12, atol=1e-9)
    assert_allclose(f["airspeed"], np.hypot(states[:, U], states[:, W]), rtol=1e-12)
    assert np.all(f["thrust_fx"] > 0)  # full throttle throughout
    water = f["hydrostatic_fz"] != 0.0
    assert water[:100].all()  # afloat at the start
    if hydro == "planing":
        # Over the hump the hull planes and friction resists the motion.
        planing = f["planing_weight"] > 0.5
        assert planing.any()
        assert np.all(f["friction_fx"][planing] < 0) and np.all(f["planing_fz"][planing] < 0)
        assert np.all((f["planing_weight"] >= 0) & (f["planing_weight"] <= 1))
    else:
        assert np.all(f["planing_weight"] == 0) and np.all(f["friction_fx"] == 0)


def test_no_water_forces_in_cruise(make_sim, cruise: dict) -> None:
    sim = make_sim()
    sim.reset(state=cruise["state"][None, :].copy())
    f = force_table(sim)
    assert f["hydro_fx"][0] == f["hydro_fz"][0] == f["hydro_m"][0] == 0.0
    assert f["aero_fz"][0] < 0  # lift (body z points down)
    assert f["airspeed"][0] == pytest.approx(38.0, rel=1e-12)


def test_the_flight_kernel_agrees_with_the_scalar_path_in_cruise(make_sim, cruise: dict) -> None:
    # Craft in cruise at different pitch rates, 1 s each way: the SIMD kernel (the default)
    # and the scalar reference path (set_kernel(False)) agree to 1e-9 (the Rust tests measure
    # 1e-14 over whole episodes).
    kernel, scalar = make_sim(num_craft=8, tag="kernel"), make_sim(num_craft=8, tag="scalar")
    assert kernel.kernel in ("avx2+fma", "baseline")
    scalar.set_kernel(False)
    try:
        assert scalar.kernel is None
        states = np.repeat(cruise["state"][None, :], 8, axis=0)
        states[:, Q] = np.linspace(-0.2, 0.2, 8)
        controls = np.repeat(cruise["controls"][None, :], 8, axis=0)
        for sim in (kernel, scalar):
            sim.reset(state=states.copy())
            for _ in range(20):
                sim.step(controls)
        assert not np.array_equal(kernel.state, scalar.state), "the kernel ran"
        assert_allclose(kernel.state, scalar.state, rtol=1e-9, atol=1e-9)
        with pytest.raises(TypeError, match="enabled"):
            scalar.set_kernel("no")
    finally:
        scalar.set_kernel(True)
    assert scalar.kernel == kernel.kernel


# --- attributes, the state buffer, pickling --------------------------------------------------


def test_configuration_attributes_and_initial_state() -> None:
    sim = Simulator(
        craft="wise18", num_craft=7, hydro="hydrostatic", dt=0.01, substeps=5, num_threads=1, seed=123
    )
    assert sim.num_craft == 7
    assert sim.dt == 0.01 and sim.substeps == 5
    assert sim.control_dt == pytest.approx(0.05, rel=1e-15)
    assert sim.num_threads == 1 and sim.seed == 123
    assert sim.craft == "wise18" and sim.hydro == "hydrostatic"
    assert sim.state_names == STATE_NAMES
    assert sim.forces().shape == (7, len(sim.force_names))
    assert "num_craft=7" in repr(sim) and "hydrostatic" in repr(sim)
    # Every craft starts at the static float, at rest, actuators at zero, not faulted.
    h0, theta0 = sim.static_float
    assert 0.0 < h0 < 1.0 and abs(theta0) < np.deg2rad(5.0)
    assert_array_equal(sim.state, np.tile([0.0, h0, 0.0, 0.0, theta0, 0.0, 0.0, 0.0], (7, 1)))
    faulted = sim.faulted
    assert faulted.shape == (7,) and faulted.dtype == np.bool_ and not faulted.any()
    default = Simulator()
    assert (default.num_craft, default.dt, default.substeps, default.seed) == (1, 0.025, 2, 0)
    assert default.hydro == "planing" and default.craft == "wise18" and default.num_threads >= 1
    assert default.static_float == (h0, theta0)  # a property of the craft, not of the water model


def test_state_is_one_preallocated_buffer_updated_in_place(make_sim) -> None:
    sim = make_sim(num_craft=3, seed=1)
    state = sim.state
    assert state.shape == (3, 8) and state.dtype == np.float64 and state.flags.c_contiguous
    assert sim.state is state
    r = sim.reset()
    first = sim.step(varied_controls(1, 3, seed=1)[0])
    snapshot = first.copy()
    second = sim.step(varied_controls(1, 3, seed=2)[0])
    assert r is state and first is state and second is state
    assert np.shares_memory(first, second)
    # ... so the array returned by a step changes with the next one.
    assert not np.array_equal(first, snapshot)
    assert_array_equal(state, second)


CONFIG = ("craft", "num_craft", "hydro", "dt", "substeps", "num_threads", "seed", "control_dt")


def test_pickle_carries_the_configuration_and_the_state(tmp_path: Path) -> None:
    craft = tmp_path / "craft.toml"
    craft.write_text((REPO / "crates/wise-core/craft/wise18.toml").read_text())
    sim = Simulator(craft=str(craft), num_craft=3, hydro="hydrostatic", dt=0.02, substeps=3)
    sim.reseed(99)
    sim.reset()
    sim.rollout(varied_controls(10, 3, seed=3))
    copy = pickle.loads(pickle.dumps(sim))
    for attr in CONFIG:
        assert getattr(copy, attr) == getattr(sim, attr), attr
    assert_array_equal(copy.state, sim.state)
    # The states and the random streams' positions came along: both go on bit for bit.
    controls = varied_controls(15, 3, seed=4)
    assert_array_equal(copy.rollout(controls), sim.rollout(controls))
    assert_array_equal(copy.reset(), sim.reset())


def test_pickle_keeps_an_explicit_thread_count(make_sim) -> None:
    sim = make_sim(num_craft=300, num_threads=1, seed=8)
    copy = pickle.loads(pickle.dumps(sim))
    for attr in CONFIG:
        assert getattr(copy, attr) == getattr(sim, attr), attr


def test_controls_that_view_the_state_buffer_are_handled(make_sim) -> None:
    n = 3
    sim = make_sim(num_craft=n, seed=1, tag="aliasing")
    before = sim.reset().copy()
    view = sim.state.reshape(-1)[: 2 * n].reshape(n, 2)  # C-contiguous, shares the buffer
    controls = view.copy()
    ref = make_sim(num_craft=n, seed=1, tag="reference")
    ref.reset(state=before)
    expected = ref.step(controls).copy()
    try:
        sim.step(view)
    except wise_gym.InvalidArgumentError:
        # Refusing is acceptable, but then nothing may have moved.
        assert_array_equal(sim.rollout(np.zeros((0, n, 2)))[0], before)
    else:
        assert_array_equal(sim.state, expected)
