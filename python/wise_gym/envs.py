"""Gymnasium environments on the Rust batch engine: ``WiseEnv`` (one craft) and
``WiseVectorEnv`` (N craft stepped in parallel, one call per step).

The physics, the observations, the rewards and the episode ends are all computed by the Rust
core (``wise_gym._core.TaskBatch``); this module only presents them in Gymnasium's terms.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from ._core import DEFAULTS, OBS_CLIP, TaskBatch
from .errors import InvalidArgumentError
from .registration import TASKS

__all__ = ["TASKS", "RENDER_MODES", "WiseEnv", "WiseVectorEnv", "observation_space", "action_space"]

_CRAFT, _HYDRO, _DT, _SUBSTEPS = DEFAULTS["craft"], DEFAULTS["hydro"], DEFAULTS["dt"], DEFAULTS["substeps"]
#: Seeds are integers in [0, 2**64): the core's per-craft random streams are keyed by 64 bits.
SEED_LIMIT = 2**64

#: Render modes of both environments (``wise_gym.rendering``, pygame).
RENDER_MODES = ("human", "rgb_array")


def observation_space(dim: int) -> spaces.Box:
    """The observation space of one craft: float32, each entry a scaled physical quantity."""
    return spaces.Box(-OBS_CLIP, OBS_CLIP, shape=(dim,), dtype=np.float32)


def action_space() -> spaces.Box:
    """The action space of one craft: throttle and elevator, each in [-1, 1]."""
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


def _entropy_seeds(rng: np.random.Generator, n: int) -> list[int]:
    return [int(s) for s in rng.integers(0, SEED_LIMIT, size=n, dtype=np.uint64)]


def _is_int(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def seed_list(seed: Any, num_envs: int) -> list[int | None] | None:
    """The per-craft seeds of a reset, by Gymnasium's contract: ``None`` (none given), an
    integer ``s`` (Python or numpy) meaning ``s, s + 1, ..., s + num_envs - 1``, or a sequence of
    ``num_envs`` entries, each an integer or ``None`` (that craft keeps its stream). Every seed
    must lie in [0, 2**64); anything else raises ``InvalidArgumentError`` naming ``seed``."""
    if seed is None:
        return None
    if _is_int(seed):
        first = int(seed)
        if first < 0 or first + num_envs > SEED_LIMIT:
            raise InvalidArgumentError(
                f"invalid argument `seed`: {first} with num_envs={num_envs} needs seeds {first} .. "
                f"{first + num_envs - 1}, which must lie in [0, 2**64)"
            )
        return [first + i for i in range(num_envs)]
    if isinstance(seed, (str, bytes)) or not hasattr(seed, "__len__"):
        raise InvalidArgumentError(
            f"invalid argument `seed`: expected None, an integer or a sequence of {num_envs} integers "
            f"or None, got {type(seed).__name__}"
        )
    seeds = list(seed)
    if len(seeds) != num_envs:
        raise InvalidArgumentError(
            f"invalid argument `seed`: a sequence of seeds must have num_envs={num_envs} entries, "
            f"got {len(seeds)}"
        )
    for i, s in enumerate(seeds):
        if s is not None and not (_is_int(s) and 0 <= int(s) < SEED_LIMIT):
            raise InvalidArgumentError(
                f"invalid argument `seed`: entry {i} is {s!r}, expected None or an integer in [0, 2**64)"
            )
    return [None if s is None else int(s) for s in seeds]


def _check_render_mode(render_mode: str | None) -> None:
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise InvalidArgumentError(
            f"invalid argument `render_mode`: {render_mode!r} is not one of {list(RENDER_MODES)}"
        )


class _View:
    """The renderer of one craft of a task batch (created only when a render mode is set)."""

    def __init__(self, batch: TaskBatch, craft: str, hydro: str, render_mode: str, title: str) -> None:
        from .rendering import Renderer  # pygame is needed only when rendering

        names = list(batch.obs_names)
        scales = batch.obs_scales
        self._time = names.index("time_fraction")
        self._time_scale = float(scales[self._time]) * float(batch.time_limit)
        self._target = names.index("target_height")
        self._target_scale = float(scales[self._target])
        self.renderer = Renderer(
            craft,
            render_mode=render_mode,
            fps=round(1.0 / batch.control_dt),
            control_dt=batch.control_dt,
            title=title,
            hydro=hydro,
        )

    def reset(self, state: np.ndarray, obs: np.ndarray) -> None:
        self.renderer.reset(
            state,
            t=float(obs[self._time]) * self._time_scale,
            target_height=float(obs[self._target]) * self._target_scale,
        )

    def record(self, state: np.ndarray, obs: np.ndarray, reward: float) -> None:
        self.renderer.record(
            state,
            reward=reward,
            t=float(obs[self._time]) * self._time_scale,
            target_height=float(obs[self._target]) * self._target_scale,
        )


def _mode(value: AutoresetMode | str) -> AutoresetMode:
    """Gymnasium's mode from the enum, its name (``NEXT_STEP``, ``next_step``) or its value (``NextStep``);
    the core is handed ``mode.value``."""
    if isinstance(value, AutoresetMode):
        return value
    if isinstance(value, str):
        if value.upper() in AutoresetMode.__members__:
            return AutoresetMode[value.upper()]
        if value in {m.value for m in AutoresetMode}:
            return AutoresetMode(value)
    raise InvalidArgumentError(
        f"invalid argument `autoreset_mode`: unknown mode {value!r} "
        f"(expected one of {[m.name for m in AutoresetMode]})"
    )


class _Config:
    """Keyword arguments shared by the environments (and what pickling carries)."""

    def __init__(
        self,
        task: str,
        craft: str,
        hydro: str,
        dt: float,
        substeps: int,
        num_threads: int | None,
        overrides: dict[str, Any] | None = None,
    ) -> None:
        self.kwargs = {
            "task": task,
            "craft": craft,
            "hydro": hydro,
            "dt": dt,
            "substeps": substeps,
            "num_threads": num_threads,
            **(overrides or {}),
        }

    def batch(self, num_envs: int, autoreset_mode: str) -> TaskBatch:
        """The core's task batch for this configuration."""
        return TaskBatch(num_envs=num_envs, autoreset_mode=autoreset_mode, **self.kwargs)


