"""Score any controller the same way: N episodes on the batch engine from a fixed seed suite.

    python -m wise_gym.benchmark --task WiSE-GroundEffect-v0 --controller pid --episodes 256 --seed 10000
        [--csv FILE] [--markdown FILE] [--num-threads T] [--craft CRAFT] [--hydro METHOD]
        [--normalizer vecnormalize.pkl]

``--controller`` is a baseline (``pid``, ``lqr``, ``openloop``) or a stable-baselines3 model
(``path/to/model.zip``; ``--normalizer``, else a ``vecnormalize.pkl`` beside it, normalises the
observations). From Python, ``evaluate(task, controller, episodes, seed, normalizer=..., craft=...,
...)`` takes any callable mapping observations (N, 14) to actions (N, 2), or an SB3 model (with its
VecNormalize, or the one its env carries); environment arguments pass through to the environment
and to the baselines. Episode i runs with seed ``seed + i`` on craft i of one vector env,
so the numbers are the same on every run and machine.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from ._core import DEFAULTS, FAILURE_REASONS, HYDRO_METHODS
from .envs import TASKS, WiseVectorEnv

__all__ = [
    "Score",
    "SeaStateScore",
    "evaluate",
    "load_policy",
    "main",
    "sea_state_markdown",
    "sea_state_sweep",
]

#: Suite seeds used by the README table (training never uses seeds at or above 10 000).
EVALUATION_SEED = 10_000


@dataclass
class Score:
    """The harness figures for one controller on one task."""

    task: str
    controller: str
    episodes: int
    success_rate: float
    crash_rate: float
    liftoff_time_s: float
    liftoff_distance_m: float
    height_rmse_m: float
    pitch_rms_deg: float
    control_effort: float
    mean_return: float
    water_contact_rate: float
    #: Mean time with the hull in the water, s (from the start; the take-off v1's cost).
    wet_time_s: float = math.nan
    #: Mean time to success over the successful episodes, s (NaN if none succeeded).
    success_time_s: float = math.nan
    #: Landing: mean sink rate at touchdown, m/s, and mean pitch at touchdown, deg (NaN otherwise).
    touchdown_sink_ms: float = math.nan
    touchdown_pitch_deg: float = math.nan

    def row(self) -> dict[str, Any]:
        return asdict(self)


def _task_name(task: str) -> str:
    return TASKS.get(task, task)


def _load_normalizer(spec: Any) -> Any:
    """A VecNormalize (its observation statistics) from an object or a pickle path; None stays None."""
    if spec is None or hasattr(spec, "normalize_obs"):
        return spec
    import pickle

    path = Path(spec)
    if not path.is_file():
        raise FileNotFoundError(f"normalizer: no VecNormalize file {path}")
    with path.open("rb") as f:
        norm = pickle.load(f)
    if not hasattr(norm, "normalize_obs"):
        raise ValueError(f"normalizer: {path} does not hold a stable-baselines3 VecNormalize")
    return norm


class _SB3Policy:
    """An SB3 model as a callable on raw observations, with the observation normaliser it was
    trained with: ``normalizer`` (a VecNormalize or its pickle), else the one the model's own env
    carries (``model.get_vec_normalize_env()``), else ``vecnormalize.pkl`` beside a model file."""

    def __init__(self, model: Any, normalizer: Any = None) -> None:
        if isinstance(model, (str, Path)):
            model, beside = self._load(Path(model))
            normalizer = normalizer if normalizer is not None else beside
        self.model = model
        if normalizer is None and hasattr(model, "get_vec_normalize_env"):
            normalizer = model.get_vec_normalize_env()
        if normalizer is None and getattr(model, "trained_with_vecnormalize", False):
            raise ValueError(
                "normalizer: this model was trained on VecNormalize observations; pass normalizer= (its "
                "VecNormalize or vecnormalize.pkl), or score the model file with vecnormalize.pkl beside it"
            )
        self.normalizer = _load_normalizer(normalizer)

    @staticmethod
    def _load(path: Path) -> tuple[Any, Path | None]:
        from stable_baselines3 import PPO, SAC

        zip_path = path if path.suffix == ".zip" else path.with_suffix(".zip")
        if not zip_path.exists():
            raise FileNotFoundError(f"controller: no model file {zip_path}")
        last_error: Exception | None = None
        for algo in (PPO, SAC):
            try:
                model = algo.load(zip_path, device="cpu")
                break
            except Exception as e:  # noqa: BLE001 - try the next algorithm
                last_error = e
        else:
            raise ValueError(f"controller: {zip_path} is not a PPO or SAC model ({last_error})")
        stats = zip_path.parent / "vecnormalize.pkl"
        return model, stats if stats.exists() else None

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        action, _ = self.model.predict(np.asarray(obs, dtype=np.float32), deterministic=True)
        return action


def _baselines() -> tuple[str, ...]:
    from .controllers import BASELINES

    return BASELINES


def load_policy(
    spec: str, task: str, num_envs: int, normalizer: Any = None, **env_kwargs: Any
) -> Callable[[np.ndarray], np.ndarray]:
    """A baseline by name (for the craft, hydro method and step in ``env_kwargs``), or an SB3 model
    by path (with ``normalizer``, or the ``vecnormalize.pkl`` saved beside it)."""
    from .controllers import BASELINES, make_controller

    if spec in BASELINES:
        kwargs = {k: env_kwargs[k] for k in ("craft", "hydro") if env_kwargs.get(k) is not None}
        if "dt" in env_kwargs or "substeps" in env_kwargs:
            dt = env_kwargs.get("dt", DEFAULTS["dt"])
            kwargs["control_dt"] = dt * env_kwargs.get("substeps", DEFAULTS["substeps"])
        return make_controller(spec, _task_name(task), num_envs, **kwargs)
    return _SB3Policy(spec, normalizer)


def evaluate(
    task: str,
    controller: Any,
    episodes: int = 256,
    seed: int = EVALUATION_SEED,
    name: str | None = None,
    num_threads: int | None = None,
    progress: bool = False,
    normalizer: Any = None,
    **env_kwargs: Any,
) -> Score:
    """Run ``episodes`` episodes of ``task`` under ``controller`` (a callable, an SB3 model, or a
    name for ``load_policy``) and return the harness figures.

    ``normalizer`` (a VecNormalize or the path of its pickle) normalises the observations of an SB3
    model; without it, a model whose env was a VecNormalize uses that one, and a model file uses the
    ``vecnormalize.pkl`` beside it. ``env_kwargs`` (``craft``, ``hydro``, ``dt``, ``substeps``, and any
    other argument of ``WiseVectorEnv``) go to the environment, and to a baseline named by string.
    A ``normalizer`` for a controller that is not an SB3 model is refused."""
    if episodes < 1:
        raise ValueError(f"episodes: must be at least 1, got {episodes}")
    task_file = _task_name(task)
    label = name or (controller if isinstance(controller, str) else type(controller).__name__)
    is_model = hasattr(controller, "predict") or (
        isinstance(controller, (str, Path)) and str(controller) not in _baselines()
    )
    if normalizer is not None and not is_model:
        raise ValueError(f"normalizer: {label} is not a stable-baselines3 model; it takes raw observations")
    if isinstance(controller, (str, Path)):
        controller = load_policy(str(controller), task_file, episodes, normalizer=normalizer, **env_kwargs)
    elif hasattr(controller, "predict"):
        controller = _SB3Policy(controller, normalizer)
    env = WiseVectorEnv(
        num_envs=episodes,
        task=task_file,
        autoreset_mode=AutoresetMode.DISABLED,
        num_threads=num_threads,
        **env_kwargs,
    )
    obs, _ = env.reset(seed=seed)
    if hasattr(controller, "reset"):
        controller.reset(None)
    done = np.zeros(episodes, dtype=bool)
    stats = {
        k: np.full(episodes, np.nan)
        for k in (
            "success",
            "reason",
            "ret",
            "lt",
            "lx",
            "rmse",
            "pitch",
            "eff",
            "wet",
            "wet_s",
            "len",
            "td_sink",
            "td_pitch",
        )
    }
    max_steps = env._batch.max_episode_steps + 1
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=max_steps, desc=f"{label} on {task}", unit="step", leave=False)
    for _ in range(max_steps):
        obs, _, term, trunc, info = env.step(np.asarray(controller(obs), dtype=np.float32))
        ended = (term | trunc) & ~done
        if ended.any():
            stats["success"][ended] = info["is_success"][ended]
            stats["reason"][ended] = info["reason"][ended]
            for key, field in [
                ("ret", "ep_return"),
                ("lt", "ep_liftoff_time"),
                ("lx", "ep_liftoff_distance"),
                ("rmse", "ep_height_rmse"),
                ("pitch", "ep_pitch_rms_deg"),
                ("eff", "ep_control_effort"),
                ("wet", "ep_touched_water"),
                ("wet_s", "ep_wet_time"),
                ("len", "ep_length"),
                ("td_sink", "ep_touchdown_sink_rate"),
                ("td_pitch", "ep_touchdown_pitch_deg"),
            ]:
                stats[key][ended] = info[field][ended]
            done |= ended
        if bar is not None:
            bar.update(1)
        if done.all():
            break
    if bar is not None:
        bar.close()
    dt = env.control_dt
    env.close()

    def mean(x: np.ndarray) -> float:
        x = x[np.isfinite(x)]
        return float(x.mean()) if len(x) else float("nan")

    return Score(
        task=task,
        controller=str(label),
        episodes=episodes,
        success_rate=float(np.nansum(stats["success"]) / episodes),
        crash_rate=float(np.isin(stats["reason"], list(FAILURE_REASONS)).sum() / episodes),
        liftoff_time_s=mean(stats["lt"]),
        liftoff_distance_m=mean(stats["lx"]),
        height_rmse_m=mean(stats["rmse"]),
        pitch_rms_deg=mean(stats["pitch"]),
        control_effort=mean(stats["eff"]),
        mean_return=mean(stats["ret"]),
        water_contact_rate=float(np.nansum(stats["wet"]) / episodes),
        wet_time_s=mean(stats["wet_s"]),
        success_time_s=mean(np.where(stats["success"] == 1, stats["len"] * dt, np.nan)),
        touchdown_sink_ms=mean(stats["td_sink"]),
        touchdown_pitch_deg=mean(stats["td_pitch"]),
    )


COLUMNS = [
    ("controller", "controller", "{}"),
    ("task", "task", "{}"),
    ("episodes", "episodes", "{}"),
    ("success_rate", "success", "{:.1%}"),
    ("crash_rate", "crash", "{:.1%}"),
    ("liftoff_time_s", "lift-off (s)", "{:.1f}"),
    ("liftoff_distance_m", "lift-off (m)", "{:.0f}"),
    ("height_rmse_m", "height RMSE (m)", "{:.3f}"),
    ("pitch_rms_deg", "pitch RMS (deg)", "{:.2f}"),
    ("control_effort", "effort", "{:.4f}"),
    ("water_contact_rate", "touched water", "{:.1%}"),
    ("wet_time_s", "time on the water (s)", "{:.1f}"),
    ("success_time_s", "time to success (s)", "{:.1f}"),
    ("touchdown_sink_ms", "touchdown sink (m/s)", "{:.2f}"),
    ("mean_return", "mean return", "{:.1f}"),
]


def markdown(scores: list[Score]) -> str:
    head = "| " + " | ".join(label for _, label, _ in COLUMNS) + " |"
    rule = "|" + "---|" * len(COLUMNS)
    rows = []
    for s in scores:
        cells = []
        for key, _, fmt in COLUMNS:
            v = getattr(s, key)
            cells.append("-" if isinstance(v, float) and math.isnan(v) else fmt.format(v))
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join([head, rule, *rows])


#: The task's main error in the harness figures: a :class:`Score` field and its label.
MAIN_ERROR = {
    "ground_effect": ("height_rmse_m", "height RMSE (m)"),
    "takeoff": ("success_time_s", "time to success (s)"),
    "landing": ("touchdown_sink_ms", "touchdown sink (m/s)"),
}


@dataclass
class SeaStateScore:
    """A :class:`Score` of one controller on one task at one sea state (WMO code)."""

    sea_state: int
    score: Score

    def row(self) -> dict[str, Any]:
        return {"sea_state": self.sea_state, **self.score.row()}


def sea_state_sweep(
    tasks: list[str],
    controllers: list[str],
    sea_states: list[int],
    episodes: int = 128,
    seed: int = EVALUATION_SEED,
    num_threads: int | None = None,
    **env_kwargs: Any,
) -> list[SeaStateScore]:
    """Every controller on every task at every sea state: the task's own weather with only its sea
    state fixed (``sea_state=k``; the wind as the task draws it), on the same seeds."""
    return [
        SeaStateScore(k, evaluate(t, c, episodes, seed, num_threads=num_threads, sea_state=k, **env_kwargs))
        for t in tasks
        for c in controllers
        for k in sea_states
    ]


def sea_state_markdown(rows: list[SeaStateScore]) -> str:
    """Success, crash rate and the task's main error per sea state, one row per task and controller."""
    from ._core import task_config

    codes = sorted({r.sea_state for r in rows})
    head = "| task | controller | " + " | ".join(f"SS {k}" for k in codes) + " |"
    lines = [head, "|---|---|" + "---|" * len(codes)]
    seen: dict[tuple[str, str], dict[int, Score]] = {}
    for r in rows:
        seen.setdefault((r.score.task, r.score.controller), {})[r.sea_state] = r.score
    for (task, controller), by_code in seen.items():
        key, label = MAIN_ERROR[task_config(_task_name(task))["kind"]]
        cells = []
        for k in codes:
            sc = by_code.get(k)
            if sc is None:
                cells.append("")
                continue
            err = getattr(sc, key)
            err_text = "-" if math.isnan(err) else f"{err:.3g}"
            cells.append(f"{sc.success_rate:.0%} ({sc.crash_rate:.0%} crash; {err_text})")
        lines.append(f"| {task} | {controller} ({label}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m wise_gym.benchmark", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--task",
        required=True,
        help="task id (e.g. WiSE-TakeOff-v1, WiSE-GroundEffectRough-v0: wise_gym.TASKS), name or .toml path",
    )
    p.add_argument("--controller", required=True, action="append", help="pid, lqr, openloop or model.zip")
    p.add_argument("--episodes", type=int, default=256)
    p.add_argument("--seed", type=int, default=EVALUATION_SEED)
    p.add_argument("--num-threads", type=int, default=None)
    p.add_argument("--csv", type=Path)
    p.add_argument("--markdown", type=Path)
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--craft", help="craft preset or .toml path (default: the task's default craft)")
    p.add_argument("--hydro", choices=HYDRO_METHODS, help="hydro method (default: the core's)")
    p.add_argument(
        "--normalizer", type=Path, help="VecNormalize pickle for the models (default: beside each)"
    )
    args = p.parse_args(argv)
    env_kwargs = {k: v for k, v in (("craft", args.craft), ("hydro", args.hydro)) if v is not None}
    scores = [
        evaluate(
            args.task,
            c,
            args.episodes,
            args.seed,
            num_threads=args.num_threads,
            progress=not args.no_progress,
            normalizer=args.normalizer if c not in _baselines() else None,
            **env_kwargs,
        )
        for c in args.controller
    ]
    table = markdown(scores)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    if args.csv:
        with args.csv.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(scores[0].row()))
            w.writeheader()
            for s in scores:
                w.writerow(s.row())
    return 0


if __name__ == "__main__":
    sys.exit(main())
