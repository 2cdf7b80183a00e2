"""``pushgrasp hand | capture-region | compare-hands | push-distance | validate-capture``: the hand and its capture regions."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from pushgrasp_ros.cli.args import (
    APERTURE_HELP,
    SEED,
    UsageError,
    add_robot,
    aperture_arg,
    emit,
    finite_float,
    float_in,
    float_list,
    int_in,
    object_by_name,
    readable,
    robot_model,
    writable,
)
from pushgrasp_ros.objects import DEFAULT_OBJECTS
from pushgrasp_ros.robot.config import robot_names


def add_region_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--object", default=DEFAULT_OBJECTS["bottle"], help="object SPEC: cylinder:radius=R,height=H | box:x=X,y=Y,z=Z | bottle | box (default: the bottle)")
    p.add_argument("--aperture", type=finite_float("--aperture"), default=None, help=APERTURE_HELP)
    add_robot(p)
    p.add_argument("--dmax", type=finite_float("--dmax"), default=None, help="push distance D_max of the precomputed region (m; default from the config, 1.0)")
    p.add_argument("--config", type=readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    p.add_argument("--mu-c", type=finite_float("--mu-c"), default=None, help="finger-object friction upper bound mu_c (default 0.5); the region holds for every value below it")
    p.add_argument("--cache-dir", type=writable("--cache-dir", directory=True), default=None, help="capture-region cache (default $PUSHGRASP_CACHE_DIR or ~/.cache/pushgrasp)")
    p.add_argument("--no-cache", action="store_true", help="compute without reading or writing the cache")
    p.add_argument("--workers", type=int_in("--workers", 1, 1024), default=None, help="threads (compiled) or processes (scalar) for the precomputation (default: all cores)")
    p.add_argument(
        "--integrator",
        choices=["compiled", "scalar"],
        default="compiled",
        help="push integrator: the compiled batch (default) or the scalar reference (slow; never cached)",
    )
    p.add_argument(
        "--support-friction", type=float_in("--support-friction", 0.0, 2.0), default=None,
        help="the region as the planner uses it: less the lines whose push tips the object over on a table of friction up to this "
        "(default: config/planner.yaml's safety.support_friction; 0: the whole region)",
    )  # fmt: skip


def region_from_args(args, *, quiet: bool = False):
    from dataclasses import replace

    from tqdm import tqdm

    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.config import load_capture_config

    try:
        obj = object_by_name(args.object)
        bounds, grid = load_capture_config(args.config)
        if args.mu_c is not None:
            bounds = replace(bounds, mu_max=args.mu_c)
        if args.dmax is not None:
            grid = replace(grid, dmax=args.dmax)
    except ValueError as exc:
        raise UsageError(str(exc)) from None

    def bar(total: int):
        return tqdm(total=total, desc="capture region", unit="line", file=sys.stderr, disable=quiet)

    robot = robot_model(args)
    try:
        region, cached = get_capture_region(
            obj, aperture_arg(args, robot), bounds=bounds, hand=robot.hand, grid=grid, cache_dir=args.cache_dir, use_cache=not args.no_cache and args.integrator == "compiled",
            workers=args.workers, progress_factory=bar, integrator=args.integrator,
        )  # fmt: skip
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if not quiet:
        print(f"capture region {'loaded from cache' if cached else 'computed'}", file=sys.stderr)
    if args.support_friction is None:
        from pushgrasp_ros.planning.config import load_planner_config

        args.support_friction = load_planner_config().support_friction
    full = int(region.valid.sum())
    region = region.without_toppling(robot.pusher_parts(region.aperture), args.support_friction)
    args.lines_left_out = full - int(region.valid.sum())
    if args.lines_left_out and not quiet:
        print(
            f"{args.lines_left_out} of {full} capturing lines left out: the hand meets the object first high enough to tip it over "
            f"(support_friction {args.support_friction:g}); the planner never pushes along them",
            file=sys.stderr,
        )
    return region


def cmd_hand(args) -> int:
    robot = robot_model(args)
    try:
        hand = robot.hand.planar(aperture_arg(args, robot))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    doc = hand.to_json()
    if args.json or args.out:
        emit(doc, args.out)
    else:
        joints = ", ".join(f"{k} {v:.4f}" for k, v in doc["finger_joints"].items())
        print(f"robot {robot.config.name}; aperture {hand.aperture:.4f} m; {joints}")
        for part in doc["parts"]:
            print(f"  {part['name']:15s} p0={part['p0']} p1={part['p1']} r={part['radius']}")
    return 0


def cmd_capture_region(args) -> int:
    from pushgrasp_ros.drawing.plots import plot_capture_region

    region = region_from_args(args)
    if args.png:
        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        plot_capture_region(region, args.png)
        print(f"wrote {args.png}", file=sys.stderr)
    summary = {
        "object": region.object.to_json(),
        "aperture": region.aperture,
        "mu_c": region.mu_c,
        "c": region.c,
        "dmax": region.dmax,
        "lines": int(region.valid.size),
        "capturable_lines": int(region.valid.sum()),
        "support_friction": float(args.support_friction),
        "lines_left_out_toppling": args.lines_left_out,
        "png": args.png,
    }
    if args.json:
        emit({**region.to_json(), "support_friction": float(args.support_friction), "lines_left_out_toppling": args.lines_left_out}, args.json)
        summary["json"] = args.json
    emit(summary, None)
    return 0


def cmd_compare_hands(args) -> int:
    """One object's capture regions for every robot's hand, each at its widest search aperture that captures it."""
    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.capture.region import apertures_for
    from pushgrasp_ros.config import load_capture_config
    from pushgrasp_ros.drawing.plots import plot_hand_comparison
    from pushgrasp_ros.robot.config import load_robot_config, robot_names
    from pushgrasp_ros.robot.model import RobotModel

    try:
        obj = object_by_name(args.object)
        bounds, grid = load_capture_config(args.config)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    panels, rows = [], []
    for name in args.robots or robot_names():
        robot = RobotModel(load_robot_config(robot=name))
        aps = apertures_for(obj, robot.config.hand.apertures, robot.hand)
        if not aps:
            rows.append({"robot": name, "aperture": None, "note": "no search aperture holds it"})
            continue
        for a in aps:  # the widest that captures anything (a hand opened too wide holds nothing)
            region, _ = get_capture_region(obj, a, bounds=bounds, grid=grid, hand=robot.hand, cache_dir=args.cache_dir)
            if region.valid.any():
                break
        ok = np.isfinite(region.dense(np.arange(-0.06, region.dmax, 0.0025), 0.0))
        ys = np.broadcast_to(region.ys[:, None], ok.shape)[ok]
        row = {"robot": name, "aperture": region.aperture, "region_width_m": round(float(np.ptp(ys)), 4) if ys.size else 0.0}
        if not region.valid.any():
            row["note"] = f"no search aperture captures it ({', '.join(f'{a:g}' for a in aps)} m tried; drawn at the narrowest)"
        rows.append(row)
        panels.append((name, region))
    if args.png and panels:
        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        plot_hand_comparison(panels, args.png)
        print(f"wrote {args.png}", file=sys.stderr)
    emit({"object": obj.to_json(), "hands": rows}, None)
    return 0


def read_poses(path: str) -> np.ndarray:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text()
    except OSError as exc:
        raise UsageError(f"cannot read poses file {path}: {exc.strerror}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise UsageError(f"poses file {path} is not valid JSON: {exc}") from None
    if not isinstance(data, list):
        raise UsageError(f"poses file {path} must hold a JSON list of [x, y, theta]")
    for i, p in enumerate(data):
        if not (isinstance(p, list) and len(p) == 3 and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)):
            raise UsageError(f"pose {i} in {path} must be a list of three numbers [x, y, theta], got {p!r}")
        if not all(math.isfinite(v) for v in p):
            raise UsageError(f"pose {i} in {path} has a non-finite value: {p!r}")
    return np.array(data, dtype=float).reshape(-1, 3)


def cmd_push_distance(args) -> int:
    poses = read_poses(args.poses)
    region = region_from_args(args)  # progress and cache messages go to stderr, the answer to stdout
    d = region.min_push_distance(poses)
    emit([None if np.isnan(v) else float(v) for v in d], args.out)
    return 0


def cmd_validate_capture(args) -> int:
    from pushgrasp_ros.validation.mujoco_capture import ValidationOptions

    try:
        opts = ValidationOptions(trials=args.trials, pressures=tuple(args.pressures.split(",")), mu_values=args.mu_values, seed=args.seed)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    region = region_from_args(args)
    try:
        doc = run_validation(region, opts, png=args.png)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    doc["support_friction"], doc["lines_left_out_toppling"] = float(args.support_friction), args.lines_left_out
    emit(doc, args.json)
    return 0 if doc["false_positives"] == 0 else 1


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("hand", help="the planar hand cross-section for an aperture")
    p.add_argument("--aperture", type=finite_float("--aperture"), default=None, help=APERTURE_HELP)
    add_robot(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--out", type=writable("--out"), default=None, help="write the JSON to this file (implies --json)")
    p.set_defaults(func=cmd_hand)


    p = sub.add_parser("capture-region", help="compute or load a capture region, write its figure")
    add_region_args(p)
    p.add_argument("--png", type=writable("--png"), default=None, help="write a Fig. 3 style figure here")
    p.add_argument("--json", type=writable("--json"), default=None, help="write the region (push distances on an x-y grid) here")
    p.set_defaults(func=cmd_capture_region)


    p = sub.add_parser("compare-hands", help="one object's capture regions for each robot's hand, side by side")
    p.add_argument("--object", default=DEFAULT_OBJECTS["bottle"], help="object SPEC or catalog-style name (bottle, box; default: the bottle)")
    p.add_argument("--robots", nargs="+", choices=robot_names(), default=None, help="robots to compare (default: all of config/robots/)")
    p.add_argument("--config", type=readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    p.add_argument("--cache-dir", type=writable("--cache-dir", directory=True), default=None)
    p.add_argument("--png", type=writable("--png"), default=None, help="write the figure here")
    p.set_defaults(func=cmd_compare_hands)


    p = sub.add_parser("push-distance", help="minimum push distance for object poses in the hand frame")
    add_region_args(p)
    p.add_argument("--poses", required=True, help="JSON file with a list of [x, y, theta] (or - for stdin)")
    p.add_argument("--out", type=writable("--out"), default=None)
    p.set_defaults(func=cmd_push_distance)


    p = sub.add_parser("validate-capture", help="check the capture region against MuJoCo pushes")
    add_region_args(p)
    p.add_argument("--trials", type=int_in("--trials", 1, 100_000), default=100, help="pushes per (pressure, mu_c) combination")
    p.add_argument("--pressures", default="rim,uniform,centre", help="support pressure distributions under the object")
    p.add_argument("--mu-values", type=float_list("--mu-values"), default=None, help="finger-object friction values to simulate, comma separated (default: 0.1, 0.3 and the bound)")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--png", type=writable("--png"), default=None, help="Fig. 5(a) style figure")
    p.add_argument("--json", type=writable("--json"), default=None, help="write the report here (default stdout)")
    p.set_defaults(func=cmd_validate_capture)


def run_validation(region, opts, png: str | None = None) -> dict:
    """Validate ``region`` in MuJoCo (:func:`~pushgrasp_ros.validation.mujoco_capture.validate`), print a
    summary table to stderr, optionally draw Fig. 5(a)."""
    from pushgrasp_ros.validation.mujoco_capture import validate  # MuJoCo: imported by this command only

    doc = validate(region, opts)
    print(f"{'pressure':9s} {'mu_c':>5s} {'pred':>5s} {'mujoco':>6s} {'FP':>3s} {'tipped':>6s} {'coverage':>8s}", file=sys.stderr)
    for c in doc["combinations"]:
        cov = "-" if c["coverage"] is None else f"{c['coverage']:.3f}"
        print(
            f"{c['pressure']:9s} {c['mu_c']:5.2f} {c['predicted_captured']:5d} {c['mujoco_captured']:6d} {c['false_positives']:3d} {c['tipped']:6d} {cov:>8s}",
            file=sys.stderr,
        )
    for c in doc["combinations"]:
        if c["tipped"]:
            why = (
                f"support half-width {c['support_half_width'] * 1000:.1f} mm < mu_s x push height {opts.mu_s * opts.push_height * 1000:.1f} mm"
                if c["tips_statically"]
                else "tipped while turning"
            )
            print(f"warning: {c['pressure']} pressure, mu_c {c['mu_c']:g}: the object fell over in {c['tipped']} pushes ({why}); the planar model assumes it slides", file=sys.stderr)
    if png:
        from pushgrasp_ros.drawing.plots import plot_validation  # matplotlib: slow to import, this figure only

        poses = np.array(doc["poses"])
        pred = np.array([v is not None for v in doc["predicted_distance"]])
        # Draw the combination with the highest friction (the bound) and rim pressure.
        combo = max(doc["combinations"], key=lambda c: (c["mu_c"], c["pressure"] == "rim"))
        cap = np.array(combo["captured"])
        title = f"{region.object.spec_string()} a={region.aperture:.3f} m; MuJoCo {combo['pressure']} pressure, mu_c={combo['mu_c']:g}; FP={combo['false_positives']}"
        plot_validation(region, poses, pred, cap, png, title)
        doc["png"] = png
    for c in doc["combinations"]:
        del c["captured"]
    return doc
