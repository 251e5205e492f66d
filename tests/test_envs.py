"""The Gymnasium and stable-baselines3 surfaces: checkers, lockstep equality with Gymnasium's own
SyncVectorEnv, autoreset modes, seeding, threads, wrappers, training, pickling and rewards."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import wise_gym  # registers the tasks
from wise_gym._core import OBS_NAMES, OBS_SCALES
from wise_gym.envs import TASKS, WiseEnv, WiseVectorEnv
from wise_gym.sb3 import WiseVecEnv

ROOT = Path(__file__).resolve().parents[1]
TASK_DIR = ROOT / "crates/wise-core/tasks"


def short_task(tmp_path: Path, name: str, seconds: float, **overrides: float) -> str:
    """A copy of a shipped task with a short time limit, so that episodes end often."""
    text = (TASK_DIR / f"{name}.toml").read_text()
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key == "time_limit_s":
            line = f"time_limit_s = {seconds}"
        elif key in overrides:
            line = f"{key} = {overrides[key]}"
        lines.append(line)
    path = tmp_path / f"{name}_short.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


# -- checkers ------------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", sorted(TASKS))
def test_gymnasium_env_checker_passes(env_id: str) -> None:
    env = gym.make(env_id)
    gym_check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("env_id", sorted(TASKS))
def test_sb3_env_checker_passes(env_id: str) -> None:
    sb3_check_env(WiseEnv(task=TASKS[env_id]))


@pytest.mark.parametrize("env_id", sorted(TASKS))
def test_make_and_make_vec(env_id: str) -> None:
    env = gym.make(env_id)
    assert env.spec is not None and env.spec.id == env_id
    venv = gym.make_vec(env_id, num_envs=3, num_threads=1)
    assert isinstance(venv.unwrapped, WiseVectorEnv)
    assert venv.unwrapped.spec is not None and venv.unwrapped.spec.id == env_id
    assert venv.num_envs == 3 and venv.unwrapped.num_threads == 1
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, _ = venv.reset(seed=1)
    assert obs.shape == (3, 14) and obs.dtype == np.float32
    assert venv.observation_space.contains(obs)


# -- lockstep against Gymnasium's SyncVectorEnv ---------------------------------------------------


def _compare_infos(a: dict, b: dict, keys: list[str]) -> None:
    for key in keys:
        assert (key in a) == (key in b), key
        if key in a:
            np.testing.assert_array_equal(a["_" + key], b["_" + key], err_msg=key)
            mask = a["_" + key]
            np.testing.assert_array_equal(np.asarray(a[key])[mask], np.asarray(b[key])[mask], err_msg=key)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED])
def test_vector_env_equals_sync_vector_env_of_single_envs(tmp_path: Path, mode: AutoresetMode) -> None:
    task = short_task(tmp_path, "ground_effect", 4.0)
    n, steps = 5, 300
    ours = WiseVectorEnv(num_envs=n, task=task, autoreset_mode=mode, num_threads=1)
    ref = SyncVectorEnv([lambda: WiseEnv(task=task) for _ in range(n)], autoreset_mode=mode)
    o1, i1 = ours.reset(seed=11)
    o2, i2 = ref.reset(seed=11)
    np.testing.assert_array_equal(o1, o2)
    _compare_infos(i1, i2, ["potential"])
    rng = np.random.default_rng(0)
    ends = 0
    keys = [f"reward_{t}" for t in ("shaping", "band", "height_error", "pitch_rate", "effort", "crash")]
    keys += ["potential", "is_success", "reason", "ep_return", "ep_length"]
    for _ in range(steps):
        actions = rng.uniform(-0.3, 0.3, size=(n, 2)).astype(np.float32)
        actions[:, 0] += 0.6
        r1 = ours.step(actions)
        r2 = ref.step(actions)
        for x, y in zip(r1[:4], r2[:4], strict=True):
            np.testing.assert_array_equal(x, y)
        _compare_infos(r1[4], r2[4], keys)
        done = r1[2] | r1[3]
        ends += int(done.sum())
        if mode == AutoresetMode.SAME_STEP and done.any():
            for i in np.flatnonzero(done):
                np.testing.assert_array_equal(r1[4]["final_obs"][i], r2[4]["final_obs"][i])
            _compare_infos(r1[4]["final_info"], r2[4]["final_info"], keys[:-1])
        if mode == AutoresetMode.DISABLED and done.any():
            a, _ = ours.reset(options={"reset_mask": done.copy()})
            b, _ = ref.reset(options={"reset_mask": done.copy()})
            np.testing.assert_array_equal(a[done], b[done])
    assert ends >= 2 * n, f"only {ends} episode ends: the lockstep did not cross autoresets"


def test_sb3_vec_env_agrees_with_the_gymnasium_one(tmp_path: Path) -> None:
    task = short_task(tmp_path, "ground_effect", 3.0)
    n = 4
    sb3 = WiseVecEnv(task=task, num_envs=n, num_threads=1)
    gym_env = WiseVectorEnv(num_envs=n, task=task, autoreset_mode=AutoresetMode.SAME_STEP, num_threads=1)
    sb3.seed(5)
    np.testing.assert_array_equal(sb3.reset(), gym_env.reset(seed=5)[0])
    rng = np.random.default_rng(1)
    ends = 0
    for _ in range(200):
        a = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        obs, rew, dones, infos = sb3.step(a)
        o, r, te, tr, info = gym_env.step(a)
        np.testing.assert_array_equal(obs, o)
        np.testing.assert_allclose(rew, r.astype(np.float32))
        np.testing.assert_array_equal(dones, te | tr)
        for i in np.flatnonzero(dones):
            ends += 1
            np.testing.assert_array_equal(infos[i]["terminal_observation"], info["final_obs"][i])
            assert infos[i]["TimeLimit.truncated"] == bool(tr[i] and not te[i])
            assert "is_success" in infos[i]
    assert ends > 0


def test_single_env_reset_is_deterministic_under_a_seed() -> None:
    env = WiseEnv(task="ground_effect")
    a, _ = env.reset(seed=3)
    env.step(env.action_space.sample())
    b, _ = env.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    c, _ = env.reset(seed=4)
    assert not np.array_equal(a, c)


def test_same_episodes_for_one_and_two_threads(tmp_path: Path) -> None:
    task = short_task(tmp_path, "ground_effect", 3.0)
    envs = [WiseVectorEnv(num_envs=128, task=task, num_threads=t) for t in (1, 2)]
    results = []
    for env in envs:
        obs, _ = env.reset(seed=42)
        rng = np.random.default_rng(7)
        trace = [obs]
        for _ in range(150):
            o, r, te, tr, _ = env.step(rng.uniform(-1, 1, size=(128, 2)).astype(np.float32))
            trace += [o, r, te, tr]
        results.append(trace)
    for x, y in zip(*results, strict=True):
        np.testing.assert_array_equal(x, y)


def _arrays(x) -> list[np.ndarray]:
    """Every numpy array inside a step's result (tuples, dicts, SB3's info mappings)."""
    if isinstance(x, np.ndarray):
        return [x] if x.dtype != object else [a for v in x if v is not None for a in _arrays(v)]
    if isinstance(x, dict) or hasattr(x, "keys"):
        return [a for k in x.keys() for a in _arrays(x[k])]
    if isinstance(x, (tuple, list)):
        return [a for v in x for a in _arrays(v)]
    return []


@pytest.mark.parametrize("kind", ["gymnasium", "gymnasium_same_step", "sb3", "task_batch"])
def test_what_a_step_returns_is_the_callers_to_keep(tmp_path: Path, kind: str) -> None:
    """The arrays of one step (observations, rewards, flags, infos, final observations) are
    never written by the next step and share no memory with its arrays."""
    task = short_task(tmp_path, "ground_effect", 1.0)  # episodes end every 20 steps
    n = 16
    if kind == "sb3":
        env = WiseVecEnv(num_envs=n, task=task)
        env.seed(3)
        env.reset()

        def step(a):
            return env.step(a)
    elif kind == "task_batch":
        batch = wise_gym._core.TaskBatch(task=task, num_envs=n)
        batch.reset(seeds=list(range(n)))
        step = batch.step
    else:
        mode = AutoresetMode.SAME_STEP if kind == "gymnasium_same_step" else AutoresetMode.NEXT_STEP
        env = WiseVectorEnv(num_envs=n, task=task, autoreset_mode=mode)
        env.reset(seed=3)
        step = env.step
    rng = np.random.default_rng(0)
    held, ended = [], 0
    for _ in range(45):
        result = step(rng.uniform(-1, 1, size=(n, 2)).astype(np.float32))
        arrays = _arrays(result)
        for old, _ in held[-3:]:
            for a in arrays:
                assert not any(np.shares_memory(a, o) for o in old)
        for old, values in held:
            for o, v in zip(old, values, strict=True):
                np.testing.assert_array_equal(o, v)
        held.append((arrays, [a.copy() for a in arrays]))
        if isinstance(result, dict):
            flags = result["terminated"] | result["truncated"]
        else:  # Gymnasium's (obs, reward, terminated, truncated, info), SB3's (obs, reward, done, infos)
            flags = result[2] | result[3] if len(result) == 5 else result[2]
        ended += int(np.sum(flags))
    assert ended >= n  # the steps at ends of episodes (final observations, summaries) were seen


def test_task_batch_reuses_only_the_arrays_nobody_holds() -> None:
    """A step writes into arrays no one outside holds (the same memory comes back when the
    caller lets go), never into arrays held whole or through a view."""
    n = 8
    batch = wise_gym._core.TaskBatch(task="ground_effect", num_envs=n)
    batch.reset(seeds=list(range(n)))
    a = np.zeros((n, 2), np.float32)

    def address(out: dict) -> int:
        return out["obs"].__array_interface__["data"][0]

    first = address(batch.step(a))  # the result is dropped at once
    assert address(batch.step(a)) == first  # so its arrays are written again
    held = batch.step(a)
    view = held["obs"][:, :4]  # a view of one array keeps the whole set out of use
    kept = view.copy()
    del held
    for _ in range(5):
        out = batch.step(a)
        assert address(out) != first
        del out
    np.testing.assert_array_equal(view, kept)
    # The craft moved on meanwhile, so an overwrite would have shown.
    assert not np.array_equal(batch.step(a)["obs"][:, :4], kept)


def test_sb3_infos_are_reused_only_when_nobody_holds_them(tmp_path: Path, monkeypatch) -> None:
    """WiseVecEnv hands out the info objects of an earlier step again once nobody holds them,
    with nothing a wrapper wrote into them; a held info (alone or in its list) keeps its
    entries and is never handed out again."""
    import copy
    import pickle

    import wise_gym.sb3

    made = []  # the steps' sets of info objects made anew
    real_init = wise_gym.sb3._Generation.__init__

    def counted_init(self, n: int) -> None:
        made.append(n)
        real_init(self, n)

    monkeypatch.setattr(wise_gym.sb3._Generation, "__init__", counted_init)
    task = short_task(tmp_path, "ground_effect", 1.0)  # episodes end every 20 steps
    n = 4
    env = WiseVecEnv(num_envs=n, task=task)
    env.seed(0)
    env.reset()
    a = np.zeros((n, 2), np.float32)
    env.step(a)  # the infos are dropped at once
    infos = env.step(a)[3]
    assert len(made) == 1  # so the first step's objects came back
    infos[0]["episode"] = {"r": 1.0}  # as VecMonitor's copy or VecNormalize would write
    del infos[1]["reward_shaping"]
    kept = infos[2]  # one info held alone keeps its generation out of use
    kept_entries = kept.copy()
    del infos
    ends = 0
    for _ in range(45):  # across episode ends, where the infos gain the episode's summary
        step_infos = env.step(a)[3]  # held until the next step returns, as SB3's loop holds them
        assert all(info is not kept for info in step_infos)
        assert all("episode" not in info and "reward_shaping" in info for info in step_infos)
        for info in step_infos:
            if "terminal_observation" in info:
                ends += 1
                assert set(info) >= {"is_success", "reason", "TimeLimit.truncated"}
    assert ends >= n
    assert kept.copy() == kept_entries
    # One set of objects kept by `kept`, and two taking turns (one held by `step_infos`).
    assert len(made) == 3
    # Copies and pickles are the plain dict of the entries.
    assert copy.deepcopy(kept) == kept_entries and type(copy.deepcopy(kept)) is dict
    assert pickle.loads(pickle.dumps(kept)) == kept_entries


# -- wrappers and training ------------------------------------------------------------------------


def test_gymnasium_vector_wrappers_run() -> None:
    from gymnasium.wrappers.vector import ClipAction, NormalizeObservation, RecordEpisodeStatistics

    env = gym.make_vec("WiSE-GroundEffect-v0", num_envs=8)
    env = RecordEpisodeStatistics(ClipAction(NormalizeObservation(env)))
    env.reset(seed=0)
    finished = 0
    rng = np.random.default_rng(0)
    for _ in range(400):
        _, _, te, tr, info = env.step(rng.uniform(-2, 2, size=(8, 2)))
        if "episode" in info:
            finished += int(info["_episode"].sum())
    assert finished > 0


def test_ppo_learns_on_the_sb3_vec_env() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    inner = WiseVecEnv(task="WiSE-GroundEffect-v0", num_envs=8)
    venv = VecNormalize(VecMonitor(inner))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=128, n_epochs=2, seed=0, device="cpu")
    untrained = PPO("MlpPolicy", venv, n_steps=64, batch_size=128, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=2048)
    # Learning changed the policy that the same seed built.
    params = model.policy.state_dict()
    for key, value in untrained.policy.state_dict().items():
        if key.startswith("mlp_extractor.policy_net"):
            assert not np.array_equal(params[key].numpy(), value.numpy()), key
    obs = venv.reset()
    assert not np.array_equal(
        model.predict(obs, deterministic=True)[0], untrained.predict(obs, deterministic=True)[0]
    )
    # The episodes SB3 saw ended within the core's step limit and scored finite returns.
    assert len(model.ep_info_buffer) > 0
    for ep in model.ep_info_buffer:
        assert 1 <= ep["l"] <= inner._batch.max_episode_steps and math.isfinite(ep["r"])


def test_sb3_vec_env_attribute_and_method_access() -> None:
    venv = WiseVecEnv(task="ground_effect", num_envs=3)
    assert venv.get_attr("task") == ["ground_effect"] * 3
    assert venv.env_is_wrapped(gym.Wrapper) == [False] * 3
    assert venv.env_method("seed", 9)[0] == [9, 10, 11]
    venv.set_attr("render_mode", None)
    with pytest.raises(ValueError, match="render_mode"):
        venv.set_attr("render_mode", None, indices=[0])


# -- pickling -------------------------------------------------------------------------------------


CUSTOM = {"hydro": "hydrostatic", "dt": 0.02, "substeps": 3}


@pytest.mark.parametrize(
    "factory",
    [
        lambda: WiseEnv(task="ground_effect", **CUSTOM),
        lambda: WiseVectorEnv(
            num_envs=2, task="ground_effect", autoreset_mode=AutoresetMode.SAME_STEP, **CUSTOM
        ),
        lambda: WiseVecEnv(task="ground_effect", num_envs=2, **CUSTOM),
    ],
)
def test_pickling_carries_the_configuration(factory) -> None:
    env = factory()
    clone = pickle.loads(pickle.dumps(env))
    assert clone._config.kwargs == env._config.kwargs
    assert {k: clone._config.kwargs[k] for k in CUSTOM} == CUSTOM
    rng = np.random.default_rng(5)
    n = 1 if isinstance(env, WiseEnv) else 2
    if isinstance(env, WiseVecEnv):
        env.seed(2)
        clone.seed(2)
        np.testing.assert_array_equal(env.reset(), clone.reset())
    else:
        np.testing.assert_array_equal(env.reset(seed=2)[0], clone.reset(seed=2)[0])
    # The same actions give the same flight: the water model and the step survived the round trip.
    for _ in range(20):
        action = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        if isinstance(env, WiseEnv):
            action = action[0]
        a, b = env.step(action), clone.step(action)
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
    if isinstance(env, WiseVectorEnv):
        assert clone.autoreset_mode == AutoresetMode.SAME_STEP


# -- rewards --------------------------------------------------------------------------------------


def elevator_action(deg: float) -> float:
    """The action for an elevator command in degrees, by the core's inverse mapping."""
    return float(wise_gym._core.command_to_action(np.array([[0.0, math.radians(deg)]]))[0, 1])


