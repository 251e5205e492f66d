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

from ._core import OBS_CLIP, TaskBatch

__all__ = ["TASKS", "RENDER_MODES", "WiseEnv", "WiseVectorEnv", "observation_space", "action_space"]

#: Task ids and the task file each one runs.
TASKS = {"WiSE-TakeOff-v0": "takeoff", "WiSE-GroundEffect-v0": "ground_effect"}

#: Render modes of both environments (``wise_gym.rendering``, pygame).
RENDER_MODES = ("human", "rgb_array")

#: Observations are clipped to this magnitude by the core.
OBS_BOUND = float(OBS_CLIP)

_MODES = {
    AutoresetMode.NEXT_STEP: "next_step",
    AutoresetMode.SAME_STEP: "same_step",
    AutoresetMode.DISABLED: "disabled",
}


def observation_space(dim: int) -> spaces.Box:
    """The observation space of one craft: float32, each entry a scaled physical quantity."""
    return spaces.Box(-OBS_BOUND, OBS_BOUND, shape=(dim,), dtype=np.float32)


def action_space() -> spaces.Box:
    """The action space of one craft: throttle and elevator, each in [-1, 1]."""
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


def _entropy_seeds(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.integers(0, 2**63 - 1, size=n, dtype=np.uint64)


def _check_render_mode(render_mode: str | None) -> None:
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode: {render_mode!r} is not one of {list(RENDER_MODES)}")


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
    if isinstance(value, AutoresetMode):
        return value
    for mode, name in _MODES.items():
        if value in (name, mode.value, mode.name):
            return mode
    raise ValueError(f"autoreset_mode: unknown mode {value!r} (expected one of {[m.name for m in _MODES]})")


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
    ) -> None:
        self.kwargs = {
            "task": task,
            "craft": craft,
            "hydro": hydro,
            "dt": dt,
            "substeps": substeps,
            "num_threads": num_threads,
        }

    def batch(self, num_envs: int, autoreset_mode: str) -> TaskBatch:
        """The core's task batch for this configuration."""
        return TaskBatch(num_envs=num_envs, autoreset_mode=autoreset_mode, **self.kwargs)


class WiseEnv(gym.Env):
    """One WiSE craft as a Gymnasium environment (see the task tables in the README).

    Args:
        task: ``"takeoff"``, ``"ground_effect"`` or a path to a task ``.toml`` file.
        craft: a craft preset (``"wise18"``) or a path to a craft ``.toml`` file.
        hydro: ``"planing"`` (default) or ``"hydrostatic"``.
        dt: physics step, s (default 0.025, from the step study).
        substeps: physics steps per control step (default 2: 20 Hz control).
        num_threads: threads of the engine's pool (irrelevant for one craft; default 1).
        render_mode: ``None`` (default: nothing is drawn, no per-step cost), ``"rgb_array"``
            (``render()`` returns the side view as an (400, 600, 3) uint8 array) or ``"human"``
            (a pygame window, drawn at every step and reset at the control rate).
    """

    metadata: dict[str, Any] = {"render_modes": list(RENDER_MODES), "render_fps": 20}

    def __init__(
        self,
        task: str = "takeoff",
        craft: str = "wise18",
        hydro: str = "planing",
        dt: float = 0.025,
        substeps: int = 2,
        num_threads: int | None = 1,
        render_mode: str | None = None,
    ) -> None:
        _check_render_mode(render_mode)
        self._config = _Config(task, craft, hydro, dt, substeps, num_threads)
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
        self._view: _View | None = None
        if render_mode is not None:
            self._view = _View(self._batch, craft, hydro, render_mode, f"wise-gym: {task} ({hydro})")

    # -- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if seed is not None:
            seeds = np.array([seed], dtype=np.uint64)
        elif not self._seeded:
            seeds = _entropy_seeds(self.np_random, 1)
        else:
            seeds = None
        self._seeded = True
        out = self._batch.reset(seeds=seeds)
        if self._view is not None:
            self._view.reset(self._batch.states()[0], out["obs"][0])
            if self.render_mode == "human":
                self.render()
        return out["obs"][0].copy(), {"potential": float(out["potential"][0])}

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(1, 2)
        out = self._batch.step(a)
        terminated = bool(out["terminated"][0])
        truncated = bool(out["truncated"][0])
        info = _single_info(self._batch, out, 0, terminated or truncated)
        if self._view is not None:
            self._view.record(self._batch.states()[0], out["obs"][0], float(out["reward"][0]))
            if self.render_mode == "human":
                self.render()
        return out["obs"][0].copy(), float(out["reward"][0]), terminated, truncated, info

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
        if self._view is not None:
            self._view.renderer.close()
        super().close()

    # -- extras ----------------------------------------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """The physical state (8,) of the craft: x, h, u, w, theta, q, throttle, elevator."""
        return self._batch.states()[0]

    @property
    def obs_names(self) -> list[str]:
        return list(self._batch.obs_names)

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._config.kwargs, "render_mode": self.render_mode}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"], render_mode=state["render_mode"])


