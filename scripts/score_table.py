"""The README's controller table: every baseline and every shipped model on each task, scored by the
harness on the evaluation suite (seeds 10 000+, never used in training)."""

from __future__ import annotations

import argparse
from pathlib import Path

from wise_gym.benchmark import EVALUATION_SEED, evaluate, markdown

ROOT = Path(__file__).resolve().parents[1]
TASKS = {
    "WiSE-TakeOff-v1": ["openloop", "pid", "lqr"],
    "WiSE-TakeOff-v0": ["openloop", "pid", "lqr"],
    "WiSE-GroundEffect-v0": ["pid", "lqr"],
}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--episodes", type=int, default=256)
    p.add_argument("--markdown", type=Path)
    args = p.parse_args()
    scores = []
    for task, baselines in TASKS.items():
        for name in baselines:
            scores.append(evaluate(task, name, args.episodes, EVALUATION_SEED, progress=True))
        model = ROOT / "models" / task / "model.zip"
        if model.exists():
            scores.append(
                evaluate(
                    task, str(model), args.episodes, EVALUATION_SEED, name="PPO (shipped)", progress=True
                )
            )
    table = markdown(scores)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
