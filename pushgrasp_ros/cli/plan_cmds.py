"""``pushgrasp plan | view | validate-plan | simulate``: plans, their 3-D page and their execution in MuJoCo."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from pushgrasp_ros.cli.args import (
    SEED,
    UsageError,
    add_planner_args,
    add_robot,
    emit,
    finite_float,
    int_in,
    load_scene_arg,
    planner_for,
    read_plan,
    readable,
    robot_model,
    writable,
)
from pushgrasp_ros.config import DEFAULT_SCENE


def cmd_plan(args) -> int:
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.scene import SceneError

    if args.time_budget is not None and not args.time_budget > 0:
        raise UsageError(f"--time-budget must be positive (s), got {args.time_budget}")
    scene = load_scene_arg(args.scene)
    planner = planner_for(args)(scene)
    t = time.perf_counter()
    try:
        planner.prepare_scene(scene, args.goal)  # one-off: regions (cached on disk) and IK seeds, not part of the budget
    except (ValueError, SceneError) as exc:
        raise UsageError(str(exc)) from None
    prepared = time.perf_counter() - t
    overrides = {"checks": args.checks}
    if args.time_budget is not None:
        overrides["time_budget"] = args.time_budget
    if args.planner == "rearrange":
        from pushgrasp_ros.planning.rearrange import Rearranger

        result = Rearranger(planner).plan(scene, args.goal, seed=args.seed, overrides=overrides)
    else:
        result = planner.plan(scene, args.goal, kind=PlannerKind(args.planner), seed=args.seed, overrides=overrides)
    doc = result.to_json()
    doc["prepare_s"] = prepared
    if args.png:
        from pushgrasp_ros.drawing.plots import plot_plan

        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        hand = None
        if result.push is not None:
            from pushgrasp_ros.hand.barrett import planar_hand

            hand = planar_hand(result.push.aperture, planner.robot.hand)
        plot_plan(scene, result, args.png, hand, args.goal, base=planner.robot.config.base[:2] + planner.robot.config.base[3:])
        doc["png"] = args.png
    emit(doc, args.json)
    if args.json:
        summary = {k: doc[k] for k in ("status", "message", "planner", "planning_time_s", "capture_estimate", "success_estimate")}
        summary["push"] = doc["push"]
        summary["actions"] = [f"{a['kind']} {a['object']}" for a in doc["actions"]]
        emit(summary, None)
    if result.outcome.value == "invalid_input":
        print(f"pushgrasp plan: error: {result.message}", file=sys.stderr)
        return 2
    return 0 if result.ok else 1


def cmd_view(args) -> int:
    from pushgrasp_ros.drawing.view import write_view

    scene = load_scene_arg(args.scene)
    plan = None
    if args.plan:
        plan = read_plan(args.plan)
        ids = {o.id for o in scene.objects}
        if plan.get("goal") and plan["goal"] not in ids:
            raise UsageError(f"--plan's goal {plan['goal']!r} is not an object of --scene ({', '.join(sorted(ids))}): plan and scene do not match")
    info = write_view(scene, plan, args.html, robot_model(args), samples=args.samples, seed=args.seed)
    print(f"wrote {info['html']} ({info['bytes'] / 1e6:.1f} MB; {', '.join(info['drawn'])}; {info['frames']} frames at {info['fps']} fps)", file=sys.stderr)
    emit(info, None)
    return 0


def cmd_simulate(args) -> int:
    if args.filmstrip:  # MuJoCo picks its GL backend at import: headless EGL unless the user chose
        os.environ.setdefault("MUJOCO_GL", "egl")
        os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.scene import SceneError
    from pushgrasp_ros.validation.mujoco_arm import simulate_plan

    scene = load_scene_arg(args.scene)
    if args.plan:
        plan = read_plan(args.plan)
        if plan.get("status") != "success" or not plan.get("push"):
            raise UsageError(f"--plan {args.plan} is not a successful plan (`pushgrasp plan --json` writes one)")
        robot = robot_model(args)
    else:
        planner = planner_for(args)(scene)
        try:
            planner.prepare_scene(scene, args.goal)
        except (ValueError, SceneError) as exc:
            raise UsageError(str(exc)) from None
        result = planner.plan(scene, args.goal, kind=PlannerKind(args.planner), seed=args.seed)
        if not result.ok:
            emit({"status": result.outcome.value, "message": result.message}, args.json)
            return 1 if result.outcome.value != "invalid_input" else 2
        plan, robot = result.to_json(), planner.robot
    goal = args.goal or plan.get("goal") or scene.goal
    if goal not in {o.id for o in scene.objects}:
        raise UsageError(f"goal {goal!r} is not an object of --scene: plan and scene do not match")
    # A rearrangement's plan: every action's trajectory in turn, in one world, judged as `bench clutter`
    # judges a trial (its top-level trajectory alone is the goal's grasp, with nothing moved yet).
    n_actions = len(plan.get("actions") or [])
    try:
        if n_actions > 1:
            from pushgrasp_ros.validation.mujoco_sequence import simulate_sequence

            doc = simulate_sequence(robot, scene, plan, goal, args.trials, args.seed)
        else:
            doc = simulate_plan(robot, scene, plan, goal, args.trials, args.seed)
    except ValueError as exc:
        raise UsageError(f"--plan: {exc}") from None
    lo, hi = doc["ci95"]
    why = ", ".join(f"{k} {v}" for k, v in sorted(doc["reasons"].items()) if k != "success") or "none"
    what = f" of {n_actions} actions in turn" if n_actions > 1 else ""
    print(f"3-D execution{what}: {doc['successes']}/{doc['trials']} succeeded ({doc['success_rate']:.1%}, 95 % CI {lo:.1%}-{hi:.1%}); failures: {why}", file=sys.stderr)
    if args.filmstrip and n_actions > 1:
        print(f"--filmstrip: not drawn for a plan of {n_actions} actions (it films one-action plans)", file=sys.stderr)
    elif args.filmstrip:
        from pushgrasp_ros.drawing.plots import filmstrip

        print(filmstrip(robot, scene, plan, goal, args.filmstrip, seed=args.seed), file=sys.stderr)
    emit(doc, args.json)
    return 0


def cmd_validate_plan(args) -> int:
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.scene import SceneError
    from pushgrasp_ros.validation.mujoco_capture import validate_plan

    if args.trials < 1:
        raise UsageError("--trials must be at least 1")
    scene = load_scene_arg(args.scene)
    planner = planner_for(args)(scene)
    try:
        planner.prepare_scene(scene, args.goal)
    except (ValueError, SceneError) as exc:
        raise UsageError(str(exc)) from None
    result = planner.plan(scene, args.goal, kind=PlannerKind.PUSHGRASP, seed=args.seed)
    if result.outcome.value == "invalid_input":
        raise UsageError(result.message)
    if not result.ok:
        emit({"status": result.outcome.value, "message": result.message}, args.json)
        return 1
    goal = scene.object(args.goal or scene.goal)
    doc = validate_plan(result, goal, goal.spec, planner.robot.hand, planner.bounds.mu_max, args.trials, seed=args.seed)
    doc["status"] = "success"
    doc["planning_time_s"] = result.planning_time
    print(f"executed capture rate {doc['executed_capture_rate']:.3f} ({doc['captured']}/{doc['trials']}); planner's estimate {doc['capture_estimate']:.3f}", file=sys.stderr)
    emit(doc, args.json)
    return 0


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("plan", help="plan a push-grasp (or a static TSR grasp) in a scene file")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--goal", default=None, help="goal object id (default: the scene's goal)")
    p.add_argument(
        "--planner", choices=["pushgrasp", "tsr", "rearrange"], default="pushgrasp",
        help="pushgrasp: the goal's push-grasp (paper Algorithm 1); tsr: the static baseline; rearrange: where the goal has no "
        "push-grasp, move what blocks it first (sweeps, pick-and-places; at most 3) (default: %(default)s)",
    )  # fmt: skip
    p.add_argument("--checks", choices=["samples", "risk"], default="samples", help="samples: every obstacle sample is a wall; risk: bound the collision estimate's 95%% upper end by max_collision_risk instead (default: %(default)s)")
    p.add_argument("--time-budget", type=finite_float("--time-budget"), default=None, help="planning time bound (s) of the whole request (default: the planner config's)")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--json", type=writable("--json"), default=None, help="write the full result here (default: stdout)")
    p.add_argument("--png", type=writable("--png"), default=None, help="top view of the plan")
    add_planner_args(p)
    p.set_defaults(func=cmd_plan)


    p = sub.add_parser("view", help="a scene and a plan in 3-D: one self-contained HTML file (meshcat) with the trajectory as an animation")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--plan", type=readable("--plan"), default=None, help="plan JSON (`pushgrasp plan --json`, `pushgrasp call --json`); default: the scene alone, the arm at home")
    p.add_argument("--html", type=writable("--html"), default="out/plan.html", help="where to write the page (default: %(default)s)")
    p.add_argument("--samples", type=int_in("--samples", 0, 500), default=30, help="pose samples per object drawn for the view when the plan carries none (default: %(default)s)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of those samples (default: %(default)s)")
    add_robot(p)
    p.set_defaults(func=cmd_view)


    p = sub.add_parser("validate-plan", help="execute a plan's push in MuJoCo on true poses drawn from the uncertainty")
    p.add_argument("--scene", required=True)
    p.add_argument("--goal", default=None)
    p.add_argument("--trials", type=int_in("--trials", 1, 100_000), default=100)
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--json", type=writable("--json"), default=None)
    add_planner_args(p)
    p.set_defaults(func=cmd_validate_plan)


    p = sub.add_parser("simulate", help="execute a plan in 3-D in MuJoCo (arm, hand, objects): approach, push, close, lift; success rate over trials")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML (default: the built-in default scene)")
    p.add_argument("--plan", type=readable("--plan"), default=None, help="plan JSON (`pushgrasp plan --json`); default: plan the scene now")
    p.add_argument("--goal", default=None, help="goal object id (default: the plan's, else the scene's)")
    p.add_argument("--planner", choices=["pushgrasp", "tsr"], default="pushgrasp", help="when planning now")
    p.add_argument("--trials", type=int_in("--trials", 1, 100_000), default=20, help="executions, each on true poses, masses and frictions drawn afresh")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the true poses, masses and frictions (and of the plan when planning now)")
    p.add_argument("--json", type=writable("--json"), default=None, help="write every trial here (default: stdout)")
    p.add_argument("--filmstrip", type=writable("--filmstrip"), default=None, help="PNG of the first trial at the end of each stage (needs MuJoCo offscreen rendering: EGL or OSMesa)")
    add_planner_args(p)
    p.set_defaults(func=cmd_simulate)
