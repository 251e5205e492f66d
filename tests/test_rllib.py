"""RLlib PPO on the native vector env (training/rllib_ppo.py): each EnvRunner steps one
WiseVectorEnv, two training iterations learn, and the policy flies in the benchmark harness. One
local Ray cluster of 2 CPUs serves the module."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np
import pytest

# The cluster's processes talk over the loopback interface only (read when Ray is imported).
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")

from ray import cloudpickle  # noqa: E402

from wise_gym.benchmark import evaluate  # noqa: E402
from wise_gym.envs import WiseVectorEnv  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TASK = "WiSE-GroundEffectRough-v0"
CRAFT = 16
BATCH = 512


def _script():
    """training/rllib_ppo.py as a module, sent to the workers by value (they cannot import it)."""
    spec = importlib.util.spec_from_file_location("rllib_ppo", ROOT / "training/rllib_ppo.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["rllib_ppo"] = module
    spec.loader.exec_module(module)
    cloudpickle.register_pickle_by_value(module)
    return module


rllib_ppo = _script()


@pytest.fixture(scope="module")
def algo():
    """PPO with one EnvRunner of CRAFT craft, small batches, built on a 2-CPU local cluster."""
    import torch

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    section = rllib_ppo.load_section(ROOT / "training/configs/rllib_ppo.yml", TASK)
    section["env_runners"] = {"num_envs_per_env_runner": CRAFT}
    section["training"] = {
        **section["training"],
        "train_batch_size_per_learner": BATCH,
        "minibatch_size": BATCH // 2,
        "num_epochs": 2,
    }
    algo = rllib_ppo.build_config(TASK, section, env_runners=1, seed=3).build_algo()
    yield algo
    algo.stop()
    torch.set_num_threads(threads)
    ray.shutdown()


def _weights(algo) -> np.ndarray:
    return np.concatenate([p.detach().numpy().ravel() for p in algo.get_module().parameters()])


def test_each_env_runner_steps_one_native_batch(algo) -> None:
    envs = algo.env_runner_group.foreach_env_runner(
        lambda r: (type(r.env.unwrapped).__name__, r.env.num_envs, r.env.unwrapped.task_config["kind"]),
        local_env_runner=False,
    )
    assert envs == [(WiseVectorEnv.__name__, CRAFT, "ground_effect")]


def test_two_training_iterations_learn_and_the_policy_flies_in_the_harness(algo) -> None:
    before = _weights(algo)
    results = [algo.train() for _ in range(2)]
    steps = [r["num_env_steps_sampled_lifetime"] for r in results]
    assert BATCH <= steps[0] < steps[1]
    assert not np.array_equal(_weights(algo), before)  # the learner updated the module
    policy = rllib_ppo.RLlibPolicy(algo.get_module())
    obs = np.zeros((5, 14), dtype=np.float32)
    actions = policy(obs)
    assert actions.shape == (5, 2) and np.all(np.abs(actions) <= 1.0)
    score = evaluate(TASK, policy, 4, name="rllib", randomize={})
    assert score.episodes == 4 and np.isfinite(score.mean_return)
