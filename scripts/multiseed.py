"""Learning results over several training seeds, reported as IQM with 95 % stratified-bootstrap
intervals (``rliable``; Agarwal et al. 2021, "Deep RL at the edge of the statistical precipice"),
beside the baselines on the same evaluation suite.

    python scripts/multiseed.py --task WiSE-GroundEffect-v0 --config training/configs/ppo.yml \\
        --seeds 0 1 2 3 4 [--runs runs/multiseed] [--episodes 256] [--markdown FILE] [--json FILE]

Each seed is trained by ``training/train.py`` into ``RUNS/<task>/seed<k>`` (a run already there is
re-scored, not retrained: ``--retrain`` to train again), then every run and every baseline is
scored by the harness on the evaluation suite (seeds 10 000+, never used in training). Per run:
the success rate and the task's main error (ground effect: the RMS height error; take-off v0: the time
to lift off; take-off v1: the time to a clean take-off, over the successful episodes). The intervals
are over runs, so they say how much a result depends on the seed.

With ``--population P`` each entry of ``--seeds`` is a trial of P runs trained on their own
seeds (trial s: seeds s, s + n, ..., s + (P - 1) n, n the number of trials), of which the one
that does best on the validation seeds (5000+, ``--validation-episodes`` episodes: success rate,
then mean return) is the trial's result on the suite. The intervals are then over trials: how
much the result of "train P runs and keep the best on validation" depends on the seeds.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from wise_gym.benchmark import EVALUATION_SEED, VALIDATION_SEED, evaluate

ROOT = Path(__file__).resolve().parents[1]
#: The task's main error: a field of the harness Score, and its label.
MAIN_ERROR = {
    "WiSE-GroundEffect-v0": ("height_rmse_m", "height RMSE (m)"),
    "WiSE-TakeOff-v0": ("liftoff_time_s", "lift-off time (s)"),
    "WiSE-TakeOff-v1": ("success_time_s", "time to success (s)"),
}
BASELINES = {task: ["pid", "lqr"] for task in MAIN_ERROR}


def iqm_interval(values: np.ndarray, reps: int = 5000, seed: int = 0) -> tuple[float, float, float]:
    """IQM of per-run values and its 95 % stratified-bootstrap interval (rliable)."""
    import warnings

    from rliable import library as rly
    from rliable import metrics

    scores = {"runs": np.asarray(values, dtype=float).reshape(-1, 1)}
    with warnings.catch_warnings():
        # rliable 1.2 hands arch its `random_state`, which arch 7 deprecates: seeded all the same.
        warnings.simplefilter("ignore", FutureWarning)
        point, interval = rly.get_interval_estimates(
            scores,
            lambda x: np.array([metrics.aggregate_iqm(x)]),
            reps=reps,
            random_state=np.random.RandomState(seed),
        )
    return float(point["runs"][0]), float(interval["runs"][0, 0]), float(interval["runs"][1, 0])


def train(task: str, config: Path, seed: int, out: Path, timesteps: float | None) -> None:
    cmd = [sys.executable, str(ROOT / "training/train.py"), "--task", task, "--algo", "ppo"]
    cmd += ["--config", str(config), "--out", str(out), "--seed", str(seed), "--no-progress"]
    if timesteps is not None:
        cmd += ["--timesteps", str(timesteps)]
    subprocess.run(cmd, check=True, cwd=ROOT)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True, choices=sorted(MAIN_ERROR))
    p.add_argument("--config", type=Path, required=True)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--runs", type=Path, default=ROOT / "runs/multiseed")
    p.add_argument("--episodes", type=int, default=256)
    p.add_argument("--timesteps", type=float, default=None, help="override the config's n_timesteps")
    p.add_argument("--retrain", action="store_true")
    p.add_argument("--population", type=int, default=1, help="runs per trial, the best on validation kept")
    p.add_argument("--validation-episodes", type=int, default=64)
    p.add_argument("--markdown", type=Path)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    if args.population < 1:
        p.error(f"--population: expected a number of runs >= 1, got {args.population}")
    key, label = MAIN_ERROR[args.task]
    every: list = []  # every run's score on the suite, in training-seed order
    walls: list[float] = []
    runs = []  # each trial's result: its run, or the one of its runs kept on validation
    trials = []
    for trial, seed in enumerate(args.seeds):
        members = [seed + j * len(args.seeds) for j in range(args.population)]
        validation, scores = [], []
        for member in members:
            out = args.runs / args.task / f"seed{member}"
            if args.retrain or not (out / "model.zip").exists():
                train(args.task, args.config, member, out, args.timesteps)
            meta = out / "training.json"
            walls.append(json.loads(meta.read_text())["wall_time_s"] if meta.exists() else math.nan)
            model = str(out / "model.zip")
            scores.append(evaluate(args.task, model, args.episodes, EVALUATION_SEED, name=f"seed {member}"))
            print(f"seed {member}: success {scores[-1].success_rate:.1%}", flush=True)
            if args.population > 1:
                validation.append(evaluate(args.task, model, args.validation_episodes, VALIDATION_SEED))
                print(f"seed {member}: validation success {validation[-1].success_rate:.1%}", flush=True)
        every += scores
        best = 0
        if validation:
            ranked = [(v.success_rate, v.mean_return) for v in validation]
            best = ranked.index(max(ranked))
        chosen = members[best]
        score = scores[best]
        if args.population > 1:
            score = dataclasses.replace(score, controller=f"trial {trial} (seed {chosen})")
        runs.append(score)
        trials.append(
            {
                "seeds": members,
                "chosen": chosen,
                "validation_success": [v.success_rate for v in validation],
                "validation_return": [v.mean_return for v in validation],
                "suite_success": [r.success_rate for r in scores],
            }
        )
        print(f"{score.controller}: success {score.success_rate:.1%}, {label} {getattr(score, key):.3f}")

    def iqm_row(who: str, scores: list) -> str:
        success = np.array([s.success_rate for s in scores])
        error = np.array([getattr(s, key) for s in scores])
        return (
            f"| PPO, {who} (IQM [95 % CI]) | "
            + "{:.1%} [{:.1%}, {:.1%}]".format(*iqm_interval(success))
            + " | "
            + ("{:.3f} [{:.3f}, {:.3f}]".format(*iqm_interval(error)) if np.isfinite(error).all() else "-")
            + f" | {success.min():.1%} – {success.max():.1%} |"
        )

    one = args.population == 1
    rows = [iqm_row(f"{len(every)} seeds", every)]
    if not one:
        rows.append(iqm_row(f"{len(runs)} trials, best of {args.population} on validation", runs))
    baselines = {}
    for name in BASELINES[args.task]:
        s = evaluate(args.task, name, args.episodes, EVALUATION_SEED)
        baselines[name] = s.row()
        value = getattr(s, key)
        rows.append(f"| {name} | {s.success_rate:.1%} | {'-' if math.isnan(value) else f'{value:.3f}'} | |")
    table = "\n".join(
        [
            f"{args.task}, {args.episodes} episodes per run (seeds {EVALUATION_SEED}+), "
            f"config `{args.config}`",
            "",
            f"| controller | success | {label} | success range over {'seeds' if one else 'runs, trials'} |",
            "|---|---|---|---|",
            *rows,
            "",
            f"Training wall time per run on this machine: median {np.nanmedian(walls):.0f} s "
            f"(range {np.nanmin(walls):.0f}–{np.nanmax(walls):.0f} s).",
        ]
    )
    if args.population > 1:
        lines = [
            "",
            f"Each trial trains {args.population} runs and keeps the best on {args.validation_episodes} "
            f"validation episodes (seeds {VALIDATION_SEED}+):",
            "",
            "| trial | training seeds | validation success | success on the suite | kept |",
            "|---|---|---|---|---|",
        ]
        for k, (t, r) in enumerate(zip(trials, runs, strict=True)):
            val = " / ".join(f"{v:.1%}" for v in t["validation_success"])
            suite = " / ".join(f"{v:.1%}" for v in t["suite_success"])
            seeds = ", ".join(str(m) for m in t["seeds"])
            lines.append(f"| {k} | {seeds} | {val} | {suite} | seed {t['chosen']}: {r.success_rate:.1%} |")
        table += "\n" + "\n".join(lines)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    if args.json:
        args.json.write_text(
            json.dumps(
                {
                    "runs": [s.row() for s in runs],
                    "every_run": [s.row() for s in every],
                    "trials": trials,
                    "wall_time_s": walls,
                    "baselines": baselines,
                },
                indent=2,
            )
            + "\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
