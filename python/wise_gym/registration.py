"""Registration with Gymnasium: ``gymnasium.make(id)`` and ``gymnasium.make_vec(id, num_envs=n)``."""

from __future__ import annotations

__all__ = ["register_envs"]


def register_envs() -> None:
    """Register ``WiSE-TakeOff-v0`` and ``WiSE-GroundEffect-v0`` (idempotent)."""
    import gymnasium

    from .envs import TASKS

    for env_id, task in TASKS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="wise_gym.envs:WiseEnv",
            vector_entry_point="wise_gym.envs:WiseVectorEnv",
            kwargs={"task": task},
        )
