"""Registration with Gymnasium: ``gymnasium.make(id)`` and ``gymnasium.make_vec(id, num_envs=n)``."""

from __future__ import annotations

from ._core import TASK_IDS

__all__ = ["TASKS", "register_envs"]

#: Gymnasium ids and the shipped task (``wise_gym._core.TASKS``) each one runs, from the core.
TASKS: dict[str, str] = dict(TASK_IDS)


def register_envs() -> None:
    """Register every id of :data:`TASKS` (idempotent)."""
    import gymnasium

    for env_id, task in TASKS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="wise_gym.envs:WiseEnv",
            vector_entry_point="wise_gym.envs:WiseVectorEnv",
            kwargs={"task": task},
        )
