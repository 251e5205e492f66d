"""Baseline controllers, the benchmark harness, and the training script end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from scipy.linalg import solve_continuous_are

from wise_gym import Simulator, takeoff
from wise_gym._core import DEFAULTS, OBS_NAMES, command_to_action
from wise_gym.benchmark import evaluate, main, markdown
from wise_gym.controllers import LQRController, OpenLoopTakeoff, PIDController, decode, make_controller
from wise_gym.controllers.base import OBS_INDEX, OBS_SCALES, actions
from wise_gym.controllers.lqr import INPUT_SCALES, STATE_SCALES, STATES
from wise_gym.envs import WiseVectorEnv

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


def _varied_obs(n: int) -> np.ndarray:
    """Observations whose rows differ in speed, height and target height."""
    obs = np.zeros((n, len(OBS_NAMES)), np.float32)
    rows = np.arange(n)
    obs[:, OBS_INDEX["u"]] = (30.0 + 1.5 * rows) / OBS_SCALES[OBS_INDEX["u"]]
    obs[:, OBS_INDEX["height"]] = (1.6 + 0.1 * rows) / OBS_SCALES[OBS_INDEX["height"]]
    obs[:, OBS_INDEX["target_height"]] = (2.3 - 0.05 * rows) / OBS_SCALES[OBS_INDEX["target_height"]]
    return obs


@pytest.mark.parametrize("task", ["takeoff", "ground_effect"])
@pytest.mark.parametrize("name", ["pid", "lqr", "openloop"])
def test_each_controller_runs_batched_on_each_task(name: str, task: str) -> None:
    n = 7
    obs = _varied_obs(n)
    ctl = make_controller(name, task, num_envs=n)
    singles = [make_controller(name, task, num_envs=1) for _ in range(n)]
    for _ in range(5):  # batching: each row is what a one-craft controller does with that row alone
        batched = ctl(obs)
        alone = np.vstack([single(obs[i : i + 1]) for i, single in enumerate(singles)])
        np.testing.assert_array_equal(batched, alone)
    mask = np.zeros(n, dtype=bool)
    mask[[0, 2, 6]] = True
    ctl.reset(mask)  # the reset rows start over like a fresh controller; the others are untouched
    after = ctl(obs)
    np.testing.assert_array_equal(after[mask], make_controller(name, task, num_envs=n)(obs)[mask])
    np.testing.assert_array_equal(
        after[~mask], np.vstack([single(obs[i : i + 1]) for i, single in enumerate(singles)])[~mask]
    )


@pytest.mark.parametrize("task", ["takeoff", "ground_effect"])
@pytest.mark.parametrize("name", ["pid", "lqr"])
def test_feedback_baselines_beat_doing_nothing(name: str, task: str) -> None:
    score = evaluate(task, make_controller(name, task, 8), episodes=8, seed=321)
    zero = evaluate(task, lambda obs: np.zeros((len(obs), 2), np.float32), episodes=8, seed=321)
    assert score.mean_return > zero.mean_return, (score, zero)
    if task == "ground_effect":
        assert score.crash_rate == 0.0 and score.water_contact_rate == 0.0, score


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
    commands = takeoff(history=True)["commands"]  # the core's throttle and elevator (rad) per step
    ctl = OpenLoopTakeoff(num_envs=1)
    obs = np.zeros((1, len(OBS_NAMES)), np.float32)
    flown = np.vstack([ctl(obs) for _ in range(len(commands))])
    expected = command_to_action(np.ascontiguousarray(commands), DEFAULTS["craft"]).astype(np.float32)
    np.testing.assert_allclose(flown, expected, atol=1e-6)


def test_lqr_gain_solves_the_riccati_equation_and_holds_height() -> None:
    ctl = LQRController(num_envs=1, integral=False)
    sim = Simulator()
    trim = sim.trim(38.0, 2.1)
    a, b = sim.linearize(trim["state"], trim["controls"])
    a, b = a[np.ix_(STATES, STATES)], b[STATES, :]
    q, r = np.diag(1.0 / STATE_SCALES**2), np.diag(1.0 / INPUT_SCALES**2)
    gain = np.linalg.solve(r, b.T @ solve_continuous_are(a, b, q, r))
    np.testing.assert_allclose(ctl.designs[0]["gain"], gain, rtol=1e-8, atol=1e-10)
    poles = np.linalg.eigvals(a - b @ gain)
    np.testing.assert_allclose(np.sort_complex(ctl.closed_loop_poles), np.sort_complex(poles), rtol=1e-9)
    # The closed loop flies: LQR holds the target height better than the open-loop trim controls.
    trim_action = actions(np.array([trim["controls"][0]]), np.array([trim["controls"][1]]))
    held = evaluate("ground_effect", make_controller("lqr", "ground_effect", 8), episodes=8, seed=11)
    open_loop = evaluate(
        "ground_effect", lambda obs: np.repeat(trim_action, len(obs), 0), episodes=8, seed=11
    )
    assert held.crash_rate == 0.0 and held.height_rmse_m < open_loop.height_rmse_m, (held, open_loop)


def test_lqr_integral_action_removes_the_steady_height_error() -> None:
    """The proportional regulator about one trim leaves a steady height offset wherever the target
    is not the design height; the integrators remove it (the last 5 s of 30 s episodes)."""
    n = 32
    last = {}
    for integral in (False, True):
        env = WiseVectorEnv(num_envs=n, task="ground_effect", autoreset_mode="disabled")
        ctl = LQRController("ground_effect", n, integral=integral)
        obs, _ = env.reset(seed=77)
        errors = []
        for _ in range(env._batch.max_episode_steps - 1):
            obs, _, term, trunc, _ = env.step(ctl(obs))
            assert not (term | trunc).any()
            errors.append(np.abs(env._batch.state[:, 1] - decode(obs)["target_height"]))
        last[integral] = float(np.mean(errors[-100:]))
    assert last[True] < 0.5 * last[False], last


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
    def strip(score) -> dict:
        row = score.row()
        row.pop("controller")
        return row

    named = evaluate("ground_effect", "pid", episodes=4, seed=1)
    callable_ = evaluate("ground_effect", make_controller("pid", "ground_effect", 4), episodes=4, seed=1)
    np.testing.assert_equal(strip(callable_), strip(named))

    class Model:  # anything with an SB3-style predict
        def __init__(self) -> None:
            self.pid = make_controller("pid", "ground_effect", 4)

        def predict(self, obs, deterministic=False):
            return self.pid(obs), None

    np.testing.assert_equal(strip(evaluate("ground_effect", Model(), episodes=4, seed=1)), strip(named))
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


def test_shipped_takeoff_v1_model_learned_from_scratch_beats_the_pid() -> None:
    task = "WiSE-TakeOff-v1"
    model = MODELS / task / "model.zip"
    assert model.exists(), f"no shipped model at {model}"
    # Trained from scratch: its record says no imitation was used.
    record = json.loads((MODELS / task / "training.json").read_text())
    assert record["pretraining"] is None and record["task"] == task
    score = evaluate(task, str(model), episodes=32, seed=10_000)
    pid = evaluate(task, "pid", episodes=32, seed=10_000)
    assert score.success_rate >= 0.9 and score.crash_rate == 0.0, score
    # Off the water and settled sooner than the PID, so it is paid more.
    assert score.wet_time_s < pid.wet_time_s and score.success_time_s < pid.success_time_s
    assert score.mean_return > pid.mean_return


def test_shipped_rough_takeoff_model_beats_the_pid_at_sea_state_0() -> None:
    task = "WiSE-TakeOffRough-v0"
    model = MODELS / task / "model.zip"
    assert model.exists(), f"no shipped model at {model}"
    # Fine-tuned from the calm take-off v1's policy (README: the two stages).
    record = json.loads((MODELS / task / "training.json").read_text())
    assert record["task"] == task and record["init_from"] is not None and record["kept"] == "best"
    # The suite's episodes at sea state 0 (64, seed 10 000).
    score = evaluate(task, str(model), episodes=64, seed=10_000, sea_state=0)
    pid = evaluate(task, "pid", episodes=64, seed=10_000, sea_state=0)
    assert score.success_rate > pid.success_rate, (score, pid)
    # It settles in the band seconds sooner and so is paid more.
    assert score.success_time_s < pid.success_time_s - 3.0
    assert score.mean_return > pid.mean_return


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
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, text=True)
    summary = json.loads((out / "training.json").read_text())
    assert (out / "vecnormalize.pkl").exists()
    assert (out / "tb").is_dir() and any((out / "checkpoints").iterdir())
    # The saved model and normaliser reproduce the final training evaluation (same harness seed).
    rescore = evaluate(
        "WiSE-GroundEffect-v0", str(out / "model.zip"), episodes=4, seed=summary["eval_seed"]
    ).row()
    final = summary["final_training_eval"]
    for key in ("controller", "timesteps"):
        final.pop(key)
        rescore.pop(key, None)
    assert final.keys() == rescore.keys()
    for key, value in final.items():
        if isinstance(value, str):
            assert rescore[key] == value, key
        else:
            np.testing.assert_allclose(rescore[key], value, rtol=1e-4, atol=1e-6, err_msg=key)


def test_imitation_pretraining_fits_the_controller() -> None:
    sys.path.insert(0, str(ROOT / "training"))
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize
    from train import pretrain_from_controller

    from wise_gym.sb3 import WiseVecEnv

    norm = VecNormalize(WiseVecEnv("WiSE-GroundEffect-v0", num_envs=16))
    norm.seed(0)
    model = PPO("MlpPolicy", norm, n_steps=16, batch_size=64, device="cpu", seed=0)
    info = pretrain_from_controller(model, norm, "WiSE-GroundEffect-v0", "pid", 8192, 20, 3e-3, iterations=2)
    assert info["final_mse"] < 0.05, info
    # Held out: states from a fresh PID rollout on other seeds, labelled with the PID's actions.
    env = WiseVectorEnv(num_envs=16, task="ground_effect")
    pid = make_controller("pid", "ground_effect", 16)
    obs, _ = env.reset(seed=4242)
    xs, ys = [], []
    for _ in range(100):
        act = pid(obs)
        xs.append(obs)
        ys.append(act)
        obs, _, term, trunc, _ = env.step(act)
        if (term | trunc).any():
            pid.reset(term | trunc)
    env.close()
    mean_action = model.predict(norm.normalize_obs(np.concatenate(xs)), deterministic=True)[0]
    rms = float(np.sqrt(np.mean((mean_action - np.concatenate(ys)) ** 2)))
    assert rms < 0.1, rms


def test_baselines_fly_a_craft_other_than_wise18() -> None:
    craft = str(ROOT / "tests" / "data" / "wise12.toml")
    n = 8
    reasons = None
    for name in ("pid", "lqr"):
        env = WiseVectorEnv(
            num_envs=n, task="ground_effect", craft=craft, autoreset_mode=AutoresetMode.DISABLED
        )
        if reasons is None:
            reasons = env._batch.reason_names
        ctl = make_controller(name, "ground_effect", n, craft=craft)
        obs, _ = env.reset(seed=2024)
        for step in range(200):
            obs, _, term, trunc, info = env.step(ctl(obs))
            ended = term | trunc
            assert not ended.any(), (name, step, [reasons[int(r)] for r in info["reason"][ended]])
        env.close()
