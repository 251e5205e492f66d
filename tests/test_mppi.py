"""MPPI (wise_gym.controllers.MPPIController on the core's Mppi): better than the PID on the rough
ground-effect task, reproducible, bound to its environment, bad settings refused by name."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from wise_gym._core import Mppi
from wise_gym.controllers import MPPIController, make_controller
from wise_gym.envs import WiseEnv, WiseVectorEnv
from wise_gym.errors import InvalidArgumentError

TASK = "ground_effect_rough"
SEED = 10_000
#: Control steps flown (3 s): enough for the PID's height error in the waves and gusts to show.
STEPS = 60


def fly(controller_for, n: int = 2, steps: int = STEPS) -> tuple[np.ndarray, np.ndarray]:
    """The return of each craft over ``steps`` control steps from seeds SEED.., and its last state."""
    env = WiseVectorEnv(num_envs=n, task=TASK, autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(seed=SEED)
    controller = controller_for(env)
    total, done = np.zeros(n), np.zeros(n, dtype=bool)
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(controller(obs))
        total += np.where(done, 0.0, reward)
        done |= terminated | truncated
    return total, env._batch.state.copy()


def test_mppi_earns_more_than_the_pid_on_the_rough_ground_effect_task():
    pid, _ = fly(lambda env: make_controller("pid", TASK, env.num_envs))
    mppi, _ = fly(lambda env: MPPIController(env, samples=128))
    assert np.all(mppi > pid), f"MPPI {mppi} against the PID {pid}"


def test_the_same_seed_flies_the_same_and_the_nominal_model_differs():
    first, s1 = fly(lambda env: MPPIController(env, samples=32, horizon=10), steps=10)
    again, s2 = fly(lambda env: MPPIController(env, samples=32, horizon=10), steps=10)
    np.testing.assert_array_equal(s1, s2)
    np.testing.assert_array_equal(first, again)
    _, nominal = fly(lambda env: MPPIController(env, samples=32, horizon=10, model="nominal"), steps=10)
    assert not np.array_equal(nominal, s1), "a model that does not know the craft acts otherwise"


def test_settings_default_to_the_core_and_bad_ones_are_refused_by_name():
    env = WiseVectorEnv(num_envs=2, task=TASK)
    env.reset(seed=SEED)
    c = MPPIController(env)
    defaults = Mppi.defaults()
    assert (c.samples, c.horizon) == (defaults["samples"], defaults["horizon"])
    assert c._mppi.model == defaults["model"] == "true"
    for kwargs, name in [
        ({"samples": 0}, "samples"),
        ({"horizon": 0}, "horizon"),
        ({"temperature": -1.0}, "temperature"),
        ({"noise": (0.1, 5.0)}, "noise"),
        ({"model": "perfect"}, "model"),
        ({"seed": -1}, "seed"),
    ]:
        with pytest.raises(InvalidArgumentError, match=name):
            MPPIController(env, **kwargs)
    with pytest.raises(TypeError, match="env"):
        MPPIController(object())
    with pytest.raises(InvalidArgumentError, match="mask"):
        c.reset(np.ones(3, dtype=bool))


def test_a_controller_is_bound_to_its_environment():
    env = WiseVectorEnv(num_envs=2, task=TASK)
    env.reset(seed=SEED)
    c = MPPIController(env, samples=8, horizon=4)
    other = WiseVectorEnv(num_envs=2, task="ground_effect")
    other.reset(seed=SEED)
    with pytest.raises(InvalidArgumentError, match="env"):
        c._mppi.act(other._batch)
    single = WiseEnv(task=TASK)
    obs, _ = single.reset(seed=SEED)
    action = MPPIController(single, samples=8, horizon=4)(obs[None])
    assert action.shape == (1, 2) and action.dtype == np.float32
    assert np.all(np.abs(action) <= 1.0)


def test_the_harness_flies_mppi_by_name():
    from wise_gym.benchmark import evaluate

    score = evaluate("WiSE-GroundEffect-v0", "mppi", episodes=1)
    assert score.controller == "mppi" and score.success_rate == 1.0, score
    with pytest.raises(ValueError, match="controller"):
        from wise_gym.controllers import make_model_based

        make_model_based("pid", WiseVectorEnv(num_envs=1, task=TASK))
