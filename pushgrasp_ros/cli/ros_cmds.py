"""``pushgrasp sim | serve | call | publish | demo | bag``: the ROS 2 side (node, simulated robot, client tools, bags)."""

from __future__ import annotations

import math
import os
import signal
import sys
from pathlib import Path

from pushgrasp_ros.cli.args import SEED, UsageError, at_least, emit, finite_float, int_in, load_scene_arg, readable, ros_name, writable
from pushgrasp_ros.config import DEFAULT_PARAMS, DEFAULT_SCENE
from pushgrasp_ros.robot.config import robot_names


def cmd_sim(args) -> int:
    from pushgrasp_ros.ros.sim_node import main as sim_main

    scene = load_scene_arg(args.scene)
    if args.goal is not None and args.goal not in {o.id for o in scene.objects}:
        raise UsageError(f"--goal {args.goal!r} is not an object of {args.scene} ({', '.join(o.id for o in scene.objects)})")
    if not args.frame_id or any(c.isspace() for c in args.frame_id):
        raise UsageError(f"--frame-id must be a non-empty word, got {args.frame_id!r}")
    ros_args = ["--ros-args", "-p", f"seed:={args.seed}", "-p", f"frame_id:={args.frame_id}"]
    if args.goal:
        ros_args += ["-p", f"goal:={args.goal}"]
    if args.exact_detections:
        ros_args += ["-p", "noise:=false"]
    if args.controller_only:
        ros_args += ["-p", "execute_topics:=false"]
    if args.keep_world:
        ros_args += ["-p", "redraw:=false"]
    if args.disturb:
        ros_args += ["-p", f"disturb:={args.disturb}"]
    if args.robot:
        ros_args += ["-p", f"robot:={args.robot}"]
    return sim_main(args.scene, [sys.argv[0], *ros_args])


def cmd_serve(args) -> int:
    from pushgrasp_ros.ros.node import main as node_main

    params = args.params or str(DEFAULT_PARAMS)
    if not Path(params).is_file():
        raise UsageError(f"parameter file {params} not found")
    return node_main(["--ros-args", "--params-file", params])


def cmd_run(args) -> int:
    from pushgrasp_ros.ros.executive import ExecutiveOptions, run_executive

    if not args.goal:
        raise UsageError("--goal must not be empty")
    at_least("--time-budget", args.time_budget, 0.0)
    at_least("--wait", args.wait, 0.0, strict=True)
    at_least("--lift-check", args.lift_check, 0.0)
    ros_name("--controller", args.controller, "action")
    opts = ExecutiveOptions(
        goal=args.goal, planner=args.planner or "", max_attempts=args.max_attempts, time_budget=args.time_budget, check=args.check,
        lift_check=args.lift_check, controller_action=args.controller, wait=args.wait, fuse=not args.no_fuse, retreat=not args.no_retreat,
    )  # fmt: skip
    try:
        run = run_executive(opts, log=lambda line: print(line, file=sys.stderr, flush=True))
    except RuntimeError as exc:
        print(f"pushgrasp run: error: {exc}", file=sys.stderr)
        return 3
    doc = run.to_json()
    if args.json:
        emit(doc, None)
    else:
        print(f"{'success' if run.success else 'failure'} after {len(run.attempts)} attempt(s)")
    return 0 if run.success else 1


def cmd_call(args) -> int:
    from pushgrasp_ros.ros.tools import call_service, response_to_json

    at_least("--time-budget", args.time_budget, 0.0)
    at_least("--timeout", args.timeout, 0.0, strict=True)
    if not args.goal:
        raise UsageError("--goal must not be empty")
    ros_name("--service", args.service, "service")
    try:
        res = call_service(args.goal, args.planner or "", service=args.service, timeout=args.timeout, samples=args.samples, time_budget=args.time_budget)
    except TimeoutError as exc:
        print(f"pushgrasp call: error: {exc}", file=sys.stderr)
        return 3
    doc = response_to_json(res)
    if args.json:
        emit(doc, None)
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

    at_least("--rate", args.rate, 0.0, strict=True)
    at_least("--duration", args.duration, 0.0)
    ros_name("--topic", args.topic, "topic")
    if not args.frame_id:
        raise UsageError("--frame-id must not be empty (the node checks detections against its frame)")
    scene = load_scene_arg(args.scene)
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

    load_scene_arg(args.scene)  # a bad scene is a usage error before any node starts
    # The demo's node and client stay on this host unless the caller says otherwise.
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return run_demo(args.scene, args.out)


