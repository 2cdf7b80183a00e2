"""``pushgrasp bench``: the benchmarks, each printing its figures and met or MISSED."""

from __future__ import annotations

import os
import sys

from pushgrasp_ros.cli.args import SEED, UsageError, add_ray, check_ray, finite_float, int_in, writable
from pushgrasp_ros.robot.config import robot_names

#: ``bench closed-loop --cells``: name -> (sigma, clutter), as in :data:`pushgrasp_ros.bench.closed_loop.CELLS`.
CELL_NAMES = {f"{s}-{c}": (s, c) for s in ("sigma3", "sigma4") for c in ("none", "medium")}
#: The benchmarks that take ``--ray``.
RAY_BENCHES = ("table1", "execution", "clutter")


def cmd_bench(args) -> int:
    for opt in ("robot", "goal"):
        if getattr(args, opt) and args.what not in ("table1", *(("robot",) if opt == "robot" else ())) and not (args.what == "execution" and args.three_d):
            raise UsageError(f"--{opt} applies to bench table1{', robot' if opt == 'robot' else ''} and execution --3d only, not {args.what}")
    goals = [g.strip() for g in (args.goal or "").split(",") if g.strip()]
    if args.what == "table1" and len(goals) > 1:
        raise UsageError("--goal: bench table1 takes one goal (execution --3d takes a comma-separated list)")
    for g in goals:
        from pushgrasp_ros.bench.table1 import goal_from_catalog

        try:
            goal_from_catalog(g)
        except ValueError as exc:
            raise UsageError(f"--goal: {exc}") from None
    if args.seeds is not None and args.what not in ("clutter", "closed-loop") and not (args.what == "execution" and args.three_d):
        raise UsageError(f"--seeds applies to bench clutter, closed-loop and execution --3d, not {args.what} (it takes --seed)")
    seeds = args.seeds or [0, 1, 2]
    if args.ray is not None and args.what not in RAY_BENCHES:
        raise UsageError(f"--ray applies to bench {', '.join(RAY_BENCHES)}, not {args.what}")
    check_ray(args)
    if args.what == "mechanics":
        from pushgrasp_ros.bench.mechanics import run_mechanics_bench

        rows = run_mechanics_bench(repeats=args.repeats, boxes=args.boxes, seed=args.seed, reference=not args.no_reference)
        return 0 if rows["met"] else 1
    if args.what == "robot":
        from pushgrasp_ros.bench.robot import run_robot_bench

        return 0 if run_robot_bench(problems=args.problems, seed=args.seed, compare_roboplan=not args.no_roboplan, robot=args.robot)["met"] else 1
    if args.what == "service":
        from pushgrasp_ros.bench.service import run_service_bench

        return 0 if run_service_bench(requests=args.requests, boxes=args.boxes)["met"] else 1
    if args.what == "startup":
        from pushgrasp_ros.bench.startup import run_startup_bench

        return 0 if run_startup_bench(runs=args.repeats)["met"] else 1
    if args.what == "table1":
        from pushgrasp_ros.bench.table1 import run_table1

        lo, hi = args.high_gap
        if not 0.0 <= lo <= hi <= 0.5:
            raise UsageError(f"--high-gap must be 0 <= LO <= HI <= 0.5 (m), got {lo} {hi}")
        return _on_tasks(
            "table1", lambda: run_table1(
                scenes_per_cell=args.scenes_per_cell, seed=args.seed, out=args.out, obstacles=args.obstacles or "both", high_gap=(lo, hi), robot=args.robot,
                goal=args.goal or "juice_bottle", ray=args.ray, cpus=args.ray_cpus,
            ),
        )  # fmt: skip
    if args.what == "clutter":
        from pushgrasp_ros.bench.clutter import run_clutter
        from pushgrasp_ros.planning.factory import build_planner

        return _on_tasks(
            "clutter", lambda: run_clutter(None if args.ray else build_planner(), tiers=tuple(args.tiers), scenes_per_cell=args.scenes_per_cell, seeds=tuple(seeds),
                                           trials=args.clutter_trials, out=args.out, ray=args.ray, cpus=args.ray_cpus),
        )  # fmt: skip
    if args.what == "closed-loop":
        from pushgrasp_ros.bench.closed_loop import run_closed_loop
        from pushgrasp_ros.planning.factory import build_planner

        return 0 if run_closed_loop(build_planner(), scenes_per_cell=args.scenes_per_cell, seeds=tuple(seeds), attempts=args.attempts, out=args.out, fuse=not args.no_fuse, cells=tuple(CELL_NAMES[c] for c in args.cells))["met"] else 1
    if args.what == "execution":
        from pushgrasp_ros.bench.execution import run_execution_bench

        if args.obstacles in ("both", "risk", "all"):
            raise UsageError(f"bench execution takes --obstacles exact or uncertain (default uncertain), not {args.obstacles}")
        if args.three_d:
            os.environ.setdefault("MUJOCO_GL", "egl")  # the failure's filmstrip renders headless
            os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
            from pushgrasp_ros.bench.execution3d import run_execution_3d_bench

            return _on_tasks(
                "execution", lambda: run_execution_3d_bench(
                    scenes_per_cell=args.scenes_per_cell, trials=max(1, args.trials // 4), planar_trials=args.trials, seed=args.seed,
                    obstacles_uncertain=args.obstacles != "exact", out=args.out, ray=args.ray, cpus=args.ray_cpus, seeds=tuple(args.seeds or [args.seed]),
                    robot=args.robot, goals=tuple(goals or ["juice_bottle"]),
                ),
            )  # fmt: skip
        return _on_tasks(
            "execution", lambda: run_execution_bench(
                scenes_per_cell=args.scenes_per_cell, trials=args.trials, seed=args.seed, obstacles_uncertain=args.obstacles != "exact", out=args.out, ray=args.ray,
                cpus=args.ray_cpus,
            ),
        )  # fmt: skip
    raise UsageError(f"unknown benchmark {args.what!r}")


def _on_tasks(what: str, run) -> int:
    """A benchmark's exit status: 0 every target met, 1 one missed or a task failed twice (named), 2 no Ray to run on."""
    from pushgrasp_ros.bench.scale import RayUnavailable, TasksFailed

    try:
        out = run()
    except TasksFailed as exc:
        print(f"pushgrasp bench {what}: {exc}", file=sys.stderr)
        return 1
    except RayUnavailable as exc:
        raise UsageError(str(exc)) from None
    return 0 if out["met"] else 1


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("bench", help="benchmarks that print figures")
    p.add_argument("what", choices=["mechanics", "robot", "table1", "execution", "service", "startup", "clutter", "closed-loop"])
    p.add_argument("--scenes-per-cell", type=int_in("--scenes-per-cell", 1, 100_000), default=10, help="table1, execution: scenes per clutter level")
    p.add_argument("--out", type=writable("--out", directory=True), default=None, help="table1, execution: directory for the Markdown table and the CSV of every run")
    p.add_argument("--trials", type=int_in("--trials", 1, 100_000), default=40, help="execution: MuJoCo executions per plan (true poses drawn independently)")
    p.add_argument(
        "--obstacles",
        choices=["exact", "uncertain", "both", "risk", "all"],
        default=None,
        help="table1: obstacle poses exact (the goal alone uncertain), uncertain like the goal's, both tables (default), risk (uncertain, "
        "risk-bounded checks) or all three; execution: exact or uncertain (default)",
    )
    p.add_argument(
        "--high-gap",
        nargs=2,
        type=finite_float("--high-gap"),
        default=[0.01, 0.05],
        metavar=("LO", "HI"),
        help="table1: high clutter's gap range (m, bounding circles) of each obstacle to an object placed before it",
    )
    p.add_argument("--repeats", type=int_in("--repeats", 1, 1000), default=5, help="mechanics, startup: runs per figure (medians)")
    p.add_argument("--boxes", type=int_in("--boxes", 0, 1000), default=4, help="mechanics: random boxes (aspect <= 3, sides 4-20 cm) beside the corner cases; service: never-seen boxes planned, each its regions computed in the request")
    p.add_argument("--no-reference", action="store_true", help="mechanics: skip the scalar reference integrator (the speed-up)")
    p.add_argument("--problems", type=int_in("--problems", 1, 100_000), default=100, help="robot: random problems")
    p.add_argument("--requests", type=int_in("--requests", 1, 100_000), default=30, help="service: back-to-back requests")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--no-roboplan", action="store_true", help="robot: skip the roboplan comparison")
    p.add_argument("--robot", choices=robot_names(), default=None, help="table1, robot, execution --3d: the robot (default wam_barrett; the paper's targets are the WAM's)")
    p.add_argument("--goal", default=None, help="table1: the goal, a catalog entry (default juice_bottle, the paper's); execution --3d: one or more, comma-separated")
    tiers = ["high", "dense", "shelf", "front"]  # bench.clutter.TIERS, not imported: --help loads no planner
    p.add_argument("--tiers", nargs="+", choices=tiers, default=tiers, help="clutter: the tiers (default: all)")
    p.add_argument("--seeds", nargs="+", type=SEED, default=None, help="clutter, closed-loop: seeds, pooled (default: 0 1 2); execution --3d: seeds pooled (default: --seed)")
    p.add_argument("--clutter-trials", type=int_in("--clutter-trials", 0, 100_000), default=20, help="clutter: MuJoCo executions of each rearrangement plan, every action in turn (0: plan only)")
    p.add_argument("--attempts", type=int_in("--attempts", 1, 100), default=3, help="closed-loop: attempts per scene (perceive, plan, execute), the world kept between them")
    p.add_argument("--no-fuse", action="store_true", help="closed-loop: plan each attempt on its own look, not on the looks since the last execution fused")
    p.add_argument("--cells", nargs="+", choices=list(CELL_NAMES), default=list(CELL_NAMES), help="closed-loop: the cells (default: all)")
    p.add_argument("--3d", dest="three_d", action="store_true", help="execution: execute in 3-D (arm, hand, lift) beside the planar check, push-grasp and TSR plans; 3-D trials per plan = --trials / 4")
    add_ray(p, "table1, execution, clutter: the scenes")
    p.set_defaults(func=cmd_bench)