def takeoff_controller(env: WiseEnv, obs: np.ndarray, h_target: float = 2.2) -> np.ndarray:
    """Full throttle; hold the bow at -1 deg on the water, rotate at 24 m/s, then hold the
    height with a pitch loop (elevator by PD on pitch error)."""
    _, h, u, w, th, q, _, _ = env.state
    vx = u * math.cos(th) + w * math.sin(th)
    vh = u * math.sin(th) - w * math.cos(th)
    if h < wise_gym._core.LIFTOFF_HEIGHT_M and vx < 24.0:
        th_ref = math.radians(-1.0)
    else:
        th_ref = math.radians(3.0) + 0.08 * (h_target - h) - 0.10 * vh
        th_ref = min(max(th_ref, math.radians(-3.0)), math.radians(8.0))
    return np.array([1.0, elevator_action(math.degrees(2.5 * (th - th_ref) + 1.0 * q))], np.float32)


def make_height_holder(trim: dict):
    """Trim throttle and elevator with a height-to-pitch loop about the trim point; the
    target height is read from the observation."""

    def policy(env: WiseEnv, obs: np.ndarray) -> np.ndarray:
        _, h, u, w, th, q, _, _ = env.state
        target = float(obs[OBS_NAMES.index("target_height")]) * OBS_SCALES[OBS_NAMES.index("target_height")]
        vh = u * math.sin(th) - w * math.cos(th)
        th_ref = trim["state"][4] + 0.05 * (target - h) - 0.08 * vh
        de = math.degrees(trim["controls"][1]) + math.degrees(2.0 * (th - th_ref) + 0.8 * q)
        return np.array([2.0 * trim["controls"][0] - 1.0, elevator_action(de)], np.float32)

    return policy


