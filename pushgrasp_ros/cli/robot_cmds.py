"""``pushgrasp ik | urdf | check``: the robot model, its description and its collisions."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pushgrasp_ros.cli.args import (
    SEED,
    UsageError,
    add_robot,
    emit,
    finite_float,
    int_in,
    joints,
    load_scene_arg,
    robot_config,
    robot_model,
    writable,
)


def cmd_ik(args) -> int:
    from pushgrasp_ros.robot.ik import IKOptions, solve_ik
    from pushgrasp_ros.robot.model import pose_from_se3, se3_from_pose

    robot = robot_model(args)
    try:
        target = se3_from_pose(args.pose)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    seed = joints(args.seed_joints, robot.n_arm, "--seed-joints")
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
    doc = res.to_json(list(robot.arm_joints))
    doc["target"] = list(map(float, args.pose))
    doc["reached_pose"] = pose_from_se3(robot.tool_pose(robot.full_q(res.arm_q, hand)))
    doc["frame"] = f"world (the robot file's mounting), tool frame {robot.config.tool_frame}; pose x y z qx qy qz qw"
    emit(doc, args.out)
    return 0 if res.reached else 1


def cmd_urdf(args) -> int:
    from pushgrasp_ros.robot.description import world_urdf

    config = robot_config(args)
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

    scene = load_scene_arg(args.scene)
    base = robot_model(args)
    robot = RobotModel(scene.robot_config(base.config))
    q = joints(args.joints, robot.n_arm, "--joints")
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
    emit({"in_collision": bool(hits), "collisions": by_link, "joints": q.tolist(), "aperture": hand}, args.out)
    return 1 if hits else 0


def register(sub) -> None:
    """Add this group's subcommands to ``sub`` (the top-level subparsers)."""
    p = sub.add_parser("ik", help="inverse kinematics of the tool frame (world frame)")
    p.add_argument("--pose", nargs=7, type=finite_float("--pose"), required=True, metavar=("X", "Y", "Z", "QX", "QY", "QZ", "QW"))
    p.add_argument("--seed-joints", nargs="+", type=finite_float("--seed-joints"), default=None, help="the arm joints to start from (default: home)")
    p.add_argument("--aperture", type=finite_float("--aperture"), default=None, help="hand aperture (m); default fingers at 0")
    p.add_argument("--restarts", type=int_in("--restarts", 1, 10_000), default=20)
    p.add_argument("--seed", type=SEED, default=0, help="seed of the random restarts")
    add_robot(p)
    p.add_argument("--out", type=writable("--out"), default=None)
    p.set_defaults(func=cmd_ik)


    p = sub.add_parser("urdf", help="the robot description for RViz / robot_state_publisher: our URDF with a world link at the mounting")
    p.add_argument("--frame-id", default="world", help="name of the world link (the node's frame_id; default: %(default)s)")
    add_robot(p)
    p.add_argument("--out", type=writable("--out"), default=None, help="write it here instead of stdout")
    p.set_defaults(func=cmd_urdf)


    p = sub.add_parser("check", help="collisions of one configuration in a scene, by link")
    p.add_argument("--scene", required=True, help="scene YAML")
    p.add_argument("--joints", nargs="+", type=finite_float("--joints"), required=True, help="the arm joints (7 for the WAM and the Panda)")
    p.add_argument("--aperture", type=finite_float("--aperture"), default=None)
    add_robot(p)
    p.add_argument("--out", type=writable("--out"), default=None)
    p.set_defaults(func=cmd_check)
