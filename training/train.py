"""Train a throttle/elevator policy with stable-baselines3 on the Rust batch engine.

    python training/train.py --task WiSE-GroundEffect-v0 --algo ppo --config training/configs/ppo.yml
        [--out models/ground_effect] [--timesteps N] [--seed 0] [--eval-episodes 64] [--no-progress]

The config is a YAML file in the form RL Zoo users know: one section per task id, with ``n_envs``,
``n_timesteps``, ``policy``, ``normalize`` (VecNormalize), ``policy_kwargs`` (a Python dict literal),
``env_kwargs`` (arguments of the environment, e.g. ``randomize: {}``) and the algorithm's keyword
arguments, plus keys of this script's own: ``pretrain`` (start from imitation of a baseline,
DAgger), ``curriculum`` (start distributions by stage, set on the training env through
``WiseVecEnv.set_start``), ``init_from`` (a model.zip to start from, with the ``vecnormalize.pkl``
beside it: fine-tuning a policy of another task, RL Zoo's ``--trained-agent``) and ``keep``
(``last``, the default, or ``best``: the policy of the periodic evaluation with the highest success
rate, ties to the higher return, is the one saved).
``learning_rate``, ``clip_range`` and ``ent_coef`` may be written ``lin_<value>`` as in RL Zoo:
falling linearly from the value to 0 over the run (the entropy coefficient by a callback, as SB3
takes a schedule only for the first two). The run writes TensorBoard logs, checkpoints, a periodic
evaluation through the benchmark harness (seeds 5000+, apart from the README's suite at 10 000+),
and finally ``model.zip`` with ``vecnormalize.pkl`` beside it and ``training.json`` (the command,
the wall time, the evaluations and which one was kept).
"""

from __future__ import annotations

import argparse
import ast
import json
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import torch
import yaml
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from wise_gym.benchmark import VALIDATION_SEED, evaluate
from wise_gym.policies import POLICIES
from wise_gym.sb3 import WiseVecEnv

ALGOS = {"ppo": PPO, "sac": SAC}
TRAINING_EVAL_SEED = VALIDATION_SEED


def pick_torch_threads(policy_kwargs: dict, batch_size: int, candidates: int | None = None) -> int:
    """The torch thread count that runs one Adam step of the policy's MLP fastest here (medians of
    repeated steps, each count measured side by side). Small MLPs are fastest on one thread; more
    threads thrash a loaded machine."""
    import os
    import statistics

    arch = policy_kwargs.get("net_arch", [64, 64])
    if isinstance(arch, dict):
        arch = arch.get("pi", [64, 64])
    layers, width = [], 14
    for h in arch:
        layers += [torch.nn.Linear(width, h), torch.nn.Tanh()]
        width = h
    net = torch.nn.Sequential(*layers, torch.nn.Linear(width, 2))
    opt = torch.optim.Adam(net.parameters(), lr=1e-4)
    x = torch.randn(batch_size, 14)
    before = torch.get_num_threads()
    best, best_time = 1, float("inf")
    for n in range(1, (candidates or os.cpu_count() or 1) + 1):
        torch.set_num_threads(n)
        times = []
        for _ in range(15):
            t0 = time.perf_counter()
            opt.zero_grad()
            net(x).square().mean().backward()
            opt.step()
            times.append(time.perf_counter() - t0)
        t = statistics.median(times[3:])
        if t < best_time:
            best, best_time = n, t
    torch.set_num_threads(before)
    return best


class Curriculum(BaseCallback):
    """Start distributions by stage: ``stages`` is a list of ``{"until": timesteps or None,
    "start": {...} or None}`` (None: the task file's ``[start]``); each stage's start is set on the
    training env (``WiseVecEnv.set_start``, through SB3's wrappers) when training reaches it, and
    every later reset draws from it."""

    def __init__(self, stages: list[dict]) -> None:
        super().__init__()
        self.stages = stages
        self.stage = -1

    def _current(self) -> int:
        for i, stage in enumerate(self.stages):
            until = stage.get("until")
            if until is None or self.num_timesteps < float(until):
                return i
        return len(self.stages) - 1

    def _on_training_start(self) -> None:
        self._apply()

    def _on_step(self) -> bool:
        self._apply()
        return True

    def _apply(self) -> None:
        i = self._current()
        if i != self.stage:
            self.stage = i
            self.training_env.env_method("set_start", self.stages[i].get("start"))
            print(
                f"[{self.num_timesteps:>9}] curriculum stage {i}: start {self.stages[i].get('start')}",
                flush=True,
            )


