"""``pushgrasp`` command line.

JSON goes to stdout (or a file), progress and errors to stderr; bad input
exits with status 2 and a message naming the problem.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import signal
import sys
import time
from pathlib import Path

import numpy as np

from pushgrasp_ros.config import DEFAULT_PARAMS, DEFAULT_SCENE
from pushgrasp_ros.objects import DEFAULT_OBJECTS, parse_object_spec

DEFAULT_APERTURE = 0.20
APERTURE_HELP = f"hand aperture between the fingertips' centre lines (m; default {DEFAULT_APERTURE} for the BarrettHand, another hand's widest search aperture)"


class UsageError(Exception):
    """Bad input from the user: exit status 2."""


def _finite_float(name: str):
    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return v

    return conv


def _int_in(name: str, low: int, high: int = 2**31 - 1):
    """An integer option in [low, high] (counts, seeds), checked when parsed."""

    def conv(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if not low <= v <= high:
            raise argparse.ArgumentTypeError(f"{name} must be in [{low}, {high}], got {v}")
        return v

    return conv


SEED = _int_in("--seed", 0, 2**32 - 1)


def _float_list(name: str):
    """Comma-separated finite numbers."""
    one = _finite_float(name)

    def conv(text: str) -> tuple[float, ...]:
        return tuple(one(v) for v in text.split(","))

    return conv


def _writable(name: str, *, directory: bool = False):
    """An output path we can create: the nearest existing ancestor is a writable directory.

    A file output must not be an existing directory; ``-`` (stdout) passes.
    Checked when parsed, so a typo fails before any work is done.
    """

    def conv(text: str) -> str:
        if text == "-" and not directory:
            return text
        if not text:
            raise argparse.ArgumentTypeError(f"{name} must not be empty")
        path = Path(text)
        if not directory and path.is_dir():
            raise argparse.ArgumentTypeError(f"{name} {text} is a directory, not a file")
        anc = path.parent if not directory else path
        while not anc.exists() and anc != anc.parent:
            anc = anc.parent
        if not anc.is_dir() or not os.access(anc, os.W_OK | os.X_OK):
            raise argparse.ArgumentTypeError(f"{name} {text}: cannot create it ({anc} is not a writable directory)")
        return text

    return conv


def _readable(name: str):
    """An input file that exists (checked when parsed)."""

    def conv(text: str) -> str:
        if not Path(text).is_file():
            raise argparse.ArgumentTypeError(f"{name} {text}: no such file")
        return text

    return conv


def _emit(doc: dict | list, out: str | None) -> None:
    text = json.dumps(doc, indent=2)
    if out in (None, "-"):
        sys.stdout.write(text + "\n")
    else:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(text + "\n")


def _add_region_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--object", default=DEFAULT_OBJECTS["bottle"], help="object SPEC: cylinder:radius=R,height=H | box:x=X,y=Y,z=Z | bottle | box (default: the bottle)")
    p.add_argument("--aperture", type=_finite_float("--aperture"), default=None, help=APERTURE_HELP)
    _add_robot(p)
    p.add_argument("--dmax", type=_finite_float("--dmax"), default=None, help="push distance D_max of the precomputed region (m; default from the config, 1.0)")
    p.add_argument("--config", type=_readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    p.add_argument("--mu-c", type=_finite_float("--mu-c"), default=None, help="finger-object friction upper bound mu_c (default 0.5); the region holds for every value below it")
    p.add_argument("--cache-dir", type=_writable("--cache-dir", directory=True), default=None, help="capture-region cache (default $PUSHGRASP_CACHE_DIR or ~/.cache/pushgrasp)")
    p.add_argument("--no-cache", action="store_true", help="compute without reading or writing the cache")
    p.add_argument("--workers", type=_int_in("--workers", 1, 1024), default=None, help="threads (compiled) or processes (scalar) for the precomputation (default: all cores)")
    p.add_argument(
        "--integrator",
        choices=["compiled", "scalar"],
        default="compiled",
        help="push integrator: the compiled batch (default) or the scalar reference (slow; never cached)",
    )


def _object_by_name(text: str):
    """An object spec, or the name of a catalog entry (``cracker_box``)."""
    from pushgrasp_ros.catalog import load_catalog

    if ":" not in text and text not in DEFAULT_OBJECTS:
        entry = load_catalog().by_name(text)
        if entry is None:
            names = ", ".join(e.name for e in load_catalog().entries)
            raise ValueError(f"object {text!r} is neither a spec ('cylinder:radius=R,height=H', 'box:x=X,y=Y,z=Z') nor a catalog entry ({names})")
        return entry.spec
    return parse_object_spec(text)


def _region_from_args(args, *, quiet: bool = False):
    from dataclasses import replace

    from tqdm import tqdm

    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.config import load_capture_config

    try:
        obj = _object_by_name(args.object)
        bounds, grid = load_capture_config(args.config)
        if args.mu_c is not None:
            bounds = replace(bounds, mu_max=args.mu_c)
        if args.dmax is not None:
            grid = replace(grid, dmax=args.dmax)
    except ValueError as exc:
        raise UsageError(str(exc)) from None

    def bar(total: int):
        return tqdm(total=total, desc="capture region", unit="line", file=sys.stderr, disable=quiet)

    robot = _robot(args)
    try:
        region, cached = get_capture_region(
            obj, _aperture(args, robot), bounds=bounds, hand=robot.hand, grid=grid, cache_dir=args.cache_dir, use_cache=not args.no_cache and args.integrator == "compiled",
            workers=args.workers, progress_factory=bar, integrator=args.integrator,
        )  # fmt: skip
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if not quiet:
        print(f"capture region {'loaded from cache' if cached else 'computed'}", file=sys.stderr)
    return region


# ---------------------------------------------------------------------------
def _aperture(args, robot) -> float:
    """``--aperture``, else the robot's default one."""
    if args.aperture is not None:
        return float(args.aperture)
    return DEFAULT_APERTURE if robot.config.hand.kind == "barrett" else float(robot.config.hand.apertures[0])


def cmd_hand(args) -> int:
    robot = _robot(args)
    try:
        hand = robot.hand.planar(_aperture(args, robot))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    doc = hand.to_json()
    if args.json or args.out:
        _emit(doc, args.out)
    else:
        joints = ", ".join(f"{k} {v:.4f}" for k, v in doc["finger_joints"].items())
        print(f"robot {robot.config.name}; aperture {hand.aperture:.4f} m; {joints}")
        for part in doc["parts"]:
            print(f"  {part['name']:15s} p0={part['p0']} p1={part['p1']} r={part['radius']}")
    return 0


