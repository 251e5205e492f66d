"""PPO with RLlib (new API stack) on the native vector env: every EnvRunner steps one WiseVectorEnv.

    python training/rllib_ppo.py --task WiSE-GroundEffectRough-v0 --config training/configs/rllib_ppo.yml
        [--env-runners 1] [--timesteps N | --iterations K] [--seed 0] [--address ADDRESS]
        [--num-cpus N] [--json FILE] [--eval-episodes 256] [--no-progress]

The environment is given to RLlib as the Gymnasium id ``wise_gym:<task>`` with
``gym_env_vectorize_mode="vector_entry_point"``: each EnvRunner calls ``gymnasium.make_vec``,
which builds one ``WiseVectorEnv`` of ``num_envs_per_env_runner`` craft (importing wise_gym
registers the ids), so a step of all its craft is one call into the core; rewards, terminations
and autoresets (Gymnasium's next-step mode, what RLlib expects) are the core's. With
``--address`` the runners go to an existing Ray cluster (``ray start --head``), else a local one
of ``--num-cpus`` CPUs is started. The run prints and writes (``--json``) one record per training
iteration (env steps, wall time, steps per second, the mean return and success rate of the
episodes that ended), then scores the deterministic policy with the benchmark harness. The
policies the project ships are SB3's (training/train.py).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

#: Seeds of the harness evaluation at the end (training/train.py's: apart from the README's 10 000+).
EVAL_SEED = 5_000


def load_section(config: Path, task: str) -> dict[str, Any]:
    """The task's section of an RLlib-form YAML config (training/configs/rllib_ppo.yml)."""
    sections = yaml.safe_load(config.read_text())
    if task not in sections:
        raise SystemExit(f"--task: {task} has no section in {config} (it has {sorted(sections)})")
    return sections[task]


def build_config(task: str, section: dict[str, Any], env_runners: int, seed: int) -> Any:
    """The PPOConfig of a section: ``env_runners`` EnvRunners (0: sample in the driver), each one
    WiseVectorEnv of ``section["env_runners"]["num_envs_per_env_runner"]`` craft."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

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
            **section.get("env_runners", {}),
        )
        .training(**section.get("training", {}))
        .rl_module(model_config=DefaultModelConfig(**section.get("model", {})))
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
    benchmark harness: the mean of its Gaussian, clipped to the action space."""

    def __init__(self, module: Any) -> None:
        self.module = module

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        import torch

        with torch.no_grad():
            out = self.module.forward_inference({"obs": torch.as_tensor(np.asarray(obs, dtype=np.float32))})
        mean = out["action_dist_inputs"][:, :2].numpy()
        return np.clip(mean, -1.0, 1.0)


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
            "ray": ray.__version__,
            "iterations": history,
        }
        if args.eval_episodes:
            from wise_gym.benchmark import evaluate

            score = evaluate(
                args.task,
                RLlibPolicy(algo.get_module()),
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
