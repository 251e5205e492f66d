"""The RLlib throughput table and learning curves from the records of training/rllib_ppo.py --json.

    python benchmarks/rllib_report.py \\
        --throughput runs/rllib/throughput_1.json runs/rllib/throughput_2.json \\
        --curve runs/rllib/curve_ground_effect.json runs/rllib/curve_rough.json \\
        --markdown benchmarks/rllib.md --figure docs/figures/rllib_ppo.png \\
        --compare models/WiSE-GroundEffectRough-v0/training.json

Each ``--curve`` gets its table, its harness score at the end and a row of the figure; a
``--compare`` SB3 training.json goes with the curve of its task. The markdown file's text from the
line ``<!-- notes -->`` on (the analysis, written by hand) is kept when it is regenerated.

Throughput is the env steps sampled per second of wall time over the iterations after the first
(which carries the actors' start), learner updates included; the timers are RLlib's own (smoothed
over iterations), per iteration: sampling (the EnvRunners in parallel), the learner's update, and
one ``env.step`` of a runner's whole batch.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any


def _load(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text())


def throughput_rows(records: list[dict[str, Any]]) -> list[str]:
    """One markdown row per run: runners, craft per runner, steps/s and the timers."""
    rows = []
    for rec in records:
        its = rec["iterations"]
        first, last = its[0], its[-1]
        rate = (last["env_steps"] - first["env_steps"]) / (last["wall_time_s"] - first["wall_time_s"])
        step_ms = last["env_step_s"] * 1e3
        per_craft = step_ms * 1e3 / rec["num_envs_per_env_runner"]
        rows.append(
            f"| {rec['env_runners']} | {rec['num_envs_per_env_runner']} | {len(its) - 1} | {rate:,.0f} | "
            f"{last['sample_s']:.2f} | {last['learn_s']:.2f} | {step_ms:.2f} | {per_craft:.1f} |"
        )
    return rows


def curve_rows(record: dict[str, Any], every: int) -> list[str]:
    rows = []
    its = record["iterations"]
    for i, it in enumerate(its):
        if i % every and i != len(its) - 1:
            continue
        ret, ok = it["episode_return_mean"], it["success_rate"]
        rows.append(
            f"| {it['iteration']} | {it['env_steps'] / 1e6:.2f} | {it['wall_time_s']:.0f} | "
            f"{'-' if math.isnan(ret) else f'{ret:.1f}'} | {'-' if math.isnan(ok) else f'{ok:.1%}'} |"
        )
    return rows


def figure(records: list[dict[str, Any]], path: Path, sb3: dict[str, dict[str, Any]]) -> None:
    """Per record, a row of return and success against env steps: RLlib's episodes ended in
    training (exploring), its deterministic policy in the harness at the end, and SB3's harness
    evaluations of the same task (``sb3``, by task)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(records), 2, figsize=(9, 3.2 * len(records)), dpi=110, squeeze=False)
    for record, (a, b) in zip(records, axes, strict=True):
        its = record["iterations"]
        steps = [it["env_steps"] / 1e6 for it in its]
        a.plot(steps, [it["episode_return_mean"] for it in its], label="RLlib, episodes in training")
        b.plot(steps, [100 * it["success_rate"] for it in its], label="RLlib, episodes in training")
        if "evaluation" in record:
            ev = record["evaluation"]
            a.plot([steps[-1]], [ev["mean_return"]], "s", label="RLlib, harness (deterministic)")
            b.plot([steps[-1]], [100 * ev["success_rate"]], "s", label="RLlib, harness (deterministic)")
        other = sb3.get(record["task"])
        if other is not None:
            hist = other["history"]
            x = [h["timesteps"] / 1e6 for h in hist]
            label = "SB3 train.py from scratch, harness"
            a.plot(x, [h["mean_return"] for h in hist], "o--", label=label)
            b.plot(x, [100 * h["success_rate"] for h in hist], "o--", label=label)
        a.set_ylabel("mean return")
        b.set_ylabel("success (%)")
        b.set_ylim(-2, 102)
        b.legend(fontsize=7)
        a.set_title(
            f"{record['task']}: {record['env_runners']} EnvRunners x "
            f"{record['num_envs_per_env_runner']} craft, seed {record['seed']}",
            fontsize=9,
            loc="left",
        )
    for ax in axes[-1]:
        ax.set_xlabel("env steps (millions)")
    fig.suptitle(
        "RLlib PPO with SB3's recipe (MeanStdFilter, reward scaling, log std -1, orthogonal init)"
        " against SB3",
        fontsize=10,
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def curve_section(record: dict[str, Any], every: int, sb3: dict[str, Any] | None) -> list[str]:
    lines = [
        f"Learning curve on {record['task']} (`{record['command']}`):",
        "",
        "| iteration | env steps (M) | wall time (s) | mean return | success |",
        "|---|---|---|---|---|",
        *curve_rows(record, every),
    ]
    if "evaluation" in record:
        ev = record["evaluation"]
        lines += [
            "",
            f"Its deterministic policy, from the checkpoint (module and MeanStdFilter statistics), in the "
            f"harness ({ev['episodes']} episodes, seeds 5000+): success {ev['success_rate']:.1%}, crash "
            f"{ev['crash_rate']:.1%}, mean return {ev['mean_return']:.1f}, height RMSE "
            f"{ev['height_rmse_m']:.3f} m.",
        ]
    if sb3 is not None:
        lines += [
            "",
            f"SB3 on the same task (`{sb3['command']}`, {sb3['wall_time_s']:.0f} s for "
            f"{sb3['timesteps'] / 1e6:.0f} M steps), its evaluations during training "
            f"({sb3['history'][0]['episodes']} episodes, seeds {sb3['eval_seed']}+):",
            "",
            "| env steps (M) | success | mean return |",
            "|---|---|---|",
            *(
                f"| {h['timesteps'] / 1e6:.2f} | {h['success_rate']:.1%} | {h['mean_return']:.1f} |"
                for h in sb3["history"]
            ),
        ]
    return lines


NOTES = "<!-- notes -->"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throughput", type=Path, nargs="+", required=True)
    p.add_argument("--curve", type=Path, nargs="+", required=True)
    p.add_argument("--markdown", type=Path)
    p.add_argument("--figure", type=Path)
    p.add_argument("--every", type=int, default=10, help="curve rows: every n-th iteration")
    p.add_argument(
        "--compare", type=Path, nargs="*", default=[], help="SB3 training.json files, for their evaluations"
    )
    args = p.parse_args(argv)
    runs = [_load(path) for path in args.throughput]
    curves = [_load(path) for path in args.curve]
    sb3 = {rec["task"]: rec for rec in map(_load, args.compare)}
    first = runs[0]
    lines = [
        "# RLlib PPO on the native vector env",
        "",
        f"ray {first['ray']} (new API stack), torch {first['torch_threads']} thread in the learner, on this "
        "2-core machine (shared with other work while measuring: read the ratios more than the absolutes).",
        "Each EnvRunner holds one `WiseVectorEnv` of "
        f'{first["num_envs_per_env_runner"]} craft (`gym_env_vectorize_mode="vector_entry_point"`); '
        "observations through RLlib's `MeanStdFilter` env-to-module connector, rewards scaled by the "
        "script's `ScaleRewards` learner connector, the log std free and started at -1, SB3's orthogonal "
        "initialisation (SB3's recipe, `training/configs/rllib_ppo.yml`). Made by "
        "`training/rllib_ppo.py` and `benchmarks/rllib_report.py` (commands below and in the README).",
        "",
        f"Throughput (`{first['command']}`, and with `--env-runners 2`):",
        "",
        "| EnvRunners | craft per runner | iterations | env steps/s | sampling (s/iteration) | "
        "learner (s/iteration) | one env.step of the batch (ms) | per craft-step (µs) |",
        "|---|---|---|---|---|---|---|---|",
        *throughput_rows(runs),
    ]
    for record in curves:
        lines += ["", *curve_section(record, args.every, sb3.get(record["task"]))]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        old = args.markdown.read_text() if args.markdown.exists() else ""
        notes = old[old.index(NOTES) :] if NOTES in old else NOTES + "\n"
        args.markdown.write_text(text + "\n" + notes)
    if args.figure:
        figure(curves, args.figure, sb3)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
