"""PPO with RLlib (new API stack) on the native vector env: every EnvRunner steps one WiseVectorEnv.

    python training/rllib_ppo.py --task WiSE-GroundEffectRough-v0 --config training/configs/rllib_ppo.yml
        [--env-runners 1] [--timesteps N | --iterations K] [--seed 0] [--address ADDRESS]
        [--num-cpus N] [--json FILE] [--checkpoint DIR] [--eval-episodes 256] [--no-progress]

The environment is given to RLlib as the Gymnasium id ``wise_gym:<task>`` with
``gym_env_vectorize_mode="vector_entry_point"``: each EnvRunner calls ``gymnasium.make_vec``,
which builds one ``WiseVectorEnv`` of ``num_envs_per_env_runner`` craft (importing wise_gym
registers the ids), so a step of all its craft is one call into the core; rewards, terminations
and autoresets (Gymnasium's next-step mode, what RLlib expects) are the core's. With
``--address`` the runners go to an existing Ray cluster (``ray start --head``), else a local one
of ``--num-cpus`` CPUs is started. The run prints and writes (``--json``) one record per training
iteration (env steps, wall time, steps per second, the mean return and success rate of the
episodes that ended), saves a checkpoint (``--checkpoint``) and scores the deterministic policy of
that checkpoint with the benchmark harness. The policies the project ships are SB3's
(training/train.py).

SB3's recipe (training/configs/ppo.yml) in RLlib's terms, where a section sets ``normalize: true``:

* observations: RLlib's ``MeanStdFilter`` env-to-module connector on every EnvRunner (running mean
  and std of each observation, clipped to +-10 as VecNormalize's); RLlib merges the runners'
  statistics after each iteration and saves them in the checkpoint's env-to-module connector, and
  the harness scores the policy through them (``RLlibPolicy.from_checkpoint``);
* rewards: RLlib has no reward-normalising connector, so ``ScaleRewards`` is one, a learner
  connector doing what VecNormalize does: each reward divided by the running std of the discounted
  return, clipped to +-10. It acts on the learner's train batch only, so the returns RLlib reports
  stay the task's;
* the initial action std: ``model: {free_log_std: true, log_std_init: -1}`` makes the log std a
  free parameter (as SB3's) and ``WisePPOTorchRLModule`` starts it at ``log_std_init`` (RLlib's
  default module starts at log std 0, std 1, and has no option for its initial value);
* the initial weights: ``model: {ortho_init: true}``, SB3's orthogonal initialisation, which
  starts the policy's mean near 0 in every state (RLlib's default, torch's, does not).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

try:  # the module and the connector pieces below are RLlib subclasses
    from ray.rllib.algorithms.ppo.torch.default_ppo_torch_rl_module import DefaultPPOTorchRLModule
    from ray.rllib.connectors.connector_v2 import ConnectorV2
    from ray.rllib.connectors.env_to_module.mean_std_filter import MeanStdFilter
    from ray.rllib.core.columns import Columns
except ImportError as e:
    raise ImportError("training/rllib_ppo.py needs RLlib and torch: pip install 'wise-gym[rllib]'") from e

#: Seeds of the harness evaluation at the end (training/train.py's: apart from the README's 10 000+).
EVAL_SEED = 5_000


def load_section(config: Path, task: str) -> dict[str, Any]:
    """The task's section of an RLlib-form YAML config (training/configs/rllib_ppo.yml)."""
    sections = yaml.safe_load(config.read_text())
    if task not in sections:
        raise SystemExit(f"--task: {task} has no section in {config} (it has {sorted(sections)})")
    return sections[task]


#: VecNormalize's clip of normalised observations and rewards (SB3's default, training/train.py's).
NORMALIZE_CLIP = 10.0