_OPTIONS = ("start", "reset_mask")


def _overrides(sea: Any, sea_state: Any, wind: Any, randomize: Any, precision: Any = None) -> dict[str, Any]:
    """The task-file overrides and the kernel's precision given (the core reads and checks them;
    None keeps the task file's, and the core's default precision)."""
    given = {"sea": sea, "sea_state": sea_state, "wind": wind, "randomize": randomize, "precision": precision}
    return {k: v for k, v in given.items() if v is not None}


def _rows_only(values: np.ndarray, rows: np.ndarray, dtype: Any = None) -> np.ndarray:
    """Zeros shaped as ``values`` (of ``dtype``, else its own) holding its rows ``rows``: a step's
    columns for the few craft that ended, at a fraction of a select over every craft."""
    out = np.zeros(values.shape, values.dtype if dtype is None else dtype)
    out[rows] = values[rows]
    return out


def _draw_info(batch: TaskBatch, reset: np.ndarray) -> dict[str, np.ndarray]:
    """What each reset drew, with Gymnasium's ``_key`` masks: for a task with weather
    ``sea_hs_m`` (H_s of the craft's sea realisation, m) and ``wind_w20_ms`` (its mean wind at
    20 ft, m/s); for a task with ``[randomize]`` the craft's variation (``batch.variation()``:
    ``mass_factor``, ``cg_shift_m``, ...)."""
    columns: dict[str, np.ndarray] = {}
    if batch.sea is not None or batch.wind is not None:
        w = batch.weather()
        columns.update({"sea_hs_m": w["hs_m"], "wind_w20_ms": w["w20_ms"]})
    if batch.randomize is not None:
        columns.update(batch.variation())
    out: dict[str, np.ndarray] = {}
    for key, col in columns.items():
        out[key] = np.where(reset, col, 0.0)
        out[f"_{key}"] = reset.copy()
    return out


