"""Exceptions of wise_gym. Every error of the Rust core arrives as one of these."""

from __future__ import annotations

__all__ = [
    "ConvergenceError",
    "CraftConfigError",
    "CraftFileError",
    "InvalidArgumentError",
    "NoTrimError",
    "UnknownCraftError",
    "WiseError",
]


class WiseError(Exception):
    """Base class of every wise_gym error."""


class InvalidArgumentError(WiseError, ValueError):
    """An argument has the wrong shape, dtype, range, or a non-finite value. The message names it."""


class CraftConfigError(WiseError, ValueError):
    """A craft file is malformed: syntax, a missing or unknown field, or a value out of its range."""


class UnknownCraftError(WiseError, ValueError):
    """A craft name that is neither a shipped preset nor a path to a ``.toml`` file."""


class CraftFileError(WiseError, OSError):
    """A craft file, or a file it names, cannot be read."""


class NoTrimError(WiseError, RuntimeError):
    """No steady level flight exists at the requested speed and height within the actuator limits."""


class ConvergenceError(WiseError, RuntimeError):
    """An iterative solver of the core did not converge."""
