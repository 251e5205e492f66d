"""Start states as a curriculum: ``reset(options={"start": ...})`` (and ``set_start`` on the SB3
env) sets the start distribution of every later reset, explicit and automatic; it is validated as
a task file's ``[start]``; the core draws the starts, so they are seeded and reproducible."""

from __future__ import annotations

import numpy as np
import pytest

from wise_gym import errors
from wise_gym.envs import WiseEnv, WiseVectorEnv
from wise_gym.sb3 import WiseVecEnv

U = 2  # state column of the body-axis speed


def test_a_moving_take_off_start_holds_for_autoresets() -> None:
    env = WiseVectorEnv(num_envs=8, task="takeoff", num_threads=1)
    env.reset(seed=3, options={"start": {"speed_range_ms": [20.0, 25.0]}})
    u = env._batch.state[:, U]
    assert np.all((u >= 20.0) & (u <= 25.0)) and np.unique(u).size == 8
    # Idle until every craft has ended one episode (they slow and settle): the automatic resets
    # draw from the same distribution.
    idle = np.tile(np.array([-1.0, 0.0], np.float32), (8, 1))
    restarted = np.zeros(8, bool)
    for _ in range(env._batch.max_episode_steps + 2):
        _, _, term, trunc, _ = env.step(idle)
        ended = term | trunc
        if ended.any():
            _, _, _, _, _ = env.step(idle)  # NEXT_STEP: the step after the end resets
            u_new = env._batch.state[ended, U]
            assert np.all((u_new >= 20.0) & (u_new <= 25.0))
            restarted |= ended
        if restarted.all():
            break
    assert restarted.any()
    env.reset(options={"start": None})
    assert np.all(env._batch.state[:, U] == 0.0)


def test_the_same_seed_and_start_give_the_same_episodes() -> None:
    starts = {"speed_range_ms": [10.0, 30.0], "pitch_perturbation_deg": 2.0}
    a, b = WiseEnv(task="takeoff"), WiseEnv(task="takeoff")
    oa, _ = a.reset(seed=5, options={"start": starts})
    ob, _ = b.reset(seed=5, options={"start": starts})
    np.testing.assert_array_equal(oa, ob)
    np.testing.assert_array_equal(a.state, b.state)
    assert a.start["speed_range_ms"] == [10.0, 30.0] and a.start["height_perturbation_m"] == 0.02


def test_ground_effect_start_ranges_are_honoured() -> None:
    env = WiseVectorEnv(num_envs=6, task="ground_effect", num_threads=1)
    env.reset(seed=1, options={"start": {"speed_range_ms": [40.0, 41.0], "height_range_m": [2.0, 2.1]}})
    s = env._batch.state
    ground_speed = s[:, 2] * np.cos(s[:, 4]) + s[:, 3] * np.sin(s[:, 4])
    assert np.all((ground_speed > 39.9) & (ground_speed < 41.1))
    assert np.all(np.abs(s[:, 1] - 2.05) < 0.05 + env.start["height_perturbation_m"] + 1e-9)


AIRBORNE = {"fraction": 0.5, "speed_range_ms": [38.0, 40.0], "height_offset_m": 0.1}


def test_a_take_off_may_start_airborne_near_its_target_a_reverse_curriculum() -> None:
    """``start.airborne``: a share of the episodes starts trimmed in flight near the drawn target
    (the rest on the water), drawn by the core from each craft's stream."""
    n = 64
    env = WiseVectorEnv(num_envs=n, task="takeoff_v1", num_threads=1)
    obs, _ = env.reset(seed=2, options={"start": {"airborne": AIRBORNE}})
    assert env.start["airborne"] == AIRBORNE
    s = env._batch.state
    airborne = s[:, 1] > 1.0  # CG heights: a float at rest is well under 1 m
    # Binomial(64, 0.5): 4 standard deviations is 16 craft either way.
    assert abs(airborne.sum() - n / 2) <= 16, airborne.sum()
    k = env._batch.obs_names.index("target_height")
    target = obs[:, k] * env._batch.obs_scales[k]
    near = np.abs(s[airborne, 1] - target[airborne])
    assert np.all(near <= AIRBORNE["height_offset_m"] + env.start["height_perturbation_m"] + 1e-5), near.max()
    airspeed = np.hypot(s[airborne, 2], s[airborne, 3])
    assert np.all((airspeed > 37.9) & (airspeed < 40.1))
    # The task file's own start again: every episode on the water.
    env.reset(seed=2, options={"start": None})
    assert "airborne" not in env.start and np.all(env._batch.state[:, 1] < 1.0)


