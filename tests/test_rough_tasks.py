"""The rough-water tasks and the weather overrides of every task: Gymnasium's checker on the new
ids, ``gymnasium.make(id, sea_state=..., wind=...)`` reaching the core, the reset's info reporting
each episode's draw, pickles carrying the weather, determinism, and bad input named."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import wise_gym  # noqa: F401  (registers the ids)
from wise_gym import Sea
from wise_gym.errors import InvalidArgumentError, TaskConfigError
from wise_gym.sb3 import WiseVecEnv

ROUGH = ["WiSE-TakeOffRough-v0", "WiSE-GroundEffectRough-v0"]


@pytest.mark.parametrize("env_id", ROUGH)
def test_the_rough_tasks_pass_gymnasiums_checker_and_carry_their_weather(env_id: str) -> None:
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    batch = env.unwrapped._batch
    assert batch.sea["sea_state"] == [0, 3] and batch.wind["w20_ms"] == [0.0, 7.7]
    _, info = env.reset(seed=3)
    assert 0.0 <= info["wind_w20_ms"] <= 7.7
    # H_s of the craft's realisation: inside the WMO band of some sea state 0-3.
    assert 0.0 <= info["sea_hs_m"] <= Sea.from_sea_state(3).hs + 1e-9


def test_sea_state_and_wind_override_the_task_file_on_any_task() -> None:
    venv = gym.make_vec(
        "WiSE-TakeOff-v1", num_envs=32, vectorization_mode="vector_entry_point", sea_state=2, wind=5.0
    )
    batch = venv.unwrapped._batch
    # Only the sea state is given: the core's default sea carries it.
    assert batch.sea["sea_state"] == 2 and batch.sea["spectrum"]["kind"] == "jonswap"
    assert batch.wind["w20_ms"] == 5.0 and batch.wind["turbulence"] is True
    _, info = venv.reset(seed=0)
    lo, hi = Sea.from_sea_state(1).hs, Sea.from_sea_state(2).hs
    assert ((info["sea_hs_m"] > lo) & (info["sea_hs_m"] <= hi + 1e-9)).all(), info["sea_hs_m"]
    assert (info["wind_w20_ms"] == 5.0).all() and info["_sea_hs_m"].all()
    # On a rough task, sea_state replaces only the sea state: the task's 32 components stay.
    env = gym.make("WiSE-GroundEffectRough-v0", sea_state=1, wind={"w20_ms": 3.0, "turbulence": False})
    batch = env.unwrapped._batch
    assert batch.sea["sea_state"] == 1 and batch.sea["components"] == 32
    assert batch.wind == {**batch.wind, "w20_ms": 3.0, "turbulence": False}
    # A whole [sea] section, and a range of winds.
    env = gym.make("WiSE-GroundEffect-v0", sea={"hs_m": 0.3, "tp_s": 3.0, "components": 8}, wind=[2.0, 4.0])
    _, info = env.reset(seed=1)
    assert 2.0 <= info["wind_w20_ms"] <= 4.0 and info["sea_hs_m"] > 0.0


def test_calm_tasks_report_no_weather() -> None:
    env = gym.make("WiSE-TakeOff-v1")
    _, info = env.reset(seed=0)
    assert set(info) == {"potential"}
    assert env.unwrapped._batch.sea is None and env.unwrapped._batch.wind is None


def test_the_weather_is_reproducible_and_pickles_carry_it() -> None:
    def run(env, steps=60):
        obs = [env.reset(seed=7)[0]]
        for k in range(steps):
            obs.append(env.step(np.array([0.9, 0.1 * np.sin(k / 5)], np.float32))[0])
        return np.array(obs)

    a = run(gym.make("WiSE-TakeOffRough-v0", sea_state=3, wind=7.7).unwrapped)
    b = run(gym.make("WiSE-TakeOffRough-v0", sea_state=3, wind=7.7).unwrapped)
    np.testing.assert_array_equal(a, b)
    # The weather moves the craft: the same actions in calm water give another record.
    calm = run(gym.make("WiSE-TakeOff-v1").unwrapped)
    assert np.abs(calm - a).max() > 1e-3
    env = gym.make("WiSE-TakeOffRough-v0", sea_state=3, wind=7.7).unwrapped
    env.reset(seed=2)
    for _ in range(20):
        env.step(np.array([1.0, 0.0], np.float32))
    twin = pickle.loads(pickle.dumps(env))
    assert twin._batch.sea == env._batch.sea and twin._batch.wind == env._batch.wind
    for _ in range(40):
        x = env.step(np.array([1.0, 0.0], np.float32))
        y = twin.step(np.array([1.0, 0.0], np.float32))
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1] == y[1]


def test_the_sb3_vec_env_takes_the_weather() -> None:
    venv = WiseVecEnv("WiSE-GroundEffect-v0", num_envs=4, sea_state=2)
    assert venv._batch.sea["sea_state"] == 2
    venv.seed(0)
    obs = venv.reset()
    assert obs.shape == (4, 14) and np.isfinite(obs).all()


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"sea_state": 9}, "sea_state"),
        ({"sea_state": "rough"}, "sea_state"),
        ({"sea_state": [3, 1]}, "sea_state"),
        ({"sea": {"sea_state": 1}, "sea_state": 2}, "sea_state"),
        ({"sea": {"hs": 1.0}}, "sea"),
        ({"sea": [1, 2]}, "sea"),
        ({"wind": "strong"}, "wind"),
        ({"wind": -3.0}, "w20_ms"),
        ({"wind": {"w20_ms": 5.0, "gusts": True}}, "wind"),
        ({"wind": float("nan")}, "wind"),
    ],
)
def test_bad_weather_is_refused_naming_the_argument(kwargs: dict, named: str) -> None:
    with pytest.raises((InvalidArgumentError, TaskConfigError)) as e:
        gym.make("WiSE-GroundEffect-v0", **kwargs)
    assert named in str(e.value), e.value


def test_the_sea_state_sweep_scores_each_sea_state_on_the_same_seeds(tmp_path) -> None:
    from wise_gym.benchmark import evaluate, sea_state_markdown, sea_state_sweep

    rows = sea_state_sweep(["WiSE-GroundEffectRough-v0"], ["lqr"], [0, 3], episodes=8)
    assert [r.sea_state for r in rows] == [0, 3]
    # Each point is the harness at that sea state, exactly.
    again = evaluate("WiSE-GroundEffectRough-v0", "lqr", 8, sea_state=3)
    assert repr(rows[1].score) == repr(again)  # every field, NaNs included
    table = sea_state_markdown(rows)
    assert "| WiSE-GroundEffectRough-v0 | lqr (height RMSE (m)) |" in table and "SS 3" in table
    pytest.importorskip("matplotlib")
    from wise_gym.plots import write_sea_state

    (path,) = write_sea_state(rows, tmp_path)
    assert path.stat().st_size > 1000
