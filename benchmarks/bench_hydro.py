"""Cost of each hydro method on what a take-off runs: N craft from the static float at full
throttle with the scripted elevator for 30 s (600 control steps at 20 Hz, 2 substeps), through
``wise_gym.Simulator.rollout``. The methods are timed in turn within each repeat (interleaved, so
that a shared machine's load falls on all of them alike); medians over the repeats, and each
method's time over the planing method's from the same repeats.

    python benchmarks/bench_hydro.py [--num-craft 256] [--threads 2] [--repeats 5] [--markdown FILE]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

import wise_gym
from wise_gym._core import HYDRO_METHODS, TAKEOFF_SCHEDULE

STEPS = 600
CONTROL_DT = 0.05


def schedule() -> np.ndarray:
    """The scripted take-off's commands, (STEPS, 2): full throttle, the core's elevator program."""
    t = CONTROL_DT * np.arange(STEPS)
    s = TAKEOFF_SCHEDULE
    k = np.clip((t - s["rotate_at_s"]) / s["ramp_s"], 0.0, 1.0)
    k = k * k * (3 - 2 * k)
    elevator = np.deg2rad(s["initial_deg"] + (s["rotate_deg"] - s["initial_deg"]) * k)
    return np.column_stack([np.ones(STEPS), elevator])


def rollouts_interleaved(
    sims: dict[str, wise_gym.Simulator], commands: np.ndarray, repeats: int
) -> dict[str, list[float]]:
    """Wall time of ``rollout(commands)`` from a fresh reset, per simulator and repeat, the
    simulators in turn within each repeat (a first, untimed round warms up)."""
    times: dict[str, list[float]] = {name: [] for name in sims}
    for r in range(repeats + 1):
        for name, sim in sims.items():
            sim.reset()
            t0 = time.perf_counter()
            sim.rollout(commands)
            if r > 0:
                times[name].append(time.perf_counter() - t0)
    return times


def table(times: dict[str, list[float]], base: str, label: str, n: int, threads: int) -> list[str]:
    """Markdown rows: craft-steps/s and µs per craft-step on one thread (medians), and each case's
    time over ``base``'s from the same repeats (the median of the ratios)."""
    rows = [
        f"| {label} | craft-steps/s | µs per craft-step on one thread "
        f"| time / {base}'s (median of repeats) |",
        "|---|---|---|---|",
    ]
    for name, ts in times.items():
        rate = n * STEPS / statistics.median(ts)
        ratio = statistics.median(a / b for a, b in zip(ts, times[base], strict=True))
        rows.append(f"| {name} | {rate:,.0f} | {1e6 / rate * threads:.2f} | {ratio:.2f} |")
    return rows


def arguments(doc: str) -> argparse.Namespace:
    """The command line every take-off rollout benchmark takes (``--num-craft``, ``--threads``,
    ``--repeats``, ``--markdown``)."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--num-craft", type=int, default=256)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--markdown", type=Path)
    return p.parse_args()


def takeoff_commands(n: int) -> np.ndarray:
    """The scripted take-off's commands for ``n`` craft, (STEPS, n, 2), C-contiguous."""
    return np.ascontiguousarray(np.broadcast_to(schedule()[:, None, :], (STEPS, n, 2)))


def main() -> None:
    args = arguments(__doc__)
    n = args.num_craft
    commands = takeoff_commands(n)
    sims = {
        f"`{h}`": wise_gym.Simulator(num_craft=n, hydro=h, num_threads=args.threads) for h in HYDRO_METHODS
    }
    times = rollouts_interleaved(sims, commands, args.repeats)
    rows = table(times, "`planing`", "hydro", n, args.threads)
    head = (
        f"N = {n} craft, {args.threads} threads, {STEPS} control steps (30 s of the scripted take-off), "
        f"{args.repeats} repeats."
    )
    text = head + "\n\n" + "\n".join(rows) + "\n"
    print(text)
    if args.markdown:
        args.markdown.write_text(text)


if __name__ == "__main__":
    main()