def _apply_start(batch: TaskBatch, options: dict[str, Any] | None, allowed: tuple[str, ...]) -> None:
    """``options={"start": {...}}`` sets the start distribution from this reset on (a curriculum:
    the task file's ``[start]`` fields it names are replaced, for explicit and automatic resets);
    ``{"start": None}`` restores the task file's. Unknown option keys are refused."""
    if options is None:
        return
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InvalidArgumentError(
            f"invalid argument `options`: unknown keys {unknown} (expected {list(allowed)})"
        )
    if "start" in options:
        batch.set_start(options["start"])


def _reset_needed(cls: str) -> gym.error.ResetNeeded:
    return gym.error.ResetNeeded(f"{cls}: call reset() before step()")


class _OnTaskBatch:
    """What both environments show of their core task batch, and the state their pickles carry."""

    _batch: TaskBatch
    _np_random: np.random.Generator | None
    _started: bool
    _seeded: bool

    @property
    def task_config(self) -> dict[str, Any]:
        """The task file's fields, as the core validated them."""
        return self._batch.config

    @property
    def start(self) -> dict[str, Any]:
        """The start distribution in force (``reset(options={"start": ...})`` changes it)."""
        return self._batch.start

    @property
    def control_dt(self) -> float:
        """The control step, s: dt x substeps."""
        return self._batch.control_dt

    @property
    def precision(self) -> str:
        """The precision of the core's SIMD kernel: ``"f64"`` or ``"f32"``."""
        return self._batch.precision

    def _carried(self) -> dict[str, Any]:
        """The episodes (a snapshot) and the Python-side random generator, for a pickle."""
        return {
            "snapshot": self._batch.snapshot() if self._started else None,
            "np_random": None if self._np_random is None else self._np_random.bit_generator.state,
        }

    def _carry_back(self, state: dict[str, Any]) -> None:
        """Put what :meth:`_carried` took back into a freshly built environment."""
        if state.get("np_random") is not None:
            self._np_random = np.random.Generator(np.random.PCG64())
            self._np_random.bit_generator.state = state["np_random"]
        if state.get("snapshot") is not None:
            self._batch.restore(state["snapshot"])
            self._seeded = self._started = True


