"""A stable-baselines3 ``VecEnv`` on the Rust batch engine (SB3 does not take Gymnasium vector envs).

``WiseVecEnv(task=..., num_envs=N)`` steps N craft in one call with SB3's conventions: ``reset()``
returns observations only (infos in ``reset_infos``), same-step autoreset, each info with
``terminal_observation`` and ``"TimeLimit.truncated"`` when its episode ends. ``VecMonitor`` and
``VecNormalize`` work on top of it.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator, MutableMapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from ._core import DEFAULTS
from .envs import (
    RENDER_MODES,
    TASKS,
    _check_render_mode,
    _Config,
    _entropy_seeds,
    _overrides,
    _View,
    action_space,
    observation_space,
    seed_list,
)
from .errors import InvalidArgumentError

__all__ = ["WiseVecEnv"]


class _InfoKeys:
    """The keys of a craft's step info, in the order of ``wise_gym.envs.WiseEnv``'s infos."""

    def __init__(self, term_names: Sequence[str], episode_names: Sequence[str]) -> None:
        self.terms = {f"reward_{n}": k for k, n in enumerate(term_names)}
        self.episode = {f"ep_{n}": k for k, n in enumerate(episode_names)}
        self.running = [*self.terms, "potential", "TimeLimit.truncated"]
        self.ended = [*self.running[:-1], "is_success", "reason", *self.episode, "TimeLimit.truncated"]
        self.ended.append("terminal_observation")
        self.running_set = frozenset(self.running)
        self.ended_set = frozenset(self.ended)


class _StepArrays:
    """The arrays of one step (the core's, never written again while held: nothing to copy)."""

    def __init__(self, out: dict[str, np.ndarray], dones: np.ndarray, keys: _InfoKeys) -> None:
        self.keys = keys
        self.dones = dones
        self.terms = out["terms"]
        self.potential = out["potential"]
        self.time_limit = out["truncated"] & ~out["terminated"]
        if dones.any():
            self.success = out["success"]
            self.reason = out["reason"]
            self.episode = out["episode"]
            self.final_obs = out["final_obs"]

    def value(self, i: int, key: str) -> Any:
        k = self.keys
        if key in k.terms:
            return float(self.terms[i, k.terms[key]])
        if key == "potential":
            return float(self.potential[i])
        if key == "TimeLimit.truncated":
            return bool(self.time_limit[i])
        if not self.dones[i]:
            raise KeyError(key)
        if key in k.episode:
            return float(self.episode[i, k.episode[key]])
        if key == "is_success":
            return bool(self.success[i])
        if key == "reason":
            return int(self.reason[i])
        if key == "terminal_observation":
            return self.final_obs[i].copy()
        raise KeyError(key)


class _Info(MutableMapping):
    """One craft's step info as SB3 expects it (``terminal_observation``, ``TimeLimit.truncated``,
    the reward terms, the episode summary at an end), built from the step's arrays on access; keys
    set by wrappers (``episode`` by ``VecMonitor``, a normalised ``terminal_observation`` by
    ``VecNormalize``) are kept as given."""

    __slots__ = ("_gen", "_i", "_set", "_deleted")

    def __init__(self, gen: _Generation, i: int) -> None:
        self._gen, self._i = gen, i
        self._set: dict[str, Any] | None = None
        self._deleted: set[str] | None = None

    def _base(self) -> frozenset[str]:
        step = self._gen.step
        return step.keys.ended_set if step.dones[self._i] else step.keys.running_set

    def _base_keys(self) -> list[str]:
        step = self._gen.step
        return step.keys.ended if step.dones[self._i] else step.keys.running

    def get(self, key: str, default: Any = None) -> Any:
        if self._set is not None and key in self._set:
            return self._set[key]
        if key not in self._base() or (self._deleted is not None and key in self._deleted):
            return default
        return self._gen.step.value(self._i, key)

    def __getitem__(self, key: str) -> Any:
        missing = _MISSING
        value = self.get(key, missing)
        if value is missing:
            raise KeyError(key)
        return value

    def __setitem__(self, key: str, value: Any) -> None:
        if self._deleted is not None:
            self._deleted.discard(key)
        if self._set is None:
            self._set = {}
            self._gen.written.append(self)
        self._set[key] = value

    def __delitem__(self, key: str) -> None:
        if key not in self:
            raise KeyError(key)
        if self._set is not None:
            self._set.pop(key, None)
        if self._deleted is None:
            self._deleted = set()
            self._gen.written.append(self)
        self._deleted.add(key)

    def __iter__(self) -> Iterator[str]:
        own = self._set or {}
        gone = self._deleted or set()
        yield from (k for k in self._base_keys() if k not in gone and k not in own)
        yield from own

    def __len__(self) -> int:
        return sum(1 for _ in self)

    def __contains__(self, key: object) -> bool:
        return self.get(key, _MISSING) is not _MISSING  # type: ignore[arg-type]

    def copy(self) -> dict[str, Any]:
        """A plain dict of every entry."""
        return dict(self.items())

    def __reduce__(self) -> tuple[type, tuple[dict[str, Any]]]:
        # Pickled and deep-copied as the plain dict of its entries, not with its generation.
        return (dict, (self.copy(),))

    def __repr__(self) -> str:
        return repr(self.copy())


_MISSING = object()


class _Generation:
    """The N infos of one step, as handed out, and the step they read from."""

    __slots__ = ("step", "infos", "written", "unheld")

    def __init__(self, n: int) -> None:
        self.step: _StepArrays | None = None
        self.infos = [_Info(self, i) for i in range(n)]
        #: Infos a wrapper wrote a key into or deleted one from.
        self.written: list[_Info] = []
        #: The reference count of an info that only this generation holds.
        self.unheld = max(map(sys.getrefcount, self.infos), default=0)

    def held(self) -> bool:
        """Whether anything outside holds one of its infos (a list of them, or one alone)."""
        return max(map(sys.getrefcount, self.infos), default=0) > self.unheld

    def renew(self, step: _StepArrays) -> list[_Info]:
        """Its infos, now reading from ``step`` with nothing a wrapper wrote, in a new list."""
        for info in self.written:
            info._set = info._deleted = None
        self.written.clear()
        self.step = step
        return list(self.infos)


class _InfoPool:
    """Per-craft info objects reused from step to step, never while anyone holds one.

    Making N objects costs more than the step of N craft in flight, and SB3 reads a few keys
    of a few infos per step: so the infos of a step are those of an earlier one whose infos
    nobody holds any more (checked by reference count, as the core's output arrays are), made
    to read from the new step's arrays. A held info (or list of them) is never touched: when
    every generation is held, a new one takes the place of the oldest, which stays its holder's.
    """

    GENERATIONS = 3

    def __init__(self, n: int) -> None:
        self.n = n
        self.generations: list[_Generation] = []
        self.free: int | None = None

    def release(self) -> None:
        """Before a step: let go of the arrays of the generations nobody holds, so that the core
        can write the step into them, and keep the first of them for ``infos``."""
        self.free = None
        for k, gen in enumerate(self.generations):
            if not gen.held():
                gen.step = None
                if self.free is None:
                    self.free = k

    def infos(self, step: _StepArrays) -> list[_Info]:
        """The infos of ``step``: a free generation's (see ``release``), or a new one."""
        gens = self.generations
        if self.free is None:
            if len(gens) == self.GENERATIONS:
                gens.pop(0)
            gen = _Generation(self.n)
        else:
            gen = gens.pop(self.free)
            self.free = None
        gens.append(gen)  # the one in use goes last, so the oldest is the first to go
        return gen.renew(step)


class WiseVecEnv(VecEnv):
    """N WiSE craft as an SB3 ``VecEnv``.

    Args:
        task: a task id (``"WiSE-TakeOff-v1"``, ``"WiSE-GroundEffectRough-v0"``, ...), a task name
            (``"takeoff_v1"``, ``"ground_effect_rough"``, ...: ``wise_gym._core.TASKS``) or a ``.toml`` path.
        num_envs, craft, hydro, dt, substeps, num_threads: as for ``wise_gym.envs.WiseVectorEnv``.
        render_mode: ``None`` (default), ``"rgb_array"`` (``render()`` returns the frame of craft
            ``render_craft``: what SB3's ``VecVideoRecorder`` records) or ``"human"``.
        render_craft: the craft drawn (default 0).
        sea, sea_state, wind: the weather, as for ``wise_gym.envs.WiseEnv``.
        randomize: the craft's variation ranges, as for ``wise_gym.envs.WiseEnv``.
        precision: the kernel's precision (``"f64"``, the default, or ``"f32"``), as for
            ``wise_gym.envs.WiseEnv``.
    """

    def __init__(
        self,
        task: str = "takeoff",
        num_envs: int = 1,
        craft: str = DEFAULTS["craft"],
        hydro: str = DEFAULTS["hydro"],
        dt: float = DEFAULTS["dt"],
        substeps: int = DEFAULTS["substeps"],
        num_threads: int | None = None,
        render_mode: str | None = None,
        render_craft: int = 0,
        sea: dict[str, Any] | None = None,
        sea_state: int | list[int] | None = None,
        wind: float | list[float] | dict[str, Any] | None = None,
        randomize: dict[str, Any] | bool | None = None,
        precision: str | None = None,
    ) -> None:
        _check_render_mode(render_mode)
        task_file = TASKS.get(task, task)
        overrides = _overrides(sea, sea_state, wind, randomize, precision)
        self._config = _Config(task_file, craft, hydro, dt, substeps, num_threads, overrides)
        self._batch = self._config.batch(num_envs, "same_step")
        if not 0 <= int(render_craft) < num_envs:
            raise InvalidArgumentError(
                f"invalid argument `render_craft`: {render_craft!r} is not a craft index in [0, {num_envs})"
            )
        self.render_mode = render_mode  # read by VecEnv.__init__ through get_attr
        super().__init__(num_envs, observation_space(len(self._batch.obs_names)), action_space())
        self.render_craft = int(render_craft)
        self._actions: np.ndarray | None = None
        self._keys = _InfoKeys(self._batch.term_names, self._batch.episode_names)
        self._info_pool = _InfoPool(num_envs)
        self._rng = np.random.default_rng()
        self._seeded = False
        self.metadata = {
            "render_modes": list(RENDER_MODES),
            "render_fps": round(1.0 / self._batch.control_dt),
        }
        self._view: _View | None = None
        if render_mode is not None:
            title = f"wise-gym: {task_file} ({hydro}), craft {self.render_craft} of {num_envs}"
            self._view = _View(self._batch, craft, hydro, render_mode, title)

    # -- VecEnv API ------------------------------------------------------------------------------
    def reset(self) -> np.ndarray:
        seeds: list[int | None] | None = (
            list(self._seeds) if any(s is not None for s in self._seeds) else None
        )
        if not self._seeded:
            fresh = iter(_entropy_seeds(self._rng, self.num_envs))
            seeds = [next(fresh) if s is None else s for s in (seeds or [None] * self.num_envs)]
        self._seeded = True
        self._actions = None
        out = self._batch.reset(seeds=seeds)
        if self._view is not None:
            self._view.reset(self._batch.state[self.render_craft], out["obs"][self.render_craft])
        self.reset_infos = [{} for _ in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return out["obs"]

    def step_async(self, actions: np.ndarray) -> None:
        a = np.asarray(actions, dtype=np.float32)
        if a.shape != (self.num_envs, 2):
            # Never reshape: (2, N) or (2N,) would silently give craft each other's commands.
            raise InvalidArgumentError(
                f"invalid argument `actions`: expected shape ({self.num_envs}, 2), got {a.shape}"
            )
        self._actions = a

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        # Taken before stepping: actions of a step that fails are not reused by the next one.
        actions, self._actions = self._actions, None
        self._info_pool.release()
        out = self._batch.step(actions)
        dones = out["terminated"] | out["truncated"]
        # The step's arrays, shared by every craft's info, which reads its entries from them
        # only when asked (SB3 reads a few keys of a few infos per step).
        infos = self._info_pool.infos(_StepArrays(out, dones, self._keys))
        for i in np.flatnonzero(dones):
            self.reset_infos[i] = {}
        if self._view is not None:
            i = self.render_craft
            if out["reset"][i]:
                self._view.reset(self._batch.state[i], out["obs"][i])
            else:
                self._view.record(self._batch.state[i], out["obs"][i], float(out["reward"][i]))
            if self.render_mode == "human":
                self.render()
        return out["obs"], out["reward"].astype(np.float32), dones, infos

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """The side view of craft ``render_craft`` (``"rgb_array"``: an (H, W, 3) uint8 array)."""
        if mode is not None and mode != self.render_mode:
            raise InvalidArgumentError(
                f"invalid argument `mode`: {mode!r}; this env renders {self.render_mode!r} (set at creation)"
            )
        if self._view is None:
            return None
        return self._view.renderer.render()

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [self.render()]

    def close(self) -> None:
        if self._view is not None:
            self._view.renderer.close()
            self._view = None
        self._batch = None  # type: ignore[assignment]

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next ``reset``: craft i gets ``seed + i`` (``seed`` drawn if None)."""
        if seed is None:
            seed = int(self._rng.integers(0, 2**31 - 1))
        self._seeds = seed_list(seed, self.num_envs)
        return self._seeds

    # The craft are not separate Python objects: attributes are those of the vector env,
    # the same for every index.
    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        value = getattr(self, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        if list(self._get_indices(indices)) != list(range(self.num_envs)):
            raise ValueError(
                f"set_attr: {attr_name!r} is shared by all craft; it can only be set for all indices"
            )
        setattr(self, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        # One batch: the method runs once for all indices (every craft shares it).
        method = getattr(self, method_name)
        result = method(*method_args, **method_kwargs)
        return [result for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: Any = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def _get_indices(self, indices: Any) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    # -- extras ----------------------------------------------------------------------------------
    @property
    def task(self) -> str:
        return self._config.kwargs["task"]

    @property
    def obs_names(self) -> list[str]:
        return list(self._batch.obs_names)

    def set_start(self, start: dict[str, Any] | None = None) -> None:
        """The start distribution of every reset from now on (a curriculum; None: the task file's).
        ``env_method("set_start", {...})`` reaches it through SB3's wrappers."""
        self._batch.set_start(start)

    @property
    def start(self) -> dict[str, Any]:
        """The start distribution in force."""
        return self._batch.start

    def snapshot(self, craft: list[int] | None = None) -> bytes:
        """The whole state of the craft ``craft`` (all if None) as versioned bytes."""
        return self._batch.snapshot(craft=None if craft is None else [int(i) for i in craft])

    def restore(self, data: bytes, craft: list[int] | None = None) -> None:
        """Put a ``snapshot`` back (see ``wise_gym.envs.WiseVectorEnv.restore``)."""
        self._batch.restore(data, craft=None if craft is None else [int(i) for i in craft])
        self._seeded = True

    def __getstate__(self) -> dict[str, Any]:
        return {
            "num_envs": self.num_envs,
            "kwargs": self._config.kwargs,
            "render_mode": self.render_mode,
            "render_craft": self.render_craft,
            "snapshot": self._batch.snapshot() if self._seeded else None,
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(
            num_envs=state["num_envs"],
            **state["kwargs"],
            render_mode=state.get("render_mode"),
            render_craft=state.get("render_craft", 0),
        )
        if state.get("snapshot") is not None:
            self.restore(state["snapshot"])
