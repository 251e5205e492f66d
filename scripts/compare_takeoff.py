"""Run the paper's scripted take-off with both hydro methods and print them side by side."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

FIELDS = [
    ("liftoff_time_s", "lift-off time (s)", "{:.2f}"),
    ("liftoff_distance_m", "lift-off distance (m)", "{:.1f}"),
    ("liftoff_speed_ms", "lift-off speed (m/s)", "{:.1f}"),
    ("max_pitch_deg", "max pitch (deg)", "{:.2f}"),
    ("min_pitch_deg", "min pitch (deg)", "{:.2f}"),
    ("max_abs_hydro_moment_nm", "max |hydro moment| (kN m)", "{:.1f}"),
    ("hump_resistance_over_weight", "hump R/W", "{:.3f}"),
    ("hump_cv", "C_v at the hump", "{:.2f}"),
    ("all_finite", "all states finite", "{}"),
]
PAPER = {"liftoff_time_s": "22", "liftoff_distance_m": "400"}


def run(binary: str, hydro: str) -> dict:
    out = subprocess.run([binary, "--hydro", hydro, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def fmt(value, pattern: str, key: str) -> str:
    if value is None:
        return "none"
    if key == "max_abs_hydro_moment_nm":
        value = value / 1000.0
    return pattern.format(value)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--binary", default="target/release/examples/takeoff", help="the takeoff example")
    args = parser.parse_args()
    results = {m: run(args.binary, m) for m in ("hydrostatic", "planing")}
    print("WiSE 18, full throttle, scripted elevator (wise-core takeoff example)\n")
    print(f"{'':28s} {'paper (method 1)':>17s} {'hydrostatic':>12s} {'planing':>12s}")
    for key, label, pattern in FIELDS:
        cells = [fmt(results[m].get(key), pattern, key) for m in ("hydrostatic", "planing")]
        print(f"{label:28s} {PAPER.get(key, ''):>17s} {cells[0]:>12s} {cells[1]:>12s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