def linear_schedule(text: object, key: str) -> float | None:
    """The initial value of RL Zoo's ``lin_<value>`` (a linear fall to 0 over the run), or None
    when ``text`` is a plain number."""
    if not (isinstance(text, str) and text.startswith("lin_")):
        return None
    try:
        value = float(text[4:])
    except ValueError:
        raise SystemExit(f"{key}: expected a number or lin_<number>, got {text!r}") from None
    if not value >= 0.0:
        raise SystemExit(f"{key}: expected a value >= 0 after lin_, got {text!r}")
    return value


class EntropySchedule(BaseCallback):
    """The entropy coefficient falling linearly from ``initial`` to 0 over the run: exploration
    early (off the water), none left for the hold, where the policy's spread is the error."""

    def __init__(self, initial: float, total: int) -> None:
        super().__init__()
        self.initial, self.total = initial, total

    def _apply(self) -> None:
        self.model.ent_coef = self.initial * max(0.0, 1.0 - self.num_timesteps / self.total)

    def _on_training_start(self) -> None:
        self._apply()

    def _on_rollout_end(self) -> None:  # before each update
        self._apply()
        self.logger.record("train/ent_coef", self.model.ent_coef)

    def _on_step(self) -> bool:
        return True


class HarnessEval(BaseCallback):
    """Every ``every`` steps, score the current policy with the benchmark harness; with ``keep_best``
    the best policy so far (success rate, then return) is saved to ``best_dir``."""

    def __init__(
        self,
        task: str,
        every: int,
        episodes: int,
        normalizer: VecNormalize | None,
        env_kwargs: dict | None = None,
        best_dir: Path | None = None,
    ) -> None:
        super().__init__()
        self.task, self.every, self.episodes, self.normalizer = task, every, episodes, normalizer
        self.env_kwargs = env_kwargs or {}
        self.best_dir = best_dir
        self.best: dict | None = None
        self.last_eval = 0
        self.history: list[dict] = []

    def policy(self, obs: np.ndarray) -> np.ndarray:
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        return self.model.predict(obs, deterministic=True)[0]

    def score(self) -> dict:
        s = evaluate(
            self.task, self.policy, self.episodes, TRAINING_EVAL_SEED, name="training", **self.env_kwargs
        ).row()
        s["timesteps"] = int(self.num_timesteps)
        self.history.append(s)
        if getattr(self.model, "_logger", None) is not None:  # set once learning has started
            for key in ("success_rate", "crash_rate", "height_rmse_m", "mean_return", "water_contact_rate"):
                self.logger.record(f"harness/{key}", s[key])
        if self.best_dir is not None and (
            self.best is None
            or (s["success_rate"], s["mean_return"]) > (self.best["success_rate"], self.best["mean_return"])
        ):
            self.best = s
            self.save_to(self.best_dir)
        return s

    def save_to(self, folder: Path) -> None:
        """The current policy (marked for the harness) and its normaliser into ``folder``."""
        folder.mkdir(parents=True, exist_ok=True)
        self.model.trained_with_vecnormalize = self.normalizer is not None
        self.model.save(folder / "model.zip")
        if self.normalizer is not None:
            self.normalizer.save(str(folder / "vecnormalize.pkl"))

    def _on_step(self) -> bool:
        if self.num_timesteps - self.last_eval >= self.every:
            self.last_eval = self.num_timesteps
            s = self.score()
            print(
                f"[{s['timesteps']:>9}] success {s['success_rate']:.1%} crash {s['crash_rate']:.1%} "
                f"rmse {s['height_rmse_m']:.3f} return {s['mean_return']:.1f}",
                flush=True,
            )
        return True