def cmd_capture_region(args) -> int:
    from pushgrasp_ros.cli.plots import plot_capture_region

    region = _region_from_args(args)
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
        "png": args.png,
    }
    if args.json:
        _emit(region.to_json(), args.json)
        summary["json"] = args.json
    _emit(summary, None)
    return 0


def cmd_compare_hands(args) -> int:
    """One object's capture regions for every robot's hand, each at its widest search aperture that captures it."""
    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.capture.region import apertures_for
    from pushgrasp_ros.cli.plots import plot_hand_comparison
    from pushgrasp_ros.config import load_capture_config
    from pushgrasp_ros.robot.config import load_robot_config, robot_names
    from pushgrasp_ros.robot.model import RobotModel

    try:
        obj = _object_by_name(args.object)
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
        rows.append({"robot": name, "aperture": region.aperture, "region_width_m": round(float(np.ptp(ys)), 4) if ys.size else 0.0})
        panels.append((name, region))
    if args.png and panels:
        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        plot_hand_comparison(panels, args.png)
        print(f"wrote {args.png}", file=sys.stderr)
    _emit({"object": obj.to_json(), "hands": rows}, None)
    return 0


def _read_poses(path: str) -> np.ndarray:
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
    poses = _read_poses(args.poses)
    region = _region_from_args(args)  # progress and cache messages go to stderr, the answer to stdout
    d = region.min_push_distance(poses)
    _emit([None if np.isnan(v) else float(v) for v in d], args.out)
    return 0


def cmd_validate_capture(args) -> int:
    from pushgrasp_ros.validation.mujoco_capture import ValidationOptions, run_validation_cli

    try:
        opts = ValidationOptions(trials=args.trials, pressures=tuple(args.pressures.split(",")), mu_values=args.mu_values, seed=args.seed)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    region = _region_from_args(args)
    try:
        doc = run_validation_cli(region, opts, png=args.png)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    _emit(doc, args.json)
    return 0 if doc["false_positives"] == 0 else 1


def _add_robot(p) -> None:
    from pushgrasp_ros.robot.config import DEFAULT_ROBOT, robot_names

    p.add_argument("--robot", choices=robot_names(), default=None, help=f"robot of config/robots/ (default {DEFAULT_ROBOT})")
    p.add_argument("--robot-config", type=_readable("--robot-config"), default=None, help="a robot file instead of --robot's")


def _robot_config(args):
    """The robot config of ``--robot`` / ``--robot-config``; UsageError naming the problem."""
    from pushgrasp_ros.config import ConfigError
    from pushgrasp_ros.robot.config import load_robot_config

    if getattr(args, "robot", None) and getattr(args, "robot_config", None):
        raise UsageError("give --robot or --robot-config, not both")
    try:
        return load_robot_config(getattr(args, "robot_config", None), getattr(args, "robot", None))
    except ConfigError as exc:
        raise UsageError(str(exc)) from None


def _robot(args):
    from pushgrasp_ros.robot.model import RobotModel

    try:
        return RobotModel(_robot_config(args))
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _joints(values, n: int, what: str) -> np.ndarray:
    if values is None:
        return None
    if len(values) != n:
        raise UsageError(f"{what} needs {n} joint values, got {len(values)}")
    return np.array(values, dtype=float)


def cmd_ik(args) -> int:
    from pushgrasp_ros.robot.ik import IKOptions, solve_ik
    from pushgrasp_ros.robot.model import pose_from_se3, se3_from_pose

    robot = _robot(args)
    try:
        target = se3_from_pose(args.pose)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    seed = _joints(args.seed_joints, 7, "--seed-joints")
    if seed is None:
        seed = np.array(robot.config.home_joints)
    try:
        hand = None if args.aperture is None else float(args.aperture)
        if hand is not None:
            robot.hand.check_aperture(hand)
        opts = IKOptions(restarts=args.restarts)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    res = solve_ik(robot, target, seed, hand_q=hand, rng=np.random.default_rng(args.seed), options=opts)
    doc = res.to_json(robot.joint_names[:7])
    doc["target"] = list(map(float, args.pose))
    doc["reached_pose"] = pose_from_se3(robot.tool_pose(robot.full_q(res.arm_q, hand)))
    doc["frame"] = f"world (the robot file's mounting), tool frame {robot.config.tool_frame}; pose x y z qx qy qz qw"
    _emit(doc, args.out)
    return 0 if res.reached else 1


def _load_scene(path: str):
    """The scene file at ``path``; a bad one is a usage error naming the problem."""
    from pushgrasp_ros.scene import SceneError, load_scene

    try:
        return load_scene(path)
    except SceneError as exc:
        raise UsageError(str(exc)) from None


def _read_plan(path: str) -> dict:
    """A plan's JSON (`pushgrasp plan --json`, `pushgrasp call --json`); anything else is a usage error."""
    try:
        plan = json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise UsageError(f"--plan {path} is not valid JSON: {exc}") from None
    if not isinstance(plan, dict) or "status" not in plan:
        raise UsageError(f"--plan {path} is not a plan (`pushgrasp plan --json` or `pushgrasp call --json` writes one)")
    return plan


def cmd_urdf(args) -> int:
    from pushgrasp_ros.robot.description import world_urdf

    config = _robot_config(args)
    try:
        text = world_urdf(config, args.frame_id)
    except ValueError as exc:
        raise UsageError(f"--frame-id: {exc}") from None
    if args.out:
        Path(args.out).write_text(text)
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        print(text)
    return 0


def cmd_check(args) -> int:
    from pushgrasp_ros.robot.collision import CollisionScene
    from pushgrasp_ros.robot.model import RobotModel

    scene = _load_scene(args.scene)
    base = _robot(args)
    robot = RobotModel(scene.robot_config(base.config))
    q = _joints(args.joints, 7, "--joints")
    if not robot.within_limits(q):
        bad = [f"{n}={v:.3f} not in [{lo}, {hi}]" for n, v, lo, hi in zip(robot.joint_names, q, robot.limits.lower, robot.limits.upper, strict=False) if not lo <= v <= hi]
        raise UsageError("joints outside the limits: " + "; ".join(bad))
    try:
        hand = None if args.aperture is None else float(args.aperture)
        cs = CollisionScene(robot, scene.table, [o.obstacle() for o in scene.objects])
        hits = cs.collisions(robot.full_q(q, hand))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    by_link: dict[str, list[str]] = {}
    for link, obj in hits:
        by_link.setdefault(link, []).append(obj)
    _emit({"in_collision": bool(hits), "collisions": by_link, "joints": q.tolist(), "aperture": hand}, args.out)
    return 1 if hits else 0


