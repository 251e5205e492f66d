"""Score any controller the same way: N episodes on the batch engine from a fixed seed suite.

    python -m wise_gym.benchmark --task WiSE-GroundEffect-v0 --controller pid --episodes 256 --seed 10000
        [--csv FILE] [--markdown FILE] [--rows FILE.parquet|FILE.csv] [--num-threads T] [--hydro METHOD]
        [--craft CRAFT ...] [--sea-state K ...] [--normalizer vecnormalize.pkl]
        [--ray [ADDRESS] [--chunk-size N] [--ray-cpus N] [--max-retries N]]

``--controller`` is a baseline (``pid``, ``lqr``, ``openloop``, ``mppi``, ``mppi-nominal``), a
stable-baselines3 model (``path/to/model.zip``; ``--normalizer``, else a ``vecnormalize.pkl`` beside
it, normalises the observations), or a user's controller by dotted path (``package.module:Class``)
or entry point (the protocol: ``wise_gym.controllers.plugin``). ``--suite standard-v1`` runs a
versioned suite (``wise_gym.suite``) and writes its leaderboard, CSVs and plots. From Python,
``evaluate(task, controller, episodes, seed, normalizer=..., craft=..., ...)`` takes any callable
mapping observations (N, 14) to actions (N, 2), or an SB3 model (with its VecNormalize, or the one
its env carries); environment arguments pass through to the environment and to the baselines.
Episode i runs with seed ``seed + i`` on craft i of one vector env, so the numbers are the same on
every run and machine.

Repeating ``--task``, ``--controller``, ``--craft`` or ``--sea-state`` sweeps the grid of them
(:func:`sweep`), one table row per cell; ``--rows`` writes one line per episode. ``--ray`` runs the
same episodes in chunks as Ray tasks (``wise_gym.distributed``) and prints the same table.
"""

from __future__ import annotations

import argparse
import csv
import functools
import math
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from ._core import DEFAULTS, FAILURE_REASONS, HYDRO_METHODS
from .envs import TASKS, WiseVectorEnv

__all__ = [
    "Cell",
    "CellScore",
    "Score",
    "SeaStateScore",
    "SweepResult",
    "episode_rows",
    "evaluate",
    "grid",
    "load_policy",
    "main",
    "merge_rows",
    "score",
    "sea_state_markdown",
    "sea_state_sweep",
    "sweep",
    "write_rows",
]

#: Suite seeds used by the README table (training never uses seeds at or above 10 000).
EVALUATION_SEED = 10_000
#: Validation seeds: training's periodic evaluation and the choice among runs (5000 .. 9999).
VALIDATION_SEED = 5_000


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
    from .controllers import BASELINES, MODEL_BASED

    return BASELINES + tuple(MODEL_BASED)


def _is_named(spec: Any) -> bool:
    """Whether ``spec`` names a controller that is not a model file: a baseline or a user's
    controller (``wise_gym.controllers.plugin``)."""
    from .controllers.plugin import is_plugin_spec

    return isinstance(spec, (str, Path)) and (str(spec) in _baselines() or is_plugin_spec(str(spec)))


class _OnEnv:
    """A controller built once the environment it controls exists (``episode_rows``): ``build``
    takes that environment and returns the controller."""

    def __init__(self, build: Callable[[Any], Any]) -> None:
        self.build = build


