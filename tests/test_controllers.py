"""Baseline controllers, the benchmark harness, and the training script end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wise_gym.benchmark import evaluate, main, markdown
from wise_gym.controllers import LQRController, OpenLoopTakeoff, PIDController, make_controller

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


@pytest.mark.parametrize("task", ["takeoff", "ground_effect"])
@pytest.mark.parametrize("name", ["pid", "lqr", "openloop"])
def test_each_controller_runs_batched_on_each_task(name: str, task: str) -> None:
    ctl = make_controller(name, task, num_envs=7)
    obs = np.zeros((7, 14), np.float32)
    obs[:, 0] = 0.9  # 36 m/s
    obs[:, 4] = 0.7  # 2.1 m
    obs[:, 11] = 0.7
    actions = ctl(obs)
    assert actions.shape == (7, 2) and actions.dtype == np.float32
    assert np.all(np.abs(actions) <= 1.0)
    ctl.reset(np.array([True, False, True, False, False, False, True]))
    score = evaluate(task, make_controller(name, task, 8), episodes=8, seed=321)
    assert 0.0 <= score.success_rate <= 1.0 and score.episodes == 8


def test_controllers_reject_bad_input() -> None:
    with pytest.raises(ValueError, match="obs"):
        PIDController(num_envs=2)(np.zeros((2, 5)))
    with pytest.raises(ValueError, match="task"):
        PIDController(task="landing")
    with pytest.raises(ValueError, match="controller"):
        make_controller("mpc", "takeoff", 1)


def test_pid_takes_off_on_most_of_a_small_suite() -> None:
    score = evaluate("WiSE-TakeOff-v0", "pid", episodes=16, seed=777)
    assert score.success_rate >= 0.75, score
    assert score.crash_rate == 0.0
    assert 10.0 < score.liftoff_time_s < 60.0


def test_open_loop_follows_the_papers_schedule() -> None:
    ctl = OpenLoopTakeoff(num_envs=1)
    obs = np.zeros((1, 14), np.float32)
    first = ctl(obs)
    for _ in range(int(20.0 / 0.05) - 1):
        last = ctl(obs)
    assert first[0, 0] == 1.0 and last[0, 0] == 1.0
    assert first[0, 1] > last[0, 1]  # nose-down first, nose-up after the rotation


def test_lqr_closed_loop_is_stable_at_the_trim_point() -> None:
    ctl = LQRController(num_envs=1)
    assert np.all(ctl.closed_loop_poles.real < 0)


def test_harness_is_deterministic_and_writes_tables(tmp_path: Path, capsys) -> None:
    a = evaluate("WiSE-GroundEffect-v0", "pid", episodes=12, seed=99)
    b = evaluate("WiSE-GroundEffect-v0", "pid", episodes=12, seed=99)
    np.testing.assert_equal(a.row(), b.row())  # NaN (no lift-off in this task) equals NaN here
    c = evaluate("WiSE-GroundEffect-v0", "pid", episodes=12, seed=98)
    assert c.mean_return != a.mean_return
    csv_path, md_path = tmp_path / "s.csv", tmp_path / "s.md"
    argv = ["--task", "WiSE-GroundEffect-v0", "--controller", "pid", "--controller", "lqr", "--episodes", "8"]
    main([*argv, "--csv", str(csv_path), "--markdown", str(md_path), "--no-progress"])
    assert "| pid |" in capsys.readouterr().out
    assert len(csv_path.read_text().splitlines()) == 3
    assert md_path.read_text().strip() == markdown(
        [evaluate("WiSE-GroundEffect-v0", n, 8) for n in ("pid", "lqr")]
    )


def test_harness_accepts_any_callable() -> None:
    score = evaluate(
        "ground_effect", lambda obs: np.zeros((len(obs), 2), np.float32), episodes=4, seed=1, name="zero"
    )
    assert score.controller == "zero"
    with pytest.raises(ValueError, match="episodes"):
        evaluate("ground_effect", "pid", episodes=0)


def test_shipped_ground_effect_model_loads_and_beats_the_pid() -> None:
    task = "WiSE-GroundEffect-v0"
    model = MODELS / task / "model.zip"
    assert model.exists(), f"no shipped model at {model}"
    score = evaluate(task, str(model), episodes=16, seed=10_000)
    pid = evaluate(task, "pid", episodes=16, seed=10_000)
    assert score.episodes == 16 and score.crash_rate == 0.0 and score.water_contact_rate == 0.0
    assert score.height_rmse_m < pid.height_rmse_m and score.mean_return > pid.mean_return


def test_shipped_takeoff_model_loads_and_takes_off() -> None:
    model = MODELS / "WiSE-TakeOff-v0" / "model.zip"
    assert model.exists(), f"no shipped model at {model}"
    score = evaluate("WiSE-TakeOff-v0", str(model), episodes=16, seed=10_000)
    assert score.success_rate >= 0.9 and score.crash_rate == 0.0, score


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_train_script_runs_end_to_end(tmp_path: Path, algo: str) -> None:
    out = tmp_path / "run"
    cmd = [
        sys.executable,
        str(ROOT / "training/train.py"),
        "--task",
        "WiSE-GroundEffect-v0",
        "--algo",
        algo,
        "--config",
        str(ROOT / f"training/configs/{algo}.yml"),
        "--out",
        str(out),
        "--timesteps",
        "4096",
        "--eval-every",
        "4096",
        "--eval-episodes",
        "4",
        "--no-progress",
    ]
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, text=True, timeout=300)
    summary = json.loads((out / "training.json").read_text())
    assert summary["timesteps"] == 4096 and summary["wall_time_s"] > 0
    assert (out / "model.zip").exists() and (out / "vecnormalize.pkl").exists()
    assert (out / "tb").is_dir() and any((out / "checkpoints").iterdir())
    score = evaluate("WiSE-GroundEffect-v0", str(out / "model.zip"), episodes=4, seed=3)
    assert score.episodes == 4


def test_imitation_pretraining_fits_the_controller() -> None:
    sys.path.insert(0, str(ROOT / "training"))
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize
    from train import pretrain_from_controller

    from wise_gym.sb3 import WiseVecEnv

    norm = VecNormalize(WiseVecEnv("WiSE-GroundEffect-v0", num_envs=16))
    norm.seed(0)
    model = PPO("MlpPolicy", norm, n_steps=16, batch_size=64, device="cpu", seed=0)
    info = pretrain_from_controller(model, norm, "WiSE-GroundEffect-v0", "pid", 4096, 20, 3e-3, iterations=2)
    assert info["iterations"] == 2 and info["samples"] == 2 * 4096
    assert info["final_mse"] < 0.05, info