class WiseEnv(_OnTaskBatch, gym.Env):
    """One WiSE craft as a Gymnasium environment (see the task tables in the README).

    Args:
        task: a shipped task (``"takeoff_v1"``, ``"takeoff_rough"``, ...: ``wise_gym._core.TASKS``)
            or a path to a task ``.toml`` file.
        craft: a craft preset (``"wise18"``) or a path to a craft ``.toml`` file.
        hydro: ``"planing"`` (default) or ``"hydrostatic"``.
        dt: physics step, s (default from the core: 0.025, the step study).
        substeps: physics steps per control step (default 2: 20 Hz control); while the hull is
            clear of calm water, ceil(substeps / 2) steps of up to 2 dt (README, *The integration step*).
        num_threads: threads of the engine's pool (irrelevant for one craft; default 1).
        render_mode: ``None`` (default: nothing is drawn, no per-step cost), ``"rgb_array"``
            (``render()`` returns the side view as an (400, 600, 3) uint8 array) or ``"human"``
            (a pygame window, drawn at every step and reset at the control rate).
        sea: the task file's ``[sea]`` section replaced by this dict (same keys, e.g.
            ``{"sea_state": [0, 3], "components": 32}``); None keeps the task file's.
        sea_state: only the sea state of the task's sea (or of the default JONSWAP sea): a WMO
            code 0-5 or a ``[low, high]`` range drawn per episode. Not with ``sea``.
        wind: the ``[wind]`` section replaced by this dict, or only its mean wind at 20 ft (m/s:
            a number or a ``[low, high]`` range) on the task's wind (or on a head wind with
            Dryden turbulence). The reset's info reports each episode's draw (``sea_hs_m``,
            ``wind_w20_ms``) when the task has weather.
        randomize: the ``[randomize]`` section replaced by this dict (ranges of ``mass_factor``,
            ``cg_shift_m``, ``iyy_factor``, ``power_factor``, ``aero_factor``, ``hydro_factor``;
            ``{}`` or ``False``: the craft file's craft); None keeps the task file's. The reset's
            info reports each episode's craft under the same keys when the task randomises it.
        precision: the precision the core's SIMD kernel evaluates the equations of motion in:
            ``"f64"`` (``None``, the default) or ``"f32"`` (eight craft per kernel call; the state
            and the integration stay f64, and craft stay within 1e-4 m of f64 over the take-off
            and the flight). Craft the kernel does not take (weather, randomised craft) are f64.

    ``snapshot()`` returns the whole state of the episode as bytes (physics, actuators, random
    stream, episode bookkeeping); ``restore(data)`` puts it back, and stepping on is bit-identical.
    Pickling and ``copy.deepcopy`` carry that state too. One thread at a time per environment
    (``wise_gym.errors.ConcurrentUseError`` otherwise).
    """

    metadata: dict[str, Any] = {"render_modes": list(RENDER_MODES), "render_fps": 20}

    def __init__(
        self,
        task: str = "takeoff",
        craft: str = _CRAFT,
        hydro: str = _HYDRO,
        dt: float = _DT,
        substeps: int = _SUBSTEPS,
        num_threads: int | None = 1,
        render_mode: str | None = None,
        sea: dict[str, Any] | None = None,
        sea_state: int | list[int] | None = None,
        wind: float | list[float] | dict[str, Any] | None = None,
        randomize: dict[str, Any] | bool | None = None,
        precision: str | None = None,
    ) -> None:
        _check_render_mode(render_mode)
        overrides = _overrides(sea, sea_state, wind, randomize, precision)
        self._config = _Config(task, craft, hydro, dt, substeps, num_threads, overrides)
        self.render_mode = render_mode
        self._batch = self._config.batch(1, "disabled")
        self.observation_space = observation_space(len(self._batch.obs_names))
        self.action_space = action_space()
        self.metadata = {
            **self.metadata,
            "render_modes": list(RENDER_MODES),  # wrappers append to it: one list per instance
            "render_fps": round(1.0 / self._batch.control_dt),
        }
        self._seeded = False
        self._started = False
        self._view: _View | None = None
        if render_mode is not None:
            self._view = _View(self._batch, craft, hydro, render_mode, f"wise-gym: {task} ({hydro})")

    # -- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        seeds = seed_list(seed, 1)
        _apply_start(self._batch, options, ("start",))
        super().reset(seed=None if seeds is None else seeds[0])
        if seeds is None and not self._seeded:
            seeds = _entropy_seeds(self.np_random, 1)
        self._seeded = self._started = True
        out = self._batch.reset(seeds=seeds)
        if self._view is not None:
            self._view.reset(self._batch.state[0], out["obs"][0])
            if self.render_mode == "human":
                self.render()
        info = {"potential": float(out["potential"][0])}
        info.update({k: float(v[0]) for k, v in _draw_info(self._batch, out["reset"]).items() if k[0] != "_"})
        return out["obs"][0], info

    def step(self, action):
        if not self._started:
            raise _reset_needed(type(self).__name__)
        if self._view is None:
            # The lean path: one binding call returns the step and builds the info.
            return self._batch.step_one(action)
        a = np.asarray(action, dtype=np.float32)
        if a.shape != (2,):
            raise InvalidArgumentError(f"invalid argument `action`: expected shape (2,), got {a.shape}")
        out = self._batch.step(a.reshape(1, 2))
        terminated = bool(out["terminated"][0])
        truncated = bool(out["truncated"][0])
        info = _single_info(self._batch, out, 0, terminated or truncated)
        self._view.record(self._batch.state[0], out["obs"][0], float(out["reward"][0]))
        if self.render_mode == "human":
            self.render()
        return out["obs"][0], float(out["reward"][0]), terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """The side view of the craft: an (H, W, 3) uint8 array (``"rgb_array"``), or ``None``
        (``"human"``: shown in the window)."""
        if self._view is None:
            gym.logger.warn(
                "You are calling render method without specifying any render mode. "
                "You can specify the render_mode at initialization, "
                f"e.g. WiseEnv(render_mode={RENDER_MODES[1]!r})"
            )
            return None
        return self._view.renderer.render()

    def close(self) -> None:
        # getattr: Gymnasium's __del__ closes an env whose __init__ raised before _view was set.
        if getattr(self, "_view", None) is not None:
            self._view.renderer.close()
        super().close()

    # -- snapshots -------------------------------------------------------------------------------
    def snapshot(self) -> bytes:
        """The whole state of the episode as versioned bytes (see the class docs)."""
        if not self._started:
            raise _reset_needed(type(self).__name__)
        return self._batch.snapshot()

    def restore(self, data: bytes) -> None:
        """Put a ``snapshot`` of an environment of the same configuration back."""
        out = self._batch.restore(data)
        self._seeded = self._started = True
        if self._view is not None:
            self._view.reset(self._batch.state[0], out["obs"][0])

    # -- extras ----------------------------------------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """The physical state (8,) of the craft: x, h, u, w, theta, q, throttle, elevator (a copy)."""
        return self._batch.state[0].copy()

    @property
    def obs_names(self) -> list[str]:
        return list(self._batch.obs_names)

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._config.kwargs, "render_mode": self.render_mode, **self._carried()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"], render_mode=state["render_mode"])
        self._carry_back(state)


