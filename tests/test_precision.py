"""The kernel's single-precision option (``precision="f32"``) through every surface: the
Simulator, the task batch, ``gym.make``, ``WiseVectorEnv`` and SB3's ``WiseVecEnv``. The core
decides what the option does (its Rust tests hold the take-off within 1e-4 m of f64); here: it
reaches the core from each constructor, is reported back, keeps the contracts, flies the same
episodes as f64 to within single precision's drift, and a wrong value is refused by name."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from numpy.testing import assert_allclose
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import wise_gym  # noqa: F401  (registers the ids)
from wise_gym import Simulator
from wise_gym._core import TaskBatch
from wise_gym.controllers import make_controller
from wise_gym.envs import WiseEnv, WiseVectorEnv
from wise_gym.errors import InvalidArgumentError
from wise_gym.sb3 import WiseVecEnv


def test_the_default_is_f64_and_f32_is_reported_back() -> None:
    assert Simulator(num_craft=2).precision == "f64"
    assert Simulator(num_craft=2, precision="f32").precision == "f32"
    assert TaskBatch(num_envs=2).precision == "f64"
    assert TaskBatch(num_envs=2, precision="f32").precision == "f32"
    env = WiseVectorEnv(num_envs=3, task="ground_effect", precision="f32")
    assert env.precision == "f32"
    env.close()
    assert WiseVectorEnv(num_envs=3, task="ground_effect").precision == "f64"
    assert gym.make("WiSE-GroundEffect-v0", precision="f32").unwrapped.precision == "f32"


@pytest.mark.parametrize("bad", ["f16", "F32", "", "double"])
def test_a_wrong_precision_is_refused_by_name(bad: str) -> None:
    for make in (
        lambda: Simulator(precision=bad),
        lambda: TaskBatch(precision=bad),
        lambda: WiseVectorEnv(num_envs=2, precision=bad),
        lambda: WiseEnv(precision=bad),
        lambda: WiseVecEnv("takeoff_v1", num_envs=2, precision=bad),
    ):
        with pytest.raises(InvalidArgumentError, match=r"`precision`.*f64.*f32"):
            make()


def test_a_precision_of_the_wrong_type_is_a_type_error() -> None:
    with pytest.raises(TypeError):
        Simulator(precision=32)  # type: ignore[arg-type]


def test_f32_envs_pass_the_gymnasium_and_sb3_checkers() -> None:
    gym_check_env(gym.make("WiSE-GroundEffect-v0", precision="f32").unwrapped)
    sb3_check_env(WiseEnv(task="takeoff_v1", precision="f32"))


@pytest.mark.parametrize("task", ["ground_effect", "takeoff_v1"])
def test_f32_flies_the_pids_episodes_as_f64_does(task: str) -> None:
    # The PID closed loop on 16 craft (two groups of eight) from the same seeds for 300 steps
    # (15 s: the take-off's water run to the hump and planing; the whole flight of ground
    # effect): the observations agree to single precision's drift, and every episode ends
    # (or not) on the same step.
    n, steps = 16, 300
    runs = {}
    for precision in ("f64", "f32"):
        env = WiseVectorEnv(num_envs=n, task=task, precision=precision)
        ctl = make_controller("pid", task, n)
        obs, _ = env.reset(seed=5)
        trace, ends = [obs], []
        for _ in range(steps):
            obs, _, terminated, truncated, _ = env.step(ctl(obs))
            done = terminated | truncated
            if done.any():
                ctl.reset(done)
            trace.append(obs)
            ends.append(done)
        runs[precision] = (np.array(trace), np.array(ends))
        env.close()
    (obs64, ends64), (obs32, ends32) = runs["f64"], runs["f32"]
    assert not np.array_equal(obs64, obs32), "the f32 kernel ran"
    np.testing.assert_array_equal(ends64, ends32)
    assert_allclose(obs32, obs64, rtol=1e-3, atol=1e-3)


def test_sb3_vec_env_carries_the_precision() -> None:
    env = WiseVecEnv("WiSE-GroundEffect-v0", num_envs=8, precision="f32")
    try:
        assert env._batch.precision == "f32"
        obs = env.reset()
        obs, reward, done, _ = env.step(np.zeros((8, 2), dtype=np.float32))
        assert obs.shape == (8, env.observation_space.shape[0]) and np.isfinite(reward).all()
    finally:
        env.close()