class WisePPOTorchRLModule(DefaultPPOTorchRLModule):
    """RLlib's default PPO module with two of SB3's ``ActorCriticPolicy`` choices, from its
    ``model_config``:

    * ``log_std_init``: the free log std (``free_log_std: true``) starts there (SB3's
      ``log_std_init``; training/configs/ppo.yml: -1, an initial action std of exp(-1) = 0.37
      where RLlib's default module starts at 1 and has no option for it);
    * ``ortho_init: true``: SB3's ``ortho_init`` (its default): orthogonal weights of gain sqrt(2)
      in the hidden layers, 0.01 in the policy's output and 1 in the value's, zero biases, so the
      initial policy's mean is about 0 in every state. RLlib documents initialisers for the
      encoder (``fcnet_kernel_initializer``), but its PPO catalog (ray 2.61) passes none to the
      policy and value heads, so the module sets them all here.
    """

    def setup(self) -> None:
        super().setup()
        import torch

        if self.model_config.get("ortho_init"):
            with torch.no_grad():
                heads = ((self.encoder, np.sqrt(2.0)), (self.pi, 0.01), (getattr(self, "vf", None), 1.0))
                for part, gain in heads:
                    if part is None:  # an inference-only module has no value head
                        continue
                    layers = [m for m in part.modules() if isinstance(m, torch.nn.Linear)]
                    for i, layer in enumerate(layers):
                        last = i == len(layers) - 1 and part is not self.encoder
                        torch.nn.init.orthogonal_(layer.weight, gain=gain if last else np.sqrt(2.0))
                        torch.nn.init.zeros_(layer.bias)
        init = self.model_config.get("log_std_init")
        if init is None:
            return
        if not self.model_config.get("free_log_std"):
            raise ValueError("model: log_std_init needs free_log_std: true (a state-independent log std)")
        with torch.no_grad():
            self.pi.log_std.fill_(float(init))


