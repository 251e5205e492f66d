"""Versioned benchmark suites: fixed tasks, sea states, controllers and seeds, a leaderboard to quote.

    python -m wise_gym.benchmark --suite standard-v1 [--out DIR] [--controller SPEC ...] [--task ID ...]
        [--episodes N] [--num-threads T] [--ray [ADDRESS]]

A suite is a TOML file (``wise_gym/suites/<name>.toml``, or a path): a seed, the episodes per cell
(and fewer for the costly controllers), and per task its sea states and controllers. Every cell
(task, controller, sea state) flies episodes ``0 .. n - 1`` on seeds ``seed + i``, so two runs, on
any number of threads or Ray workers, give the same table. A suite is frozen: it records each task's
fingerprint (:func:`task_fingerprint`: the task as the core reads it and its craft file) and refuses
to run when a task has changed; a changed task or seed makes a new suite version.

``--controller`` chooses the contenders: the suite's own, or any controller the harness takes (a
baseline, a model path, or a user's controller by dotted path, ``wise_gym.controllers.plugin``),
which is then flown on every task and sea state of the suite. ``--task`` keeps some of its tasks and
``--episodes`` fewer episodes: such a run is marked *reduced* in its leaderboard.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import benchmark as harness
from ._core import DEFAULTS, TASK_IDS, craft_preset_toml, task_config
from .benchmark import MAIN_ERROR, Cell, CellScore, SeaStateScore, _task_name

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "SUITES_DIR",
    "Suite",
    "SuiteChanged",
    "SuiteResult",
    "SuiteTask",
    "available_suites",
    "load_suite",
    "run_suite",
    "task_fingerprint",
]

#: Where the shipped suites live.
SUITES_DIR = Path(__file__).parent / "suites"


class SuiteChanged(ValueError):
    """A task of the suite is no longer the one it was frozen with."""


def available_suites() -> list[str]:
    """The names of the shipped suites."""
    return sorted(p.stem for p in SUITES_DIR.glob("*.toml"))


def _canonical(value: Any) -> bytes:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str).encode()


def task_fingerprint(task: str) -> str:
    """SHA-256 (hex) of what defines a task's episodes: its configuration as the core reads it
    (``task_config``), the environments' defaults (craft, hydro method, step, substeps) and the
    TOML of the default craft, which the tasks fly."""
    config = task_config(_task_name(task))
    defaults = {k: DEFAULTS[k] for k in ("craft", "hydro", "dt", "substeps")}
    craft_text = craft_preset_toml(DEFAULTS["craft"])
    return hashlib.sha256(_canonical([config, defaults]) + b"\0" + craft_text.encode()).hexdigest()


@dataclass(frozen=True)
class SuiteTask:
    """One task of a suite: its id, sea states (WMO codes; ``(None,)``: the task's own weather),
    controllers (names or model paths, as the suite spells them) and recorded fingerprint."""

    id: str
    sea_states: tuple[int | None, ...]
    controllers: tuple[str, ...]
    fingerprint: str


@dataclass(frozen=True)
class Suite:
    """A benchmark suite as its file defines it (see the module docs)."""

    name: str
    seed: int
    episodes: int
    episodes_by_controller: dict[str, int]
    tasks: tuple[SuiteTask, ...]
    path: Path

    def episodes_for(self, controller: str) -> int:
        """Episodes per cell for ``controller`` (its entry in ``episodes_by_controller``, else the
        suite's)."""
        return int(self.episodes_by_controller.get(controller, self.episodes))

    def definition(self) -> dict[str, Any]:
        """Everything that makes the suite's numbers: the digest is taken over this."""
        return {
            "name": self.name,
            "seed": self.seed,
            "episodes": self.episodes,
            "episodes_by_controller": dict(sorted(self.episodes_by_controller.items())),
            "tasks": [
                {
                    "id": t.id,
                    "sea_states": list(t.sea_states),
                    "controllers": list(t.controllers),
                    "fingerprint": t.fingerprint,
                }
                for t in self.tasks
            ],
        }

    @property
    def digest(self) -> str:
        """SHA-256 (hex, first 16) of :meth:`definition`: the suite's identity in its results."""
        return hashlib.sha256(_canonical(self.definition())).hexdigest()[:16]

    def check(self) -> None:
        """Raise :class:`SuiteChanged` if a task no longer matches its recorded fingerprint."""
        for t in self.tasks:
            now = task_fingerprint(t.id)
            if now != t.fingerprint:
                raise SuiteChanged(
                    f"suite: {t.id} is not the task {self.name} was frozen with (fingerprint {now[:16]}, "
                    f"recorded {t.fingerprint[:16] or 'none'}); a changed task needs a new suite version"
                )


def _positive_int(value: Any, what: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise ValueError(f"suite: {what} must be a positive integer, got {value!r}")
    return value


def load_suite(suite: str | Path) -> Suite:
    """A suite by name (:func:`available_suites`) or by the path of its TOML file."""
    path = Path(suite)
    if path.suffix != ".toml":
        path = SUITES_DIR / f"{suite}.toml"
    if not path.is_file():
        raise ValueError(
            f"suite: no suite {suite!r} (shipped: {', '.join(available_suites())}, or a .toml path)"
        )
    with path.open("rb") as f:
        data = tomllib.load(f)
    for key in ("name", "seed", "episodes", "tasks"):
        if key not in data:
            raise ValueError(f"suite: {path} has no {key!r}")
    seed = data["seed"]
    if not isinstance(seed, int) or seed < 0:
        raise ValueError(f"suite: seed must be a non-negative integer, got {seed!r}")
    by_controller = {
        str(k): _positive_int(v, f"episodes_by_controller.{k}")
        for k, v in data.get("episodes_by_controller", {}).items()
    }
    tasks = []
    for entry in data["tasks"]:
        task_id = entry.get("id")
        if task_id not in TASK_IDS:
            raise ValueError(
                f"suite: {task_id!r} is not a registered task (expected one of {sorted(TASK_IDS)})"
            )
        codes = entry.get("sea_states", [])
        if any(not isinstance(k, int) or isinstance(k, bool) for k in codes):
            raise ValueError(f"suite: {task_id} sea_states must be WMO codes (integers), got {codes!r}")
        controllers = entry.get("controllers", [])
        if not controllers or not all(isinstance(c, str) for c in controllers):
            raise ValueError(f"suite: {task_id} needs a list of controllers, got {controllers!r}")
        tasks.append(
            SuiteTask(
                task_id,
                tuple(codes) if codes else (None,),
                tuple(controllers),
                str(entry.get("fingerprint", "")),
            )
        )
    return Suite(
        name=str(data["name"]),
        seed=seed,
        episodes=_positive_int(data["episodes"], "episodes"),
        episodes_by_controller=by_controller,
        tasks=tuple(tasks),
        path=path,
    )


@dataclass
class SuiteResult:
    """What a suite run produced: scores and per-episode rows by cell (suite order), the chunks it
    could not run (Ray), and what a reduced run left out (``reduced``: empty for the whole suite)."""

    suite: Suite
    scores: list[CellScore]
    rows: dict[Cell, dict[str, np.ndarray]]
    failures: list[dict[str, Any]] = field(default_factory=list)
    reduced: list[str] = field(default_factory=list)

    def title(self) -> str:
        s = self.suite
        text = f"Suite {s.name} (digest {s.digest}): episode i of every cell on seed {s.seed} + i"
        if self.reduced:
            text += "; REDUCED (" + "; ".join(self.reduced) + "): not the suite's figures"
        return text

    def leaderboard(self) -> str:
        """Markdown: the title, then one table per task: each controller at each sea state, with
        the task's main error and the returns' median and interquartile range."""
        out = [f"**{self.title()}**", ""]
        for task in dict.fromkeys(c.cell.task for c in self.scores):
            key, label = MAIN_ERROR[task_config(_task_name(task))["kind"]]
            mine = [c for c in self.scores if c.cell.task == task]
            out += [
                f"#### {task}",
                "",
                f"| controller | sea state | episodes | success | crash | {label} | mean return |"
                " return: median [IQR] |",
                "|---|---|---|---|---|---|---|---|",
            ]
            for c in mine:
                r = self.rows[c.cell]["return"]
                r = r[np.isfinite(r)]
                q = np.percentile(r, [25, 50, 75]) if len(r) else [math.nan] * 3
                err = getattr(c.score, key)
                out.append(
                    f"| {c.cell.controller} | {'task' if c.cell.sea_state is None else c.cell.sea_state} | "
                    f"{c.score.episodes} | {c.score.success_rate:.1%} | {c.score.crash_rate:.1%} | "
                    f"{'-' if math.isnan(err) else f'{err:.3g}'} | {c.score.mean_return:.1f} | "
                    f"{q[1]:.1f} [{q[0]:.1f}, {q[2]:.1f}] |"
                )
            out.append("")
        return "\n".join(out).rstrip() + "\n"

    def csv_rows(self) -> list[dict[str, Any]]:
        """One dict per cell: suite, digest, then the cell's :class:`Score` fields."""
        return [
            {
                "suite": self.suite.name,
                "digest": self.suite.digest,
                "sea_state": c.cell.sea_state,
                **c.score.row(),
            }
            for c in self.scores
        ]

    def write(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write ``leaderboard.md``, ``scores.csv`` (one line per cell), ``episodes.csv`` (one line
        per episode) and, with ``plots``, ``sea_state.png`` (success and main error against sea
        state per controller) and ``returns.png`` (the distribution of returns) into ``out``."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = [out / "leaderboard.md", out / "scores.csv"]
        paths[0].write_text(self.leaderboard())
        table = self.csv_rows()
        with paths[1].open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(table[0]) if table else ["suite"])
            w.writeheader()
            w.writerows(table)
        paths.append(harness.write_rows(out / "episodes.csv", self.rows))
        if plots and self.scores:
            paths += self._plots(out)
        return paths

    def _plots(self, out: Path) -> list[Path]:
        from .plots.figures import save
        from .plots.sea_state import sea_state_figure

        paths = []
        swept = [c for c in self.scores if c.cell.sea_state is not None]
        if swept:
            rows = [SeaStateScore(int(c.cell.sea_state), c.score) for c in swept]  # type: ignore[arg-type]
            paths.append(save(sea_state_figure(rows), out / "sea_state.png"))
        paths.append(save(returns_figure(self), out / "returns.png"))
        return paths


def returns_figure(result: SuiteResult) -> Any:
    """One panel per task: the distribution of episode returns per controller (box: quartiles,
    whiskers: 5-95 %), the sea states of a rough task pooled."""
    from .plots.figures import _figure

    tasks = list(dict.fromkeys(c.cell.task for c in result.scores))
    cols = min(3, len(tasks))
    nrows = math.ceil(len(tasks) / cols)
    fig = _figure(figsize=(4.6 * cols, 3.6 * nrows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, cols, squeeze=False)).ravel()
    for ax, task in zip(axes, tasks, strict=False):
        by_controller: dict[str, list[np.ndarray]] = {}
        for c in result.scores:
            if c.cell.task == task:
                by_controller.setdefault(c.cell.controller, []).append(result.rows[c.cell]["return"])
        labels = list(by_controller)
        data = [np.concatenate(v) for v in by_controller.values()]
        data = [d[np.isfinite(d)] for d in data]
        ax.boxplot(data, whis=(5, 95), showfliers=False)
        ax.set_xticks(range(1, len(labels) + 1), [_short(label) for label in labels], rotation=20, fontsize=8)
        ax.set(title=task, ylabel="episode return")
        ax.grid(alpha=0.3, axis="y")
    for ax in axes[len(tasks) :]:
        ax.set_visible(False)
    fig.suptitle(result.title()[:120], fontsize=9)
    return fig


def _short(label: str) -> str:
    """A label on a plot: a model path's (``models/<task>/model.zip``) is ``policy``."""
    return "policy" if label.endswith(".zip") else label


def run_suite(
    suite: str | Path | Suite,
    controllers: list[str] | None = None,
    tasks: list[str] | None = None,
    episodes: int | None = None,
    root: str | Path = ".",
    num_threads: int | None = None,
    progress: bool = False,
    ray: str | None = None,
    **ray_kwargs: Any,
) -> SuiteResult:
    """Run ``suite`` (a name, a path or a :class:`Suite`): every task's controllers at every sea
    state on the suite's seeds. ``controllers`` replaces the suite's contenders (each then flown on
    every task), ``tasks`` keeps some of the suite's, ``episodes`` caps the episodes per cell (each
    makes the run *reduced*). Model paths are taken from ``root`` (the repository's, by default the
    working directory). ``ray`` (``""``: a local cluster; an address) runs the cells on Ray
    (``wise_gym.distributed.sweep``, ``ray_kwargs`` passed on) with the same result."""
    suite = suite if isinstance(suite, Suite) else load_suite(suite)
    suite.check()
    reduced = []
    chosen = list(suite.tasks)
    if tasks:
        unknown = [t for t in tasks if t not in {s.id for s in suite.tasks}]
        if unknown:
            raise ValueError(f"tasks: {unknown} are not in {suite.name} ({[s.id for s in suite.tasks]})")
        chosen = [s for s in suite.tasks if s.id in tasks]
        reduced.append("tasks " + ", ".join(s.id for s in chosen))
    if controllers:
        reduced.append("controllers " + ", ".join(controllers))
    if episodes is not None:
        _positive_int(episodes, "episodes")
        reduced.append(f"at most {episodes} episodes per cell")
    plan: list[tuple[SuiteTask, str, Any, int]] = []
    for t in chosen:
        for label in controllers or t.controllers:
            spec: Any = label
            if not harness._is_named(label):
                spec = Path(root) / label
                if not spec.with_suffix(".zip").exists():
                    raise FileNotFoundError(f"controller: no model {spec} (root: {Path(root).resolve()})")
            n = suite.episodes_for(label) if episodes is None else min(episodes, suite.episodes_for(label))
            plan.append((t, label, spec, n))
    scores, rows, failures = [], {}, []
    with contextlib.ExitStack() as stack:
        if ray is not None:
            from . import distributed

            stack.enter_context(distributed.cluster(ray or None, ray_kwargs.pop("num_cpus", None)))
        for t, label, spec, n in plan:
            common = dict(sea_states=list(t.sea_states), num_threads=num_threads, progress=progress)
            if ray is None:
                r = harness.sweep([t.id], {label: spec}, n, suite.seed, **common)
            else:
                r = distributed.sweep([t.id], {label: spec}, n, suite.seed, **common, **ray_kwargs)
            scores += r.scores
            rows.update(r.rows)
            failures += r.failures
    return SuiteResult(suite, scores, rows, failures, reduced)
