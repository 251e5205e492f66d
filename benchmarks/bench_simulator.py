"""Throughput of the batch engine through Python and in pure Rust, side by side in one run.

One block = a sampled reset at the static float, then 20 control steps at full throttle: the
first second from rest, displacement only, at the default step (dt = 0.025 s, 2 substeps,
20 Hz control). This is the cheapest second of the water run, kept as a labelled reference
row; what the tasks cost, whole episodes by the PID, is `benchmarks/bench_envs.py`. Python
timings are medians over repeated blocks; the Rust figures are the medians of the criterion
bench `crates/wise-core/benches/batch.rs`, run by this script right after the Python
measurements.

    python benchmarks/bench_simulator.py [--sizes 1,64,1024,4096,65536] [--repeats 7]
        [--skip-rust] [--markdown FILE] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import wise_gym

BLOCK_STEPS = 20
ROOT = Path(__file__).resolve().parents[1]


def python_rate(n: int, threads: int, repeats: int) -> float:
    """Median craft control-steps per second through ``wise_gym.Simulator``."""
    sim = wise_gym.Simulator(num_craft=n, num_threads=threads)
    controls = np.zeros((n, 2))
    controls[:, 0] = 1.0
    # Enough blocks that small batches are timed over a meaningful interval.
    blocks = max(1, 20_000 // (n * BLOCK_STEPS))
    times = []
    for _ in range(repeats + 1):
        elapsed = 0.0
        for _ in range(blocks):
            sim.reset()
            t0 = time.perf_counter()
            for _ in range(BLOCK_STEPS):
                sim.step(controls)
            elapsed += time.perf_counter() - t0
        times.append(elapsed / blocks)
    return n * BLOCK_STEPS / statistics.median(times[1:])


def rust_rates(sizes: list[int]) -> dict[tuple[int, int], float]:
    """Median craft control-steps per second from the criterion bench."""
    env = dict(os.environ, WISE_BENCH_SIZES=",".join(map(str, sizes)))
    subprocess.run(
        ["cargo", "bench", "-q", "-p", "wise-core", "--bench", "batch", "--", "--noplot"],
        cwd=ROOT,
        env=env,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    out = {}
    for n in sizes:
        for threads in (1, 2):
            path = ROOT / f"target/criterion/batch_step/threads={threads}/{n}/new/estimates.json"
            median_ns = json.loads(path.read_text())["median"]["point_estimate"]
            out[(n, threads)] = n * BLOCK_STEPS / (median_ns * 1e-9)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--sizes", default="1,64,1024,4096,65536")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--skip-rust", action="store_true", help="Python figures only")
    parser.add_argument("--markdown", type=Path, help="write the table here too")
    parser.add_argument("--json", type=Path, help="write the figures as JSON")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    py = {(n, t): python_rate(n, t, args.repeats) for n in sizes for t in (1, 2)}
    rust = {} if args.skip_rust else rust_rates(sizes)
    lines = [
        "| N | threads | Python (craft-steps/s) | Rust (craft-steps/s) | Python / Rust | 2 threads / 1 |",
        "|---|---|---|---|---|---|",
    ]
    for n in sizes:
        for t in (1, 2):
            r = rust.get((n, t))
            ratio = f"{py[(n, t)] / r:.3f}" if r else "-"
            speedup = f"{py[(n, 2)] / py[(n, 1)]:.2f}" if t == 2 else ""
            rust_txt = f"{r:,.0f}" if r else "-"
            lines.append(f"| {n} | {t} | {py[(n, t)]:,.0f} | {rust_txt} | {ratio} | {speedup} |")
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    if args.json:
        rows = [
            {"n": n, "threads": t, "python": py[(n, t)], "rust": rust.get((n, t))}
            for n in sizes
            for t in (1, 2)
        ]
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
