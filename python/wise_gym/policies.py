"""Policies for stable-baselines3 beside its own.

``BoundedMeanPolicy`` is SB3's ``ActorCriticPolicy`` (the ``MlpPolicy`` of PPO and A2C) with its
Gaussian's mean passed through tanh, so that the mean stays inside the action box [-1, 1] that the
environment clips every action to. With an unbounded mean, a policy that has once pushed a mean
well past a bound (full throttle through the hump of a take-off) has every sample of that action
clipped to the bound: the action the environment sees no longer varies, the advantage carries no
information about it, and the policy cannot learn to leave the bound again (the bias of clipped
Gaussian actions: Chou, Maturana & Scherer 2017; Fujita & Maeda 2018). Measured on
WiSE-TakeOff-v1 (README, *Learning results over seeds*): the training seeds that never learn the
take-off are those whose throttle and elevator means sit at 1.5-2.5, so that they hold full
throttle to the end. The samples stay Gaussian around the bounded mean and are clipped as before,
so PPO's likelihood ratios are unchanged; only the mean's parameterisation differs (the choice
Andrychowicz et al. 2021 study as the action's parameterisation).
"""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.policies import ActorCriticPolicy
from torch import nn

__all__ = ["BoundedMeanPolicy", "POLICIES"]


class BoundedMeanPolicy(ActorCriticPolicy):
    """``MlpPolicy`` with the Gaussian's mean bounded to (-1, 1) by tanh (the module docstring).
    Takes every argument of ``ActorCriticPolicy``; only the diagonal Gaussian is supported (not
    gSDE, which has its own ``squash_output``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        if kwargs.get("use_sde", False):
            raise ValueError("BoundedMeanPolicy: use_sde=True is not supported (gSDE has squash_output)")
        super().__init__(*args, **kwargs)

    def _build(self, lr_schedule: Any) -> None:
        super()._build(lr_schedule)
        # The linear head keeps its parameters (and the optimizer built on them); tanh has none.
        self.action_net = nn.Sequential(self.action_net, nn.Tanh())


#: Policies a training config may name, beside SB3's own ("MlpPolicy", ...).
POLICIES: dict[str, type[ActorCriticPolicy]] = {"BoundedMeanPolicy": BoundedMeanPolicy}
