"""The engine's control step (RK4, the actuators on their exact paths, the flight step once the hull
is clear, the water step on the water) against an independent adaptive integrator of its own
right-hand side.

``Simulator.derivatives`` is integrated by SciPy's DOP853 (rtol = atol = 1e-10) over the scripted
take-off, restarted at each 0.05 s control step with that step's commands held, as the README's
step study does with its own Dormand-Prince 5(4). The engine's trajectory (``takeoff`` history,
shown elsewhere to be bitwise the ``Simulator``'s) must agree with it within the error that study
reports for the default dt = 0.025 s (at most ~4e-4 m in x and ~1e-5 m in h): here |error| <= 1e-3 m in x
and h, over the first 10 s, over the whole planing take-off, and over the hydrostatic one up to
lift-off; the error must also shrink as the step does (RK4 converges to the reference, unevenly
across the kinks of the interpolated hydrostatic and resistance tables).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import wise_gym
from wise_gym._core import WATER_STEP_TOLERANCE

X, H, U, W, THETA, Q = range(6)
CONTROL_DT = 0.05
TOLERANCE_M = 1e-3


def held(sim: wise_gym.Simulator, command: np.ndarray) -> Callable[[float, np.ndarray], np.ndarray]:
    """The right-hand side for solve_ivp (vectorized: y is (8, k)) with ``command`` held."""

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        states = np.ascontiguousarray(y.T)
        controls = np.ascontiguousarray(np.broadcast_to(command, (states.shape[0], 2)))
        return sim.derivatives(states, controls).T

    return rhs


def reference(sim: wise_gym.Simulator, start: np.ndarray, commands: np.ndarray) -> np.ndarray:
    """DOP853 over each control step in turn: the states at the control instants, (C + 1, 8)."""
    out = [np.array(start, dtype=np.float64)]
    for command in commands:
        sol = solve_ivp(
            held(sim, command),
            (0.0, CONTROL_DT),
            out[-1],
            method="DOP853",
            rtol=1e-10,
            atol=1e-10,
            vectorized=True,
        )
        assert sol.success, sol.message
        out.append(sol.y[:, -1].copy())
    return np.array(out)


@pytest.fixture(scope="module")
def planing_reference(takeoff_run, make_sim) -> np.ndarray:
    run = takeoff_run("planing")
    return reference(make_sim(hydro="planing"), run["states"][0], run["commands"])


def errors_at_control_steps(run: dict, ref: np.ndarray) -> np.ndarray:
    # The history has a row per RK4 step: `substeps` per control step flown in the physics steps,
    # fewer where the long step (water or flight) was kept; the control instants are the rows at
    # multiples of 0.05 s.
    t = run["t"]
    at_instant = np.abs(t - CONTROL_DT * np.rint(t / CONTROL_DT)) < 1e-9
    states = run["states"][at_instant][: ref.shape[0]]
    assert states.shape == ref.shape
    return np.abs(states - ref)


def rk4_by_hand(f: Callable[[float, np.ndarray], np.ndarray], y: np.ndarray, h: float) -> tuple:
    """One classical RK4 step of ``h`` from ``y``, and its last stage k4 and its end's derivative k5."""
    k1 = f(0, y[:, None])[:, 0]
    k2 = f(0, (y + h / 2 * k1)[:, None])[:, 0]
    k3 = f(0, (y + h / 2 * k2)[:, None])[:, 0]
    k4 = f(0, (y + h * k3)[:, None])[:, 0]
    out = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return out, k4, f(0, out[:, None])[:, 0]