class ScaleRewards(ConnectorV2):
    """VecNormalize's reward normalisation as a learner connector piece: each reward of the train
    batch divided by the running std of the discounted return ``R = gamma R + r`` (a running
    mean and variance over every step seen), then clipped to +-``clip``.

    RLlib's PPO learner cuts each ongoing episode into one chunk per iteration (and adds one
    bootstrap step with reward 0 at the end of each, ``AddOneTsToEpisodesAndTruncate``, before this
    piece); the discounted return of an episode goes on from one chunk to the next, as
    VecNormalize's does from one rollout to the next, and starts from 0 at a new episode. The
    piece fills the batch's rewards column, so RLlib's default ``AddColumnsFromEpisodesToTrainBatch``
    leaves it as it is; the episodes (and so the returns RLlib reports) are left unchanged. Unlike
    VecNormalize, which scales each step's reward by the statistics up to that step, a batch's
    returns update the statistics first and all its rewards are scaled by the result. RLlib
    (2.61) does not checkpoint a learner's connector pieces: a restored run starts these
    statistics anew (they only train; the policy never sees them)."""

    def __init__(
        self,
        input_observation_space: Any = None,
        input_action_space: Any = None,
        *,
        gamma: float,
        clip: float = NORMALIZE_CLIP,
        epsilon: float = 1e-8,
    ) -> None:
        super().__init__(input_observation_space, input_action_space)
        self.gamma, self.clip, self.epsilon = float(gamma), float(clip), float(epsilon)
        # The running statistics of the discounted return (SB3's RunningMeanStd, its initial count).
        self.mean, self.var, self.count = 0.0, 1.0, 1e-4
        # Episode id -> its discounted return at the end of its last chunk, for episodes still going.
        self._returns: dict[str, float] = {}

    @property
    def std(self) -> float:
        return float(np.sqrt(self.var + self.epsilon))

    def _update(self, x: np.ndarray) -> None:
        """The running mean and variance over ``x`` too (Chan et al.'s parallel update, SB3's)."""
        if x.size == 0:
            return
        mean, var, n = float(x.mean()), float(x.var()), x.size
        delta, total = mean - self.mean, self.count + n
        m2 = self.var * self.count + var * n + delta**2 * self.count * n / total
        self.mean, self.var, self.count = self.mean + delta * n / total, m2 / total, total

    def __call__(
        self,
        *,
        rl_module: Any,
        batch: dict[str, Any],
        episodes: list[Any],
        explore: bool | None = None,
        shared_data: dict | None = None,
        **kwargs: Any,
    ) -> Any:
        # PPO's first learner piece adds a bootstrap step to each chunk and a "_<i>" to its id.
        extended = bool((shared_data or {}).get("_added_loss_mask_for_valid_episode_ts"))
        chunks = list(self.single_agent_episode_iterator(episodes, agents_that_stepped_only=False))
        rewards, returns, going = [], [], {}
        for episode in chunks:
            r = np.asarray(episode.get_rewards(slice(0, len(episode))), dtype=np.float64)
            real = len(r) - 1 if extended else len(r)
            key = episode.id_.rsplit("_", 1)[0] if extended else episode.id_
            ret = np.empty(real)
            acc = self._returns.get(key, 0.0)
            for t in range(real):
                acc = acc * self.gamma + r[t]
                ret[t] = acc
            if not episode.is_terminated:
                going[key] = acc
            rewards.append(r)
            returns.append(ret)
        # Episodes that ended (terminated, or truncated and so absent from the next batch) drop out.
        self._returns = going
        self._update(np.concatenate(returns) if returns else np.empty(0))
        std = self.std
        for episode, r in zip(chunks, rewards, strict=True):
            self.add_n_batch_items(
                batch,
                Columns.REWARDS,
                items_to_add=np.clip(r / std, -self.clip, self.clip).astype(np.float32),
                num_items=len(episode),
                single_agent_episode=episode,
            )
        return batch

    def get_state(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        return {"mean": self.mean, "var": self.var, "count": self.count, "returns": dict(self._returns)}

    def set_state(self, state: dict[str, Any]) -> None:
        self.mean, self.var, self.count = state["mean"], state["var"], state["count"]
        self._returns = dict(state["returns"])


def build_config(task: str, section: dict[str, Any], env_runners: int, seed: int) -> Any:
    """The PPOConfig of a section: ``env_runners`` EnvRunners (0: sample in the driver), each one
    WiseVectorEnv of ``section["env_runners"]["num_envs_per_env_runner"]`` craft; with
    ``normalize: true``, observations through a MeanStdFilter and rewards through ScaleRewards."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec

    model = dict(section.get("model", {}))
    # The module's own keys (WisePPOTorchRLModule), beside DefaultModelConfig's.
    own = {key: model.pop(key) for key in ("log_std_init", "ortho_init") if key in model}
    model_config = dataclasses.asdict(DefaultModelConfig(**model)) | own
    training = dict(section.get("training", {}))
    normalize = bool(section.get("normalize", False))
    gamma = float(training.get("gamma", 0.99))
    learner_connector = (
        (lambda obs_space, act_space: ScaleRewards(obs_space, act_space, gamma=gamma)) if normalize else None
    )
    return (
        PPOConfig()
        # The action space is [-1, 1]^2 and the core clips: RLlib need neither rescale nor clip.
        .environment(
            f"wise_gym:{task}",
            env_config=dict(section.get("env_config", {})),
            normalize_actions=False,
            clip_actions=False,
        )
        .env_runners(
            num_env_runners=env_runners,
            gym_env_vectorize_mode="vector_entry_point",
            env_to_module_connector=(
                (lambda env, spaces, device: MeanStdFilter(clip_by_value=NORMALIZE_CLIP))
                if normalize
                else None
            ),
            **section.get("env_runners", {}),
        )
        .training(**training)
        .learners(learner_connector=learner_connector)
        .rl_module(rl_module_spec=RLModuleSpec(module_class=WisePPOTorchRLModule), model_config=model_config)
        .callbacks(on_episode_end=log_success)
        .debugging(seed=seed)
    )


def log_success(*, episode: Any, metrics_logger: Any, **_: Any) -> None:
    """Each ended episode's ``is_success`` (the core's, in the last step's info) into RLlib's metrics
    (``env_runners/is_success``: the mean over the episodes that ended in the iteration)."""
    info = episode.get_infos(-1)
    if "is_success" in info:
        metrics_logger.log_value("is_success", float(info["is_success"]), reduce="mean")


class RLlibPolicy:
    """The deterministic policy of an RLlib PPO module as a callable on observations (N, 14) for the
    benchmark harness: the observations through the run's MeanStdFilter (its statistics frozen), if
    it had one, then the mean of the module's Gaussian, clipped to the action space."""

    def __init__(self, module: Any, obs_filter: Any = None) -> None:
        self.module = module
        self.obs_filter = obs_filter

    @classmethod
    def from_checkpoint(cls, path: Path) -> RLlibPolicy:
        """The policy of an Algorithm checkpoint (``algo.save_to_path``): its module, and the
        MeanStdFilter of its env-to-module connector (the EnvRunners' merged statistics)."""
        from ray.rllib.connectors.env_to_module import EnvToModulePipeline
        from ray.rllib.core import (
            COMPONENT_ENV_RUNNER,
            COMPONENT_ENV_TO_MODULE_CONNECTOR,
            COMPONENT_LEARNER,
            COMPONENT_LEARNER_GROUP,
            COMPONENT_RL_MODULE,
            DEFAULT_MODULE_ID,
        )
        from ray.rllib.core.rl_module.rl_module import RLModule

        path = Path(path)
        module = RLModule.from_checkpoint(
            path / COMPONENT_LEARNER_GROUP / COMPONENT_LEARNER / COMPONENT_RL_MODULE / DEFAULT_MODULE_ID
        )
        # With a local EnvRunner (RLlib's default) the connector is saved under it, else beside it.
        for connector in (
            path / COMPONENT_ENV_RUNNER / COMPONENT_ENV_TO_MODULE_CONNECTOR,
            path / COMPONENT_ENV_TO_MODULE_CONNECTOR,
        ):
            if connector.is_dir():
                return cls(module, mean_std_filter(EnvToModulePipeline.from_checkpoint(connector)))
        raise FileNotFoundError(f"{path}: no {COMPONENT_ENV_TO_MODULE_CONNECTOR} in the checkpoint")

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float32)
        return obs if self.obs_filter is None else self.obs_filter(obs, update=False)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        import torch

        with torch.no_grad():
            out = self.module.forward_inference({"obs": torch.as_tensor(self.normalize(obs))})
        mean = out["action_dist_inputs"][:, :2].numpy()
        return np.clip(mean, -1.0, 1.0)