def _planner(args):
    from pushgrasp_ros.config import ConfigError, load_capture_config
    from pushgrasp_ros.planning.config import load_planner_config
    from pushgrasp_ros.planning.planner import Planner
    from pushgrasp_ros.robot.model import RobotModel

    try:
        bounds, grid = load_capture_config(getattr(args, "config", None))
        options = load_planner_config(args.planner_config)
        catalog = _catalog(args)
    except ConfigError as exc:
        raise UsageError(str(exc)) from None
    from tqdm import tqdm

    robot = _robot(args)

    def bar(total: int):
        return tqdm(total=total, desc="capture region (one-off, cached)", unit="line", file=sys.stderr)

    return lambda scene: Planner(
        RobotModel(scene.robot_config(robot.config)), options, bounds=bounds, grid=grid, cache_dir=args.cache_dir, progress_factory=bar, catalog=catalog
    )


def _catalog(args):
    """The object catalog of ``--catalog`` (``none``: no catalog); ConfigError naming the problem."""
    from pushgrasp_ros.catalog import DEFAULT_TOLERANCE, load_catalog

    path = getattr(args, "catalog", None)
    if path == "none":
        return None
    tol = getattr(args, "catalog_tolerance", DEFAULT_TOLERANCE)
    if not (math.isfinite(tol) and 0 <= tol <= 0.05):
        raise UsageError(f"--catalog-tolerance must be in [0, 0.05] m, got {tol}")
    return load_catalog(path, tol)


def _add_planner_args(p) -> None:
    """What builds a planner: planner config, robot, region cache, catalog (plan, validate-plan, simulate)."""
    p.add_argument("--planner-config", type=_readable("--planner-config"), default=None)
    _add_robot(p)
    p.add_argument("--cache-dir", type=_writable("--cache-dir", directory=True), default=None)
    _add_catalog_args(p)


def _add_catalog_args(p) -> None:
    p.add_argument("--catalog", default=None, help="object catalog YAML (default config/objects.yaml; 'none': match nothing)")
    p.add_argument("--catalog-tolerance", type=_finite_float("--catalog-tolerance"), default=0.005, help="largest dimension difference (m) for a match")


def cmd_plan(args) -> int:
    from pushgrasp_ros.planning.planner import PlannerKind
    from pushgrasp_ros.scene import SceneError

    scene = _load_scene(args.scene)
    planner = _planner(args)(scene)
    t = time.perf_counter()
    try:
        planner.prepare_scene(scene, args.goal)  # one-off: regions (cached on disk) and IK seeds, not part of the budget
    except (ValueError, SceneError) as exc:
        raise UsageError(str(exc)) from None
    prepared = time.perf_counter() - t
    result = planner.plan(scene, args.goal, kind=PlannerKind(args.planner), seed=args.seed)
    doc = result.to_json()
    doc["prepare_s"] = prepared
    if args.png:
        from pushgrasp_ros.cli.plots import plot_plan

        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        hand = None
        if result.push is not None:
            from pushgrasp_ros.hand.barrett import planar_hand

            hand = planar_hand(result.push.aperture, planner.robot.hand)
        plot_plan(scene, result, args.png, hand, args.goal, base=planner.robot.config.base[:2] + planner.robot.config.base[3:])
        doc["png"] = args.png
    _emit(doc, args.json)
    if args.json:
        summary = {k: doc[k] for k in ("status", "message", "planner", "planning_time_s", "capture_estimate")}
        summary["push"] = doc["push"]
        _emit(summary, None)
    if result.outcome.value == "invalid_input":
        print(f"pushgrasp plan: error: {result.message}", file=sys.stderr)
        return 2
    return 0 if result.ok else 1


def cmd_view(args) -> int:
    from pushgrasp_ros.cli.view import write_view

    scene = _load_scene(args.scene)
    plan = None
    if args.plan:
        plan = _read_plan(args.plan)
        ids = {o.id for o in scene.objects}
        if plan.get("goal") and plan["goal"] not in ids:
            raise UsageError(f"--plan's goal {plan['goal']!r} is not an object of --scene ({', '.join(sorted(ids))}): plan and scene do not match")
    info = write_view(scene, plan, args.html, _robot(args), samples=args.samples, seed=args.seed)
    print(f"wrote {info['html']} ({info['bytes'] / 1e6:.1f} MB; {', '.join(info['drawn'])}; {info['frames']} frames at {info['fps']} fps)", file=sys.stderr)
    _emit(info, None)
    return 0


def cmd_simulate(args) -> int:
    if args.filmstrip:  # MuJoCo picks its GL backend at import: headless EGL unless the user chose
        os.environ.setdefault("MUJOCO_GL", "egl")
        os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
    from pushgrasp_ros.planning.planner import PlannerKind
    from pushgrasp_ros.scene import SceneError
    from pushgrasp_ros.validation.mujoco_arm import simulate_plan

    if _robot_config(args).example_robot_data:
        raise UsageError("simulate builds its MuJoCo world from our own URDFs (wam_barrett); example-robot-data robots (panda) are not simulated in 3-D yet")
    scene = _load_scene(args.scene)
    if args.plan:
        plan = _read_plan(args.plan)
        if plan.get("status") != "success" or not plan.get("push"):
            raise UsageError(f"--plan {args.plan} is not a successful plan (`pushgrasp plan --json` writes one)")
        robot = _robot(args)
    else:
        planner = _planner(args)(scene)
        try:
            planner.prepare_scene(scene, args.goal)
        except (ValueError, SceneError) as exc:
            raise UsageError(str(exc)) from None
        result = planner.plan(scene, args.goal, kind=PlannerKind(args.planner), seed=args.seed)
        if not result.ok:
            _emit({"status": result.outcome.value, "message": result.message}, args.json)
            return 1 if result.outcome.value != "invalid_input" else 2
        plan, robot = result.to_json(), planner.robot
    goal = args.goal or plan.get("goal") or scene.goal
    if goal not in {o.id for o in scene.objects}:
        raise UsageError(f"goal {goal!r} is not an object of --scene: plan and scene do not match")
    try:
        doc = simulate_plan(robot, scene, plan, goal, args.trials, args.seed)
    except ValueError as exc:
        raise UsageError(f"--plan: {exc}") from None
    lo, hi = doc["ci95"]
    why = ", ".join(f"{k} {v}" for k, v in sorted(doc["reasons"].items()) if k != "success") or "none"
    print(f"3-D execution: {doc['successes']}/{doc['trials']} succeeded ({doc['success_rate']:.1%}, 95 % CI {lo:.1%}-{hi:.1%}); failures: {why}", file=sys.stderr)
    if args.filmstrip:
        from pushgrasp_ros.cli.plots import filmstrip

        print(filmstrip(robot, scene, plan, goal, args.filmstrip, seed=args.seed), file=sys.stderr)
    _emit(doc, args.json)
    return 0