def test_the_reference_integrates_the_same_right_hand_side(takeoff_run, make_sim) -> None:
    # The engine's control steps by hand from ``derivatives`` (the actuators start at their
    # commands, which hold until the rotation at 16 s, so plain RK4 on all eight states is the
    # engine's arithmetic): the first, from rest, where the water step's estimate h/6 (k4 - k5) is
    # beyond the core's tolerance and two RK4 steps of 0.025 s are flown, and the first that keeps
    # the water step, one RK4 step of 0.05 s with the estimate within it.
    run = takeoff_run("planing")
    t, states, commands = run["t"], run["states"], run["commands"]
    tolerance = np.array(WATER_STEP_TOLERANCE)
    sim = make_sim(hydro="planing")
    assert np.allclose(t[:3], [0.0, 0.025, 0.05], rtol=0, atol=1e-12)
    f = held(sim, commands[0])
    _, k4, k5 = rk4_by_hand(f, states[0], 0.05)
    assert np.any(np.abs(0.05 / 6 * (k4 - k5)) > tolerance)
    y = states[0].copy()
    for _ in range(2):
        y = rk4_by_hand(f, y, 0.025)[0]
    np.testing.assert_allclose(y, states[2], rtol=1e-13, atol=1e-15)
    on_instant = np.abs(t - CONTROL_DT * np.rint(t / CONTROL_DT)) < 1e-9
    long = np.isclose(np.diff(t), CONTROL_DT, rtol=0, atol=1e-9)
    kept = np.flatnonzero(on_instant[:-1] & long & (t[:-1] < 16.0))
    assert kept.size > 0
    i = kept[0]
    y, k4, k5 = rk4_by_hand(held(sim, commands[int(np.rint(t[i] / CONTROL_DT))]), states[i], 0.05)
    assert np.all(np.abs(0.05 / 6 * (k4 - k5)) <= tolerance)
    np.testing.assert_allclose(y, states[i + 1], rtol=1e-13, atol=1e-15)


def test_planing_first_ten_seconds_agree_with_the_reference(takeoff_run, planing_reference) -> None:
    err = errors_at_control_steps(takeoff_run("planing"), planing_reference)[: 200 + 1]  # 200 control steps
    assert err[-1, X] <= TOLERANCE_M and err[-1, H] <= TOLERANCE_M
    assert err[:, X].max() <= TOLERANCE_M and err[:, H].max() <= TOLERANCE_M
    # Velocities and attitude agree as well (m/s, rad, rad/s).
    assert err[:, [U, W, THETA, Q]].max() <= TOLERANCE_M
    # A real comparison: the engine's step is not the reference (measured: 3.7e-5 m in x at 10 s).
    assert err[-1, X] > 1e-8


def test_whole_planing_takeoff_agrees_with_the_reference(takeoff_run, planing_reference) -> None:
    run = takeoff_run("planing")
    err = errors_at_control_steps(run, planing_reference)
    assert err.shape[0] == 601
    assert err[:, X].max() <= TOLERANCE_M and err[:, H].max() <= TOLERANCE_M  # measured: 3.6e-4, 8.4e-6
    # The reference lifts off too, at the same instant within a control step.
    lifted = planing_reference[:, H] >= 1.0
    assert lifted.any()
    t_ref = CONTROL_DT * np.argmax(lifted)
    assert abs(t_ref - run["liftoff_time_s"]) <= CONTROL_DT


def test_rk4_converges_to_the_reference_as_the_step_shrinks(takeoff_run, planing_reference) -> None:
    err = {}
    for substeps in (1, 2, 4, 8, 16):
        run = takeoff_run("planing", substeps)
        err[substeps] = errors_at_control_steps(run, planing_reference)[:, X].max()
    # Measured over the take-off: 4.2e-4 m (1 substep), 3.7e-4 m (2), 2.0e-5 m (4), 1.6e-5 m (8),
    # 3.7e-6 m (16). The hull's hydrostatic tables are interpolated bilinearly (2 cm by 0.5 deg nodes,
    # hydro/hydrostatics.rs) and the pre-planing residuary resistance linearly in F_nabla
    # (hydro/preplaning.rs), so the right-hand side has kinks; with the hull wet while the craft
    # planes, RK4 loses its fourth order and the error falls unevenly, but it falls. With two or more
    # substeps the water run keeps the water step nearly everywhere: substeps/2 RK4 steps of 2 dt,
    # so the error of n substeps is about that of n/2 physics steps.
    assert err[4] < err[2] and err[16] < err[4]
    assert err[4] <= err[1] / 10 and err[16] <= err[1] / 50
    assert max(err.values()) <= TOLERANCE_M


def test_hydrostatic_takeoff_agrees_with_the_reference_up_to_liftoff(takeoff_run, make_sim) -> None:
    run = takeoff_run("hydrostatic")
    steps = int(np.ceil(run["liftoff_time_s"] / CONTROL_DT))
    ref = reference(make_sim(hydro="hydrostatic"), run["states"][0], run["commands"][:steps])
    err = errors_at_control_steps(run, ref)
    assert ref[-1, H] >= 1.0 > ref[-2, H]  # the reference lifts off in the same control step
    assert err[:, X].max() <= TOLERANCE_M and err[:, H].max() <= TOLERANCE_M  # measured: 2e-6, 7e-5
