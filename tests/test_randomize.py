"""Domain randomisation through the Python surface: ``gymnasium.make(id, randomize=...)`` reaching the
core, each reset's info reporting the craft it drew (the same numbers as ``TaskBatch.variation()``),
draws reproducible by seed and carried by pickles, the rough tasks' ranges, and bad input named.
The physics of each factor is checked in ``crates/wise-core/tests/randomize.rs``."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

import wise_gym  # noqa: F401  (registers the ids)
from wise_gym.errors import InvalidArgumentError, TaskConfigError

NAMES = ["mass_factor", "cg_shift_m", "iyy_factor", "power_factor", "aero_factor", "hydro_factor"]
ROUGH_RANGES = {
    "mass_factor": [0.95, 1.05],
    "cg_shift_m": [-0.05, 0.05],
    "iyy_factor": [0.9, 1.1],
    "power_factor": [0.95, 1.05],
    "aero_factor": [0.95, 1.05],
    "hydro_factor": [0.9, 1.1],
}


@pytest.mark.parametrize("env_id", ["WiSE-TakeOffRough-v0", "WiSE-GroundEffectRough-v0"])
def test_the_rough_tasks_draw_each_episodes_craft_and_report_it(env_id: str) -> None:
    venv = gym.make_vec(env_id, num_envs=64, vectorization_mode="vector_entry_point")
    batch = venv.unwrapped._batch
    assert batch.randomize == ROUGH_RANGES
    _, info = venv.reset(seed=4)
    drawn = batch.variation()
    for name, (lo, hi) in ROUGH_RANGES.items():
        assert info[f"_{name}"].all()
        np.testing.assert_array_equal(info[name], drawn[name])
        assert ((info[name] >= lo) & (info[name] <= hi)).all(), name
        # 64 uniform draws spread over most of the range.
        assert np.ptp(info[name]) > 0.6 * (hi - lo), name


def test_calm_tasks_draw_no_craft_and_report_none() -> None:
    env = gym.make("WiSE-TakeOff-v1")
    _, info = env.reset(seed=0)
    assert not set(NAMES) & set(info)
    batch = env.unwrapped._batch
    assert batch.randomize is None
    assert all((batch.variation()[n] == (0.0 if n == "cg_shift_m" else 1.0)).all() for n in NAMES)


def test_the_override_replaces_the_section() -> None:
    env = gym.make("WiSE-GroundEffect-v0", randomize={"mass_factor": 1.04, "cg_shift_m": [-0.1, 0.1]})
    _, info = env.reset(seed=2)
    assert info["mass_factor"] == 1.04 and -0.1 <= info["cg_shift_m"] <= 0.1
    assert info["iyy_factor"] == 1.0 and info["hydro_factor"] == 1.0
    for off in ({}, False):
        env = gym.make("WiSE-GroundEffectRough-v0", randomize=off)
        _, info = env.reset(seed=2)
        assert env.unwrapped._batch.randomize is None and "mass_factor" not in info


def test_draws_are_reproducible_and_change_the_flight() -> None:
    def run(**kwargs):
        env = gym.make("WiSE-GroundEffect-v0", **kwargs).unwrapped
        obs, info = env.reset(seed=9)
        rows = [obs]
        for _ in range(40):
            rows.append(env.step(np.array([0.3, 0.0], np.float32))[0])
        return np.array(rows), info

    ranges = {"mass_factor": [0.9, 1.1], "aero_factor": [0.9, 1.1]}
    a, ia = run(randomize=ranges)
    b, ib = run(randomize=ranges)
    np.testing.assert_array_equal(a, b)
    assert ia == ib
    plain, _ = run()
    assert np.abs(plain - a).max() > 1e-3


def test_pickles_carry_the_ranges_and_each_craft() -> None:
    env = gym.make("WiSE-GroundEffectRough-v0").unwrapped
    env.reset(seed=5)
    for _ in range(10):
        env.step(np.array([0.2, 0.0], np.float32))
    twin = pickle.loads(pickle.dumps(env))
    assert twin._batch.randomize == env._batch.randomize
    for name, col in env._batch.variation().items():
        np.testing.assert_array_equal(twin._batch.variation()[name], col)
    for _ in range(30):
        x = env.step(np.array([0.2, 0.0], np.float32))
        y = twin.step(np.array([0.2, 0.0], np.float32))
        np.testing.assert_array_equal(x[0], y[0])


@pytest.mark.parametrize(
    ("randomize", "named"),
    [
        ({"mass": [0.9, 1.1]}, "randomize"),
        ({"mass_factor": [1.1, 0.9]}, "randomize.mass_factor"),
        ({"power_factor": 3.0}, "randomize.power_factor"),
        ({"cg_shift_m": [-2.0, 0.0]}, "randomize.cg_shift_m"),
        ({"aero_factor": float("nan")}, "randomize"),
        ({"hydro_factor": "high"}, "randomize"),
        (True, "randomize"),
        ("heavy", "randomize"),
    ],
)
def test_bad_ranges_are_refused_naming_the_field(randomize, named: str) -> None:
    with pytest.raises((InvalidArgumentError, TaskConfigError)) as e:
        gym.make("WiSE-GroundEffect-v0", randomize=randomize)
    assert named in str(e.value), e.value