def idle(env: WiseEnv, obs: np.ndarray) -> np.ndarray:
    return np.array([-1.0, elevator_action(0.0)], np.float32)


def run_episode(env: WiseEnv, policy, seed: int) -> tuple[float, dict, list[dict]]:
    obs, info0 = env.reset(seed=seed)
    infos = [info0]
    total = 0.0
    while True:
        obs, r, te, tr, info = env.step(policy(env, obs))
        total += r
        infos.append(info)
        if te or tr:
            return total, info, infos


def test_takeoff_reward_prefers_a_good_take_off_to_idling_or_crashing() -> None:
    env = WiseEnv(task="takeoff")
    good, good_end, _ = run_episode(env, takeoff_controller, seed=0)
    idle_return, idle_end, _ = run_episode(env, idle, seed=0)
    # The same take-off, then the elevator hard nose-down once airborne: into the water.
    state = {"airborne": False}

    def dive(e: WiseEnv, o: np.ndarray) -> np.ndarray:
        state["airborne"] |= bool(e.state[1] > 1.3)
        return np.array([1.0, 1.0], np.float32) if state["airborne"] else takeoff_controller(e, o)

    crash, crash_end, _ = run_episode(env, dive, seed=0)
    assert good_end["is_success"] and good_end["ep_liftoff_time"] > 0
    assert not idle_end["is_success"] and not crash_end["is_success"]
    assert crash_end["reason"] not in (0, 1, 8), crash_end
    assert good > idle_return > crash, (good, idle_return, crash)


