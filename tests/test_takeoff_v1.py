"""WiSE-TakeOff-v1 as a task worth learning: its return orders idling < stuck on the hump < lift-off
then skim < success, no constant action passes it, its episodes differ, and v0 stays as it was.

Every episode here runs on the core's batch engine through ``WiseVectorEnv``; the scenarios are
flown by the project's baselines or by fixed actions, and judged only by what the core reports
(returns, end reasons, episode summaries)."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import wise_gym  # noqa: F401 - registers the tasks
from wise_gym._core import REASON_NAMES, task_config
from wise_gym.controllers import make_controller
from wise_gym.controllers.base import OBS_INDEX, OBS_SCALES, decode
from wise_gym.envs import TASKS, WiseVectorEnv

TASK = "takeoff_v1"
#: Episodes per scenario (seeds 10 000 + i, the README's suite).
EPISODES = 32
SEED = 10_000
#: The issue's bound on any constant action's success rate.
CONSTANT_SUCCESS_MAX = 0.10
#: The grid of constant actions: every throttle and elevator action on these steps.
THROTTLE_GRID = np.round(np.linspace(-1.0, 1.0, 11), 2)
ELEVATOR_GRID = np.round(np.linspace(-1.0, 1.0, 21), 2)
#: Episodes per constant action.
GRID_EPISODES = 16
#: The skimming scenario: the PID cascade told to hold its CG this high (m), below the height at
#: which the hull clears the water, so it lifts off and then runs along the surface.
SKIM_HEIGHT_M = 0.8
#: The stuck-on-the-hump scenario: full throttle with the elevator hard nose-up.
HUMP_ACTION = (1.0, -1.0)
IDLE_ACTION = (-1.0, 0.0)


def fly(controller, episodes: int = EPISODES, seed: int = SEED, task: str = TASK) -> dict[str, np.ndarray]:
    """Run one episode per craft to its end; the core's summary of each."""
    env = WiseVectorEnv(num_envs=episodes, task=task, autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(seed=seed)
    if hasattr(controller, "reset"):
        controller.reset(None)
    out = {k: np.full(episodes, np.nan) for k in ("return", "reason", "liftoff", "wet", "length", "speed")}
    done = np.zeros(episodes, dtype=bool)
    for _ in range(env._batch.max_episode_steps + 1):
        obs, _, term, trunc, info = env.step(np.asarray(controller(obs), dtype=np.float32))
        speed = decode(obs)["u"]
        out["speed"] = np.where(done, out["speed"], np.fmax(out["speed"], speed))
        ended = (term | trunc) & ~done
        if ended.any():
            out["return"][ended] = info["ep_return"][ended]
            out["reason"][ended] = info["reason"][ended]
            out["liftoff"][ended] = info["ep_liftoff_time"][ended]
            out["wet"][ended] = info["ep_wet_time"][ended]
            out["length"][ended] = info["ep_length"][ended]
            done |= ended
        if done.all():
            break
    env.close()
    assert done.all()
    return out


class Constant:
    def __init__(self, action) -> None:
        self.action = np.asarray(action, dtype=np.float32)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.action, (len(obs), 2))


class PIDAtHeight:
    """The PID baseline with the observed target height replaced by ``height`` (m)."""

    def __init__(self, height: float, n: int) -> None:
        self.pid = make_controller("pid", TASK, n)
        self.height = height

    def reset(self, mask=None) -> None:
        self.pid.reset(mask)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        o = obs.copy()
        i = OBS_INDEX["target_height"]
        o[:, i] = self.height / OBS_SCALES[i]
        return self.pid(o)


def reason(name: str) -> int:
    return REASON_NAMES.index(name)


@pytest.fixture(scope="module")
def scenarios() -> dict[str, dict[str, np.ndarray]]:
    return {
        "idle": fly(Constant(IDLE_ACTION)),
        "hump": fly(Constant(HUMP_ACTION)),
        "skim": fly(PIDAtHeight(SKIM_HEIGHT_M, EPISODES)),
        "success": fly(make_controller("pid", TASK, EPISODES)),
    }


def test_v1_is_registered_beside_v0_from_the_core() -> None:
    assert TASKS["WiSE-TakeOff-v0"] == "takeoff"
    assert TASKS["WiSE-TakeOff-v1"] == TASK
    v0, v1 = task_config("takeoff"), task_config(TASK)
    # v0 as it was: its band is the whole range, no time-on-the-water or time-left terms.
    assert v0["target"]["height_tolerance_m"] is None
    assert v0["rewards"]["hull_wet"] is None
    assert v0["rewards"]["success"]["per_second_left"] == 0.0
    assert v0["rewards"]["crash"]["per_second_left"] == 0.0
    assert v1["target"]["height_tolerance_m"] > 0