def _single_info(batch: TaskBatch, out: dict[str, np.ndarray], i: int, done: bool) -> dict[str, Any]:
    info: dict[str, Any] = {f"reward_{n}": float(out["terms"][i, k]) for k, n in enumerate(batch.term_names)}
    info["potential"] = float(out["potential"][i])
    if done:
        info["is_success"] = bool(out["success"][i])
        info["reason"] = int(out["reason"][i])
        for k, n in enumerate(batch.episode_names):
            info[f"ep_{n}"] = float(out["episode"][i, k])
    return info


class WiseVectorEnv(_OnTaskBatch, gym.vector.VectorEnv):
    """N WiSE craft stepped in parallel by the Rust core, as a Gymnasium ``VectorEnv``.

    Args:
        num_envs: number of craft.
        task, craft, hydro, dt, substeps: as for :class:`WiseEnv`.
        num_threads: threads of the engine's own pool (``None``: all cores).
        autoreset_mode: ``AutoresetMode.NEXT_STEP`` (default), ``SAME_STEP`` or ``DISABLED``
            (then reset ended craft with ``reset(options={"reset_mask": mask})``).
        render_mode: ``None`` (default), ``"rgb_array"`` or ``"human"``, as for :class:`WiseEnv`,
            for the one craft ``render_craft``: ``render()`` returns its frame (not a tuple of all).
        render_craft: index of the craft that is drawn (default 0).
        sea, sea_state, wind: the weather, as for :class:`WiseEnv` (each craft draws its own).
        randomize: the craft's variation ranges, as for :class:`WiseEnv` (each craft draws its own).
        precision: the kernel's precision, as for :class:`WiseEnv`.

    Seeds (``reset(seed=...)``): an integer ``s`` seeds craft i with ``s + i`` (all must lie in
    [0, 2**64)); a sequence of ``num_envs`` integers or ``None`` seeds each craft (``None``: it keeps
    its stream; on the very first reset it draws fresh entropy). ``snapshot(craft=None)`` and
    ``restore(data, craft=None)`` carry the whole state of chosen craft (see :class:`WiseEnv`).
    """

    metadata: dict[str, Any] = {
        "render_modes": list(RENDER_MODES),
        "render_fps": 20,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        task: str = "takeoff",
        craft: str = _CRAFT,
        hydro: str = _HYDRO,
        dt: float = _DT,
        substeps: int = _SUBSTEPS,
        num_threads: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        render_craft: int = 0,
        sea: dict[str, Any] | None = None,
        sea_state: int | list[int] | None = None,
        wind: float | list[float] | dict[str, Any] | None = None,
        randomize: dict[str, Any] | bool | None = None,
        precision: str | None = None,
    ) -> None:
        mode = _mode(autoreset_mode)
        _check_render_mode(render_mode)
        if not _is_int(num_envs):
            raise InvalidArgumentError(f"invalid argument `num_envs`: expected an integer, got {num_envs!r}")
        overrides = _overrides(sea, sea_state, wind, randomize, precision)
        self._config = _Config(task, craft, hydro, dt, substeps, num_threads, overrides)
        # The core checks num_envs (and every other argument) first.
        self._batch = self._config.batch(int(num_envs), mode.value)
        if not _is_int(render_craft) or not 0 <= render_craft < num_envs:
            raise InvalidArgumentError(
                f"invalid argument `render_craft`: {render_craft!r} is not a craft index in [0, {num_envs})"
            )
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self.autoreset_mode = mode
        self.render_craft = int(render_craft)
        self.metadata = {
            **self.metadata,
            "autoreset_mode": mode,
            "render_modes": list(RENDER_MODES),
            "render_fps": round(1.0 / self._batch.control_dt),
        }
        self.single_observation_space = observation_space(len(self._batch.obs_names))
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seeded = False
        self._started = False
        self._term_keys = [f"reward_{n}" for n in self._batch.term_names]
        self._ep_keys = [f"ep_{n}" for n in self._batch.episode_names]
        self._view: _View | None = None
        if render_mode is not None:
            title = f"wise-gym: {task} ({hydro}), craft {self.render_craft} of {num_envs}"
            self._view = _View(self._batch, craft, hydro, render_mode, title)

    @property
    def num_threads(self) -> int:
        return self._batch.num_threads

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        mask = None
        if options is not None and "reset_mask" in options:
            mask = options["reset_mask"]
            if not isinstance(mask, np.ndarray) or mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
                raise InvalidArgumentError(
                    f"invalid argument `options['reset_mask']`: expected a bool array of shape "
                    f"({self.num_envs},), got {mask!r}"
                )
        seeds = seed_list(seed, self.num_envs)
        _apply_start(self._batch, options, _OPTIONS)
        if seeds is not None and _is_int(seed):
            super().reset(seed=seeds[0])
        if not self._seeded:
            # Craft without a seed of their own start from fresh entropy, as in Gymnasium.
            fresh = iter(_entropy_seeds(self.np_random, self.num_envs))
            seeds = [next(fresh) if s is None else s for s in (seeds or [None] * self.num_envs)]
        self._seeded = self._started = True
        out = self._batch.reset(seeds=seeds, mask=mask)
        obs = out["obs"]
        reset = out["reset"] if mask is None else mask.copy()
        if self._view is not None and (mask is None or mask[self.render_craft]):
            i = self.render_craft
            self._view.reset(self._batch.state[i], obs[i])
            if self.render_mode == "human":
                self.render()
        info = {"potential": np.where(reset, out["potential"], 0.0), "_potential": reset}
        return obs, {**info, **_draw_info(self._batch, reset)}

    def step(self, actions):
        if not self._started:
            raise _reset_needed(type(self).__name__)
        a = np.asarray(actions, dtype=np.float32)
        if a.shape != (self.num_envs, 2):
            raise InvalidArgumentError(
                f"invalid argument `actions`: expected shape ({self.num_envs}, 2), got {a.shape}"
            )
        out = self._batch.step(a)
        # The core never writes into arrays it handed out that are still held: pass them on as they are.
        obs, rewards = out["obs"], out["reward"]
        terminated, truncated = out["terminated"], out["truncated"]
        infos = self._infos(out, terminated | truncated)
        if self._view is not None:
            i = self.render_craft
            if out["reset"][i]:
                self._view.reset(self._batch.state[i], obs[i])
            else:
                self._view.record(self._batch.state[i], obs[i], float(rewards[i]))
            if self.render_mode == "human":
                self.render()
        return obs, rewards, terminated, truncated, infos

    def render(self) -> np.ndarray | None:
        """The side view of craft ``render_craft``: an (H, W, 3) uint8 array (``"rgb_array"``), or
        ``None`` (``"human"``: shown in the window)."""
        if self._view is None:
            gym.logger.warn(
                "You are calling render method without specifying any render mode. "
                "You can specify the render_mode at initialization, "
                f"e.g. WiseVectorEnv(render_mode={RENDER_MODES[1]!r}, render_craft=0)"
            )
            return None
        return self._view.renderer.render()

    # -- snapshots -------------------------------------------------------------------------------
    def snapshot(self, craft: list[int] | None = None) -> bytes:
        """The whole state of the craft ``craft`` (all if None) as versioned bytes."""
        if not self._started:
            raise _reset_needed(type(self).__name__)
        return self._batch.snapshot(craft=None if craft is None else [int(i) for i in craft])

    def restore(self, data: bytes, craft: list[int] | None = None) -> None:
        """Put a ``snapshot`` back: into the craft it was taken from, or into ``craft`` (as many
        indices as it holds, or any number for a one-craft snapshot, copied into each)."""
        self._batch.restore(data, craft=None if craft is None else [int(i) for i in craft])
        self._seeded = self._started = True

    def _infos(self, out: dict[str, np.ndarray], done: np.ndarray) -> dict[str, Any]:
        """Infos as Gymnasium's ``SyncVectorEnv`` of :class:`WiseEnv` would build them."""
        stepped = (
            ~out["reset"] if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.ones(self.num_envs, bool)
        )
        # The core never writes again into arrays still held, so the terms go out as views of
        # them (a column per term), the masks as rows of one new array.
        nt = len(self._term_keys)
        terms = out["terms"]
        masks = np.empty((nt + 1, self.num_envs), bool)
        masks[:nt] = stepped
        masks[nt] = True
        step_info: dict[str, Any] = {}
        for k, key in enumerate(self._term_keys):
            step_info[key] = terms[:, k]
            step_info["_" + key] = masks[k]
        step_info["potential"] = out["potential"]
        step_info["_potential"] = masks[nt]
        if done.any():
            ne = len(self._ep_keys)
            ended = np.empty((ne + 2, self.num_envs), bool)
            ended[:] = done
            idx = np.flatnonzero(done)
            episode = _rows_only(out["episode"], idx)
            step_info["is_success"] = out["success"] & done
            step_info["_is_success"] = ended[ne]
            step_info["reason"] = _rows_only(out["reason"], idx, np.int64)
            step_info["_reason"] = ended[ne + 1]
            for k, key in enumerate(self._ep_keys):
                step_info[key] = episode[:, k]
                step_info["_" + key] = ended[k]
        if self.autoreset_mode != AutoresetMode.SAME_STEP or not done.any():
            return step_info
        # SAME_STEP: the ended craft's step info moves into final_info; at top level they
        # carry their (empty) reset info.
        infos: dict[str, Any] = {}
        keep = ~done
        for key, value in step_info.items():
            if key.startswith("_") or key in ("is_success", "reason") or key.startswith("ep_"):
                continue
            if key == "potential":
                # Ended craft carry their reset info: the potential of the new start.
                infos[key] = value
                infos["_" + key] = np.ones(self.num_envs, bool)
            elif keep.any():
                kept = value.copy()
                kept[idx] = 0.0
                infos[key] = kept
                infos["_" + key] = keep & step_info["_" + key]
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in idx:
            final_obs[i] = out["final_obs"][i]
        final_info = {}
        for key, value in step_info.items():
            if key.startswith("_") or key == "potential":
                continue
            final_info[key] = _rows_only(value, idx)
            final_info["_" + key] = done.copy()
        final_info["potential"] = _rows_only(out["final_potential"], idx)
        final_info["_potential"] = done.copy()
        infos["final_obs"] = final_obs
        infos["_final_obs"] = done.copy()
        infos["final_info"] = final_info
        infos["_final_info"] = done.copy()
        return infos

    def close(self, **kwargs: Any) -> None:
        # getattr: Gymnasium's __del__ closes an env whose __init__ raised before _view was set.
        if getattr(self, "_view", None) is not None:
            self._view.renderer.close()
            self._view = None
        self._batch = None  # type: ignore[assignment]

    def __getstate__(self) -> dict[str, Any]:
        return {
            "num_envs": self.num_envs,
            "kwargs": self._config.kwargs,
            "autoreset_mode": self.autoreset_mode,
            "render_mode": self.render_mode,
            "render_craft": self.render_craft,
            **self._carried(),
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(
            num_envs=state["num_envs"],
            **state["kwargs"],
            autoreset_mode=state["autoreset_mode"],
            render_mode=state.get("render_mode"),
            render_craft=state.get("render_craft", 0),
        )
        self._carry_back(state)