def load_policy(spec: str, task: str, num_envs: int, normalizer: Any = None, **env_kwargs: Any) -> Any:
    """A baseline by name (for the craft, hydro method and step in ``env_kwargs``; a model-based one,
    ``mppi`` or ``mppi-nominal``, is built on the environment by :func:`episode_rows`), a user's
    controller by dotted path or entry point (``wise_gym.controllers.plugin``, also built there), or
    an SB3 model by path (with ``normalizer``, or the ``vecnormalize.pkl`` saved beside it)."""
    from .controllers import BASELINES, MODEL_BASED, make_controller, make_model_based
    from .controllers.plugin import Plugin, is_plugin_spec

    if spec in MODEL_BASED:
        return _OnEnv(functools.partial(make_model_based, spec))
    if spec in BASELINES:
        kwargs = {k: env_kwargs[k] for k in ("craft", "hydro") if env_kwargs.get(k) is not None}
        if "dt" in env_kwargs or "substeps" in env_kwargs:
            dt = env_kwargs.get("dt", DEFAULTS["dt"])
            kwargs["control_dt"] = dt * env_kwargs.get("substeps", DEFAULTS["substeps"])
        return make_controller(spec, _task_name(task), num_envs, **kwargs)
    if is_plugin_spec(spec):
        plugin = Plugin(spec)  # resolved now: a bad name fails before any episode runs
        return _OnEnv(lambda env: plugin.build(num_envs, _task_name(task), env.control_dt, env, **env_kwargs))
    return _SB3Policy(spec, normalizer)


#: Per-episode columns of :func:`episode_rows` read from the episode's end info: column, info key.
EPISODE_FIELDS = (
    ("success", "is_success"),
    ("reason", "reason"),
    ("return", "ep_return"),
    ("length", "ep_length"),
    ("liftoff_time_s", "ep_liftoff_time"),
    ("liftoff_distance_m", "ep_liftoff_distance"),
    ("height_rmse_m", "ep_height_rmse"),
    ("pitch_rms_deg", "ep_pitch_rms_deg"),
    ("control_effort", "ep_control_effort"),
    ("touched_water", "ep_touched_water"),
    ("wet_time_s", "ep_wet_time"),
    ("touchdown_sink_ms", "ep_touchdown_sink_rate"),
    ("touchdown_pitch_deg", "ep_touchdown_pitch_deg"),
)


def controller_label(controller: Any, name: str | None = None) -> str:
    """The name a controller is reported under: ``name``, else the string or path that named it,
    else its type's name."""
    if name is not None:
        return str(name)
    if isinstance(controller, (str, Path)):
        return str(controller)
    return type(controller).__name__


def _policy(
    task_file: str, controller: Any, episodes: int, label: str, normalizer: Any, env_kwargs: dict[str, Any]
) -> Callable[[np.ndarray], np.ndarray]:
    """The callable that flies ``episodes`` craft: a baseline or model by name, an SB3 model with its
    normaliser, or the callable itself."""
    is_model = hasattr(controller, "predict") or (
        isinstance(controller, (str, Path)) and not _is_named(controller)
    )
    if normalizer is not None and not is_model:
        raise ValueError(f"normalizer: {label} is not a stable-baselines3 model; it takes raw observations")
    if isinstance(controller, (str, Path)):
        return load_policy(str(controller), task_file, episodes, normalizer=normalizer, **env_kwargs)
    if hasattr(controller, "predict"):
        return _SB3Policy(controller, normalizer)
    if not callable(controller):
        raise ValueError(f"controller: {label} is neither a name, a model nor a callable on observations")
    return controller


