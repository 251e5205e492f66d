"""RLlib PPO on the native vector env (training/rllib_ppo.py): each EnvRunner steps one
WiseVectorEnv through a MeanStdFilter, the module starts at the config's log std, ScaleRewards
scales the learner's rewards as VecNormalize does, two training iterations learn, and the policy of
a checkpoint (its module and its filter's statistics) flies in the benchmark harness. One local Ray
cluster of 2 CPUs serves the module."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import gymnasium as gym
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


def test_the_module_starts_at_the_configs_log_std(algo) -> None:
    import torch

    # Module-scoped fixture: this runs before the training test (pytest keeps the file's order).
    module = algo.get_module()
    assert isinstance(module, rllib_ppo.WisePPOTorchRLModule)
    np.testing.assert_array_equal(module.pi.log_std.detach().numpy(), [-1.0, -1.0])
    out = module.forward_inference({"obs": torch.zeros((3, 14))})
    np.testing.assert_array_equal(out["action_dist_inputs"][:, 2:].numpy(), -np.ones((3, 2)))

    # SB3's orthogonal initialisation in the learner's module (the runners' has no value head):
    # every singular value of a layer's weights is its gain.
    def gains(learner) -> dict[str, list[np.ndarray]]:
        from ray.rllib.core import DEFAULT_MODULE_ID

        learned = learner.module[DEFAULT_MODULE_ID]
        return {
            name: [
                torch.linalg.svdvals(m.weight.detach()).numpy()
                for m in getattr(learned, name).modules()
                if isinstance(m, torch.nn.Linear)
            ]
            for name in ("encoder", "pi", "vf")
        }

    (result,) = algo.learner_group.foreach_learner(gains)
    learned = result.get()
    assert len(learned["encoder"]) == 4  # two layers of the policy's MLP, two of the value's
    for sv in learned["encoder"]:
        np.testing.assert_allclose(sv, np.sqrt(2.0), rtol=1e-5)
    ((pi,), (vf,)) = learned["pi"], learned["vf"]
    np.testing.assert_allclose(pi, 0.01, rtol=1e-5)
    np.testing.assert_allclose(vf, 1.0, rtol=1e-5)


def _filters(algo) -> list[tuple[int, list[float]]]:
    """Each remote EnvRunner's MeanStdFilter, from the runner's state: how many observations it
    has seen, and their means (a KeyError if the runner's env-to-module pipeline has no filter)."""
    from ray.rllib.core import COMPONENT_ENV_TO_MODULE_CONNECTOR
    from ray.rllib.utils.filter import RunningStat

    def read(runner):
        state = runner.get_state(components=COMPONENT_ENV_TO_MODULE_CONNECTOR)
        (agent,) = state[COMPONENT_ENV_TO_MODULE_CONNECTOR]["MeanStdFilter"].values()
        (stats,) = [RunningStat.from_state(s) for s in agent["running_stats"]]
        return stats.n, stats.mean.tolist()

    return algo.env_runner_group.foreach_env_runner(read, local_env_runner=False)


def _scale_rewards(algo) -> list[dict]:
    """The state of each ScaleRewards piece of the learner's connector (RLlib keeps it private)."""

    def read(learner):
        pieces = learner._learner_connector.connectors
        return [c.get_state() for c in pieces if isinstance(c, rllib_ppo.ScaleRewards)]

    (result,) = algo.learner_group.foreach_learner(read)
    return result.get()


def test_two_training_iterations_learn_and_the_policy_flies_in_the_harness(algo, tmp_path) -> None:
    (before,) = _filters(algo)
    assert before[0] == 0  # the filter is in the runner's pipeline, and has seen nothing yet
    assert len(_scale_rewards(algo)) == 1
    weights = _weights(algo)
    results = [algo.train() for _ in range(2)]
    steps = [r["num_env_steps_sampled_lifetime"] for r in results]
    assert BATCH <= steps[0] < steps[1]
    assert not np.array_equal(_weights(algo), weights)  # the learner updated the module
    # Every observation the runner saw went through its filter (each step's, and each reset's).
    ((seen, means),) = _filters(algo)
    assert seen >= steps[1]
    # The learner scaled the rewards: its statistics count every real step it trained on.
    (scale,) = _scale_rewards(algo)
    assert scale["count"] == pytest.approx(1e-4 + steps[1]) and scale["var"] > 0.0
    # The running returns of the episodes still going, by the episodes' own ids (without the "_<i>"
    # PPO's learner appends to each chunk's), so that the next chunk goes on from them.
    assert 0 < len(scale["returns"]) <= CRAFT
    assert all("_" not in key for key in scale["returns"])

    # The checkpoint carries the filter's statistics (merged from the runner) and the harness
    # scores the policy through them.
    policy = rllib_ppo.RLlibPolicy.from_checkpoint(Path(algo.save_to_path(str(tmp_path / "checkpoint"))))
    stats = policy.obs_filter.running_stats
    assert stats.n == seen
    np.testing.assert_allclose(stats.mean, means)
    obs = gym.make(TASK, randomize={}).reset(seed=11)[0][None, :].repeat(5, axis=0)
    normalized = policy.normalize(obs)
    expected = np.clip((obs - stats.mean) / (stats.std + 1e-8), -10.0, 10.0)
    np.testing.assert_allclose(normalized, expected, atol=1e-4)  # the filter computes in float32
    assert not np.allclose(normalized, obs)
    actions = policy(obs)
    assert actions.shape == (5, 2) and np.all(np.abs(actions) <= 1.0)
    raw = rllib_ppo.RLlibPolicy(policy.module)  # the same module without the filter acts differently
    assert not np.allclose(raw(obs), actions)
    score = evaluate(TASK, policy, 4, name="rllib", randomize={})
    assert score.episodes == 4 and np.isfinite(score.mean_return)


def _episode(rewards: list[float], terminated: bool, id_: str):
    from ray.rllib.env.single_agent_episode import SingleAgentEpisode

    n = len(rewards)
    return SingleAgentEpisode(
        id_=id_,
        observations=[np.zeros(1, np.float32)] * (n + 1),
        actions=[np.zeros(1, np.float32)] * n,
        rewards=rewards,
        terminated=terminated,
        len_lookback_buffer=0,
    )


def test_scale_rewards_divides_by_the_running_std_of_the_discounted_return() -> None:
    from ray.rllib.core.columns import Columns

    gamma = 0.9
    piece = rllib_ppo.ScaleRewards(gamma=gamma)
    # First batch: episode "a" goes on, "b" terminates.
    a1, b = [1.0, 2.0, -1.0], [4.0, 0.5]
    batch: dict = {}
    piece(rl_module=None, batch=batch, episodes=[_episode(a1, False, "a"), _episode(b, True, "b")])

    def discounted(rewards, start=0.0):
        out, acc = [], start
        for r in rewards:
            acc = acc * gamma + r
            out.append(acc)
        return out

    returns = discounted(a1) + discounted(b)
    # SB3's RunningMeanStd from its initial count 1e-4 (mean 0, var 1), updated by the batch.
    count = 1e-4 + len(returns)
    mean = len(returns) * np.mean(returns) / count
    var = (
        1e-4 + np.var(returns) * len(returns) + np.mean(returns) ** 2 * 1e-4 * len(returns) / count
    ) / count
    std = np.sqrt(var + 1e-8)
    np.testing.assert_allclose(piece.mean, mean)
    np.testing.assert_allclose(piece.var, var)
    np.testing.assert_allclose(np.concatenate(batch[Columns.REWARDS][("a",)]), np.array(a1) / std, rtol=1e-6)
    np.testing.assert_allclose(np.concatenate(batch[Columns.REWARDS][("b",)]), np.array(b) / std, rtol=1e-6)
    # Second batch: "a" goes on from its discounted return (b ended and is forgotten).
    a2 = [3.0]
    piece(rl_module=None, batch={}, episodes=[_episode(a2, True, "a")])
    assert piece.count == pytest.approx(count + 1)
    np.testing.assert_allclose(piece.mean, (mean * count + discounted(a1 + a2)[-1]) / (count + 1))
    assert piece.get_state()["returns"] == {}
    # A reward of 50 standard deviations is clipped to 10.
    piece.set_state({"mean": 0.0, "var": 1.0, "count": 1e9, "returns": {}})
    batch = {}
    piece(rl_module=None, batch=batch, episodes=[_episode([50.0, -50.0], False, "c")])
    assert np.concatenate(batch[Columns.REWARDS][("c",)]).tolist() == [10.0, -10.0]
    assert piece.get_state()["returns"] == {"c": pytest.approx(50.0 * gamma - 50.0)}