def cmd_sim(args) -> int:
    from pushgrasp_ros.ros.sim_node import main as sim_main

    scene = _load_scene(args.scene)
    if args.goal is not None and args.goal not in {o.id for o in scene.objects}:
        raise UsageError(f"--goal {args.goal!r} is not an object of {args.scene} ({', '.join(o.id for o in scene.objects)})")
    if not args.frame_id or any(c.isspace() for c in args.frame_id):
        raise UsageError(f"--frame-id must be a non-empty word, got {args.frame_id!r}")
    ros_args = ["--ros-args", "-p", f"seed:={args.seed}", "-p", f"frame_id:={args.frame_id}"]
    if args.goal:
        ros_args += ["-p", f"goal:={args.goal}"]
    if args.no_lift:
        ros_args += ["-p", "lift:=false"]
    if args.exact_detections:
        ros_args += ["-p", "noise:=false"]
    return sim_main(args.scene, [sys.argv[0], *ros_args])


def cmd_cache(args) -> int:
    """``cache warm``: every catalog entry's regions at the planner's apertures, loaded or computed."""
    from tqdm import tqdm

    from pushgrasp_ros.capture.cache import default_cache_dir, get_capture_region
    from pushgrasp_ros.capture.region import apertures_for, warm_up_kernel
    from pushgrasp_ros.catalog import load_catalog
    from pushgrasp_ros.config import ConfigError, load_capture_config
    from pushgrasp_ros.planning.config import load_planner_config

    if args.catalog == "none":
        raise UsageError("--catalog none: nothing to warm")
    try:
        catalog = load_catalog(args.catalog)
        bounds, grid = load_capture_config(args.config)
        options = load_planner_config(args.planner_config)
    except ConfigError as exc:
        raise UsageError(str(exc)) from None
    entries = list(catalog.entries)
    if args.object:
        names = {e.name for e in entries}
        unknown = [n for n in args.object if n not in names]
        if unknown:
            raise UsageError(f"not in the catalog: {', '.join(unknown)}; entries: {', '.join(sorted(names))}")
        entries = [e for e in entries if e.name in args.object]
    t0 = time.perf_counter()
    compile_s = warm_up_kernel()
    robot = _robot(args)
    hand = robot.hand
    rows = []
    jobs = [(e, a) for e in entries for a in apertures_for(e.spec, options.apertures or robot.config.hand.apertures, hand)]
    with tqdm(total=len(jobs), desc="capture regions", unit="region", file=sys.stderr) as bar:
        for e, a in jobs:
            t = time.perf_counter()
            try:
                region, loaded = get_capture_region(e.spec, a, bounds=bounds, grid=grid, hand=hand, cache_dir=args.cache_dir)
            except ValueError as exc:
                raise UsageError(f"{e.name} at aperture {a}: {exc}") from None
            rows.append({"object": e.name, "aperture": a, "loaded": loaded, "seconds": round(time.perf_counter() - t, 4), "capturable_lines": int(region.valid.sum())})
            bar.update(1)
    doc = {
        "cache_dir": str(Path(args.cache_dir) if args.cache_dir else default_cache_dir()),
        "objects": len(entries),
        "regions": len(rows),
        "computed": sum(not r["loaded"] for r in rows),
        "loaded": sum(r["loaded"] for r in rows),
        "kernel_compile_or_load_s": round(compile_s, 3),
        "total_s": round(time.perf_counter() - t0, 3),
        "details": rows,
    }
    _emit(doc, args.json)
    return 0


def cmd_validate_plan(args) -> int:
    from pushgrasp_ros.planning.planner import PlannerKind, object_spec
    from pushgrasp_ros.scene import SceneError
    from pushgrasp_ros.validation.mujoco_capture import validate_plan

    if args.trials < 1:
        raise UsageError("--trials must be at least 1")
    scene = _load_scene(args.scene)
    planner = _planner(args)(scene)
    try:
        planner.prepare_scene(scene, args.goal)
    except (ValueError, SceneError) as exc:
        raise UsageError(str(exc)) from None
    result = planner.plan(scene, args.goal, kind=PlannerKind.PUSHGRASP, seed=args.seed)
    if result.outcome.value == "invalid_input":
        raise UsageError(result.message)
    if not result.ok:
        _emit({"status": result.outcome.value, "message": result.message}, args.json)
        return 1
    goal = scene.object(args.goal or scene.goal)
    doc = validate_plan(result, goal, object_spec(goal), planner.robot.hand, planner.bounds.mu_max, args.trials, seed=args.seed)
    doc["status"] = "success"
    doc["planning_time_s"] = result.planning_time
    print(f"executed capture rate {doc['executed_capture_rate']:.3f} ({doc['captured']}/{doc['trials']}); planner's estimate {doc['capture_estimate']:.3f}", file=sys.stderr)
    _emit(doc, args.json)
    return 0




def cmd_serve(args) -> int:
    from pushgrasp_ros.ros.node import main as node_main

    params = args.params or str(DEFAULT_PARAMS)
    if not Path(params).is_file():
        raise UsageError(f"parameter file {params} not found")
    return node_main(["--ros-args", "--params-file", params])


def _at_least(name: str, value, low, *, strict: bool = False) -> None:
    """UsageError unless ``value`` >= ``low`` (> with ``strict``)."""
    if value < low or (strict and value == low):
        raise UsageError(f"{name} must be {'>' if strict else '>='} {low}, got {value}")