def test_making_v0_points_to_v1() -> None:
    import gymnasium as gym

    with pytest.warns(DeprecationWarning, match="WiSE-TakeOff-v0 is out of date.*v1"):
        gym.make("WiSE-TakeOff-v0").close()


def test_each_scenario_is_what_it_claims(scenarios) -> None:
    tl = reason("time_limit")
    idle, hump, skim, good = (scenarios[k] for k in ("idle", "hump", "skim", "success"))
    for s in (idle, hump, skim):
        assert (s["reason"] == tl).all(), "none of these ends early"
    assert np.isnan(idle["liftoff"]).all() and np.isnan(hump["liftoff"]).all()
    assert hump["speed"].max() > 3 * idle["speed"].max(), "the hump scenario is under way"
    assert np.isfinite(skim["liftoff"]).all(), "the skim scenario lifts off"
    limit = task_config(TASK)["time_limit_s"]
    assert (skim["wet"] > skim["liftoff"] + 0.25 * (limit - skim["liftoff"])).all(), "... and then skims"
    assert (good["reason"] == reason("success")).all()


def test_the_return_orders_idle_hump_skim_success(scenarios) -> None:
    order = ["idle", "hump", "skim", "success"]
    for low, high in zip(order, order[1:], strict=False):
        lo, hi = scenarios[low]["return"], scenarios[high]["return"]
        # Episode by episode (same seeds), and with no overlap at all between the two scenarios.
        assert (lo < hi).all(), f"{low} {lo} against {high} {hi}"
        assert lo.max() < hi.min(), f"{low} up to {lo.max():.2f}, {high} from {hi.min():.2f}"


def test_sooner_and_drier_pays() -> None:
    """Of two successful take-offs on the same seed, the one off the water sooner and settled
    sooner returns more. The pair: the PID cascade rotating at 24 m/s and at 30 m/s."""
    from wise_gym.controllers import PIDController

    a = fly(PIDController(task="takeoff", num_envs=EPISODES, rotate_speed=24.0))
    b = fly(PIDController(task="takeoff", num_envs=EPISODES, rotate_speed=30.0))
    both = (a["reason"] == reason("success")) & (b["reason"] == reason("success"))
    b_better = both & (b["wet"] < a["wet"]) & (b["length"] < a["length"])
    a_better = both & (a["wet"] < b["wet"]) & (a["length"] < b["length"])
    assert (b_better | a_better).sum() >= EPISODES // 2, "the pair differs on most seeds"
    assert (b["return"][b_better] > a["return"][b_better]).all()
    assert (a["return"][a_better] > b["return"][a_better]).all()


def test_no_constant_action_takes_off_cleanly() -> None:
    actions = np.array([(a, b) for a in THROTTLE_GRID for b in ELEVATOR_GRID], dtype=np.float32)
    per_craft = np.repeat(actions, GRID_EPISODES, axis=0)
    out = fly(lambda obs: per_craft, episodes=len(per_craft))
    success = (out["reason"] == reason("success")).reshape(len(actions), GRID_EPISODES).mean(axis=1)
    worst = int(np.argmax(success))
    assert success.max() <= CONSTANT_SUCCESS_MAX, f"{actions[worst]} succeeds in {success.max():.0%}"
    # The grid holds actions that do lift off: the bound is not met by never leaving the water.
    lifted = np.isfinite(out["liftoff"]).reshape(len(actions), GRID_EPISODES).mean(axis=1)
    assert (lifted > 0.5).sum() >= 5


def test_episodes_differ() -> None:
    """The start distribution spreads what the craft is asked and where it starts."""
    env = WiseVectorEnv(num_envs=256, task=TASK)
    obs, _ = env.reset(seed=SEED)
    s = decode(obs)
    cfg = task_config(TASK)
    lo, hi = cfg["target"]["height_range_m"]
    assert s["target_height"].min() < lo + 0.1 * (hi - lo) and s["target_height"].max() > hi - 0.1 * (hi - lo)
    vlo, vhi = cfg["start"]["speed_range_ms"]
    assert s["u"].min() < vlo + 0.1 * (vhi - vlo) and s["u"].max() > vhi - 0.1 * (vhi - vlo)
    assert np.ptp(s["theta"]) > np.radians(cfg["start"]["pitch_perturbation_deg"])
    # ... and the outcomes differ: the PID's time to success spreads over seconds.
    good = fly(make_controller("pid", TASK, EPISODES))
    assert np.ptp(good["length"]) * env.control_dt > 1.0
