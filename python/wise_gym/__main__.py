"""Command line: ``python -m wise_gym takeoff --hydro planing [--craft NAME] [--json]`` and
``python -m wise_gym plot {takeoff,hydrostatics,frames,readme,sea-state} [--hydro planing] [--out DIR]``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from . import takeoff
from ._core import DEFAULTS, HYDRO_METHODS
from .errors import WiseError

_ROWS = [
    ("liftoff_time_s", "lift-off time", "s", "{:.2f}"),
    ("liftoff_distance_m", "lift-off distance", "m", "{:.1f}"),
    ("liftoff_speed_ms", "lift-off speed", "m/s", "{:.2f}"),
    ("hull_clear_time_s", "hull clear (1 s) at", "s", "{:.2f}"),
    ("hull_clear_distance_m", "hull clear after", "m", "{:.1f}"),
    ("hull_clear_speed_ms", "hull clear speed", "m/s", "{:.1f}"),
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
        print(f"  {label:22s} {text} {unit if value is not None else ''}".rstrip())
    return 0


def _plot(args: argparse.Namespace) -> int:
    from gymnasium.error import DependencyNotInstalled

    from . import plots

    try:
        return _write_plots(plots, args)
    except DependencyNotInstalled as e:  # matplotlib (and pygame for the frames) are optional
        print(f"error: {e}", file=sys.stderr)
        return 2


def _write_plots(plots, args: argparse.Namespace) -> int:
    out = args.out
    if args.what == "takeoff":
        paths = plots.write_takeoff(out, hydro=args.hydro, craft=args.craft, dpi=args.dpi)
    elif args.what == "hydrostatics":
        paths = plots.write_hydrostatics(out, craft=args.craft, dpi=args.dpi)
    elif args.what == "frames":
        image, _ = plots.takeoff_frames(hydro=args.hydro, craft=args.craft)
        Path(out).mkdir(parents=True, exist_ok=True)
        paths = [plots.save_image(image, Path(out) / f"takeoff_frames_{args.hydro}.png")]
    elif args.what == "sea-state":
        from ._core import TASK_IDS, task_config
        from .benchmark import sea_state_markdown, sea_state_sweep

        # By default every shipped task with a sea of its own (the rough tasks, the landing).
        rough = [env_id for env_id, name in TASK_IDS.items() if task_config(name).get("sea") is not None]
        rows = sea_state_sweep(
            list(args.task or rough),
            list(args.controller or ["pid", "lqr"]),
            list(range(4)),
            episodes=args.episodes,
            craft=args.craft,
            hydro=args.hydro,
        )
        table = sea_state_markdown(rows)
        print(table)
        if args.markdown:
            Path(args.markdown).write_text(table + "\n")
        paths = plots.write_sea_state(rows, out, dpi=args.dpi)
    else:
        paths = plots.write_readme_figures(out, craft=args.craft)
    for path in paths:
        print(path)
    return 0


def _grid(text: str) -> list[float]:
    """``lo:hi:step`` (hi included) or a comma-separated list, as floats."""
    if ":" in text:
        lo, hi, step = (float(v) for v in text.split(":"))
        if step <= 0 or hi < lo:
            raise argparse.ArgumentTypeError(f"expected lo:hi:step with hi >= lo and step > 0, got {text!r}")
        return [lo + i * step for i in range(int(round((hi - lo) / step)) + 1)]
    return [float(v) for v in text.split(",")]


def _aero_table(args: argparse.Namespace) -> int:
    from .physics import aero_table_csv

    text = aero_table_csv(
        args.craft,
        args.alpha_deg,
        args.h_over_c,
        args.elevator_deg,
        spanwise_panels=args.spanwise_panels,
        chordwise_panels=args.chordwise_panels,
    )
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    rows = text.count("\n") - 1
    shape = f"{len(args.alpha_deg)} alpha x {len(args.h_over_c)} h/c x {len(args.elevator_deg)} elevator"
    print(f"{args.out}: {rows} rows ({shape})")
    return 0


def _ground_effect(args: argparse.Namespace) -> int:
    from .physics import fit_ground_effect

    fit = fit_ground_effect(
        args.craft, spanwise_panels=args.spanwise_panels, chordwise_panels=args.chordwise_panels
    )
    print(f"# {args.craft}: lattice zero lift {math.degrees(fit['alpha_zero_lift']):.3f} deg")
    print("# deg  h/c  | C_L/C_L_inf lattice, fit, file | phi lattice, fit, file | dC_m lattice, fit, file")
    for r in fit["samples"]:
        lift = f"{r['lift_ratio']:6.3f} {r['model_lift_ratio']:6.3f} {r['file_lift_ratio']:6.3f}"
        phi = f"{r['induced_factor']:6.3f} {r['model_induced_factor']:6.3f} {r['file_induced_factor']:6.3f}"
        cm = f"{r['pitch_increment']:8.4f} {r['model_pitch_increment']:8.4f} {r['file_pitch_increment']:8.4f}"
        print(f"# {r['angle_deg']:4.0f} {r['h_over_c']:5.2f} | {lift} | {phi} | {cm}")
    for key, label in (("errors", "fit"), ("file_errors", "file")):
        e = fit[key]
        print(
            f"# worst ({label}): C_L/C_L_inf {100 * e['lift_ratio']:.1f} %, "
            f"phi {100 * e['induced_factor']:.1f} %, dC_L/d(h/c) over 0.2-0.5 {100 * e['lift_slope']:.1f} %, "
            f"dC_m {e['pitch_increment']:.4f}"
        )

    def numbers(v: list[float]) -> str:
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"

    print("[wing.ground_effect]")
    print(f"lift = {numbers(fit['lift'])}")
    print(f"induced_drag = {numbers(fit['induced_drag'])}")
    print(f"pitch = {numbers(fit['pitch'])}")
    print(f"pitch_half_height = {fit['pitch_half_height']:.4g}")
    print(f"chord_point = {fit['chord_point']:.4g}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m wise_gym", description="wise_gym command line")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("takeoff", help="the paper's scripted take-off")
    p.add_argument("--hydro", choices=HYDRO_METHODS, default=DEFAULTS["hydro"])
    p.add_argument("--craft", default=DEFAULTS["craft"], help="preset name or path to a craft .toml")
    p.add_argument("--substeps", type=int, default=DEFAULTS["substeps"], help="RK4 substeps per control step")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_takeoff)
    p = sub.add_parser("plot", help="the paper's figures as PNG files (needs matplotlib; frames: pygame)")
    p.add_argument(
        "what",
        choices=["takeoff", "hydrostatics", "frames", "readme", "sea-state"],
        help="takeoff: time histories (Figs. 18-30), R/W against C_v and the hydrostatics (Figs. 5-7); "
        "hydrostatics: Figs. 5-7; frames: rendered take-off frames; readme: the README's pictures; "
        "sea-state: success and main error against sea state per controller (a harness sweep)",
    )
    p.add_argument(
        "--task",
        action="append",
        help="sea-state: a task id (repeat; default: every shipped task with a [sea])",
    )
    p.add_argument(
        "--controller", action="append", help="sea-state: a baseline or model.zip (default: pid, lqr)"
    )
    p.add_argument("--episodes", type=int, default=128, help="sea-state: episodes per point")
    p.add_argument("--markdown", help="sea-state: also write the table to this file")
    p.add_argument("--hydro", choices=HYDRO_METHODS, default=DEFAULTS["hydro"])
    p.add_argument("--craft", default=DEFAULTS["craft"], help="preset name or path to a craft .toml")
    p.add_argument("--out", default="figures", help="directory for the PNG files (created)")
    p.add_argument("--dpi", type=int, default=100)
    p.set_defaults(func=_plot)
    p = sub.add_parser(
        "aero-table",
        help="the craft's aerodynamic table (CSV for aero.model = 'table') from its wing and tail by the "
        "vortex lattice",
    )
    p.add_argument("craft", help="preset name or path to a craft .toml")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument(
        "--alpha-deg",
        type=_grid,
        default=_grid("-6:14:2"),
        help="body angles of attack, deg: lo:hi:step or a,b,c, written --alpha-deg=-6:14:2 when it starts "
        "with '-' (keep them below the stall)",
    )
    p.add_argument(
        "--h-over-c",
        type=_grid,
        default=_grid("0.05,0.075,0.1,0.15,0.2,0.3,0.4,0.5,0.75,1,1.5,2,3,5,10"),
        help="heights of the wing's trailing edge over the chord: lo:hi:step or a,b,c",
    )
    p.add_argument("--elevator-deg", type=_grid, default=_grid("-25:20:5"), help="elevator deflections, deg")
    p.add_argument("--spanwise-panels", type=int, default=24, help="lattice panels along the wing's span")
    p.add_argument("--chordwise-panels", type=int, default=12, help="lattice panels along the wing's chord")
    p.set_defaults(func=_aero_table)
    p = sub.add_parser(
        "ground-effect",
        help="fit the craft's [wing.ground_effect] constants to its wing's vortex lattice and print them",
    )
    p.add_argument("craft", help="preset name or path to a craft .toml")
    p.add_argument("--spanwise-panels", type=int, default=24, help="lattice panels along the wing's span")
    p.add_argument("--chordwise-panels", type=int, default=12, help="lattice panels along the wing's chord")
    p.set_defaults(func=_ground_effect)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except WiseError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
