"""Cost of waves and wind on what a take-off runs: N craft from the static float at full throttle
with the scripted elevator for 30 s (600 control steps at 20 Hz, 2 substeps, the planing hull),
through ``wise_gym.Simulator.rollout``, in calm water and still air, then with a JONSWAP sea
(WMO sea state 3) of 32 and 64 components, moderate wind with Dryden turbulence, and both. The
cases are timed in turn within each repeat (interleaved, so that a shared machine's load falls on
all of them alike); medians over the repeats, and each case's time over the calm one's from the
same repeats.

    python benchmarks/bench_weather.py [--num-craft 256] [--threads 2] [--repeats 5] [--markdown FILE]
"""

from __future__ import annotations

from bench_hydro import STEPS, arguments, rollouts_interleaved, table, takeoff_commands

import wise_gym

WIND = {"w20_ms": 15.4}
CASES = {
    "calm water, still air": {},
    "sea state 3, 32 components": {"sea": {"sea_state": 3, "components": 32}},
    "sea state 3, 64 components": {"sea": {"sea_state": 3, "components": 64}},
    "moderate wind and turbulence": {"wind": WIND},
    "sea state 3 (32) and moderate wind": {"sea": {"sea_state": 3, "components": 32}, "wind": WIND},
}


def main() -> None:
    args = arguments(__doc__)
    n = args.num_craft
    commands = takeoff_commands(n)
    sims = {
        name: wise_gym.Simulator(num_craft=n, num_threads=args.threads, **kw) for name, kw in CASES.items()
    }
    times = rollouts_interleaved(sims, commands, args.repeats)
    text = "\n".join(table(times, "calm water, still air", "weather", n, args.threads))
    print(text)
    if args.markdown:
        args.markdown.write_text(
            f"N = {n}, {args.threads} threads, {args.repeats} repeats, "
            f"{STEPS} control steps of the scripted take-off (planing hull)\n\n{text}\n"
        )


if __name__ == "__main__":
    main()