def _ros_name(option: str, name: str, kind: str) -> None:
    """UsageError unless ``name`` is a valid ROS 2 topic or service name."""
    from rclpy.exceptions import InvalidServiceNameException, InvalidTopicNameException
    from rclpy.validate_topic_name import validate_topic_name

    try:
        validate_topic_name(name, is_service=kind == "service")
    except (InvalidTopicNameException, InvalidServiceNameException) as exc:
        raise UsageError(f"{option} {name!r} is not a valid ROS {kind} name: {str(exc).splitlines()[0]}") from None


def cmd_call(args) -> int:
    from pushgrasp_ros.ros.tools import call_service, response_to_json

    _at_least("--time-budget", args.time_budget, 0.0)
    _at_least("--timeout", args.timeout, 0.0, strict=True)
    if not args.goal:
        raise UsageError("--goal must not be empty")
    _ros_name("--service", args.service, "service")
    try:
        res = call_service(args.goal, args.planner or "", service=args.service, timeout=args.timeout, samples=args.samples, time_budget=args.time_budget)
    except TimeoutError as exc:
        print(f"pushgrasp call: error: {exc}", file=sys.stderr)
        return 3
    doc = response_to_json(res)
    if args.json:
        _emit(doc, None)
    else:
        print(f"{doc['status']}: {doc['message']} ({doc['planning_time_s']:.3f} s)")
        if doc["push"]:
            from pushgrasp_ros.hand import metres

            p = doc["push"]
            print(f"push {p['distance']:.3f} m along ({p['direction'][0]:.3f}, {p['direction'][1]:.3f}), aperture {metres(p['aperture'])} m; {len(doc['trajectory'])} trajectory points")
    return 0 if doc["status"] == "success" else 1


def _raise_interrupt(*_) -> None:
    raise KeyboardInterrupt


def cmd_publish(args) -> int:
    from pushgrasp_ros.ros.tools import publish_detections, scene_to_detections

    _at_least("--rate", args.rate, 0.0, strict=True)
    _at_least("--duration", args.duration, 0.0)
    _ros_name("--topic", args.topic, "topic")
    if not args.frame_id:
        raise UsageError("--frame-id must not be empty (the node checks detections against its frame)")
    scene = _load_scene(args.scene)
    if args.duration == 0:  # until stopped: SIGTERM ends it as Ctrl-C does, with the count
        signal.signal(signal.SIGTERM, _raise_interrupt)
        print(f"publishing on {args.topic} at {args.rate:g} Hz until stopped (Ctrl-C)", file=sys.stderr)
    counter = [0]
    try:
        publish_detections(scene_to_detections(scene, args.frame_id), topic=args.topic, duration=args.duration or math.inf, rate=args.rate, counter=counter)
    except KeyboardInterrupt:
        pass
    print(f"published {counter[0]} detection sets of {len(scene.objects)} objects on {args.topic}", file=sys.stderr)
    return 0


def cmd_demo(args) -> int:
    from pushgrasp_ros.ros.tools import run_demo

    _load_scene(args.scene)  # a bad scene is a usage error before any node starts
    return run_demo(args.scene, args.out)


def cmd_bag(args) -> int:
    from pushgrasp_ros.ros import bags

    try:
        if args.bag_cmd == "record":
            _at_least("--duration", args.duration, 0.0, strict=True)
            n = bags.record(args.out, args.duration, storage=args.storage)
            print(f"recorded {n} messages into {args.out}", file=sys.stderr)
        elif args.bag_cmd == "play":
            if not (0 <= args.wait <= 600):
                raise UsageError(f"--wait must be in [0, 600] s, got {args.wait}")
            n = bags.play(args.bag, rate=args.rate, loop=args.loop, wait=args.wait)
            print(f"published {n} messages", file=sys.stderr)
        elif args.bag_cmd == "example":
            n = bags.write_example(args.out, storage=args.storage)
            print(f"wrote {n} messages into {args.out}", file=sys.stderr)
        elif args.bag_cmd == "plan":
            from tqdm import tqdm

            with tqdm(desc="bag plan", unit="plan", file=sys.stderr) as bar:
                counts = bags.plan_offline(args.bag, args.out, goal=args.goal, storage=args.storage, seed=args.seed, progress=bar.update)
            _emit({"input": args.bag, "output": args.out, **counts}, None)
    except bags.BagError as exc:
        raise UsageError(str(exc)) from None
    return 0


