"""Controllers from outside the project: a user's controller named on the command line.

The protocol (what the harness, ``python -m wise_gym.benchmark`` and the suite fly):

- **A policy**: a function ``policy(obs) -> actions`` over batched observations, ``obs`` (N, 14)
  float32 (the README's observation table) to ``actions`` (N, 2) in [-1, 1] (throttle, elevator).
  It holds no state between episodes.
- **A controller class**: instances are callables as above, and may define ``reset(mask)``, called
  with ``None`` before the first step (every craft) and with a boolean (N,) mask for the craft whose
  episodes restart. The harness builds it with the keyword arguments its constructor declares among
  ``num_envs`` (craft per call), ``task`` (the task file's name), ``control_dt`` (s), ``craft`` and
  ``hydro`` (the environment's, when the run sets them) and ``env``.
- **A model-based controller** declares ``env`` (or sets the class attribute ``needs_env = True``):
  it gets the environment it controls (a ``WiseVectorEnv``), whose ``snapshot()`` and
  ``restore()`` give it the state of every craft, as :class:`~wise_gym.controllers.MPPIController`
  does.

It is named as ``package.module:attribute`` or ``package.module.attribute`` (the module importable
from the working directory or ``PYTHONPATH``), or by the name of an entry point in the group
``wise_gym.controllers`` of an installed package::

    [project.entry-points."wise_gym.controllers"]
    my-controller = "my_package.control:MyController"
"""

from __future__ import annotations

import importlib
import inspect
import re
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

__all__ = ["ENTRY_POINT_GROUP", "Plugin", "build_plugin", "find_plugin", "is_plugin_spec"]

#: The entry-point group of installed controllers.
ENTRY_POINT_GROUP = "wise_gym.controllers"
#: What the harness may pass a controller class by keyword.
CONSTRUCTOR_ARGUMENTS = ("num_envs", "task", "control_dt", "craft", "hydro", "env")

_DOTTED = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*(:[A-Za-z_]\w*(\.[A-Za-z_]\w*)*|\.[A-Za-z_]\w*)$")


def _entry_point(name: str) -> Any:
    found = [ep for ep in entry_points(group=ENTRY_POINT_GROUP) if ep.name == name]
    return found[0] if found else None


def is_plugin_spec(spec: Any) -> bool:
    """Whether ``spec`` names a user controller (an entry point, or a dotted path that is not a file
    and not a model ``.zip``) rather than a baseline or a model file."""
    if not isinstance(spec, str) or spec.endswith(".zip") or Path(spec).exists():
        return False
    return _entry_point(spec) is not None or bool(_DOTTED.match(spec))


class Plugin:
    """A user controller by name (see the module docs), resolved once; :meth:`build` makes the
    controller for a batch."""

    def __init__(self, spec: str) -> None:
        self.spec = spec
        self.target = find_plugin(spec)

    def build(self, num_envs: int, task: str, control_dt: float, env: Any = None, **env_kwargs: Any) -> Any:
        return build_plugin(self.target, self.spec, num_envs, task, control_dt, env, **env_kwargs)


def find_plugin(spec: str) -> Any:
    """The object ``spec`` names: an entry point of :data:`ENTRY_POINT_GROUP`, or
    ``module:attribute`` / ``module.attribute``; an error names ``controller`` and what failed."""
    ep = _entry_point(spec)
    if ep is not None:
        try:
            return ep.load()
        except Exception as e:
            raise ValueError(f"controller: the entry point {spec!r} ({ep.value}) did not load: {e}") from e
    if ":" in spec:
        module_name, _, attr = spec.partition(":")
    else:
        module_name, _, attr = spec.rpartition(".")
    if not module_name or not attr:
        raise ValueError(f"controller: expected package.module:attribute, got {spec!r}")
    try:
        obj: Any = importlib.import_module(module_name)
    except ImportError as e:
        raise ValueError(
            f"controller: cannot import {module_name!r} for {spec!r} ({e}); is it on PYTHONPATH?"
        ) from e
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ValueError(f"controller: {module_name!r} has no attribute {attr!r} (from {spec!r})")
        obj = getattr(obj, part)
    if not callable(obj):
        raise ValueError(f"controller: {spec!r} is a {type(obj).__name__}, not a class or a function")
    return obj


def _wants_env(target: Any) -> bool:
    if getattr(target, "needs_env", False):
        return True
    return inspect.isclass(target) and "env" in _parameters(target)


def _parameters(cls: Any) -> dict[str, inspect.Parameter]:
    try:
        return dict(inspect.signature(cls).parameters)
    except (TypeError, ValueError):
        return {}


def build_plugin(
    target: Any, spec: str, num_envs: int, task: str, control_dt: float, env: Any = None, **env_kwargs: Any
) -> Any:
    """The controller ``target`` (:func:`find_plugin`) for a batch of ``num_envs`` craft: a function
    as it is, a class built with the :data:`CONSTRUCTOR_ARGUMENTS` its constructor declares."""
    if not inspect.isclass(target):
        return target
    available = {
        "num_envs": num_envs,
        "task": task,
        "control_dt": control_dt,
        "env": env,
        **{k: env_kwargs[k] for k in ("craft", "hydro") if env_kwargs.get(k) is not None},
    }
    params = _parameters(target)
    takes_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    kwargs = {k: v for k, v in available.items() if takes_any or k in params}
    if _wants_env(target):
        if env is None:
            raise ValueError(f"controller: {spec!r} is model-based and needs the environment it controls")
        kwargs["env"] = env
    try:
        controller = target(**kwargs)
    except TypeError as e:
        raise ValueError(
            f"controller: {spec!r} could not be built with {sorted(kwargs)} "
            f"(its constructor may take {', '.join(CONSTRUCTOR_ARGUMENTS)} by keyword): {e}"
        ) from e
    if not callable(controller):
        raise ValueError(f"controller: an instance of {spec!r} is not callable on observations")
    return controller
