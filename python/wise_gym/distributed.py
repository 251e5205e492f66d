"""The benchmark harness on Ray: the episodes of a benchmark or of a sweep split into chunks, one
``WiseVectorEnv`` batch per Ray task, the per-episode rows merged in episode order.

    python -m wise_gym.benchmark --task WiSE-GroundEffectRough-v0 --controller pid --controller lqr \\
        --sea-state 0 --sea-state 3 --episodes 4096 --rows rows.parquet --ray [ADDRESS]

From Python, ``benchmark(task, controllers, episodes, seed, ...)`` returns the :class:`Score` of each
controller, exactly (``==``) those of ``wise_gym.benchmark.evaluate``, and ``sweep(tasks, controllers,
episodes, seed, sea_states=..., crafts=..., out=...)`` the :class:`SweepResult` of
``wise_gym.benchmark.sweep``: episode i of every cell runs on its own seed ``seed + i`` whatever chunk it
falls in, its row comes from the core's episode bookkeeping, and the figures are computed from the
rows of all chunks in episode order, so neither the number of workers nor the chunk size changes a
bit (for the baselines; an SB3 policy's actions are torch matmuls, whose last bits may depend on the
batch size: see the README).

With no ``address`` a local Ray cluster is started for the call (``num_cpus``: all cores); with one
(``"auto"``, ``"host:6379"``, ``"ray://host:10001"``) the tasks go to that cluster, whose nodes
need wise-gym installed and the model files at the same paths; if Ray is already initialised the
call uses that. A task whose worker died (a killed process, a lost node) is retried up to
``max_retries`` times; results are kept by chunk, so a retried chunk is counted once. A chunk that
still fails (or raises) is reported in ``SweepResult.failures``, its cell left out of the scores.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from .benchmark import (
    EVALUATION_SEED,
    Cell,
    CellScore,
    Score,
    SweepResult,
    _is_model_spec,
    _task_name,
    build_controller,
    episode_rows,
    grid,
    load_policy,
    merge_rows,
    rows_path,
    score,
    write_rows,
)
from .envs import SEED_LIMIT, WiseVectorEnv
from .errors import InvalidArgumentError

__all__ = ["benchmark", "chunks", "cluster", "sweep"]

#: Most episodes in one task when the chunk size is not given (a batch of 4096 ground-effect
#: episodes is about 10 s of one core).
MAX_CHUNK = 4096


def chunks(episodes: int, chunk_size: int) -> list[tuple[int, int]]:
    """The chunks of a suite of ``episodes``: (first episode, number of episodes), in order, all of
    ``chunk_size`` but the last."""
    if not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes: must be an integer of at least 1, got {episodes!r}")
    if not isinstance(chunk_size, (int, np.integer)) or chunk_size < 1:
        raise ValueError(f"chunk_size: must be an integer of at least 1, got {chunk_size!r}")
    return [(a, min(int(chunk_size), int(episodes) - a)) for a in range(0, int(episodes), int(chunk_size))]


#: The SB3 policies a worker process has loaded, by model path and normaliser.
_MODELS: dict[tuple[str, str | None], Any] = {}


def _run_chunk(
    cell: Cell,
    spec: Any,
    first: int,
    count: int,
    seed: int,
    num_threads: int,
    normalizer: Any,
    env_kwargs: dict[str, Any],
) -> dict[str, np.ndarray]:
    """One Ray task: episodes ``first`` .. ``first + count - 1`` of ``cell`` in one batch. A model
    file is loaded once per worker process (its policy holds no per-craft state)."""
    controller = build_controller(spec, count)
    if _is_model_spec(spec):
        key = (str(spec), None if normalizer is None else str(normalizer))
        if key not in _MODELS:
            _MODELS[key] = load_policy(str(spec), cell.task, count, normalizer=normalizer)
        controller, normalizer = _MODELS[key], None
    return episode_rows(
        cell.task,
        controller,
        count,
        seed,
        first=first,
        name=cell.controller,
        num_threads=num_threads,
        normalizer=normalizer,
        **cell.env_kwargs(),
        **env_kwargs,
    )


def _ray() -> Any:
    """The ray module, or an ImportError that says how to install it."""
    try:
        import ray
    except ImportError as e:
        raise ImportError("wise_gym.distributed needs Ray: pip install 'wise-gym[ray]'") from e
    return ray


@contextmanager
def cluster(address: str | None = None, num_cpus: int | None = None) -> Iterator[None]:
    """Ray for the block: the cluster at ``address``, else a local one of ``num_cpus`` CPUs (default
    all), unless Ray is already initialised (then that cluster, kept); a cluster started here is
    stopped when the block ends."""
    ray = _ray()

    started = False
    if not ray.is_initialized():
        if address:
            if num_cpus is not None:
                raise ValueError("num_cpus: only for a local cluster, not with an address")
            ray.init(address=address)
        else:
            if num_cpus is not None and (not isinstance(num_cpus, int) or num_cpus < 1):
                raise ValueError(f"num_cpus: must be a positive integer, got {num_cpus!r}")
            ray.init(num_cpus=num_cpus, include_dashboard=False)
        started = True
    try:
        yield
    finally:
        if started:
            ray.shutdown()


def sweep(
    tasks: list[str],
    controllers: Any,
    episodes: int = 256,
    seed: int = EVALUATION_SEED,
    sea_states: list[int | None] | tuple[int | None, ...] = (None,),
    crafts: list[str | None] | tuple[str | None, ...] = (None,),
    out: str | Path | None = None,
    *,
    address: str | None = None,
    num_cpus: int | None = None,
    chunk_size: int | None = None,
    cpus_per_task: int = 1,
    max_retries: int = 3,
    max_in_flight: int | None = None,
    num_threads: int | None = None,
    progress: bool = True,
    normalizer: Any = None,
    **env_kwargs: Any,
) -> SweepResult:
    """``wise_gym.benchmark.sweep`` on Ray: every cell of the grid (task x controller x sea state x
    craft) on the same ``episodes`` seeds, in chunks of ``chunk_size`` episodes (default: the
    episodes spread over the cluster's task slots, at most :data:`MAX_CHUNK`), each a Ray task of
    ``cpus_per_task`` CPUs stepping one batch on as many engine threads (``num_threads`` to
    override). At most ``max_in_flight`` tasks are queued at once (default: 4 per task slot) and
    the progress bar (``progress``) counts finished chunks. A task whose worker died is retried up
    to ``max_retries`` times; what still fails is in the result's ``failures``. ``out``
    (``.parquet`` or ``.csv``) receives one row per episode run, in grid and episode order.
    ``controllers`` are names, model paths or factories (see ``wise_gym.benchmark.grid``); a factory
    is pickled to the workers, so it must be importable there or picklable by value."""
    ray = _ray()

    plan = grid(tasks, controllers, sea_states, crafts)
    if out is not None:
        rows_path(out)
    if not isinstance(cpus_per_task, int) or cpus_per_task < 1:
        raise ValueError(f"cpus_per_task: must be a positive integer, got {cpus_per_task!r}")
    if not isinstance(max_retries, int) or max_retries < 0:
        raise ValueError(f"max_retries: must be a non-negative integer, got {max_retries!r}")
    if max_in_flight is not None and (not isinstance(max_in_flight, int) or max_in_flight < 1):
        raise ValueError(f"max_in_flight: must be a positive integer, got {max_in_flight!r}")
    chunks(episodes, 1 if chunk_size is None else chunk_size)  # checks both
    _check(plan, int(episodes), seed, env_kwargs)
    with cluster(address, num_cpus):
        slots = max(1, int(ray.cluster_resources().get("CPU", 1)) // cpus_per_task)
        size = int(chunk_size) if chunk_size else min(MAX_CHUNK, math.ceil(episodes / slots))
        parts = chunks(episodes, size)
        work = [(c, k, first, count) for c in range(len(plan)) for k, (first, count) in enumerate(parts)]
        task = ray.remote(_run_chunk).options(
            num_cpus=cpus_per_task, max_retries=max_retries, retry_exceptions=False
        )
        results, failures = _gather(
            task,
            plan,
            work,
            seed,
            num_threads or cpus_per_task,
            normalizer,
            env_kwargs,
            max_in_flight or 4 * slots,
            progress,
        )
    scores, rows = [], {}
    for c, (cell, _) in enumerate(plan):
        done = [results[(c, k)] for k in range(len(parts)) if (c, k) in results]
        if not done:
            continue
        if len(done) == len(parts):
            rows[cell] = merge_rows(done)
            scores.append(CellScore(cell, score(cell.task, cell.controller, rows[cell])))
        else:
            rows[cell] = {k: np.concatenate([d[k] for d in done]) for k in done[0]}
    result = SweepResult(scores, rows, failures)
    if out is not None:
        write_rows(out, rows)
    return result


def _check(plan: list[tuple[Cell, Any]], episodes: int, seed: Any, env_kwargs: dict[str, Any]) -> None:
    """Refuse here, before any task runs, what every chunk would refuse: a seed range outside
    [0, 2**64) (``InvalidArgumentError`` naming ``seed``) and an environment the core will not
    build (its own error, naming the argument; one craft per distinct task, sea state and craft)."""
    integer = isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)
    if not integer or not 0 <= seed <= SEED_LIMIT - episodes:
        raise InvalidArgumentError(
            f"invalid argument `seed`: {seed!r} with {episodes} episodes needs seeds in [0, 2**64)"
        )
    for key in dict.fromkeys((cell.task, cell.sea_state, cell.craft) for cell, _ in plan):
        cell = Cell(key[0], "", key[1], key[2])
        WiseVectorEnv(num_envs=1, task=_task_name(cell.task), **cell.env_kwargs(), **env_kwargs).close()


def _gather(
    task: Any,
    plan: list[tuple[Cell, Any]],
    work: list[tuple[int, int, int, int]],
    seed: int,
    num_threads: int,
    normalizer: Any,
    env_kwargs: dict[str, Any],
    window: int,
    progress: bool,
) -> tuple[dict[tuple[int, int], dict[str, np.ndarray]], list[dict[str, Any]]]:
    """Submit the chunks (at most ``window`` pending), collect each one's rows under its (cell,
    chunk) key as it finishes; a chunk whose task failed for good goes to the failures."""
    import ray
    from ray.exceptions import RayError

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(work), desc="chunks", unit="chunk")
    results: dict[tuple[int, int], dict[str, np.ndarray]] = {}
    failures: list[dict[str, Any]] = []
    pending: dict[Any, tuple[int, int, int, int]] = {}
    queue: Iterator[tuple[int, int, int, int]] = iter(work)
    model_normalizer = {c: normalizer if _is_model_spec(spec) else None for c, (_, spec) in enumerate(plan)}
    try:
        while True:
            for item in queue:
                c, _, first, count = item
                cell, spec = plan[c]
                ref = task.remote(
                    cell, spec, first, count, seed, num_threads, model_normalizer[c], env_kwargs
                )
                pending[ref] = item
                if len(pending) >= window:
                    break
            if not pending:
                break
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                c, k, first, count = pending.pop(ref)
                try:
                    rows = ray.get(ref)
                except RayError as e:
                    cell = plan[c][0]
                    failures.append({"cell": cell, "chunk": k, "first": first, "episodes": count})
                    failures[-1]["error"] = _brief(e)
                else:
                    expected = np.arange(first, first + count)
                    if not np.array_equal(rows["episode"], expected):
                        raise RuntimeError(f"chunk {k} of {plan[c][0]} returned other episodes")
                    results[(c, k)] = rows  # by key: a chunk is counted once
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        for ref in pending:
            ray.cancel(ref, force=True)
    return results, failures


def _brief(error: Exception) -> str:
    """What failed, in one line: the exception a task raised (its type and message), or the first
    line of Ray's own error (a worker that died, a lost node)."""
    from ray.exceptions import RayTaskError

    cause = getattr(error, "cause", None) if isinstance(error, RayTaskError) else None
    if isinstance(cause, BaseException):
        return f"{type(cause).__name__}: {cause}"
    text = re.sub(r"\x1b\[[0-9;]*m", "", str(error)).strip().splitlines()
    return f"{type(error).__name__}: {text[0] if text else ''}"


def benchmark(
    task: str,
    controllers: Any,
    episodes: int = 256,
    seed: int = EVALUATION_SEED,
    **kwargs: Any,
) -> list[Score]:
    """The :class:`Score` of each controller on ``task`` (as ``wise_gym.benchmark.evaluate`` gives it),
    computed on Ray by :func:`sweep` (``kwargs``: its arguments, and the environment's). Raises
    ``RuntimeError`` naming the chunks that could not be run."""
    result = sweep([task], controllers, episodes, seed, **kwargs)
    if result.failures:
        lines = [f"{f['cell'].controller} chunk {f['chunk']}: {f['error']}" for f in result.failures]
        raise RuntimeError("benchmark: chunks failed after their retries:\n" + "\n".join(lines))
    return [s.score for s in result.scores]
