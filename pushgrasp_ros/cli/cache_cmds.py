"""``pushgrasp cache warm``: every catalog object's capture regions, loaded or computed, here or on Ray."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from pushgrasp_ros.cli.args import UsageError, add_ray, add_robot, check_ray, emit, readable, robot_model, writable


def cmd_cache(args) -> int:
    """``cache warm``: every catalog entry's regions at the planner's apertures, loaded or computed."""
    from tqdm import tqdm

    from pushgrasp_ros.capture.cache import default_cache_dir, get_capture_region
    from pushgrasp_ros.capture.compute import warm_up_kernel
    from pushgrasp_ros.capture.region import apertures_for
    from pushgrasp_ros.catalog import load_catalog
    from pushgrasp_ros.config import ConfigError, load_capture_config
    from pushgrasp_ros.planning.config import load_planner_config

    check_ray(args)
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
    robot = robot_model(args)
    hand = robot.hand
    rows = []
    jobs = [(e, a) for e in entries for a in apertures_for(e.spec, options.apertures or robot.config.hand.apertures, hand)]
    if args.ray is None:
        with tqdm(total=len(jobs), desc="capture regions", unit="region", file=sys.stderr) as bar:
            for e, a in jobs:
                t = time.perf_counter()
                try:
                    region, loaded = get_capture_region(e.spec, a, bounds=bounds, grid=grid, hand=hand, cache_dir=args.cache_dir)
                except ValueError as exc:
                    raise UsageError(f"{e.name} at aperture {a}: {exc}") from None
                rows.append({"object": e.name, "aperture": a, "loaded": loaded, "seconds": round(time.perf_counter() - t, 4), "capturable_lines": int(region.valid.sum())})
                bar.update(1)
    else:
        rows = _warm_on_ray(args, jobs, bounds, grid, hand)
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
    emit(doc, args.json)
    return 0


def _warm_on_ray(args, jobs, bounds, grid, hand) -> list[dict]:
    """``cache warm --ray``: one Ray task per region; each comes back and is cached here too (a cluster's
    workers compute into their own machines' caches)."""
    from pushgrasp_ros.bench.scale import RayUnavailable, Task, TasksFailed, run_tasks
    from pushgrasp_ros.capture.cache import default_cache_dir, region_key, region_path, save_region

    for e, a in jobs:  # a bad aperture is named before any task starts
        try:
            hand.check_aperture(a)
        except ValueError as exc:
            raise UsageError(f"{e.name} at aperture {a}: {exc}") from None
    cache_dir = str(args.cache_dir) if args.cache_dir else None
    tasks = [Task(f"{e.name} at aperture {a}", f"{__name__}:warm_task", (e.spec, a, bounds, grid, args.robot, args.robot_config, cache_dir)) for e, a in jobs]
    try:
        done = run_tasks(tasks, ray=args.ray, cpus=args.ray_cpus, desc="capture regions on Ray")
    except (TasksFailed, RayUnavailable) as exc:
        raise UsageError(str(exc)) from None
    rows = []
    for (e, a), (region, loaded, seconds) in zip(jobs, done, strict=True):
        key, meta = region_key(e.spec, a, bounds, grid, hand)
        path = region_path(Path(cache_dir) if cache_dir else default_cache_dir(), e.spec, a, key)
        if not path.exists():
            save_region(region, path, meta)
        rows.append({"object": e.name, "aperture": a, "loaded": loaded, "seconds": round(seconds, 4), "capturable_lines": int(region.valid.sum())})
    return rows


_HANDS: dict = {}


def warm_task(spec, aperture, bounds, grid, robot, robot_config, cache_dir):
    """A Ray task of ``cache warm``: one region, loaded or computed on the worker; (region, loaded, seconds)."""
    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.robot.config import load_robot_config
    from pushgrasp_ros.robot.model import RobotModel

    if (robot, robot_config) not in _HANDS:
        _HANDS[robot, robot_config] = RobotModel(load_robot_config(robot_config, robot)).hand
    t = time.perf_counter()
    region, loaded = get_capture_region(spec, aperture, bounds=bounds, grid=grid, hand=_HANDS[robot, robot_config], cache_dir=cache_dir, workers=1)
    return region, loaded, time.perf_counter() - t


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("cache", help="the capture-region cache")
    csub = p.add_subparsers(dest="cache_cmd", required=True)
    q = csub.add_parser("warm", help="load or compute the capture regions of every catalog object (what the node does at start)")
    q.add_argument("--object", action="append", default=None, help="only this catalog entry (repeatable)")
    q.add_argument("--planner-config", type=readable("--planner-config"), default=None, help="planner config YAML: its apertures if it sets any (default: the robot's)")
    add_robot(q)
    q.add_argument("--config", type=readable("--config"), default=None, help="capture config YAML (default config/capture.yaml)")
    q.add_argument("--cache-dir", type=writable("--cache-dir", directory=True), default=None)
    q.add_argument("--catalog", default=None, help="object catalog YAML (default config/objects.yaml)")
    q.add_argument("--json", type=writable("--json"), default=None)
    add_ray(q, "one region a task (each also cached here)")
    p.set_defaults(func=cmd_cache)