def pretrain_from_controller(
    model,
    env: VecNormalize | None,
    task: str,
    controller: str,
    steps: int,
    epochs: int,
    lr: float,
    iterations: int = 1,
) -> dict:
    """Imitation of a baseline controller: DAgger (Ross, Gordon & Bagnell 2011). The first pass
    rolls out the controller (which also fits the observation normaliser); each further pass rolls
    out the current policy and labels the states it visits with the controller's actions; the
    policy's mean action is regressed on all the labels gathered so far."""
    from wise_gym.benchmark import load_policy

    venv = model.get_env()
    n = venv.num_envs
    policy = model.policy
    opt = torch.optim.Adam(policy.parameters(), lr=lr)
    raw_xs: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    losses: list[float] = []
    for it in range(iterations):
        ctl = load_policy(controller, task, n)
        if hasattr(ctl, "reset"):
            ctl.reset(None)
        obs = venv.reset()
        raw = env.get_original_obs() if env is not None else obs
        for _ in range(max(steps // n, 1)):
            label = np.asarray(ctl(raw), dtype=np.float32)
            act = label if it == 0 else model.predict(obs, deterministic=True)[0]
            raw_xs.append(raw.copy())
            ys.append(label)
            obs, _, done, _ = venv.step(act)
            raw = env.get_original_obs() if env is not None else obs
            if done.any() and hasattr(ctl, "reset"):
                ctl.reset(done)
        x = np.concatenate(raw_xs)
        if env is not None:
            x = env.normalize_obs(x)
        y = np.concatenate(ys)
        # Where the controller sits on an actuator limit, aim the Gaussian's mean past it, so that
        # exploration noise keeps the clipped action on the limit (a take-off needs full throttle).
        y = np.where(np.abs(y) >= 1.0, np.sign(y) * 1.5, y)
        xt = torch.as_tensor(x, dtype=torch.float32)
        yt = torch.as_tensor(y, dtype=torch.float32)
        for _ in range(epochs):
            perm = torch.randperm(len(xt))
            for i in range(0, len(xt), 4096):
                idx = perm[i : i + 4096]
                mean = policy.get_distribution(xt[idx]).distribution.mean
                loss = torch.nn.functional.mse_loss(mean, yt[idx])
                opt.zero_grad()
                loss.backward()
                opt.step()
            losses.append(loss.item())
    return {
        "controller": controller,
        "iterations": iterations,
        "samples": int(sum(len(v) for v in raw_xs)),
        "epochs": epochs,
        "final_mse": losses[-1],
    }


def start_from(model, norm: VecNormalize | None, path: Path) -> None:
    """The policy and value networks of the model at ``path`` (same spaces and architecture), and the
    observation and return statistics of the ``vecnormalize.pkl`` beside it into ``norm``, which goes
    on updating them on the new task."""
    import pickle

    model.set_parameters(str(path), exact_match=True, device="cpu")
    stats = path.parent / "vecnormalize.pkl"
    if norm is None:
        return
    if not stats.is_file():
        raise SystemExit(f"init_from: {path} has no vecnormalize.pkl beside it, and this run normalises")
    with stats.open("rb") as f:
        old = pickle.load(f)
    norm.obs_rms, norm.ret_rms = old.obs_rms, old.ret_rms


def load_config(path: Path, task: str) -> dict:
    with path.open() as f:
        cfg = yaml.safe_load(f)
    if task not in cfg:
        raise SystemExit(f"--config: {path} has no section for {task} (it has {sorted(cfg)})")
    hp = dict(cfg[task])
    if isinstance(hp.get("policy_kwargs"), str):
        hp["policy_kwargs"] = parse_kwargs(hp["policy_kwargs"])
    return hp


def parse_kwargs(text: str) -> dict:
    """``dict(a=1, b=[2, 3])`` (RL Zoo's form) or a dict literal, with literal values only."""
    node = ast.parse(text, mode="eval").body
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "dict"
        and not node.args
    ):
        return {kw.arg: ast.literal_eval(kw.value) for kw in node.keywords}
    value = ast.literal_eval(node)
    if not isinstance(value, dict):
        raise SystemExit(f"policy_kwargs: expected dict(...) or a dict literal, got {text!r}")
    return value


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True)
    p.add_argument("--algo", choices=sorted(ALGOS), default="ppo")
    p.add_argument("--config", type=Path, required=True)
    p.add_argument("--out", type=Path, default=None, help="output folder (default models/<task>)")
    p.add_argument("--timesteps", type=float, default=None, help="override n_timesteps")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--eval-every", type=float, default=None, help="timesteps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=64)
    p.add_argument("--threads", type=int, default=None, help="engine threads (default: all cores)")
    p.add_argument(
        "--torch-threads",
        default="auto",
        help="torch threads, or 'auto': the fastest, measured on the policy",
    )
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)

    hp = load_config(args.config, args.task)
    written = dict(hp)  # as the file writes them (``lin_...`` schedules become callables below)
    n_envs = int(hp.pop("n_envs", 16))
    total = int(args.timesteps if args.timesteps is not None else float(hp.pop("n_timesteps")))
    hp.pop("n_timesteps", None)
    policy = hp.pop("policy", "MlpPolicy")
    policy = POLICIES.get(policy, policy)  # wise_gym.policies' own, by name; else SB3's
    normalize = hp.pop("normalize", True)
    eval_every = int(args.eval_every or hp.pop("eval_every", max(total // 10, 1)))
    hp.pop("eval_every", None)
    pretrain = hp.pop("pretrain", None)
    curriculum = hp.pop("curriculum", None)
    keep = hp.pop("keep", "last")
    init_from = hp.pop("init_from", None)
    if init_from is not None and not Path(init_from).is_file():
        raise SystemExit(f"init_from: expected the path of a model.zip, got {init_from!r} (no such file)")
    if keep not in ("last", "best"):
        raise SystemExit(f"keep: expected 'last' or 'best', got {keep!r}")
    for key in ("learning_rate", "clip_range"):
        initial = linear_schedule(hp.get(key), key)
        if initial is not None:
            hp[key] = lambda progress_remaining, v=initial: progress_remaining * v
    ent_initial = linear_schedule(hp.get("ent_coef"), "ent_coef")
    if ent_initial is not None:
        if args.algo != "ppo":
            raise SystemExit(f"ent_coef: lin_<value> is a schedule of PPO's coefficient, not {args.algo}'s")
        hp["ent_coef"] = ent_initial
    # RL Zoo's key: arguments of the environment (e.g. `randomize: {}`), for training and its evaluations.
    env_kwargs = hp.pop("env_kwargs", None) or {}
    out = args.out or Path("models") / args.task
    out.mkdir(parents=True, exist_ok=True)
    torch_threads = (
        pick_torch_threads(hp.get("policy_kwargs", {}), int(hp.get("batch_size", 64)))
        if args.torch_threads == "auto"
        else int(args.torch_threads)
    )
    torch.set_num_threads(torch_threads)
    print(f"torch threads: {torch_threads}", flush=True)

    env = VecMonitor(WiseVecEnv(args.task, num_envs=n_envs, num_threads=args.threads, **env_kwargs))
    norm = None
    if normalize:
        env = norm = VecNormalize(env, norm_obs=True, norm_reward=True, gamma=hp.get("gamma", 0.99))
    env.seed(args.seed)
    model = ALGOS[args.algo](
        policy, env, seed=args.seed, device="cpu", tensorboard_log=str(out / "tb"), verbose=0, **hp
    )
    best_dir = out / "best" if keep == "best" else None
    harness = HarnessEval(args.task, eval_every, args.eval_episodes, norm, env_kwargs, best_dir)
    if init_from is not None:
        start_from(model, norm, Path(init_from))
        harness.init_callback(model)
        s = harness.score()
        print(f"initialised from {init_from}; success {s['success_rate']:.1%}", flush=True)
    checkpoints = CheckpointCallback(
        save_freq=max(eval_every // n_envs, 1),
        save_path=str(out / "checkpoints"),
        save_vecnormalize=normalize,
    )
    start = time.perf_counter()
    pretrained = None
    if pretrain is not None:
        pretrained = pretrain_from_controller(
            model,
            norm,
            args.task,
            pretrain["controller"],
            int(float(pretrain.get("steps", 1e6))),
            int(pretrain.get("epochs", 10)),
            float(pretrain.get("learning_rate", 1e-3)),
            int(pretrain.get("iterations", 1)),
        )
        harness.init_callback(model)
        s = harness.score()
        print(f"behaviour cloning: {pretrained}; success {s['success_rate']:.1%}", flush=True)
    callbacks = [harness, checkpoints] + ([Curriculum(curriculum)] if curriculum else [])
    if ent_initial is not None:
        callbacks.append(EntropySchedule(ent_initial, total))
    model.learn(total, callback=CallbackList(callbacks), progress_bar=not args.no_progress)
    wall = time.perf_counter() - start
    final = harness.score()
    # Marks the model so that the harness refuses to score it on raw observations.
    harness.save_to(out)
    kept = final
    if best_dir is not None and harness.best is not None:
        kept = harness.best
        for name in ("model.zip", "vecnormalize.pkl"):
            if (best_dir / name).exists():
                (out / name).write_bytes((best_dir / name).read_bytes())
    summary = {
        "command": " ".join(
            shlex.quote(a)
            for a in [sys.executable.split("/")[-1], "training/train.py", *(argv or sys.argv[1:])]
        ),
        "task": args.task,
        "algo": args.algo,
        "timesteps": total,
        "wall_time_s": round(wall, 1),
        "torch_threads": torch_threads,
        "config": str(args.config),
        "hyperparameters": {k: repr(written.get(k, v)) for k, v in hp.items()},
        "env_kwargs": env_kwargs,
        "pretraining": pretrained,
        "init_from": init_from,
        "eval_seed": TRAINING_EVAL_SEED,
        "final_training_eval": final,
        "kept": keep,
        "kept_eval": kept,
        "history": harness.history,
    }
    (out / "training.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"saved {out / 'model.zip'} after {wall:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