def episode_rows(
    task: str,
    controller: Any,
    episodes: int = 256,
    seed: int = EVALUATION_SEED,
    first: int = 0,
    name: str | None = None,
    num_threads: int | None = None,
    progress: bool = False,
    normalizer: Any = None,
    **env_kwargs: Any,
) -> dict[str, np.ndarray]:
    """Run episodes ``first`` .. ``first + episodes - 1`` of the suite that starts at ``seed`` (episode i
    on seed ``seed + i``), all in one vector env, and return one row per episode: a dict of (episodes,)
    arrays, the columns ``episode``, ``seed``, then :data:`EPISODE_FIELDS` (NaN where an episode did
    not end) and ``time_s`` (``length`` x the control step, s), then what each reset drew when the task
    draws it (``sea_hs_m``, ``wind_w20_ms``, the craft's variation). Every value comes from the core's
    episode bookkeeping. Since each craft runs on its own seed's stream, a row does not depend on
    which other episodes share its batch: any split of the suite into chunks gives the same rows.
    Arguments as for :func:`evaluate`."""
    if not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes: must be an integer of at least 1, got {episodes!r}")
    if not isinstance(first, (int, np.integer)) or first < 0:
        raise ValueError(f"first: must be an integer of at least 0, got {first!r}")
    task_file = _task_name(task)
    label = controller_label(controller, name)
    policy = _policy(task_file, controller, int(episodes), label, normalizer, env_kwargs)
    env = WiseVectorEnv(
        num_envs=int(episodes),
        task=task_file,
        autoreset_mode=AutoresetMode.DISABLED,
        num_threads=num_threads,
        **env_kwargs,
    )
    obs, reset_info = env.reset(seed=int(seed) + int(first))
    if isinstance(policy, _OnEnv):
        policy = policy.build(env)
    if hasattr(policy, "reset"):
        policy.reset(None)
    done = np.zeros(episodes, dtype=bool)
    stats = {column: np.full(episodes, np.nan) for column, _ in EPISODE_FIELDS}
    max_steps = env._batch.max_episode_steps + 1
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=max_steps, desc=f"{label} on {task}", unit="step", leave=False)
    for _ in range(max_steps):
        obs, _, term, trunc, info = env.step(np.asarray(policy(obs), dtype=np.float32))
        ended = (term | trunc) & ~done
        if ended.any():
            for column, key in EPISODE_FIELDS:
                stats[column][ended] = info[key][ended]
            done |= ended
        if bar is not None:
            bar.update(1)
        if done.all():
            break
    if bar is not None:
        bar.close()
    dt = env.control_dt
    env.close()
    index = int(first) + np.arange(episodes, dtype=np.int64)
    rows: dict[str, np.ndarray] = {
        "episode": index,
        "seed": np.array([int(seed) + int(i) for i in index], dtype=np.uint64),
        **stats,
        "time_s": stats["length"] * dt,
    }
    for key, value in reset_info.items():
        if not key.startswith("_") and key != "potential":
            rows[key] = np.asarray(value, dtype=np.float64).copy()
    return rows