def mean_std_filter(pipeline: Any) -> Any:
    """The observation filter of the MeanStdFilter piece of an env-to-module pipeline, or None if it
    has none: RLlib's ``utils.filter.MeanStdFilter`` built from the piece's state (its running
    statistics, as the piece's ``set_state`` builds it), to be called with ``update=False``."""
    import tree
    from ray.rllib.utils.filter import MeanStdFilter as ObservationFilter
    from ray.rllib.utils.filter import RunningStat

    pieces = [c for c in pipeline.connectors if isinstance(c, MeanStdFilter)]
    if not pieces:
        return None
    (piece,) = pieces
    (state,) = piece.get_state().values()  # single-agent: one filter
    obs_filter = ObservationFilter(
        state["shape"],
        demean=state["de_mean_to_zero"],
        destd=state["de_std_to_one"],
        clip=state["clip_by_value"],
    )
    obs_filter.running_stats = tree.unflatten_as(
        obs_filter.shape, [RunningStat.from_state(s) for s in state["running_stats"]]
    )
    return obs_filter


def _get(result: dict[str, Any], *path: str, default: float = float("nan")) -> float:
    for key in path:
        if not isinstance(result, dict) or key not in result:
            return default
        result = result[key]
    return float(result)


def train(
    task: str,
    section: dict[str, Any],
    env_runners: int,
    seed: int = 0,
    timesteps: int | None = None,
    iterations: int | None = None,
    progress: bool = True,
) -> tuple[Any, list[dict[str, float]]]:
    """Train until ``timesteps`` env steps (default: the section's) or ``iterations`` iterations;
    the algorithm and one record per iteration."""
    algo = build_config(task, section, env_runners, seed).build_algo()
    goal = int(timesteps if timesteps is not None else section["timesteps"])
    history: list[dict[str, float]] = []
    t0 = time.perf_counter()
    while True:
        result = algo.train()
        steps = _get(result, "num_env_steps_sampled_lifetime")
        wall = time.perf_counter() - t0
        record = {
            "iteration": len(history) + 1,
            "env_steps": steps,
            "wall_time_s": wall,
            "steps_per_s": steps / wall,
            "episode_return_mean": _get(result, "env_runners", "episode_return_mean"),
            "success_rate": _get(result, "env_runners", "is_success"),
            "episodes": _get(result, "env_runners", "num_episodes", default=0.0),
            # RLlib's timers (s, smoothed over iterations): sampling (the EnvRunners, in parallel),
            # the learner's update, and one env.step of a runner's whole batch.
            "sample_s": _get(result, "timers", "env_runner_sampling_timer"),
            "learn_s": _get(result, "timers", "learner_update_timer"),
            "env_step_s": _get(result, "env_runners", "env_step_timer"),
        }
        history.append(record)
        if progress:
            print(json.dumps(record), flush=True)
        if iterations is not None and len(history) >= iterations:
            break
        if iterations is None and steps >= goal:
            break
    return algo, history


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", required=True, help="task id with a section in --config")
    p.add_argument("--config", type=Path, default=Path(__file__).parent / "configs/rllib_ppo.yml")
    p.add_argument("--env-runners", type=int, default=1, help="EnvRunner actors (0: sample in the driver)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--timesteps", type=int, help="env steps to train (default: the config's)")
    group.add_argument("--iterations", type=int, help="training iterations instead of --timesteps")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--address", help="an existing Ray cluster (default: a local one)")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local cluster (default: all)")
    p.add_argument("--json", type=Path, help="write the iterations and the evaluation here")
    p.add_argument("--eval-episodes", type=int, default=256, help="harness episodes at the end (0: none)")
    p.add_argument(
        "--checkpoint", type=Path, help="save the final Algorithm here (default: a temporary directory)"
    )
    p.add_argument(
        "--torch-threads", type=int, default=1, help="torch threads of the learner in this process"
    )
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    if args.env_runners < 0:
        p.error(f"--env-runners: must be at least 0, got {args.env_runners}")
    section = load_section(args.config, args.task)

    import ray
    import torch

    # Small MLPs learn fastest on one thread, and the EnvRunners need the other cores.
    torch.set_num_threads(args.torch_threads)

    if args.address:
        ray.init(address=args.address)
    else:
        ray.init(num_cpus=args.num_cpus, include_dashboard=False)
    try:
        algo, history = train(
            args.task,
            section,
            args.env_runners,
            args.seed,
            timesteps=args.timesteps,
            iterations=args.iterations,
            progress=not args.no_progress,
        )
        record: dict[str, Any] = {
            "command": " ".join(["python", "training/rllib_ppo.py", *(argv or sys.argv[1:])]),
            "task": args.task,
            "env_runners": args.env_runners,
            "num_envs_per_env_runner": section.get("env_runners", {}).get("num_envs_per_env_runner"),
            "seed": args.seed,
            "torch_threads": args.torch_threads,
            "normalize": bool(section.get("normalize", False)),
            "log_std_init": section.get("model", {}).get("log_std_init"),
            "ortho_init": bool(section.get("model", {}).get("ortho_init", False)),
            "ray": ray.__version__,
            "iterations": history,
        }
        with tempfile.TemporaryDirectory(prefix="rllib_ppo-") as scratch:
            checkpoint = Path(algo.save_to_path(str((args.checkpoint or Path(scratch)).resolve())))
            if args.checkpoint:
                record["checkpoint"] = str(args.checkpoint)
            if args.eval_episodes:
                from wise_gym.benchmark import evaluate

                # The policy as it was saved: the module and the observation filter's statistics.
                policy = RLlibPolicy.from_checkpoint(checkpoint)
                score = evaluate(
                    args.task,
                    policy,
                    args.eval_episodes,
                    seed=EVAL_SEED,
                    name="rllib-ppo",
                    **section.get("env_config", {}),
                )
                record["evaluation"] = score.row()
                print(json.dumps(record["evaluation"]))
        algo.stop()
    finally:
        ray.shutdown()
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(record, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
