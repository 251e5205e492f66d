"""Success rate and the task's main error against sea state, one line per controller, from a
harness sweep (:func:`wise_gym.benchmark.sea_state_sweep`): ``python -m wise_gym plot sea-state``."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

from .._core import task_config
from ..benchmark import MAIN_ERROR, SeaStateScore, _task_name
from .figures import _figure, save

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["sea_state_figure", "write_sea_state"]


def sea_state_figure(rows: list[SeaStateScore]) -> Figure:
    """One column per task: success rate (top) and the task's main error (bottom) against the
    WMO sea state, a line per controller."""
    tasks = list(dict.fromkeys(r.score.task for r in rows))
    # One colour per controller across every panel.
    cycle = [f"C{i}" for i in range(10)]
    colour = {c: cycle[i % 10] for i, c in enumerate(dict.fromkeys(r.score.controller for r in rows))}
    fig = _figure(figsize=(4.2 * len(tasks), 6.0), layout="constrained")
    axes = fig.subplots(2, len(tasks), squeeze=False)
    for j, task in enumerate(tasks):
        key, label = MAIN_ERROR[task_config(_task_name(task))["kind"]]
        mine = [r for r in rows if r.score.task == task]
        for controller in dict.fromkeys(r.score.controller for r in mine):
            line = sorted((r.sea_state, r.score) for r in mine if r.score.controller == controller)
            codes = [k for k, _ in line]
            style = {"marker": "o", "label": controller, "color": colour[controller]}
            axes[0, j].plot(codes, [100 * s.success_rate for _, s in line], **style)
            errors = [getattr(s, key) for _, s in line]
            axes[1, j].plot(codes, [math.nan if e is None else e for e in errors], **style)
        axes[0, j].set(title=task, ylabel="success (%)", ylim=(-5, 105))
        axes[1, j].set(xlabel="WMO sea state", ylabel=label)
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
            ax.set_xticks(sorted({r.sea_state for r in mine}))
        axes[0, j].legend(fontsize=8)
    return fig


def write_sea_state(rows: list[SeaStateScore], out: str | os.PathLike[str], dpi: int = 100) -> list[Path]:
    """Write the figure as ``sea_state.png`` in ``out`` (created)."""
    Path(out).mkdir(parents=True, exist_ok=True)
    return [save(sea_state_figure(rows), Path(out) / "sea_state.png", dpi=dpi)]