def merge_rows(chunks: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Chunks of :func:`episode_rows` of one suite, in any order, as the rows of one run: sorted by
    episode; an episode given twice or missing is an error (``chunks`` names it)."""
    if not chunks:
        raise ValueError("chunks: no rows to merge")
    ordered = sorted(chunks, key=lambda c: int(c["episode"][0]))
    merged = {k: np.concatenate([c[k] for c in ordered]) for k in ordered[0]}
    expected = np.arange(int(merged["episode"][0]), int(merged["episode"][0]) + len(merged["episode"]))
    if not np.array_equal(merged["episode"], expected):
        seen, counts = np.unique(merged["episode"], return_counts=True)
        twice = seen[counts > 1].tolist()
        raise ValueError(f"chunks: the episodes are not one run (given twice: {twice[:10]}, or some missing)")
    return merged


def score(task: str, controller: str, rows: dict[str, np.ndarray]) -> Score:
    """The harness figures of one controller on one task from its per-episode ``rows``
    (:func:`episode_rows`, or :func:`merge_rows` of its chunks): rates over every episode, means
    over the episodes where a figure exists, in episode order."""
    episodes = len(rows["episode"])

    def mean(x: np.ndarray) -> float:
        x = x[np.isfinite(x)]
        return float(x.mean()) if len(x) else float("nan")

    return Score(
        task=task,
        controller=str(controller),
        episodes=episodes,
        success_rate=float(np.nansum(rows["success"]) / episodes),
        crash_rate=float(np.isin(rows["reason"], list(FAILURE_REASONS)).sum() / episodes),
        liftoff_time_s=mean(rows["liftoff_time_s"]),
        liftoff_distance_m=mean(rows["liftoff_distance_m"]),
        height_rmse_m=mean(rows["height_rmse_m"]),
        pitch_rms_deg=mean(rows["pitch_rms_deg"]),
        control_effort=mean(rows["control_effort"]),
        mean_return=mean(rows["return"]),
        water_contact_rate=float(np.nansum(rows["touched_water"]) / episodes),
        wet_time_s=mean(rows["wet_time_s"]),
        success_time_s=mean(np.where(rows["success"] == 1, rows["time_s"], np.nan)),
        touchdown_sink_ms=mean(rows["touchdown_sink_ms"]),
        touchdown_pitch_deg=mean(rows["touchdown_pitch_deg"]),
    )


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
    A ``normalizer`` for a controller that is not an SB3 model is refused. The figures are
    :func:`score` of :func:`episode_rows`; ``wise_gym.distributed`` computes the same from chunks."""
    rows = episode_rows(
        task,
        controller,
        episodes,
        seed,
        name=name,
        num_threads=num_threads,
        progress=progress,
        normalizer=normalizer,
        **env_kwargs,
    )
    return score(task, controller_label(controller, name), rows)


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


def markdown(scores: list[Score], lead: list[dict[str, Any]] | None = None) -> str:
    """The harness table, one row per score; ``lead`` (one dict per score, e.g. ``{"sea state": 2}``)
    adds columns before the figures."""
    lead_keys = list(lead[0]) if lead else []
    head = "| " + " | ".join([*lead_keys, *(label for _, label, _ in COLUMNS)]) + " |"
    rule = "|" + "---|" * (len(lead_keys) + len(COLUMNS))
    rows = []
    for i, s in enumerate(scores):
        cells = ["-" if lead[i][k] is None else str(lead[i][k]) for k in lead_keys] if lead else []
        for key, _, fmt in COLUMNS:
            v = getattr(s, key)
            cells.append("-" if isinstance(v, float) and math.isnan(v) else fmt.format(v))
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join([head, rule, *rows])


@dataclass(frozen=True)
class Cell:
    """One point of a sweep's grid: a task, a controller (by the label it is reported under), a sea
    state (WMO code; None: the task's own sea) and a craft (preset or .toml path; None: the task's)."""

    task: str
    controller: str
    sea_state: int | None = None
    craft: str | None = None

    def env_kwargs(self) -> dict[str, Any]:
        """The environment arguments this cell sets (``sea_state``, ``craft``)."""
        given = {"sea_state": self.sea_state, "craft": self.craft}
        return {k: v for k, v in given.items() if v is not None}


@dataclass
class CellScore:
    """The :class:`Score` of one :class:`Cell`."""

    cell: Cell
    score: Score

    def row(self) -> dict[str, Any]:
        return {"sea_state": self.cell.sea_state, "craft": self.cell.craft, **self.score.row()}


def grid(
    tasks: list[str],
    controllers: Any,
    sea_states: list[int | None] | tuple[int | None, ...] = (None,),
    crafts: list[str | None] | tuple[str | None, ...] = (None,),
) -> list[tuple[Cell, Any]]:
    """Every task x controller x sea state x craft, in that order (the last varies fastest), each
    cell with the controller's spec. ``controllers`` is a list of specs or a dict {label: spec}; a
    spec is a baseline's name or a model's path (loaded for each batch, a path made absolute here),
    or a factory: a callable taking the number of craft of a batch and returning a controller for
    them (a callable on observations, or an SB3 model), reported under its ``__name__``."""
    if isinstance(tasks, str) or not tasks:
        raise ValueError(f"tasks: expected a non-empty list of task ids, got {tasks!r}")
    if isinstance(controllers, dict):
        named = [(str(k), v) for k, v in controllers.items()]
    elif isinstance(controllers, (str, Path)) or not controllers:
        raise ValueError(f"controllers: expected a non-empty list or dict of specs, got {controllers!r}")
    else:
        named = [(_spec_label(c), c) for c in controllers]
    specs = []
    for label, spec in named:
        if isinstance(spec, (str, Path)) and not _is_named(spec):
            spec = str(Path(spec).resolve())
        elif not isinstance(spec, (str, Path)) and not callable(spec):
            raise ValueError(f"controllers: {label} is neither a name, a model path nor a factory")
        specs.append((label, spec))
    labels = [label for label, _ in specs]
    if len(set(labels)) != len(labels):
        raise ValueError(f"controllers: two controllers share a label in {labels}")
    for k in sea_states:
        if k is not None and not isinstance(k, (int, np.integer)):
            raise ValueError(f"sea_states: expected WMO codes (integers) or None, got {k!r}")
    return [
        (Cell(t, label, None if k is None else int(k), None if c is None else str(c)), spec)
        for t in tasks
        for label, spec in specs
        for k in sea_states
        for c in crafts
    ]


def grid_keys(cells: list[Cell]) -> list[str]:
    """The cell fields beyond task and controller that the grid sets (``sea_state``, ``craft``)."""
    return [k for k in ("sea_state", "craft") if any(getattr(c, k) is not None for c in cells)]


def _spec_label(spec: Any) -> str:
    if isinstance(spec, (str, Path)):
        return str(spec)
    return str(getattr(spec, "__name__", None) or type(spec).__name__)


def build_controller(spec: Any, num_envs: int) -> Any:
    """What :func:`episode_rows` flies for a grid's spec on a batch of ``num_envs`` craft: a name or
    path as it is (loaded by the harness), a factory's controller for that many craft."""
    return spec if isinstance(spec, (str, Path)) else spec(num_envs)


@dataclass
class SweepResult:
    """What a sweep produced: the scores of its complete cells (grid order), one row dict per
    episode run, keyed by cell (episode order), and the chunks it could not run (``failures``:
    dicts of cell, chunk, first, episodes, error; always empty for the local harness)."""

    scores: list[CellScore]
    rows: dict[Cell, dict[str, np.ndarray]]
    failures: list[dict[str, Any]] = field(default_factory=list)

    def table(self) -> str:
        """The harness table of the complete cells, with a sea-state and a craft column when the
        grid sets them."""
        lead_keys = [
            k for k in ("sea_state", "craft") if any(getattr(s.cell, k) is not None for s in self.scores)
        ]
        lead = [{k.replace("_", " "): getattr(s.cell, k) for k in lead_keys} for s in self.scores]
        return markdown([s.score for s in self.scores], lead if lead_keys else None)


def sweep(
    tasks: list[str],
    controllers: Any,
    episodes: int = 256,
    seed: int = EVALUATION_SEED,
    sea_states: list[int | None] | tuple[int | None, ...] = (None,),
    crafts: list[str | None] | tuple[str | None, ...] = (None,),
    out: str | Path | None = None,
    num_threads: int | None = None,
    progress: bool = False,
    normalizer: Any = None,
    **env_kwargs: Any,
) -> SweepResult:
    """Every cell of :func:`grid` scored on this machine, each on the same ``episodes`` seeds (episode
    i on ``seed + i``), one vector env per cell; ``out`` (``.parquet`` or ``.csv``) receives one row
    per episode (:func:`write_rows`). ``wise_gym.distributed.sweep`` runs the same on Ray and
    returns the same result."""
    if out is not None:
        rows_path(out)
    scores, rows = [], {}
    for cell, spec in grid(tasks, controllers, sea_states, crafts):
        r = episode_rows(
            cell.task,
            build_controller(spec, episodes),
            episodes,
            seed,
            name=cell.controller,
            num_threads=num_threads,
            progress=progress,
            normalizer=normalizer if _is_model_spec(spec) else None,
            **cell.env_kwargs(),
            **env_kwargs,
        )
        rows[cell] = r
        scores.append(CellScore(cell, score(cell.task, cell.controller, r)))
    result = SweepResult(scores, rows)
    if out is not None:
        write_rows(out, rows)
    return result


def _is_model_spec(spec: Any) -> bool:
    return isinstance(spec, (str, Path)) and not _is_named(spec)


def rows_path(path: str | Path) -> Path:
    """``path`` as the file of per-episode rows: it must end in ``.parquet`` or ``.csv``."""
    path = Path(path)
    if path.suffix not in (".parquet", ".csv"):
        raise ValueError(f"rows: expected a .parquet or .csv path, got {path}")
    return path


def write_rows(path: str | Path, rows: dict[Cell, dict[str, np.ndarray]]) -> Path:
    """One line per episode, in the order given: the cell (task, controller, sea_state and craft
    where the grid sets them) then the columns of :func:`episode_rows` (NaN where a cell's task does
    not draw a column). ``path`` ends in ``.parquet`` (pyarrow) or ``.csv``."""
    path = rows_path(path)
    cells = list(rows)
    keys = grid_keys(cells)
    data_columns: list[str] = []
    for r in rows.values():
        data_columns += [k for k in r if k not in data_columns]
    columns: dict[str, list[Any]] = {k: [] for k in ("task", "controller", *keys)}
    arrays: dict[str, list[np.ndarray]] = {k: [] for k in data_columns}
    for cell, r in rows.items():
        n = len(r["episode"])
        for k in columns:
            columns[k] += [getattr(cell, k)] * n
        for k in data_columns:
            arrays[k].append(r[k] if k in r else np.full(n, np.nan))
    data = {**columns, **{k: np.concatenate(v) if v else np.array([]) for k, v in arrays.items()}}
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError as e:
            raise ImportError("rows: writing Parquet needs pyarrow (pip install 'wise-gym[ray]')") from e
        pq.write_table(pa.table(data), path)
    else:
        with path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(list(data))
            w.writerows(zip(*(list(v) for v in data.values()), strict=True))
    return path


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
        action="append",
        help="task id (e.g. WiSE-TakeOff-v1, WiSE-GroundEffectRough-v0: wise_gym.TASKS), name or .toml path;"
        " repeat for a sweep (with --suite: keep only these of the suite's tasks)",
    )
    p.add_argument(
        "--controller",
        action="append",
        help="pid, lqr, openloop, mppi (MPPI on the true model), mppi-nominal (on the file's craft),"
        " model.zip, or your own: package.module:Class or an entry point of wise_gym.controllers"
        " (with --suite: fly these on every task of the suite instead of its own)",
    )
    p.add_argument(
        "--suite",
        help="run a versioned suite (standard-v1, or a suite .toml): its tasks, sea states, controllers"
        " and seeds; writes the leaderboard, CSVs and plots to --out",
    )
    p.add_argument(
        "--out", type=Path, help="--suite: the folder for its results (default: benchmarks/suite/NAME)"
    )
    p.add_argument("--root", type=Path, default=Path("."), help="--suite: where its model paths start")
    p.add_argument(
        "--episodes", type=int, default=None, help="episodes per cell (default 256; --suite: its own)"
    )
    p.add_argument("--seed", type=int, default=None, help=f"first seed (default {EVALUATION_SEED})")
    p.add_argument("--num-threads", type=int, default=None)
    p.add_argument("--csv", type=Path, help="the table (one line per controller and cell) as CSV")
    p.add_argument("--markdown", type=Path)
    p.add_argument("--rows", type=Path, help="one line per episode: FILE.parquet or FILE.csv")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument(
        "--craft",
        action="append",
        help="craft preset or .toml path (default: the task's); repeat for a sweep",
    )
    p.add_argument(
        "--sea-state", type=int, action="append", help="WMO sea state 0-5 (default: the task's); repeat"
    )
    p.add_argument("--hydro", choices=HYDRO_METHODS, help="hydro method (default: the core's)")
    p.add_argument(
        "--normalizer", type=Path, help="VecNormalize pickle for the models (default: beside each)"
    )
    ray = p.add_argument_group("Ray (wise_gym.distributed; pip install 'wise-gym[ray]')")
    ray.add_argument(
        "--ray",
        nargs="?",
        const="",
        metavar="ADDRESS",
        help="run the episodes as Ray tasks: on a local cluster started here, or on the cluster at ADDRESS"
        " ('auto': the one `ray start` began on this machine, or host:6379, ray://host:10001)",
    )
    ray.add_argument("--chunk-size", type=int, help="episodes per Ray task (default: spread over the CPUs)")
    ray.add_argument("--ray-cpus", type=int, help="CPUs of the local cluster (default: all)")
    ray.add_argument("--max-retries", type=int, default=3, help="retries of a task whose worker died")
    args = p.parse_args(argv)
    if args.suite is not None:
        fixed = (
            ("--sea-state", args.sea_state),
            ("--craft", args.craft),
            ("--seed", args.seed),
            ("--hydro", args.hydro),
        )
        for flag, value in fixed:
            if value is not None:
                p.error(f"{flag}: a suite fixes it (make a new suite file to change it)")
        for flag, value in (("--csv", args.csv), ("--markdown", args.markdown), ("--rows", args.rows)):
            if value is not None:
                p.error(f"{flag}: a suite writes its tables to --out")
        if args.normalizer is not None:
            p.error("--normalizer: a suite's models take the vecnormalize.pkl beside them")
        return _run_suite(args)
    if not args.task or not args.controller:
        p.error("--task and --controller are required (or --suite)")
    if args.episodes is None:
        args.episodes = 256
    if args.ray is None:
        for flag, value in (("--chunk-size", args.chunk_size), ("--ray-cpus", args.ray_cpus)):
            if value is not None:
                p.error(f"{flag} needs --ray")
    env_kwargs = {"hydro": args.hydro} if args.hydro is not None else {}
    common: dict[str, Any] = dict(
        sea_states=args.sea_state or [None],
        crafts=args.craft or [None],
        out=args.rows,
        num_threads=args.num_threads,
        progress=not args.no_progress,
        normalizer=args.normalizer,
        **env_kwargs,
    )
    if args.seed is None:
        args.seed = EVALUATION_SEED
    if args.ray is None:
        result = sweep(args.task, args.controller, args.episodes, args.seed, **common)
    else:
        from . import distributed

        result = distributed.sweep(
            args.task,
            args.controller,
            args.episodes,
            args.seed,
            address=args.ray or None,
            num_cpus=args.ray_cpus,
            chunk_size=args.chunk_size,
            max_retries=args.max_retries,
            **common,
        )
    table = result.table()
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    if args.csv and result.scores:
        with args.csv.open("w", newline="") as f:
            fields = [k for k in result.scores[0].row() if k not in ("sea_state", "craft")]
            lead = [
                k
                for k in ("sea_state", "craft")
                if any(getattr(s.cell, k) is not None for s in result.scores)
            ]
            w = csv.DictWriter(f, fieldnames=[*lead, *fields])
            w.writeheader()
            for s in result.scores:
                w.writerow({k: v for k, v in s.row().items() if k in lead or k in fields})
    for failure in result.failures:
        print(
            f"failed: {failure['cell']} chunk {failure['chunk']} (episodes {failure['first']} .. "
            f"{failure['first'] + failure['episodes'] - 1}): {failure['error']}",
            file=sys.stderr,
        )
    return 1 if result.failures else 0


def _run_suite(args: argparse.Namespace) -> int:
    """``--suite``: run it, print its leaderboard, write its results (``SuiteResult.write``)."""
    from .suite import load_suite, run_suite

    suite = load_suite(args.suite)
    ray_kwargs: dict[str, Any] = {}
    if args.ray is not None:
        ray_kwargs = {
            "chunk_size": args.chunk_size,
            "num_cpus": args.ray_cpus,
            "max_retries": args.max_retries,
        }
    result = run_suite(
        suite,
        controllers=args.controller,
        tasks=args.task,
        episodes=args.episodes,
        root=args.root,
        num_threads=args.num_threads,
        progress=not args.no_progress,
        ray=args.ray,
        **ray_kwargs,
    )
    print(result.leaderboard())
    out = args.out if args.out is not None else Path("benchmarks") / "suite" / suite.name
    for path in result.write(out):
        print(f"wrote {path}", file=sys.stderr)
    for failure in result.failures:
        print(f"failed: {failure['cell']} chunk {failure['chunk']}: {failure['error']}", file=sys.stderr)
    return 1 if result.failures else 0


if __name__ == "__main__":
    sys.exit(main())
