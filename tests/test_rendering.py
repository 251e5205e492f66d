"""Rendering: the side view of the craft as Gymnasium render modes (rgb_array, human), on the
single and the vector environment, Gymnasium's checker and RecordVideo, and no cost without it."""

from __future__ import annotations

import math
import pickle
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from gymnasium.vector import AutoresetMode

import wise_gym  # noqa: F401  (registers the tasks)
from wise_gym.envs import RENDER_MODES, WiseEnv, WiseVectorEnv
from wise_gym.rendering import CraftGeometry, Renderer, hydro_regime

ROOT = Path(__file__).resolve().parents[1]
TASK_DIR = ROOT / "crates/wise-core/tasks"
SHAPE = (400, 600, 3)
FULL_THROTTLE = np.array([1.0, 0.0], dtype=np.float32)


def short_task(tmp_path: Path, name: str, seconds: float) -> str:
    """A copy of a shipped task with a short time limit."""
    lines = [
        f"time_limit_s = {seconds}" if line.split("=")[0].strip() == "time_limit_s" else line
        for line in (TASK_DIR / f"{name}.toml").read_text().splitlines()
    ]
    path = tmp_path / f"{name}_short.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.fixture
def dummy_display(monkeypatch: pytest.MonkeyPatch) -> None:
    """SDL without a screen, for the "human" mode."""
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")


# -- the picture ----------------------------------------------------------------------------------


def test_geometry_is_read_from_the_craft_file_and_matches_the_core() -> None:
    geometry = CraftGeometry.load("wise18")
    assert geometry.name == "wise18"
    assert geometry.chord == 5.87 and geometry.beam == 2.0 and geometry.mass_kg == 7200.0
    assert (geometry.elevator_min_deg, geometry.elevator_max_deg) == (-25.0, 20.0)
    assert geometry.tail_z == -3.5 and geometry.tail_x == -10.0  # the high T-tail
    # The fallback constants are wise18's, and an unknown craft falls back to them.
    assert CraftGeometry.load("no-such-craft") == CraftGeometry()
    assert geometry == CraftGeometry()
    # The hull clearance and the wing's h/c agree with the core's observation.
    env = WiseEnv(task="takeoff")
    obs, _ = env.reset(seed=4)
    for _ in range(100):
        obs, *_ = env.step(FULL_THROTTLE)
    names = env.obs_names
    h, theta = env.state[1], env.state[4]
    clearance = obs[names.index("hull_clearance")] * 1.0
    assert geometry.hull_clearance(h, theta) == pytest.approx(clearance, abs=1e-5)
    hc = obs[names.index("wing_height_over_chord")] * 0.5
    assert geometry.wing_height_over_chord(h, theta) == pytest.approx(hc, abs=1e-5)


def test_regimes_follow_cv_and_the_hull() -> None:
    assert hydro_regime(1.0, -0.5) == "transitional"
    assert hydro_regime(3.0, -0.5) == "blending"
    assert hydro_regime(4.0, -0.1) == "planing"
    assert hydro_regime(4.0, 0.1) == "airborne"
    assert hydro_regime(4.0, -0.1, "hydrostatic") == "hydrostatic"
    assert CraftGeometry().cv(3.0 * math.sqrt(9.81 * 2.0), 0.0, 0.0) == pytest.approx(3.0)
    assert CraftGeometry().cv(-1.0, 0.0, 0.0) == 0.0