def _single_info(batch: TaskBatch, out: dict[str, np.ndarray], i: int, done: bool) -> dict[str, Any]:
    info: dict[str, Any] = {f"reward_{n}": float(out["terms"][i, k]) for k, n in enumerate(batch.term_names)}
    info["potential"] = float(out["potential"][i])
    if done:
        info["is_success"] = bool(out["success"][i])
        info["reason"] = int(out["reason"][i])
        for k, n in enumerate(batch.episode_names):
            info[f"ep_{n}"] = float(out["episode"][i, k])
    return info


class WiseVectorEnv(gym.vector.VectorEnv):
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
        craft: str = "wise18",
        hydro: str = "planing",
        dt: float = 0.025,
        substeps: int = 2,
        num_threads: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        render_craft: int = 0,
    ) -> None:
        mode = _mode(autoreset_mode)
        _check_render_mode(render_mode)
        if not isinstance(render_craft, (int, np.integer)) or not 0 <= render_craft < num_envs:
            raise ValueError(f"render_craft: {render_craft!r} is not a craft index in [0, {num_envs})")
        self._config = _Config(task, craft, hydro, dt, substeps, num_threads)
        self._batch = self._config.batch(num_envs, _MODES[mode])
        self.num_envs = num_envs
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
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._seeded = False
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
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({self.num_envs},)")
        if isinstance(seed, int):
            super().reset(seed=seed)
            self._seeded = True
            out = self._batch.reset(seeds=np.arange(seed, seed + self.num_envs, dtype=np.uint64), mask=mask)
        elif seed is not None:
            if len(seed) != self.num_envs:
                raise ValueError(
                    f"seed: a list of seeds must have num_envs={self.num_envs} entries, got {len(seed)}"
                )
            given = np.array([s is not None for s in seed])
            values = np.array([0 if s is None else s for s in seed], dtype=np.uint64)
            base = np.ones(self.num_envs, bool) if mask is None else mask
            if not self._seeded:
                # Craft without a seed of their own start from fresh entropy, as in Gymnasium.
                values[~given] = _entropy_seeds(self.np_random, int((~given).sum()))
                given[:] = True
            self._seeded = True
            if (base & given).any():
                out = self._batch.reset(seeds=values, mask=base & given)
            if (base & ~given).any():
                out = self._batch.reset(seeds=None, mask=base & ~given)
        else:
            seeds = None if self._seeded else _entropy_seeds(self.np_random, self.num_envs)
            self._seeded = True
            out = self._batch.reset(seeds=seeds, mask=mask)
        obs = out["obs"].copy()
        reset = out["reset"].copy() if mask is None else mask.copy()
        if self._view is not None and (mask is None or mask[self.render_craft]):
            i = self.render_craft
            self._view.reset(self._batch.states()[i], obs[i])
            if self.render_mode == "human":
                self.render()
        return obs, {"potential": np.where(reset, out["potential"], 0.0), "_potential": reset}

    def step(self, actions):
        out = self._batch.step(np.asarray(actions, dtype=np.float32))
        obs = out["obs"].copy()
        rewards = out["reward"].copy()
        terminated = out["terminated"].copy()
        truncated = out["truncated"].copy()
        infos = self._infos(out, terminated | truncated)
        if self._view is not None:
            i = self.render_craft
            if out["reset"][i]:
                self._view.reset(self._batch.states()[i], obs[i])
            else:
                self._view.record(self._batch.states()[i], obs[i], float(rewards[i]))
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

    def _infos(self, out: dict[str, np.ndarray], done: np.ndarray) -> dict[str, Any]:
        """Infos as Gymnasium's ``SyncVectorEnv`` of :class:`WiseEnv` would build them."""
        stepped = (
            ~out["reset"] if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.ones(self.num_envs, bool)
        )
        step_info: dict[str, Any] = {}
        for k, key in enumerate(self._term_keys):
            step_info[key] = out["terms"][:, k].copy()
            step_info["_" + key] = stepped.copy()
        step_info["potential"] = out["potential"].copy()
        step_info["_potential"] = np.ones(self.num_envs, bool)
        if done.any():
            step_info["is_success"] = out["success"] & done
            step_info["_is_success"] = done.copy()
            step_info["reason"] = np.where(done, out["reason"], 0).astype(np.int64)
            step_info["_reason"] = done.copy()
            for k, key in enumerate(self._ep_keys):
                step_info[key] = np.where(done, out["episode"][:, k], 0.0)
                step_info["_" + key] = done.copy()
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
                infos[key] = np.where(keep, value, 0.0)
                infos["_" + key] = keep & step_info["_" + key]
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in np.flatnonzero(done):
            final_obs[i] = out["final_obs"][i].copy()
        final_info = {}
        for key, value in step_info.items():
            if key.startswith("_") or key == "potential":
                continue
            final_info[key] = np.where(done, value, np.zeros_like(value))
            final_info["_" + key] = done.copy()
        final_info["potential"] = np.where(done, out["final_potential"], 0.0)
        final_info["_potential"] = done.copy()
        infos["final_obs"] = final_obs
        infos["_final_obs"] = done.copy()
        infos["final_info"] = final_info
        infos["_final_info"] = done.copy()
        return infos

    def close(self, **kwargs: Any) -> None:
        if self._view is not None:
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
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(
            num_envs=state["num_envs"],
            **state["kwargs"],
            autoreset_mode=state["autoreset_mode"],
            render_mode=state.get("render_mode"),
            render_craft=state.get("render_craft", 0),
        )
