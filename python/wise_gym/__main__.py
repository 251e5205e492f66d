"""Command line: ``python -m wise_gym takeoff --hydro planing [--craft NAME] [--json]``."""

from __future__ import annotations

import argparse
import json
import sys

from . import takeoff
from .errors import WiseError

_ROWS = [
    ("liftoff_time_s", "lift-off time", "s", "{:.2f}"),
    ("liftoff_distance_m", "lift-off distance", "m", "{:.1f}"),
    ("liftoff_speed_ms", "lift-off speed", "m/s", "{:.2f}"),
    ("max_pitch_deg", "max pitch", "deg", "{:.2f}"),
    ("min_pitch_deg", "min pitch", "deg", "{:.2f}"),
    ("max_abs_hydro_moment_nm", "max |hydro moment|", "N m", "{:.0f}"),
    ("hump_resistance_over_weight", "hump R/W", "", "{:.3f}"),
    ("hump_cv", "C_v at the hump", "", "{:.2f}"),
    ("all_finite", "all finite", "", "{}"),
]


def _takeoff(args: argparse.Namespace) -> int:
    summary = takeoff(craft=args.craft, hydro=args.hydro, substeps=args.substeps)
    if args.json:
        print(json.dumps(summary))
        return 0
    print(f"scripted take-off of {args.craft}, hydro method {summary['hydro']}, dt = {summary['dt_s']} s")
    for key, label, unit, pattern in _ROWS:
        value = summary.get(key)
        text = "none" if value is None else pattern.format(value)
        print(f"  {label:22s} {text} {unit}".rstrip())
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m wise_gym", description="wise_gym command line")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("takeoff", help="the paper's scripted take-off")
    p.add_argument("--hydro", choices=["hydrostatic", "planing"], default="planing")
    p.add_argument("--craft", default="wise18", help="preset name or path to a craft .toml")
    p.add_argument("--substeps", type=int, default=2, help="RK4 substeps per 20 Hz control step")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_takeoff)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except WiseError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