def test_renderer_draws_any_state_without_gymnasium() -> None:
    renderer = Renderer("wise18", width=300, height=200)
    state = np.array([0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    renderer.reset(state)
    first = renderer.render()
    assert first.shape == (200, 300, 3) and first.dtype == np.uint8
    pitched = renderer.frame(state + np.array([0, 0, 0, 0, math.radians(8), 0, 0, 0]))
    assert (pitched != first).any(axis=2).mean() > 0.005
    deflected = renderer.frame(state + np.array([0, 0, 0, 0, math.radians(8), 0, 0, math.radians(-20)]))
    assert (deflected != pitched).any()
    broken = renderer.frame(np.full(8, np.nan))  # a faulted craft: a message, no exception
    assert broken.shape == (200, 300, 3)
    assert len(renderer.trail) == 3  # the non-finite state is not on the trail
    with pytest.raises(ValueError, match="render_mode"):
        Renderer(render_mode="ansi")


def test_rgb_frames_have_the_declared_shape_and_follow_the_craft() -> None:
    env = gym.make("WiSE-TakeOff-v0", render_mode="rgb_array")
    assert env.metadata["render_modes"] == list(RENDER_MODES) and env.metadata["render_fps"] == 20
    env.reset(seed=0)
    first = env.render()
    assert isinstance(first, np.ndarray) and first.shape == SHAPE and first.dtype == np.uint8
    assert first.flags.c_contiguous
    frames = [first]
    for _ in range(3):
        for _ in range(40):
            env.step(FULL_THROTTLE)
        frames.append(env.render())
    for a, b in zip(frames, frames[1:], strict=False):
        assert a.shape == b.shape == SHAPE
        assert (a != b).any(axis=2).mean() > 0.01  # the water, the posts, the readout move
    assert len(env.unwrapped._view.renderer.trail) == 121
    env.close()


def test_vector_env_renders_the_chosen_craft() -> None:
    n, seed = 3, 10
    venv = WiseVectorEnv(num_envs=n, render_mode="rgb_array", render_craft=2, num_threads=1)
    single = WiseEnv(render_mode="rgb_array")
    venv.reset(seed=seed)
    single.reset(seed=seed + 2)  # craft i of the vector env has the seed seed + i
    np.testing.assert_array_equal(venv.render(), single.render())
    rng = np.random.default_rng(0)
    for _ in range(30):
        actions = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        venv.step(actions)
        single.step(actions[2])
    frame = venv.render()
    assert frame.shape == SHAPE and frame.dtype == np.uint8
    np.testing.assert_array_equal(frame, single.render())
    # Another craft of the same batch (another random start) gives another picture.
    other = WiseVectorEnv(num_envs=n, render_mode="rgb_array", render_craft=0, num_threads=1)
    other.reset(seed=seed)
    venv.reset(seed=seed)
    assert not np.array_equal(other.render(), venv.render())
    other.close()
    venv.close()
    single.close()


def test_vector_env_render_arguments_are_checked() -> None:
    with pytest.raises(ValueError, match="render_craft"):
        WiseVectorEnv(num_envs=2, render_mode="rgb_array", render_craft=2)
    with pytest.raises(ValueError, match="render_mode"):
        WiseVectorEnv(num_envs=2, render_mode="ansi")
    with pytest.raises(ValueError, match="render_mode"):
        WiseEnv(render_mode="rgb_array_list")
    venv = gym.make_vec("WiSE-GroundEffect-v0", num_envs=2, render_mode="rgb_array", render_craft=1)
    venv.reset(seed=0)
    assert venv.render().shape == SHAPE
    assert venv.render_craft == 1 and venv.metadata["render_fps"] == 20
    venv.close()


def test_vector_env_trail_restarts_with_the_craft(tmp_path: Path) -> None:
    task = short_task(tmp_path, "takeoff", 1.0)
    for mode in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        venv = WiseVectorEnv(
            num_envs=2, task=task, render_mode="rgb_array", autoreset_mode=mode, num_threads=1
        )
        venv.reset(seed=1)
        trail = venv._view.renderer.trail
        lengths = []
        for _ in range(25):
            venv.step(np.tile(FULL_THROTTLE, (2, 1)))
            lengths.append(len(trail))
        assert max(lengths) >= 20 and lengths[-1] < 10, (mode, lengths)
        assert venv._view.renderer.trail[0][0] == 0.0  # the new episode starts at x = 0
        venv.close()


def test_no_render_mode_means_no_renderer_and_no_pygame() -> None:
    env = WiseEnv(task="takeoff")
    assert env.render_mode is None and env._view is None
    env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(1000):
        env.step(FULL_THROTTLE)
    assert time.perf_counter() - start < 1.0  # ~25 us a step; nothing is drawn or recorded
    assert env._view is None
    with pytest.warns(UserWarning, match="without specifying any render mode"):
        assert env.render() is None
    venv = WiseVectorEnv(num_envs=4, num_threads=1)
    assert venv._view is None
    with pytest.warns(UserWarning, match="without specifying any render mode"):
        assert venv.render() is None
    # In a fresh interpreter, stepping without a render mode never imports the renderer.
    code = (
        "import sys, numpy as np, gymnasium as gym, wise_gym\n"
        "env = gym.make('WiSE-TakeOff-v0'); env.reset(seed=0)\n"
        "for _ in range(10): env.step(np.array([1.0, 0.0], np.float32))\n"
        "print('pygame' in sys.modules, 'wise_gym.rendering' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


# -- Gymnasium's tools ----------------------------------------------------------------------------


@pytest.mark.parametrize("render_mode", ["rgb_array", "human"])
def test_env_checker_passes_with_each_render_mode(render_mode: str, dummy_display: None) -> None:
    env = gym.make("WiSE-GroundEffect-v0", render_mode=render_mode)
    gym_check_env(env.unwrapped)  # also makes and renders the other declared mode
    env.close()


def test_human_mode_opens_a_window_and_keeps_the_control_rate(dummy_display: None) -> None:
    import pygame

    env = WiseEnv(task="takeoff", render_mode="human")
    env.reset(seed=0)
    assert pygame.display.get_surface() is not None
    assert pygame.display.get_surface().get_size() == (600, 400)
    start = time.perf_counter()
    for _ in range(6):
        env.step(FULL_THROTTLE)
    assert env.render() is None
    assert time.perf_counter() - start >= 5 / 20  # ticked at 20 frames per second
    env.close()
    assert not pygame.display.get_init()
    venv = gym.make_vec("WiSE-TakeOff-v0", num_envs=2, render_mode="human", render_craft=1)
    venv.reset(seed=0)
    venv.step(np.tile(FULL_THROTTLE, (2, 1)))
    assert venv.render() is None and pygame.display.get_surface() is not None
    venv.close()
    assert not pygame.display.get_init()


def test_record_video_writes_an_mp4(tmp_path: Path) -> None:
    task = short_task(tmp_path, "takeoff", 2.0)
    folder = tmp_path / "videos"
    env = gym.wrappers.RecordVideo(
        gym.make("WiSE-TakeOff-v0", task=task, render_mode="rgb_array"),
        video_folder=str(folder),
        episode_trigger=lambda episode: True,
    )
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, _, terminated, truncated, _ = env.step(FULL_THROTTLE)
        done = terminated or truncated
        steps += 1
    env.close()
    assert steps == 40
    videos = sorted(folder.glob("*.mp4"))
    assert [v.name for v in videos] == ["rl-video-episode-0.mp4"]
    data = videos[0].read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"


def test_pickling_keeps_the_render_configuration() -> None:
    env = pickle.loads(pickle.dumps(WiseEnv(task="ground_effect", render_mode="rgb_array")))
    env.reset(seed=0)
    assert env.render_mode == "rgb_array" and env.render().shape == SHAPE
    venv = WiseVectorEnv(num_envs=3, task="ground_effect", render_mode="rgb_array", render_craft=2)
    venv = pickle.loads(pickle.dumps(venv))
    assert venv.render_mode == "rgb_array" and venv.render_craft == 2
    venv.reset(seed=0)
    assert venv.render().shape == SHAPE