def cmd_bench(args) -> int:
    for opt in ("robot", "goal"):
        if getattr(args, opt) and args.what != "table1":
            raise UsageError(f"--{opt} applies to bench table1 only, not {args.what}")
    if args.what == "mechanics":
        from pushgrasp_ros.bench.mechanics import run_mechanics_bench

        rows = run_mechanics_bench(repeats=args.repeats, boxes=args.boxes, seed=args.seed, reference=not args.no_reference)
        return 0 if rows["met"] else 1
    if args.what == "robot":
        from pushgrasp_ros.bench.robot import run_robot_bench

        run_robot_bench(problems=args.problems, seed=args.seed, compare_roboplan=not args.no_roboplan)
        return 0
    if args.what == "service":
        from pushgrasp_ros.bench.service import run_service_bench

        return 0 if run_service_bench(requests=args.requests)["met"] else 1
    if args.what == "startup":
        from pushgrasp_ros.bench.startup import run_startup_bench

        return 0 if run_startup_bench(runs=args.repeats)["met"] else 1
    if args.what == "table1":
        from pushgrasp_ros.bench.table1 import run_table1

        lo, hi = args.high_gap
        if not 0.0 <= lo <= hi <= 0.5:
            raise UsageError(f"--high-gap must be 0 <= LO <= HI <= 0.5 (m), got {lo} {hi}")
        planner = None
        if args.robot:
            from pushgrasp_ros.planning.planner import Planner

            planner = Planner(_robot(args))
        from pushgrasp_ros.bench.table1 import goal_from_catalog

        if args.goal:
            try:
                goal_from_catalog(args.goal)
            except ValueError as exc:
                raise UsageError(f"--goal: {exc}") from None
        run_table1(
            scenes_per_cell=args.scenes_per_cell, seed=args.seed, out=args.out, obstacles=args.obstacles or "both", high_gap=(lo, hi), planner=planner,
            goal=args.goal or "juice_bottle",
        )  # fmt: skip
        return 0
    if args.what == "execution":
        from pushgrasp_ros.bench.execution import run_execution_bench

        if args.obstacles == "both":
            raise UsageError("bench execution takes --obstacles exact or uncertain (default uncertain), not both")
        if args.three_d:
            os.environ.setdefault("MUJOCO_GL", "egl")  # the failure's filmstrip renders headless
            os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
            from pushgrasp_ros.bench.execution3d import run_execution_3d_bench

            out = run_execution_3d_bench(
                scenes_per_cell=args.scenes_per_cell, trials=max(1, args.trials // 4), planar_trials=args.trials, seed=args.seed,
                obstacles_uncertain=args.obstacles != "exact", out=args.out,
            )  # fmt: skip
            return 0 if out["met"] else 1
        out = run_execution_bench(
            scenes_per_cell=args.scenes_per_cell, trials=args.trials, seed=args.seed, obstacles_uncertain=args.obstacles != "exact", out=args.out
        )
        return 0 if out["met"] else 1
    raise UsageError(f"unknown benchmark {args.what!r}")


#: Help for options that several subcommands share (by argparse dest), and for a few by
#: (subcommand, dest); :func:`_document` fills in what an option does not say itself and
#: appends every option's default.
SHARED_HELP = {
    "aperture": "hand aperture, fingertip to fingertip (m)",
    "seed": "seed of the random draws (pose samples, IK restarts, trials)",
    "robot_config": "a robot file (config/robots/*.yaml format) instead of --robot's",
    "planner_config": "planner config YAML (default: config/planner.yaml)",
    "cache_dir": "capture-region cache directory (default: $PUSHGRASP_CACHE_DIR, else ~/.cache/pushgrasp)",
    "out": "write the JSON here instead of stdout",
    "storage": "bag storage format",
    "planner": "pushgrasp (push-grasps) or tsr (the static-grasp baseline)",
    "scene": "scene YAML (default: the built-in default scene)",
    "goal": "goal object id (default: the scene's goal)",
}
COMMAND_HELP = {
    ("ik", "pose"): "target tool pose in the world: position (m) and quaternion",
    ("ik", "restarts"): "random restarts after the seeded attempt",
    ("check", "aperture"): "hand aperture (m); default: fingers at 0",
    ("cache warm", "json"): "write the summary here (default: stdout)",
    ("validate-plan", "scene"): "scene YAML to plan in",
    ("validate-plan", "trials"): "MuJoCo pushes on true poses drawn from the uncertainty",
    ("validate-plan", "json"): "write the report here (default: stdout)",
    ("call", "goal"): "id of the detected object to grasp",
    ("call", "planner"): "pushgrasp or tsr (default: the node's default_planner)",
    ("call", "time_budget"): "planning budget in seconds (0: the node's time_budget)",
    ("call", "service"): "the node's service name",
    ("call", "timeout"): "seconds to wait for the answer",
    ("call", "json"): "print the whole response as JSON",
    ("publish", "scene"): "scene YAML whose objects to publish (default: the built-in default scene)",
    ("publish", "topic"): "DetectedObjectArray topic",
    ("publish", "frame_id"): "header frame of the detections (the node's frame_id)",
    ("demo", "scene"): "scene YAML (default: the built-in default scene)",
    ("demo", "out"): "directory for plan_service.json, plan_service.png, plan.html and node.log",
    ("bag record", "out"): "the bag to create (a directory that must not exist yet)",
    ("bag play", "bag"): "the bag to play",
    ("bag play", "rate"): "playback speed factor",
    ("bag play", "loop"): "play again and again until Ctrl-C",
    ("bag plan", "bag"): "the bag of detections to plan for",
    ("bag plan", "out"): "the new bag: inputs, requests and results",
    ("bag example", "out"): "the bag to create",
    ("bench", "what"): "which benchmark",
    ("push-distance", "out"): "write the JSON here instead of stdout",
}


def _document(parser: argparse.ArgumentParser, path: str = "") -> None:
    """Fill in missing option help (:data:`SHARED_HELP`, :data:`COMMAND_HELP`) and show every default."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                _document(sub, f"{path} {name}".strip())
            continue
        if isinstance(action, argparse._HelpAction):
            continue
        if not action.help:
            action.help = COMMAND_HELP.get((path, action.dest)) or SHARED_HELP.get(action.dest)
        shown = action.help and ("default" in action.help or "%(default)" in action.help)
        if action.option_strings and not any(action.default is v for v in (None, False, argparse.SUPPRESS)) and not shown:
            action.help = f"{action.help or ''} (default: %(default)s)".strip()


def build_parser() -> argparse.ArgumentParser:
    from pushgrasp_ros.robot.config import robot_names

    ap = argparse.ArgumentParser(prog="pushgrasp", description="Push-grasp planning for a Barrett WAM + BarrettHand or a Franka Panda (Dogar & Srinivasa 2010).")
    ap.add_argument("-v", "--verbose", action="store_true")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("hand", help="the planar hand cross-section for an aperture")
    p.add_argument("--aperture", type=_finite_float("--aperture"), default=None, help=APERTURE_HELP)
    _add_robot(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--out", type=_writable("--out"), default=None, help="write the JSON to this file (implies --json)")
    p.set_defaults(func=cmd_hand)

    p = sub.add_parser("capture-region", help="compute or load a capture region, write its figure")
    _add_region_args(p)
    p.add_argument("--png", type=_writable("--png"), default=None, help="write a Fig. 3 style figure here")
    p.add_argument("--json", type=_writable("--json"), default=None, help="write the region (push distances on an x-y grid) here")
    p.set_defaults(func=cmd_capture_region)

    p = sub.add_parser("compare-hands", help="one object's capture regions for each robot's hand, side by side")
    p.add_argument("--object", default=DEFAULT_OBJECTS["bottle"], help="object SPEC or catalog-style name (bottle, box; default: the bottle)")
    p.add_argument("--robots", nargs="+", choices=robot_names(), default=None, help="robots to compare (default: all of config/robots/)")
    p.add_argument("--config", type=_readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    p.add_argument("--cache-dir", type=_writable("--cache-dir", directory=True), default=None)
    p.add_argument("--png", type=_writable("--png"), default=None, help="write the figure here")
    p.set_defaults(func=cmd_compare_hands)

    p = sub.add_parser("push-distance", help="minimum push distance for object poses in the hand frame")
    _add_region_args(p)
    p.add_argument("--poses", required=True, help="JSON file with a list of [x, y, theta] (or - for stdin)")
    p.add_argument("--out", type=_writable("--out"), default=None)
    p.set_defaults(func=cmd_push_distance)

    p = sub.add_parser("validate-capture", help="check the capture region against MuJoCo pushes")
    _add_region_args(p)
    p.add_argument("--trials", type=_int_in("--trials", 1, 100_000), default=100, help="pushes per (pressure, mu_c) combination")
    p.add_argument("--pressures", default="rim,uniform,centre", help="support pressure distributions under the object")
    p.add_argument("--mu-values", type=_float_list("--mu-values"), default=None, help="finger-object friction values to simulate, comma separated (default: 0.1, 0.3 and the bound)")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--png", type=_writable("--png"), default=None, help="Fig. 5(a) style figure")
    p.add_argument("--json", type=_writable("--json"), default=None, help="write the report here (default stdout)")
    p.set_defaults(func=cmd_validate_capture)

    p = sub.add_parser("ik", help="inverse kinematics of the tool frame (world frame)")
    p.add_argument("--pose", nargs=7, type=_finite_float("--pose"), required=True, metavar=("X", "Y", "Z", "QX", "QY", "QZ", "QW"))
    p.add_argument("--seed-joints", nargs="+", type=_finite_float("--seed-joints"), default=None, help="7 arm joints to start from (default: home)")
    p.add_argument("--aperture", type=_finite_float("--aperture"), default=None, help="hand aperture (m); default fingers at 0")
    p.add_argument("--restarts", type=_int_in("--restarts", 1, 10_000), default=20)
    p.add_argument("--seed", type=SEED, default=0, help="seed of the random restarts")
    _add_robot(p)
    p.add_argument("--out", type=_writable("--out"), default=None)
    p.set_defaults(func=cmd_ik)

    p = sub.add_parser("urdf", help="the robot description for RViz / robot_state_publisher: our URDF with a world link at the mounting")
    p.add_argument("--frame-id", default="world", help="name of the world link (the node's frame_id; default: %(default)s)")
    _add_robot(p)
    p.add_argument("--out", type=_writable("--out"), default=None, help="write it here instead of stdout")
    p.set_defaults(func=cmd_urdf)

    p = sub.add_parser("check", help="collisions of one configuration in a scene, by link")
    p.add_argument("--scene", required=True, help="scene YAML")
    p.add_argument("--joints", nargs="+", type=_finite_float("--joints"), required=True, help="7 arm joints")
    p.add_argument("--aperture", type=_finite_float("--aperture"), default=None)
    _add_robot(p)
    p.add_argument("--out", type=_writable("--out"), default=None)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("plan", help="plan a push-grasp (or a static TSR grasp) in a scene file")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--goal", default=None, help="goal object id (default: the scene's goal)")
    p.add_argument("--planner", choices=["pushgrasp", "tsr"], default="pushgrasp")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--json", type=_writable("--json"), default=None, help="write the full result here (default: stdout)")
    p.add_argument("--png", type=_writable("--png"), default=None, help="top view of the plan")
    _add_planner_args(p)
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("view", help="a scene and a plan in 3-D: one self-contained HTML file (meshcat) with the trajectory as an animation")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--plan", type=_readable("--plan"), default=None, help="plan JSON (`pushgrasp plan --json`, `pushgrasp call --json`); default: the scene alone, the arm at home")
    p.add_argument("--html", type=_writable("--html"), default="out/plan.html", help="where to write the page (default: %(default)s)")
    p.add_argument("--samples", type=_int_in("--samples", 0, 500), default=30, help="pose samples per object drawn for the view when the plan carries none (default: %(default)s)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of those samples (default: %(default)s)")
    _add_robot(p)
    p.set_defaults(func=cmd_view)

    p = sub.add_parser("cache", help="the capture-region cache")
    csub = p.add_subparsers(dest="cache_cmd", required=True)
    q = csub.add_parser("warm", help="load or compute the capture regions of every catalog object (what the node does at start)")
    q.add_argument("--object", action="append", default=None, help="only this catalog entry (repeatable)")
    q.add_argument("--planner-config", type=_readable("--planner-config"), default=None, help="planner config YAML: its apertures if it sets any (default: the robot's)")
    _add_robot(q)
    q.add_argument("--config", type=_readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    q.add_argument("--cache-dir", type=_writable("--cache-dir", directory=True), default=None)
    q.add_argument("--catalog", default=None, help="object catalog YAML (default config/objects.yaml)")
    q.add_argument("--json", type=_writable("--json"), default=None)
    p.set_defaults(func=cmd_cache)

    p = sub.add_parser("validate-plan", help="execute a plan's push in MuJoCo on true poses drawn from the uncertainty")
    p.add_argument("--scene", required=True)
    p.add_argument("--goal", default=None)
    p.add_argument("--trials", type=_int_in("--trials", 1, 100_000), default=100)
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--json", type=_writable("--json"), default=None)
    _add_planner_args(p)
    p.set_defaults(func=cmd_validate_plan)

    p = sub.add_parser("simulate", help="execute a plan in 3-D in MuJoCo (arm, hand, objects): approach, push, close, lift; success rate over trials")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--plan", type=_readable("--plan"), default=None, help="plan JSON (`pushgrasp plan --json`); default: plan the scene now")
    p.add_argument("--goal", default=None, help="goal object id (default: the plan's, else the scene's)")
    p.add_argument("--planner", choices=["pushgrasp", "tsr"], default="pushgrasp", help="when planning now")
    p.add_argument("--trials", type=_int_in("--trials", 1, 100_000), default=20, help="executions, each on true poses, masses and frictions drawn afresh")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the true poses, masses and frictions (and of the plan when planning now)")
    p.add_argument("--json", type=_writable("--json"), default=None, help="write every trial here (default: stdout)")
    p.add_argument("--filmstrip", type=_writable("--filmstrip"), default=None, help="PNG of the first trial at the end of each stage (needs MuJoCo offscreen rendering: EGL or OSMesa)")
    _add_planner_args(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("sim", help="a simulated robot for the ROS loop: MuJoCo world publishing joint_states and detections, executing planned_trajectory, publishing execution_outcome")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML: the objects and their covariances (default: the built-in default scene)")
    p.add_argument("--goal", default=None, help="the object a trajectory grasps, for judging (default: the scene's goal)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the true poses, the detection noise, masses and frictions")
    p.add_argument("--frame-id", default="world", help="frame of detections and outcomes (the planning node's frame_id)")
    p.add_argument("--no-lift", action="store_true", help="execute the trajectory as received, without the lift stage")
    p.add_argument("--exact-detections", action="store_true", help="publish the true poses (with the covariances) instead of noisy ones: every detection set the same, the plan repeatable")
    p.set_defaults(func=cmd_sim)

    p = sub.add_parser("serve", help="run the ROS 2 node")
    p.add_argument("--params", type=_readable("--params"), default=None, help="ROS parameter file (ros__parameters form; default config/pushgrasp.yaml)")
    p.set_defaults(func=cmd_serve)

    p = sub.add_parser("call", help="call the node's plan service and print the result")
    p.add_argument("--goal", required=True)
    p.add_argument("--planner", choices=["pushgrasp", "tsr"], default=None)
    p.add_argument("--samples", type=_int_in("--samples", 0, 2**32 - 1), default=0, help="pose samples per object (0: the node's default)")
    p.add_argument("--time-budget", type=_finite_float("--time-budget"), default=0.0)
    p.add_argument("--service", default="plan_push_grasp")
    p.add_argument("--timeout", type=_finite_float("--timeout"), default=60.0)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_call)

    p = sub.add_parser("publish", help="publish a scene file's objects as detections")
    p.add_argument("--scene", default=str(DEFAULT_SCENE))
    p.add_argument("--topic", default="detections")
    p.add_argument("--frame-id", default="world")
    p.add_argument("--duration", type=_finite_float("--duration"), default=3.0, help="seconds to publish for; 0: until stopped (Ctrl-C or SIGTERM) (default: %(default)s)")
    p.add_argument("--rate", type=_finite_float("--rate"), default=5.0, help="detection sets per second, each freshly stamped (default: %(default)s)")
    p.set_defaults(func=cmd_publish)

    p = sub.add_parser("demo", help="full loop: start the node, publish the default scene, call, print, draw, stop")
    p.add_argument("--scene", default=str(DEFAULT_SCENE))
    p.add_argument("--out", type=_writable("--out", directory=True), default="out")
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("bag", help="record, play, make and plan bag files of detections")
    bsub = p.add_subparsers(dest="bag_cmd", required=True)
    q = bsub.add_parser("record", help="record detections and joint states from a live graph")
    q.add_argument("out", type=_writable("OUT", directory=True))
    q.add_argument("--duration", type=_finite_float("--duration"), required=True, help="seconds")
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    q = bsub.add_parser("play", help="publish a bag's messages with their recorded timing")
    q.add_argument("bag")
    q.add_argument("--wait", type=_finite_float("--wait"), default=2.0, help="seconds to wait for a subscriber on every topic before publishing (DDS discovery)")
    q.add_argument("--rate", type=_finite_float("--rate"), default=1.0)
    q.add_argument("--loop", action="store_true")
    q = bsub.add_parser("plan", help="plan offline for every detection set; write inputs, requests and results to a new bag")
    q.add_argument("bag")
    q.add_argument("out", type=_writable("OUT", directory=True))
    q.add_argument("--goal", default=None, help="goal id (default: the first detected object)")
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    q.add_argument("--seed", type=SEED, default=0)
    q = bsub.add_parser("example", help="write a small bag of the default scene's detections")
    q.add_argument("out", type=_writable("OUT", directory=True))
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    p.set_defaults(func=cmd_bag)

    p = sub.add_parser("bench", help="benchmarks that print figures")
    p.add_argument("what", choices=["mechanics", "robot", "table1", "execution", "service", "startup"])
    p.add_argument("--scenes-per-cell", type=_int_in("--scenes-per-cell", 1, 100_000), default=10, help="table1, execution: scenes per clutter level")
    p.add_argument("--out", type=_writable("--out", directory=True), default=None, help="table1, execution: directory for the Markdown table and the CSV of every run")
    p.add_argument("--trials", type=_int_in("--trials", 1, 100_000), default=40, help="execution: MuJoCo executions per plan (true poses drawn independently)")
    p.add_argument(
        "--obstacles",
        choices=["exact", "uncertain", "both"],
        default=None,
        help="table1: obstacle poses exact (the goal alone uncertain), uncertain like the goal's, or both tables (default); execution: exact or uncertain (default)",
    )
    p.add_argument(
        "--high-gap",
        nargs=2,
        type=_finite_float("--high-gap"),
        default=[0.01, 0.05],
        metavar=("LO", "HI"),
        help="table1: high clutter's gap range (m, bounding circles) of each obstacle to an object placed before it",
    )
    p.add_argument("--repeats", type=_int_in("--repeats", 1, 1000), default=5, help="mechanics, startup: runs per figure (medians)")
    p.add_argument("--boxes", type=_int_in("--boxes", 0, 1000), default=4, help="mechanics: random boxes (aspect <= 3, sides 4-20 cm) beside the corner cases")
    p.add_argument("--no-reference", action="store_true", help="mechanics: skip the scalar reference integrator (the speed-up)")
    p.add_argument("--problems", type=_int_in("--problems", 1, 100_000), default=100, help="robot: random problems")
    p.add_argument("--requests", type=_int_in("--requests", 1, 100_000), default=30, help="service: back-to-back requests")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--no-roboplan", action="store_true", help="robot: skip the roboplan comparison")
    p.add_argument("--robot", choices=robot_names(), default=None, help="table1: the robot (default wam_barrett; the paper's targets are the WAM's)")
    p.add_argument("--goal", default=None, help="table1: the goal, a catalog entry (default juice_bottle, the paper's)")
    p.add_argument("--3d", dest="three_d", action="store_true", help="execution: execute in 3-D (arm, hand, lift) beside the planar check, push-grasp and TSR plans; 3-D trials per plan = --trials / 4")
    p.set_defaults(func=cmd_bench)
    _document(ap)
    return ap


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return args.func(args)
    except UsageError as exc:
        print(f"pushgrasp {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # stdout closed early (`pushgrasp urdf | head`): not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a path the user gave that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"pushgrasp {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
