"""How much room a static grasp needs in a hand, measured in 3-D in MuJoCo: the robot file's
``grasp.palm_clearance`` and ``grasp.centre_depth`` (:class:`~pushgrasp_ros.robot.config.GraspMargins`).

One static grasp of a lone upright object is planned with no margins at all (the TSR
planner, the object's pose exact); then the object's true pose is moved along the hand's
push axis, so that its centre stands ``x`` in front of the palm, from touching the palm to
past the fingertip line, and the plan is executed as planned (approach, close to stall,
lift) ``trials`` times at each ``x`` with masses and frictions drawn afresh
(:func:`~pushgrasp_ros.validation.mujoco_arm.simulate_plan`).  A hand needs:

- ``palm_clearance``: the smallest gap between the palm and the object at which every
  trial succeeded (nearer, the approach brushes the object);
- ``centre_depth``: the smallest depth of the object's centre inside the fingertip line at
  which every trial succeeded (shallower, the closing fingers squeeze it out).

``python -m pushgrasp_ros.validation.grasp_margins --robot panda --object tomato_soup_can``
prints the table (README, "Robots").
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np


def _lone_object(robot_name: str, object_name: str, **free):
    """(robot, planner, scene document, scene) for a lone upright object, its pose exact, half a metre
    in from the table's near edge; the robot's ``grasp`` margins named in ``free`` set to 0."""
    from pushgrasp_ros.catalog import object_by_name
    from pushgrasp_ros.planning.factory import build_planner
    from pushgrasp_ros.robot.config import load_robot_config
    from pushgrasp_ros.robot.model import RobotModel
    from pushgrasp_ros.scene import parse_scene

    config = load_robot_config(robot=robot_name)
    robot = RobotModel(dataclasses.replace(config, grasp=dataclasses.replace(config.grasp, **free)))
    planner = build_planner(robot_model=robot)
    spec = object_by_name(object_name)
    t = config.table
    x0 = t.center[0] - t.size[0] / 2 + 0.5
    doc = {"table": {"height": t.height, "size": list(t.size), "center": list(t.center)}, "goal": "goal", "samples": 1,
           "objects": [{"id": "goal", "shape": spec.shape, "dims": dict(spec.dims), "pose": [x0, 0.0, 0.0], "sigma": [0.0, 0.0, 0.0]}]}  # fmt: skip
    scene = parse_scene(doc)
    planner.prepare_scene(scene, "goal")
    return robot, planner, doc, scene


def measure(robot_name: str, object_name: str, step: float = 0.002, trials: int = 10, seed: int = 0) -> dict:
    """Per centre position ``x`` (m in front of the palm): the executed successes of a static grasp."""
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.scene import parse_scene
    from pushgrasp_ros.validation.mujoco_arm import simulate_plan

    robot, planner, doc, scene = _lone_object(robot_name, object_name, palm_clearance=0.0, centre_depth=0.0)
    res = planner.plan(scene, "goal", kind=PlannerKind.TSR, seed=seed)
    if not res.ok:
        raise RuntimeError(f"no static grasp of {object_name} with the {robot_name}'s hand even without margins: {res.message}")
    plan = res.to_json()
    hand = robot.hand.planar(plan["push"]["aperture"])
    tip = float(hand.captured_polygon[:, 0].max())  # the fingertip line, m in front of the palm
    v = np.asarray(plan["push"]["direction"], dtype=float)  # the palm's normal on the table: the hand's x axis
    palm = np.asarray(plan["push"]["hand_end"][:2], dtype=float)  # a static grasp: start = end
    solid = scene.object("goal").solid
    # The object's half depth along the push (a box keeps its planned yaw, 0).
    half = float(solid.radius) if hasattr(solid, "radius") else float(abs(solid.x / 2 * v[0]) + abs(solid.y / 2 * v[1]))
    rows = []
    for x in np.arange(half, tip + 2 * step, step):
        xy = palm + x * v
        moved = parse_scene({**doc, "objects": [{**doc["objects"][0], "pose": [float(xy[0]), float(xy[1]), 0.0]}]})
        sim = simulate_plan(robot, moved, plan, "goal", trials, seed)
        rows.append({"x": float(x), "palm_gap": float(x - half), "depth": float(tip - x), "successes": sim["successes"], "trials": trials, "reasons": sim["reasons"]})
    ok = [r for r in rows if r["successes"] == r["trials"]]
    return {
        "robot": robot_name, "object": object_name, "aperture": plan["push"]["aperture"], "tip": tip, "half_width": half, "rows": rows,
        "palm_clearance": min((r["palm_gap"] for r in ok), default=None), "centre_depth": min((r["depth"] for r in ok), default=None),
    }  # fmt: skip


def measure_push_start(robot_name: str, object_name: str, step: float = 0.002, trials: int = 10, seed: int = 0) -> dict:
    """``palm_clearance`` where a hand holds nothing without a push (the Z1's wedge): per gap
    between the hand at the push's start and the object, the executed successes of a push-grasp.

    One push-grasp of a lone object is planned with no palm clearance (the hand still backs up
    ``backoff_margin`` more); the object's true pose is then moved towards the hand along the
    push, so that the gap at the push's start (the object's distance along the push from where
    it would overlap the hand, the capture region's ``x_ref``) shrinks from the planned one to 0,
    and the plan is executed as planned (the approach, the push, the close to stall, the lift)
    ``trials`` times at each gap.
    """
    from pushgrasp_ros.scene import parse_scene
    from pushgrasp_ros.validation.mujoco_arm import simulate_plan

    robot, planner, doc, scene = _lone_object(robot_name, object_name, palm_clearance=0.0)
    res = planner.plan(scene, "goal", seed=seed, overrides={"time_budget": 60.0})  # a measurement, not a request: no hurry
    if not res.ok:
        raise RuntimeError(f"no push-grasp of {object_name} with the {robot_name}'s hand even without a palm clearance: {res.message}")
    plan = res.to_json()
    v = np.asarray(plan["push"]["direction"], dtype=float)
    start = np.asarray(plan["push"]["hand_start"][:2], dtype=float)
    goal = scene.object("goal")
    centre = np.asarray(goal.pose[:2], dtype=float)
    rel = centre - start
    x, y = float(rel @ v), float(rel @ np.array([-v[1], v[0]]))
    region = dict(planner.regions(goal.spec))[plan["push"]["aperture"]]
    x_ref = float(region.line_bounds_at(np.array([y]), np.array([-np.arctan2(v[1], v[0])]))[0][0])  # nearer, it overlaps the hand
    gap0 = x - x_ref  # the hand's clearance from the object at the push's start, as planned
    rows = []
    for gap in np.arange(gap0, -step / 2, -step):
        xy = centre - (gap0 - gap) * v
        moved = parse_scene({**doc, "objects": [{**doc["objects"][0], "pose": [float(xy[0]), float(xy[1]), 0.0]}]})
        sim = simulate_plan(robot, moved, plan, "goal", trials, seed)
        rows.append({"hand_gap": float(gap), "successes": sim["successes"], "trials": trials, "reasons": sim["reasons"]})
    clear = None  # the smallest gap from which every larger one lifted in every trial
    for r in rows:
        if r["successes"] != r["trials"]:
            break
        clear = r["hand_gap"]
    return {"robot": robot_name, "object": object_name, "aperture": plan["push"]["aperture"], "push": plan["push"]["distance"], "planned_gap": gap0, "rows": rows, "palm_clearance": clear}


def main(argv: list[str] | None = None) -> int:
    from pushgrasp_ros.robot.config import robot_names

    p = argparse.ArgumentParser(prog="python -m pushgrasp_ros.validation.grasp_margins", description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", choices=robot_names(), default="panda")
    p.add_argument("--object", default="tomato_soup_can", help="a catalog entry or an object SPEC (cylinder:radius=R,height=H | box:x=X,y=Y,z=Z), upright on the table")
    p.add_argument("--trials", type=int, default=10, help="3-D executions per centre position (>= 1)")
    p.add_argument("--step", type=float, default=0.002, help="m between the tried centre positions, in [0.0005, 0.02]")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--push-start", action="store_true", help="measure the palm's gap at a push-grasp's start instead (a hand that holds nothing without a push: the Z1)")
    a = p.parse_args(argv)
    if a.trials < 1:
        p.error(f"--trials must be at least 1, got {a.trials}")
    if not 0.0005 <= a.step <= 0.02:  # also false for NaN
        p.error(f"--step must be in [0.0005, 0.02] m, got {a.step}")
    try:
        out = (measure_push_start if a.push_start else measure)(a.robot, a.object, a.step, a.trials, a.seed)
    except (ValueError, RuntimeError) as exc:
        p.exit(2, f"{p.prog}: {exc}\n")
    if a.push_start:
        print(f"{a.robot}, {a.object}: push-grasp of {out['push'] * 100:.1f} cm at aperture {out['aperture']:.3f} m, the hand {out['planned_gap'] * 100:.1f} cm clear of it at the push's start")
        print("| hand's gap to the object at the push's start (cm) | lifted | failures |")
        print("|---|---|---|")
        for r in out["rows"]:
            why = ", ".join(f"{k} {v}" for k, v in r["reasons"].items() if k != "success") or "-"
            print(f"| {r['hand_gap'] * 100:.1f} | {r['successes']}/{r['trials']} | {why} |")
        print(f"every trial lifted from a gap of {out['palm_clearance']} m")
        return 0
    print(f"{a.robot}, {a.object}: static grasp at aperture {out['aperture']:.3f} m, fingertip line {out['tip'] * 100:.1f} cm in front of the palm")
    print("| centre (cm from palm) | palm gap (cm) | depth inside fingertips (cm) | lifted | failures |")
    print("|---|---|---|---|---|")
    for r in out["rows"]:
        why = ", ".join(f"{k} {v}" for k, v in r["reasons"].items() if k != "success") or "-"
        print(f"| {r['x'] * 100:.1f} | {r['palm_gap'] * 100:.1f} | {r['depth'] * 100:.1f} | {r['successes']}/{r['trials']} | {why} |")
    print(f"every trial lifted from palm gap {out['palm_clearance']} m and depth {out['centre_depth']} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