def test_ground_effect_reward_prefers_holding_height_to_idling_or_crashing() -> None:
    env = WiseEnv(task="ground_effect")
    trim = wise_gym.Simulator().trim(38.0, 2.1)
    good, good_end, _ = run_episode(env, make_height_holder(trim), seed=0)
    idle_return, idle_end, _ = run_episode(env, idle, seed=0)
    crash, crash_end, _ = run_episode(env, lambda e, o: np.array([0.0, 1.0], np.float32), seed=0)
    assert good > idle_return and good > crash, (good, idle_return, crash)
    assert good_end["reason"] == 8 and good_end["ep_touched_water"] == 0.0, good_end  # flew to the limit
    assert idle_end["reason"] in (4, 9), idle_end  # throttle closed: it settles on the water
    assert crash_end["reason"] in (2, 4, 5), crash_end  # nose-down: into the water


@pytest.mark.parametrize("task", ["takeoff", "ground_effect"])
def test_shaping_terms_sum_to_the_potential_difference(tmp_path: Path, task: str) -> None:
    path = short_task(tmp_path, task, 6.0, shaping_gamma=1.0)
    env = WiseEnv(task=path)
    rng = np.random.default_rng(3)
    _, end, infos = run_episode(env, lambda e, o: rng.uniform(-1, 1, size=2).astype(np.float32), seed=1)
    shaping = sum(i["reward_shaping"] for i in infos[1:])
    # With gamma = 1 the shaping telescopes: sum F = Phi(s_T) - Phi(s_0), Phi = 0 at a terminal state.
    assert shaping == pytest.approx(infos[-1]["potential"] - infos[0]["potential"], abs=1e-9)
    total = sum(sum(v for k, v in i.items() if k.startswith("reward_")) for i in infos[1:])
    assert total == pytest.approx(end["ep_return"], rel=1e-9, abs=1e-9)
