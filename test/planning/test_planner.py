"""Seeded planner scenes with known answers."""

from dataclasses import replace

import numpy as np
import pytest

from pushgrasp_ros.planning.planner import Outcome, Planner, PlannerKind, PlannerOptions
from pushgrasp_ros.scene import parse_scene

BOTTLE = {"shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}}


def scene(objects, goal="bottle", samples=None):
    doc = {"objects": objects, "goal": goal}
    if samples:
        doc["samples"] = samples
    return parse_scene(doc)


@pytest.fixture(scope="module")
def planner():
    return Planner(options=replace(PlannerOptions(), apertures=(0.26, 0.22, 0.18), time_budget=5.0))


def wall(y: float, x0: float = 0.42, n: int = 4) -> list[dict]:
    return [{"id": f"box{i}", "shape": "box", "dims": {"x": 0.093, "y": 0.097, "z": 0.141}, "pose": [x0 + 0.1 * i, y, 0.0]} for i in range(n)]


def test_lone_bottle_without_uncertainty_gets_a_plan(planner):
    s = scene([dict(BOTTLE, id="bottle", pose=[0.55, 0.0, 0.0])])
    res = planner.plan(s, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message
    p = res.push
    assert p.distance >= 0 and p.aperture in (0.26, 0.22, 0.18)
    assert np.hypot(*p.direction) == pytest.approx(1.0)
    traj = res.trajectory
    assert traj.joint_names[:7] == tuple(f"wam_j{i}" for i in range(1, 8))
    assert np.all(np.diff(traj.times) > 0)
    assert res.capture_estimate == 1.0  # no uncertainty: every fresh sample is the mean
    # The tool closes where the push ends, then rises lift_height with the goal held.
    assert [n for n, _, _ in traj.stages] == ["open", "approach", "push", "close", "lift"]
    t_close = next(b for n, _, b in traj.stages if n == "close")
    k = int(np.argmin(np.abs(traj.times - t_close)))
    X = planner.robot.tool_pose(planner.robot.full_q(traj.positions[k, :7], traj.positions[k, 7:]))
    np.testing.assert_allclose(X.translation, p.hand_end[:3], atol=1e-3)
    X = planner.robot.tool_pose(planner.robot.full_q(traj.positions[-1, :7], traj.positions[-1, 7:]))
    np.testing.assert_allclose(X.translation, np.add(p.hand_end[:3], [0.0, 0.0, planner.options.lift_height]), atol=1e-3)
    # TSR finds a static grasp here too.
    assert planner.plan(s, kind=PlannerKind.TSR, seed=0).outcome is Outcome.SUCCESS


def test_bottle_by_a_wall_with_uncertainty_needs_a_push(planner):
    s = scene([dict(BOTTLE, id="bottle", pose=[0.56, -0.02, 0.0], sigma=[0.02, 0.02, 0.0])] + wall(0.11), samples=30)
    pg = planner.plan(s, seed=1)
    tsr = planner.plan(s, kind=PlannerKind.TSR, seed=1)
    assert pg.outcome is Outcome.SUCCESS, pg.message
    assert pg.push.distance > 0
    assert tsr.outcome is Outcome.NO_PLAN and "static hand pose" in tsr.message
    assert 0.75 < pg.capture_estimate <= 1.0  # 30 samples at sigma 2 cm; 1000 fresh ones judge it
    # The swept hand misses every wall box (checked independently of the planner's samples).
    from pushgrasp_ros.robot.collision import CollisionScene

    boxes = [o.obstacle() for o in s.objects if o.id != "bottle"]
    cs = CollisionScene(planner.robot, s.table, boxes)
    push_stage = next(st for st in pg.trajectory.stages if st[0] == "push")
    i0 = int(np.searchsorted(pg.trajectory.times, push_stage[1]))
    q0 = pg.trajectory.positions[i0]
    push = np.array(pg.push.hand_end[:3]) - np.array(pg.push.hand_start[:3])
    assert cs.push_sweep_hits(planner.robot.full_q(q0[:7], q0[7:]), push, [(b, np.array([b.pose])) for b in boxes]) == []
    for q in pg.trajectory.positions[:: max(1, len(pg.trajectory.times) // 100)]:
        assert not cs.in_collision(planner.robot.full_q(q[:7], q[7:]))


def test_same_seed_same_push(planner):
    s = scene([dict(BOTTLE, id="bottle", pose=[0.55, 0.05, 0.0], sigma=[0.01, 0.01, 0.0])], samples=20)
    a, b = planner.plan(s, seed=4), planner.plan(s, seed=4)
    assert a.ok and b.ok
    assert a.push == b.push


def test_out_of_reach_gets_no_plan_with_the_reason(planner):
    s = scene([dict(BOTTLE, id="bottle", pose=[1.12, 0.35, 0.0])])
    res = planner.plan(s, seed=0)
    assert res.outcome is Outcome.NO_PLAN
    assert "reach" in res.message


def test_bad_requests_are_invalid_input(planner):
    s = scene([dict(BOTTLE, id="bottle", pose=[0.55, 0.0, 0.0])])
    res = planner.plan(s, goal="nope")
    assert res.outcome is Outcome.INVALID_INPUT and "unknown object id 'nope'" in res.message
    res = planner.plan(s, start_joints=[0.0] * 6)
    assert res.outcome is Outcome.INVALID_INPUT and "7 finite" in res.message
    res = planner.plan(s, start_joints=[0, 0, 0, 5.0, 0, 0, 0])
    assert res.outcome is Outcome.INVALID_INPUT and "joint limits" in res.message
    too_wide = scene([{"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.2, "height": 0.2}, "pose": [0.55, 0, 0]}])
    res = planner.plan(too_wide)
    assert res.outcome is Outcome.NO_PLAN and "too wide" in res.message


def test_no_push_leaves_the_goal_off_the_table():
    """A goal near the table's side edge, uncertain: whatever push the planner picks ends with the
    goal's centre (anywhere in the hand) on the table top, clear of its edge by the goal's radius."""
    planner = Planner()
    for k, (x, y) in enumerate([(0.55, 0.33), (0.7, -0.33), (0.95, 0.1)]):
        doc = {"objects": [{"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [x, y, 0.0], "sigma": [0.02, 0.02, 0.0]}], "goal": "bottle", "samples": 30}
        scene = parse_scene(doc)
        planner.prepare(scene.object("bottle").spec)
        res = planner.plan(scene, seed=k)
        if not res.ok:
            continue
        t, p = scene.table, res.push
        v = np.asarray(p.direction)
        hand = planner.robot.hand.planar(p.aperture)
        ph = np.array([-v[1], v[0]])
        for cx, cy in hand.captured_polygon:
            c = np.asarray(p.hand_end[:2]) + cx * v + cy * ph
            assert abs(c[0] - t.center[0]) <= t.size[0] / 2 - 0.034 + 1e-9 and abs(c[1] - t.center[1]) <= t.size[1] / 2 - 0.034 + 1e-9, (k, c)


def test_a_requests_own_apertures_are_the_ones_it_plans_at(planner):
    """``overrides={"apertures": ...}`` restricts the plan to those apertures (their regions, not the planner's)."""
    s = scene([dict(BOTTLE, id="bottle", pose=[0.55, 0.0, 0.0])])
    for a in (0.26, 0.18):
        res = planner.plan(s, seed=0, overrides={"apertures": (a,)})
        assert res.ok and res.push.aperture == a, (a, res.message)