@pytest.mark.parametrize(
    ("task", "start", "field"),
    [
        ("takeoff", {"speed_range_ms": [25.0, 20.0]}, "start.speed_range_ms"),
        ("takeoff", {"height_range_m": [1.0, 2.0]}, "start.height_range_m"),
        ("takeoff", {"pitch_perturbation_deg": -1.0}, "start.pitch_perturbation_deg"),
        ("ground_effect", {"speed_range_ms": None}, "start.speed_range_ms"),
        ("ground_effect", {"speed_range_ms": [30.0, 31.0, 32.0]}, "two numbers"),
        ("takeoff", {"bogus": 1.0}, "bogus"),
        ("takeoff_v1", {"airborne": {**AIRBORNE, "fraction": 1.5}}, "start.airborne.fraction"),
        ("takeoff_v1", {"airborne": {"fraction": 0.5}}, "speed_range_ms"),
        ("ground_effect", {"airborne": AIRBORNE}, "start.airborne"),
    ],
)
def test_bad_starts_are_refused_and_change_nothing(task: str, start: dict, field: str) -> None:
    env = WiseVectorEnv(num_envs=2, task=task, num_threads=1)
    env.reset(seed=0)
    before = env.start
    with pytest.raises(errors.TaskConfigError, match=field):
        env.reset(options={"start": start})
    assert env.start == before


def test_unknown_reset_options_are_refused() -> None:
    with pytest.raises(errors.InvalidArgumentError, match="options"):
        WiseEnv().reset(options={"reset_mask": np.ones(1, bool)})


def test_the_sb3_env_takes_a_start_through_env_method() -> None:
    venv = WiseVecEnv("WiSE-TakeOff-v0", num_envs=4)
    venv.env_method("set_start", {"speed_range_ms": [15.0, 16.0]})
    venv.seed(0)
    venv.reset()
    u = venv._batch.state[:, U]
    assert np.all((u >= 15.0) & (u <= 16.0))
    assert venv.get_attr("start")[0]["speed_range_ms"] == [15.0, 16.0]


def test_train_py_walks_the_curriculum_stages(tmp_path) -> None:
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    config = tmp_path / "curriculum.yml"
    config.write_text(
        "WiSE-TakeOff-v0:\n"
        "  n_envs: 16\n  n_timesteps: 4096\n  policy: MlpPolicy\n  normalize: true\n"
        "  n_steps: 64\n  batch_size: 256\n  n_epochs: 1\n"
        "  curriculum:\n"
        "    - {until: 1024, start: {speed_range_ms: [20.0, 30.0]}}\n"
        "    - {until: 2048, start: {speed_range_ms: [0.0, 30.0]}}\n"
        "    - {until: null, start: null}\n"
    )
    out = tmp_path / "run"
    cmd = [sys.executable, str(root / "training/train.py"), "--task", "WiSE-TakeOff-v0", "--algo", "ppo"]
    cmd += ["--config", str(config), "--out", str(out), "--eval-every", "4096", "--eval-episodes", "2"]
    result = subprocess.run([*cmd, "--no-progress"], cwd=root, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    stages = [line for line in result.stdout.splitlines() if "curriculum stage" in line]
    assert [s.split("curriculum stage ")[1].split(":")[0] for s in stages] == ["0", "1", "2"], stages
    assert "start None" in stages[-1] and (out / "model.zip").is_file()


def test_train_py_hands_env_kwargs_to_the_training_env(tmp_path) -> None:
    """RL Zoo's ``env_kwargs`` reach the native training env and its evaluations: a rough task trained
    on the craft file's craft records it, and a bad override is refused by the core, naming the field."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]

    def train(env_kwargs: str) -> subprocess.CompletedProcess:
        config = tmp_path / "rough.yml"
        config.write_text(
            "WiSE-GroundEffectRough-v0:\n"
            "  n_envs: 8\n  n_timesteps: 512\n  policy: MlpPolicy\n  normalize: true\n"
            f"  n_steps: 64\n  batch_size: 256\n  n_epochs: 1\n  env_kwargs: {env_kwargs}\n"
        )
        cmd = [sys.executable, str(root / "training/train.py"), "--task", "WiSE-GroundEffectRough-v0"]
        cmd += ["--algo", "ppo", "--config", str(config), "--out", str(tmp_path / "run")]
        cmd += ["--eval-every", "512", "--eval-episodes", "2", "--no-progress"]
        return subprocess.run(cmd, cwd=root, capture_output=True, text=True)

    result = train("{randomize: {}, sea_state: 1}")
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "run" / "training.json").read_text())
    assert summary["env_kwargs"] == {"randomize": {}, "sea_state": 1}
    result = train("{randomize: {mass_factor: 9.0}}")
    assert result.returncode != 0 and "randomize.mass_factor" in result.stderr


def _configs() -> list[tuple[str, str, dict]]:
    """(config file, task id, section) of every training config under training/configs."""
    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[1] / "training" / "configs"
    out = []
    for path in sorted(root.glob("*.yml")):
        for task, section in yaml.safe_load(path.read_text()).items():
            if isinstance(section, dict) and "curriculum" in section:
                out.append((path.name, task, section))
    return out


def _label(value: object) -> str:
    return value if isinstance(value, str) else ""


@pytest.mark.parametrize(("config", "task", "section"), _configs(), ids=_label)
def test_every_shipped_curriculum_stage_is_a_valid_start(config: str, task: str, section: dict) -> None:
    """The stages of the configs in training/configs are start distributions the core accepts for
    the task (a typo there would only fail after minutes of training), ordered by `until`."""
    import gymnasium as gym

    env = gym.make(task).unwrapped
    untils = [stage["until"] for stage in section["curriculum"]]
    limits = untils[:-1]
    assert untils[-1] is None and limits == sorted(set(limits)), untils
    for stage in section["curriculum"]:
        env.reset(seed=0, options={"start": stage["start"]})
