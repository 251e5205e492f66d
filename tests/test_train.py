"""training/train.py's own keys: RL Zoo's ``lin_<value>`` schedules (the entropy coefficient's by a
callback) and ``keep: best`` (the evaluation's best policy is the one saved), and their bad values
refused by name before any training."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _train(
    tmp_path: Path, body: str, algo: str = "ppo", timesteps: int = 4096
) -> subprocess.CompletedProcess:
    tmp_path.mkdir(parents=True, exist_ok=True)
    config = tmp_path / "config.yml"
    config.write_text(
        "WiSE-TakeOff-v1:\n"
        f"  n_envs: 16\n  n_timesteps: {timesteps}\n  policy: MlpPolicy\n  normalize: true\n" + body
    )
    cmd = [sys.executable, str(ROOT / "training/train.py"), "--task", "WiSE-TakeOff-v1", "--algo", algo]
    cmd += ["--config", str(config), "--out", str(tmp_path / "run"), "--eval-every", "1024"]
    cmd += ["--eval-episodes", "2", "--no-progress", "--torch-threads", "1"]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)


def test_schedules_fall_linearly_and_the_best_evaluation_is_kept(tmp_path) -> None:
    from stable_baselines3 import PPO

    body = (
        "  n_steps: 64\n  batch_size: 256\n  n_epochs: 1\n  keep: best\n"
        "  learning_rate: lin_3e-4\n  clip_range: lin_0.2\n  ent_coef: lin_0.01\n"
    )
    result = _train(tmp_path, body)
    assert result.returncode == 0, result.stderr[-3000:]
    run = tmp_path / "run"
    summary = json.loads((run / "training.json").read_text())
    assert summary["kept"] == "best"
    assert summary["hyperparameters"]["ent_coef"] == "'lin_0.01'"
    rank = [(h["success_rate"], h["mean_return"]) for h in summary["history"]]
    kept = summary["kept_eval"]
    assert len(rank) >= 4 and (kept["success_rate"], kept["mean_return"]) == max(rank)
    # The saved policy is the best evaluation's, with its own normaliser beside it.
    assert (run / "model.zip").read_bytes() == (run / "best" / "model.zip").read_bytes()
    assert (run / "vecnormalize.pkl").read_bytes() == (run / "best" / "vecnormalize.pkl").read_bytes()
    model = PPO.load(run / "model.zip", device="cpu")
    assert model.lr_schedule(1.0) == pytest.approx(3e-4) and model.lr_schedule(0.5) == pytest.approx(1.5e-4)
    assert model.clip_range(0.25) == pytest.approx(0.05)
    # The entropy coefficient: 0.01 × (1 − timesteps / the run's), set before each update. Every
    # evaluation falls on the last step of a rollout of 64 × 16 steps, before its update, so the
    # policy kept at T has the coefficient of T − 1024, and the last checkpoint that of 3072.
    rollout = 64 * 16
    assert model.ent_coef == pytest.approx(0.01 * (1.0 - (kept["timesteps"] - rollout) / 4096))
    last = PPO.load(run / "checkpoints" / "rl_model_4096_steps.zip", device="cpu")
    assert last.ent_coef == pytest.approx(0.01 * (1.0 - 3072 / 4096))


@pytest.mark.parametrize(
    ("body", "algo", "named"),
    [
        ("  keep: worst\n", "ppo", "keep"),
        ("  ent_coef: lin_abc\n", "ppo", "ent_coef"),
        ("  learning_rate: lin_-1\n", "ppo", "learning_rate"),
        ("  ent_coef: lin_0.01\n", "sac", "ent_coef"),
    ],
)
def test_bad_values_are_refused_by_name(tmp_path, body: str, algo: str, named: str) -> None:
    result = _train(tmp_path, body, algo=algo, timesteps=64)
    assert result.returncode != 0 and named in result.stderr, result.stderr[-2000:]
    assert not (tmp_path / "run" / "model.zip").exists()


def test_init_from_carries_the_policy_and_its_normaliser(tmp_path) -> None:
    """A run started from another run's model.zip scores, before any update, exactly what that run
    scored last on the same evaluation episodes: the networks and the observation statistics came over."""
    body = "  n_steps: 64\n  batch_size: 256\n  n_epochs: 1\n"
    first = _train(tmp_path / "a", body)
    assert first.returncode == 0, first.stderr[-3000:]
    done = json.loads((tmp_path / "a" / "run" / "training.json").read_text())
    model = tmp_path / "a" / "run" / "model.zip"
    second = _train(tmp_path / "b", body + f"  init_from: {model}\n", timesteps=1024)
    assert second.returncode == 0, second.stderr[-3000:]
    summary = json.loads((tmp_path / "b" / "run" / "training.json").read_text())
    assert summary["init_from"] == str(model) and "initialised from" in second.stdout
    before, last = summary["history"][0], done["final_training_eval"]
    for key in ("mean_return", "success_rate", "wet_time_s", "pitch_rms_deg", "control_effort"):
        assert before[key] == last[key], key


def test_init_from_a_missing_model_is_refused_by_name(tmp_path) -> None:
    result = _train(tmp_path, f"  init_from: {tmp_path / 'nothing.zip'}\n", timesteps=64)
    assert result.returncode != 0 and "init_from" in result.stderr and "no such file" in result.stderr


def test_the_bounded_mean_policy_keeps_its_mean_inside_the_action_box(tmp_path) -> None:
    """wise_gym.policies.BoundedMeanPolicy: whatever the head's weights, the Gaussian's mean lies in
    (-1, 1) where MlpPolicy's does not; it learns, saves and loads as SB3's own (PPO.load finds the
    class), and gSDE is refused by name."""
    import numpy as np
    import torch
    from stable_baselines3 import PPO

    from wise_gym.policies import POLICIES, BoundedMeanPolicy
    from wise_gym.sb3 import WiseVecEnv

    assert POLICIES["BoundedMeanPolicy"] is BoundedMeanPolicy
    env = WiseVecEnv("WiSE-TakeOff-v1", num_envs=8, num_threads=1)
    obs = torch.as_tensor(env.reset(), dtype=torch.float32)
    means = {}
    for name, policy in (("bounded", BoundedMeanPolicy), ("mlp", "MlpPolicy")):
        model = PPO(policy, env, n_steps=64, batch_size=128, n_epochs=1, seed=0, device="cpu")
        head = model.policy.action_net[0] if name == "bounded" else model.policy.action_net
        with torch.no_grad():
            head.bias.fill_(3.0)
            means[name] = model.policy.get_distribution(obs).distribution.mean.numpy()
    assert np.all(np.abs(means["bounded"]) < 1.0) and np.all(means["mlp"] > 2.0)

    model = PPO(BoundedMeanPolicy, env, n_steps=64, batch_size=128, n_epochs=1, seed=0, device="cpu")
    model.learn(512)
    model.save(tmp_path / "model.zip")
    loaded = PPO.load(tmp_path / "model.zip", device="cpu")
    assert isinstance(loaded.policy, BoundedMeanPolicy)
    raw = env.reset()
    assert np.array_equal(
        model.predict(raw, deterministic=True)[0], loaded.predict(raw, deterministic=True)[0]
    )
    with pytest.raises(ValueError, match="use_sde"):
        PPO(BoundedMeanPolicy, env, use_sde=True, device="cpu")
