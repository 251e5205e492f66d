"""From how many craft a step pays for the thread pool: the pure-Rust task batch
(``examples/task_replay``) on the episode mix of each task at small N, on one thread against
two threads with the pool always used (``--serial-below 1``), side by side in one run.

The PID's actions are recorded once at the largest N (``bench_envs.record``) and every N flies
the first N of those craft, so each row is the same episodes. Medians of repeats, µs per
control step of the whole batch.

    python benchmarks/bench_threshold.py [--sizes 1,2,4,8,16,24,32,48,64,96,128] [--repeats 15]
        [--tasks ground_effect,takeoff_v1] [--markdown FILE]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import tempfile
from pathlib import Path

from bench_envs import ROOT, TASK_IDS, record


def step_time(binary: Path, task: str, path: Path, n: int, threads: int, steps: int) -> float:
    """Seconds per control step of ``n`` craft (one run over the recorded steps)."""
    cmd = [str(binary), "--task", task, "--num-envs", str(n), "--threads", str(threads)]
    cmd += ["--actions", str(path), "--repeats", "1", "--serial-below", "1" if threads > 1 else "1000000000"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return float(json.loads(out)["median_s"]) / steps


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--sizes", default="1,2,4,8,16,24,32,48,64,96,128")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--tasks", default="ground_effect,takeoff_v1")
    parser.add_argument("--binary", type=Path, default=ROOT / "target/release/examples/task_replay")
    parser.add_argument("--markdown", type=Path)
    args = parser.parse_args()
    if not args.binary.exists():
        parser.error(f"--binary: {args.binary} not found (cargo build --release --example task_replay)")
    sizes = [int(s) for s in args.sizes.split(",")]
    lines = [
        "| task | N | 1 thread (µs per step) | 2 threads (µs per step) | 1 thread / 2 threads |",
        "|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for task in args.tasks.split(","):
            actions = record(task, max(sizes))
            steps = len(actions)
            times: dict[tuple[int, int], list[float]] = {}
            paths = {}
            for n in sizes:
                paths[n] = Path(tmp) / f"{task}_{n}.f32"
                actions[:, :n].copy().tofile(paths[n])
            for _ in range(args.repeats):
                for n in sizes:
                    for threads in (1, 2):
                        t = step_time(args.binary, task, paths[n], n, threads, steps)
                        times.setdefault((n, threads), []).append(t)
            for n in sizes:
                one, two = (statistics.median(times[(n, k)]) * 1e6 for k in (1, 2))
                lines.append(f"| {TASK_IDS[task]} | {n} | {one:.2f} | {two:.2f} | {one / two:.2f} |")
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
