"""The paper's plots from the simulator (matplotlib, drawn off-screen with the Agg canvas).

- :mod:`.history`: :func:`takeoff_history` runs the scripted take-off
  (``wise_gym.takeoff(..., history=True)``) and adds the force breakdown and the core's
  description at every sample; :func:`rollout_history` does the same for a
  :class:`~wise_gym.Simulator` rollout, :func:`history_from_states` for any state trajectory;
  :func:`resistance_over_weight` is R/W = -(F_hx cos(theta) + F_hz sin(theta)) / W with the
  craft's weight from the core. numpy only.
- :mod:`.figures`: the time histories of the paper's Figs. 18-30 (:func:`time_history_figures`,
  :func:`time_history_grid`), Figs. 5-7 (:func:`hydrostatic_curves`, :func:`hydrostatic_figures`,
  :func:`hydrostatic_grid`), R/W against C_v (:func:`resistance_figure`) and the PNG writers
  (:func:`write_takeoff`: ``python -m wise_gym plot``).
- :mod:`.frames`: :func:`takeoff_frames` tiles rendered frames of a take-off (needs pygame).
- :mod:`.sea_state`: :func:`sea_state_figure`, success rate and main error against sea state per
  controller, from a harness sweep (``python -m wise_gym plot sea-state``).

Importing this package needs neither matplotlib nor pygame; making a figure without matplotlib (or
frames without pygame) raises ``gymnasium.error.DependencyNotInstalled``
(``pip install "wise-gym[render]"``). No pyplot: every figure is a
:class:`matplotlib.figure.Figure`, so the caller's backend is untouched.
"""

from __future__ import annotations

from .figures import (
    PITCHES_DEG,
    hydrostatic_curves,
    hydrostatic_figures,
    hydrostatic_grid,
    resistance_figure,
    save,
    save_image,
    time_history_figures,
    time_history_grid,
    write_hydrostatics,
    write_readme_figures,
    write_takeoff,
)
from .frames import takeoff_frames
from .history import (
    history_from_states,
    liftoff_index,
    liftoff_time,
    resistance_over_weight,
    rollout_history,
    takeoff_history,
)
from .sea_state import sea_state_figure, write_sea_state

__all__ = [
    "PITCHES_DEG",
    "history_from_states",
    "hydrostatic_curves",
    "hydrostatic_figures",
    "hydrostatic_grid",
    "liftoff_index",
    "liftoff_time",
    "resistance_figure",
    "resistance_over_weight",
    "rollout_history",
    "save",
    "save_image",
    "sea_state_figure",
    "takeoff_frames",
    "takeoff_history",
    "time_history_figures",
    "time_history_grid",
    "write_hydrostatics",
    "write_readme_figures",
    "write_sea_state",
    "write_takeoff",
]
