"""Baseline controllers, batched over numpy arrays (one call for N craft, no per-craft loop).

A controller is a callable ``controller(obs) -> actions`` taking observations (N, 14) and
returning actions (N, 2) in [-1, 1]; stateful ones also have ``reset(mask)`` (called for the craft
whose episodes restart). ``make_controller(name, task)`` builds one by name.
"""

from __future__ import annotations

from .base import Controller, decode, elevator_action, throttle_action
from .lqr import LQRController
from .openloop import OpenLoopTakeoff
from .pid import PIDController

__all__ = [
    "Controller",
    "LQRController",
    "OpenLoopTakeoff",
    "PIDController",
    "decode",
    "elevator_action",
    "make_controller",
    "throttle_action",
]


def make_controller(name: str, task: str, num_envs: int) -> Controller:
    """The baseline ``name`` (pid, lqr, openloop) for ``task`` (takeoff or ground_effect)."""
    if name == "pid":
        return PIDController(task=task, num_envs=num_envs)
    if name == "lqr":
        return LQRController(task=task, num_envs=num_envs)
    if name == "openloop":
        return OpenLoopTakeoff(num_envs=num_envs)
    raise ValueError(f"controller: unknown baseline {name!r} (expected pid, lqr or openloop)")
