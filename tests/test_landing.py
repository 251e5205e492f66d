"""WiSE-Landing-v0 through the Python surface: Gymnasium's checker, the observed target (the water:
the float height, from the core), the end codes, the landing baselines, and a grid of constant
actions of which none lands cleanly in more than 10 % of episodes. The judgement of a touchdown is
checked on scripted states in ``crates/wise-core/tests/landing.rs``."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import wise_gym  # noqa: F401  (registers the ids)
from wise_gym import Simulator
from wise_gym._core import FAILURE_REASONS, REASON_NAMES, task_config
from wise_gym.benchmark import evaluate
from wise_gym.controllers import LandingSequence, make_controller
from wise_gym.controllers.base import decode

ID = "WiSE-Landing-v0"


def test_the_landing_passes_gymnasiums_checker_and_draws_its_weather_and_craft() -> None:
    env = gym.make(ID)
    check_env(env.unwrapped, skip_render_check=True)
    _, info = env.reset(seed=3)
    assert {"sea_hs_m", "wind_w20_ms", "mass_factor", "hydro_factor"} <= set(info)
    cfg = task_config("landing")
    assert cfg["kind"] == "landing" and "height_range_m" not in cfg["target"]


def test_the_target_is_the_float_height_and_the_start_is_trimmed_flight() -> None:
    venv = gym.make_vec(ID, num_envs=16, vectorization_mode="vector_entry_point", sea_state=0, wind=0.0)
    obs, _ = venv.reset(seed=0)
    s = decode(obs)
    float_height, _ = Simulator().static_float
    np.testing.assert_allclose(s["target_height"], float_height, atol=1e-5)
    assert (s["hull_clearance"] > 0.3).all() and (s["u"] > 35.0).all()


def test_landed_is_an_end_but_no_failure() -> None:
    landed = REASON_NAMES.index("landed")
    assert landed not in FAILURE_REASONS and REASON_NAMES.index("water_impact") in FAILURE_REASONS


@pytest.mark.parametrize("name", ["pid", "lqr"])
def test_the_baselines_fly_the_landing_sequence(name: str) -> None:
    c = make_controller(name, "landing", 8)
    assert isinstance(c, LandingSequence)
    score = evaluate(ID, name, episodes=32, sea_state=0, wind=0.0)
    # In calm water and still air every episode reaches the water and ends before the time limit.
    assert np.isfinite(score.touchdown_sink_ms) and score.touchdown_sink_ms < 2.0
    assert score.success_rate + score.crash_rate > 0.0


def test_no_constant_action_lands_cleanly() -> None:
    worst = 0.0
    for throttle in (-1.0, 0.0):
        for elevator in (-0.6, -0.3, 0.0, 0.3):
            a = np.array([throttle, elevator], np.float32)
            score = evaluate(ID, lambda obs, a=a: np.tile(a, (len(obs), 1)), episodes=48)
            worst = max(worst, score.success_rate)
    assert worst <= 0.10, worst
    # The PID's landing sequence beats every one of them on the same seeds.
    assert evaluate(ID, "pid", episodes=48).success_rate > worst
