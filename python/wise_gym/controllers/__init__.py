"""Baseline controllers, batched over numpy arrays (one call for N craft, no per-craft loop).

A controller is a callable ``controller(obs) -> actions`` taking observations (N, 14) and
returning actions (N, 2) in [-1, 1]; stateful ones also have ``reset(mask)`` (called for the craft
whose episodes restart). ``make_controller(name, task)`` builds one by name.
"""

from __future__ import annotations

from .._core import DEFAULTS, task_config
from .base import Controller, actions, decode
from .landing import LandingSequence
from .lqr import LQRController
from .mppi import MPPIController
from .openloop import OpenLoopTakeoff
from .pid import PIDController

__all__ = [
    "BASELINES",
    "MODEL_BASED",
    "Controller",
    "LQRController",
    "LandingSequence",
    "MPPIController",
    "OpenLoopTakeoff",
    "PIDController",
    "actions",
    "decode",
    "make_controller",
    "make_model_based",
]


#: The baselines by name.
BASELINES = ("pid", "lqr", "openloop")
#: The model-based baselines by name, built on the environment they control
#: (:func:`make_model_based`): MPPI on the true model, and on the task file's nominal craft.
MODEL_BASED = {"mppi": "true", "mppi-nominal": "nominal"}


def make_controller(
    name: str,
    task: str,
    num_envs: int,
    craft: str = DEFAULTS["craft"],
    hydro: str = DEFAULTS["hydro"],
    control_dt: float = DEFAULTS["control_dt"],
) -> Controller:
    """The baseline ``name`` (one of :data:`BASELINES`) for ``task`` on ``craft`` with ``hydro``, at
    the control step ``control_dt`` (s). ``task`` is a task kind (``takeoff``, ``ground_effect``,
    ``landing``), a shipped task's name or a task ``.toml`` path; the baseline follows the task's
    kind (the landing: the ground-effect controller inside :class:`LandingSequence`)."""
    kinds = ("takeoff", "ground_effect", "landing")
    config = None if task in kinds else task_config(task)
    task = task if config is None else config["kind"]
    # The speed loop holds what the task measures: the ground speed, or the airspeed.
    airspeed = config is not None and config["target"].get("speed_reference") == "air"
    kwargs = {"num_envs": num_envs, "craft": craft, "control_dt": control_dt}
    if task == "landing" and name in ("pid", "lqr"):
        inner = make_controller(name, "ground_effect", num_envs, craft, hydro, control_dt)
        return LandingSequence(inner, hydro=hydro, **kwargs)
    if name == "pid":
        return PIDController(task=task, hydro=hydro, airspeed=airspeed, **kwargs)
    if name == "lqr":
        return LQRController(task=task, hydro=hydro, airspeed=airspeed, **kwargs)
    if name == "openloop":
        return OpenLoopTakeoff(**kwargs)
    raise ValueError(f"controller: unknown baseline {name!r} (expected pid, lqr or openloop)")


def make_model_based(name: str, env) -> Controller:
    """The model-based baseline ``name`` (one of :data:`MODEL_BASED`) for the craft of ``env``
    (a ``WiseEnv`` or ``WiseVectorEnv``), at the core's default settings, its rollouts on as many
    threads as the environment steps on."""
    if name not in MODEL_BASED:
        expected = ", ".join(sorted(MODEL_BASED))
        raise ValueError(f"controller: unknown model-based baseline {name!r} (expected one of {expected})")
    threads = getattr(getattr(env, "unwrapped", env), "num_threads", None)
    return MPPIController(env, model=MODEL_BASED[name], num_threads=threads)