def cmd_bag(args) -> int:
    from pushgrasp_ros.ros import bags

    try:
        if args.bag_cmd == "record":
            at_least("--duration", args.duration, 0.0, strict=True)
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
            emit({"input": args.bag, "output": args.out, **counts}, None)
    except bags.BagError as exc:
        raise UsageError(str(exc)) from None
    return 0


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("sim", help="a simulated robot for the ROS loop: MuJoCo world publishing joint_states and detections, executing planned_trajectory, publishing execution_outcome")
    p.add_argument("--scene", default=str(DEFAULT_SCENE), help="scene YAML: the objects and their covariances (default: the built-in default scene)")
    p.add_argument("--goal", default=None, help="the object a trajectory grasps, for judging (default: the scene's goal)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the true poses, the detection noise, masses and frictions")
    p.add_argument("--frame-id", default="world", help="frame of detections and outcomes (the planning node's frame_id)")
    p.add_argument("--exact-detections", action="store_true", help="publish the true poses (with the covariances) instead of noisy ones: every detection set the same, the plan repeatable")
    p.add_argument(
        "--controller-only", action="store_true",
        help="execute only what comes through the follow_joint_trajectory action (as a real arm's controller), not planned_trajectory or planned_sequence",
    )  # fmt: skip
    p.add_argument("--keep-world", action="store_true", help="keep the world as each execution leaves it (default: new true poses after each), and detect the objects where they now stand")
    p.add_argument("--disturb", type=finite_float("--disturb"), default=0.0, help="move the goal this far (m, +y) at the start of the next execution, once: a failure to re-plan from")
    p.add_argument("--robot", choices=robot_names(), default=None, help="the simulated robot, its world built from its URDF (default wam_barrett; run the planning node with the same robot parameter)")
    p.set_defaults(func=cmd_sim)


    p = sub.add_parser("serve", help="run the ROS 2 node")
    p.add_argument("--params", type=readable("--params"), default=None, help="ROS parameter file (ros__parameters form; default config/pushgrasp.yaml)")
    p.set_defaults(func=cmd_serve)


    p = sub.add_parser("run", help="the executive: detect, plan (the node's action), execute (follow_joint_trajectory), check; re-plan on failure")
    p.add_argument("--goal", required=True, help="the object to grasp (its detection id)")
    p.add_argument("--planner", choices=["pushgrasp", "tsr", "rearrange"], default=None, help="the node's planner (default: its default_planner)")
    p.add_argument("--max-attempts", type=int_in("--max-attempts", 1, 100), default=3, help="attempts before giving up; a NO_PLAN counts")
    p.add_argument("--time-budget", type=finite_float("--time-budget"), default=0.0, help="each plan's budget (s; 0: the node's)")
    p.add_argument("--check", choices=["outcome", "detections"], default="outcome", help="how success is judged: the simulator's execution_outcome, or the next detections (the goal gone or lifted)")
    p.add_argument("--lift-check", type=finite_float("--lift-check"), default=0.05, help="detections check: how much higher (m) the goal must be seen")
    p.add_argument("--controller", default="joint_trajectory_controller/follow_joint_trajectory", help="the arm controller's FollowJointTrajectory action")
    p.add_argument("--wait", type=finite_float("--wait"), default=60.0, help="seconds to wait for detections, a plan, an execution's outcome")
    p.add_argument("--no-fuse", action="store_true", help="plan each attempt on its own look alone, not on the looks fused while the arm stood still")
    p.add_argument("--no-retreat", action="store_true", help="after a failed execution, plan the next attempt from where the arm stopped, not after backing out along the trajectory it ran")
    p.add_argument("--json", action="store_true", help="print every attempt as JSON")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("call", help="call the node's plan service and print the result")
    p.add_argument("--goal", required=True)
    p.add_argument("--planner", choices=["pushgrasp", "tsr"], default=None)
    p.add_argument("--samples", type=int_in("--samples", 0, 2**32 - 1), default=0, help="pose samples per object (0: the node's default)")
    p.add_argument("--time-budget", type=finite_float("--time-budget"), default=0.0)
    p.add_argument("--service", default="plan_push_grasp")
    p.add_argument("--timeout", type=finite_float("--timeout"), default=60.0)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_call)


    p = sub.add_parser("publish", help="publish a scene file's objects as detections")
    p.add_argument("--scene", default=str(DEFAULT_SCENE))
    p.add_argument("--topic", default="detections")
    p.add_argument("--frame-id", default="world")
    p.add_argument("--duration", type=finite_float("--duration"), default=3.0, help="seconds to publish for; 0: until stopped (Ctrl-C or SIGTERM) (default: %(default)s)")
    p.add_argument("--rate", type=finite_float("--rate"), default=5.0, help="detection sets per second, each freshly stamped (default: %(default)s)")
    p.set_defaults(func=cmd_publish)


    p = sub.add_parser("demo", help="full loop: start the node, publish the default scene, call, print, draw, stop")
    p.add_argument("--scene", default=str(DEFAULT_SCENE))
    p.add_argument("--out", type=writable("--out", directory=True), default="out")
    p.set_defaults(func=cmd_demo)


    p = sub.add_parser("bag", help="record, play, make and plan bag files of detections")
    bsub = p.add_subparsers(dest="bag_cmd", required=True)
    q = bsub.add_parser("record", help="record detections and joint states from a live graph")
    q.add_argument("out", type=writable("OUT", directory=True))
    q.add_argument("--duration", type=finite_float("--duration"), required=True, help="seconds")
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    q = bsub.add_parser("play", help="publish a bag's messages with their recorded timing")
    q.add_argument("bag")
    q.add_argument("--wait", type=finite_float("--wait"), default=2.0, help="seconds to wait for a subscriber on every topic before publishing (DDS discovery)")
    q.add_argument("--rate", type=finite_float("--rate"), default=1.0)
    q.add_argument("--loop", action="store_true")
    q = bsub.add_parser("plan", help="plan offline for every detection set; write inputs, requests and results to a new bag")
    q.add_argument("bag")
    q.add_argument("out", type=writable("OUT", directory=True))
    q.add_argument("--goal", default=None, help="goal id (default: the first detected object)")
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    q.add_argument("--seed", type=SEED, default=0)
    q = bsub.add_parser("example", help="write a small bag of the default scene's detections")
    q.add_argument("out", type=writable("OUT", directory=True))
    q.add_argument("--storage", choices=["mcap", "sqlite3"], default="mcap")
    p.set_defaults(func=cmd_bag)
