"""The planner as a pipeline of stages: every stage timed and its rejects declared, one context per
request, the close checked to the fingers' joint limit and ending on the goal, the lift in every plan."""

import threading
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from test_stages import around  # the scene builder of the stage tests (pytest puts this folder on the path)

from pushgrasp_ros.planning.context import PREPARATION
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.planner import STAGES, Outcome, Planner, PlannerKind, PlannerOptions
from pushgrasp_ros.planning.stages import Close, Reject, all_stages
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle

PLAN_TIMING = Path(__file__).resolve().parents[2] / "pushgrasp_msgs_py" / "msg" / "PlanTiming.msg"
@pytest.fixture(scope="module")
def planner():
    return Planner(options=replace(PlannerOptions(), apertures=(0.26, 0.22, 0.18), time_budget=5.0))


def test_every_stage_is_timed_in_the_result_and_the_message_and_declares_its_rejects():
    stages = all_stages()
    names = [s.name for s in stages]
    assert names == ["ik", "push_path", "push_sweep", "close", "lift", "approach", "timing", "risk"]
    assert STAGES == PREPARATION + tuple(names) + ("mechanics", "place")
    fields = [ln.split()[1] for ln in PLAN_TIMING.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    assert sorted(fields) == sorted([*STAGES, "total"]), "PlanTiming.msg must have a field per stage"
    reasons = [r for s in stages for r in s.reasons]
    assert len(reasons) == len(set(reasons)), "a reject reason names one stage"
    for s in stages:
        assert s.title and (s.reasons or s.name == "timing"), s.name
        with pytest.raises(ValueError, match="no reject reason"):
            s.reject("a reason nobody declared")


def test_rejects_are_declared_reasons_naming_what_they_hit(planner):
    known = {r for s in all_stages() for r in s.reasons}
    ids = set()
    for gap, angles in ((0.04, (60, 270)), (0.02, (0, 120, 240)), (0.03, (90, 200))):
        s = around(gap, angles, sigma=(0.01, 0.01, 0.0))
        res = planner.plan(s, seed=0)
        assert set(res.rejects) <= known, res.rejects
        assert set(res.blockers) <= {o.id for o in s.objects} | {"table"}, res.blockers
        assert sum(res.timing.values()) == pytest.approx(res.planning_time, abs=1e-6)
        assert set(res.timing) == set(STAGES)
        ids |= set(res.blockers)
    assert ids, "the cans block some candidates and are named"


def test_a_reject_carries_its_stage_and_object():
    r = Close().reject(Close.HIT, "can0#17")
    assert r == Reject("close", Close.HIT, "can0", longer_may_help=True)


def test_two_requests_on_two_threads_see_only_their_own_options(planner):
    s = around(0.083, (90,), sigma=(0.02, 0.02, 0.0), samples=10)  # the can 0.15 m off, 2 cm uncertain
    risky_alone = planner.plan(s, seed=0, overrides={"max_collision_risk": 1.0})
    safe_alone = planner.plan(s, seed=0)
    assert risky_alone.collision_estimate > 0.05 >= safe_alone.collision_estimate
    before = planner.options
    got = {"risky": [], "safe": []}
    start = threading.Barrier(2)

    def run(name, overrides):
        start.wait()
        for _ in range(3):
            got[name].append(planner.plan(s, seed=0, overrides=overrides))

    threads = [threading.Thread(target=run, args=("risky", {"max_collision_risk": 1.0})), threading.Thread(target=run, args=("safe", None))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
    assert planner.options is before and planner.options.max_collision_risk == 0.05
    for name, alone in (("risky", risky_alone), ("safe", safe_alone)):
        assert len(got[name]) == 3
        for res in got[name]:
            assert res.ok, res.message
            assert (res.push.direction, res.push.aperture, res.push.distance) == (alone.push.direction, alone.push.aperture, alone.push.distance)
    assert all(r.collision_estimate > 0.05 for r in got["risky"]) and all(r.collision_estimate <= 0.05 for r in got["safe"])


def test_bad_overrides_are_invalid_input(planner):
    res = planner.plan(around(0.1, (90,)), seed=0, overrides={"lift_height": -1.0})
    assert res.outcome is Outcome.INVALID_INPUT and "lift_height" in res.message
    res = planner.plan(around(0.1, (90,)), seed=0, overrides={"no_such_option": 1})
    assert res.outcome is Outcome.INVALID_INPUT and "no_such_option" in res.message


def _stage(res, name):
    start, end = next((a, b) for n, a, b in res.trajectory.stages if n == name)
    sel = (res.trajectory.times >= start - 1e-9) & (res.trajectory.times <= end + 1e-9)
    return res.trajectory.positions[sel]


@pytest.mark.parametrize(
    ("kind", "scene"),
    [
        (PlannerKind.PUSHGRASP, around(0.05, (60, 270), sigma=(0.005, 0.005, 0.0))),  # earlier candidates' closes hit a can
        (PlannerKind.TSR, around(0.08, (90, 270), sigma=(0.005, 0.005, 0.0), goal_sigma=(0.002, 0.002, 0.0))),
    ],
)
def test_the_close_is_clear_to_the_joint_limit_and_ends_on_the_goal(planner, kind, scene):
    s = scene
    res = planner.plan(s, seed=1, kind=kind)
    assert res.ok, res.message
    robot, hand = planner.robot, planner.robot.hand
    close = _stage(res, "close")
    q_end, open_q = close[0, :7], close[0, 7:]
    np.testing.assert_allclose(close[-1, 7:], res.push.close_positions, atol=1e-9)
    # Independently of the planner's scenes: the fingers closing all the way to the joint limit miss
    # the table and every can, at its mean pose and at every planning sample.
    cans = [Obstacle(f"{o.id}#{k}", o.shape, dict(o.dims), tuple(map(float, p))) for o in s.objects if o.id != "bottle" for k, p in enumerate([o.pose, *res.samples[o.id]])]
    cs = CollisionScene(robot, s.table, cans)
    limit = hand.closed_positions(open_q)
    for t in np.linspace(0.0, 1.0, 80):
        assert not cs.in_collision(robot.full_q(q_end, open_q + t * (limit - open_q)))
    # Each finger ends a squeeze past where it meets the goal at its pushed pose, and just short of
    # that it does not touch it.
    goal = s.object("bottle")
    only_goal = CollisionScene(robot, s.table, [Obstacle("bottle", goal.shape, dict(goal.dims), tuple(res.push.goal_end))], include_table=False)
    finger = {1: "bh_f1", 2: "bh_f2", 3: "bh_f3"}
    for slot in hand.finger_slots:
        q = np.array(res.push.close_positions)
        if q[slot] >= limit[slot] - 1e-9:
            continue  # this finger met nothing before its limit
        q[slot] -= hand.squeeze
        touch = {link for link, _ in only_goal.collisions(robot.full_q(q_end, q))}
        assert any(link.startswith(finger[slot]) for link in touch), (slot, touch)
        q[slot] -= 0.02
        touch = {link for link, _ in only_goal.collisions(robot.full_q(q_end, q))}
        assert not any(link.startswith(finger[slot]) for link in touch), (slot, touch)


def test_every_plan_lifts_the_goal_clear(planner):
    s = around(0.1, (45, 180, 300), sigma=(0.005, 0.005, 0.0))
    res = planner.plan(s, seed=1)
    assert res.ok, res.message
    robot = planner.robot
    lift = _stage(res, "lift")
    assert [n for n, _, _ in res.trajectory.stages] == ["open", "approach", "push", "close", "lift"]
    X0 = robot.tool_pose(robot.full_q(lift[0, :7], lift[0, 7:]))
    X1 = robot.tool_pose(robot.full_q(lift[-1, :7], lift[-1, 7:]))
    np.testing.assert_allclose(X1.translation - X0.translation, [0.0, 0.0, planner.options.lift_height], atol=2e-3)
    np.testing.assert_allclose(lift[:, 7:], np.repeat(lift[:1, 7:], len(lift), 0))  # the hand holds
    assert res.to_json()["push"]["lift_height"] == planner.options.lift_height
    # A lower lift is a lower last point.
    low = planner.plan(s, seed=1, overrides={"lift_height": 0.03})
    assert low.ok and low.push.lift_height == 0.03


def test_one_factory_builds_every_callers_planner(tmp_path):
    p = build_planner(cache_dir=tmp_path)
    assert p.catalog is not None and p.options.lift_height == 0.10 and p.options.apertures == tuple(p.robot.config.hand.apertures)
    assert build_planner(catalog="none", cache_dir=tmp_path).catalog is None
    assert build_planner(robot="panda", cache_dir=tmp_path).robot.config.name == "panda"


def test_min_capture_estimate_picks_a_push_that_captures_more_or_says_none_does(planner):
    """A lone bottle 2 cm uncertain, 10 planner samples: the first push that captures all ten
    captures 91 % of 1000 fresh samples.  Asked for 99 %, the planner passes over candidates
    until one does; asked for every fresh sample, it answers NO_PLAN and says why."""
    s = around(0.2, (), goal_sigma=(0.02, 0.02, 0.2), samples=10)
    first = planner.plan(s, seed=0)
    assert first.outcome is Outcome.SUCCESS and first.capture_estimate < 0.95, first.capture_estimate
    sure = planner.plan(s, seed=0, overrides={"min_capture_estimate": 0.99})
    assert sure.outcome is Outcome.SUCCESS and sure.capture_estimate >= 0.99, sure.message
    assert sure.rejects.get("capture estimate below min_capture_estimate at every push length", 0) >= 1, sure.rejects
    none = planner.plan(s, seed=0, overrides={"min_capture_estimate": 1.0})
    assert none.outcome is Outcome.NO_PLAN and "capture estimate below min_capture_estimate" in none.message, none.message


def test_a_hands_capture_floor_holds_whatever_a_request_asks(planner):
    """``grasp.min_capture_estimate`` in a robot file is a floor under every request's own: the same scene
    as above, a request for 0 (the node's default) still gets a push that captures at least the hand's 0.99;
    a request may ask for more.  A floor outside [0, 1] is named."""
    from pushgrasp_ros.robot.config import GraspMargins
    from pushgrasp_ros.robot.model import RobotModel

    config = planner.robot.config
    floored = Planner(RobotModel(replace(config, grasp=replace(config.grasp, min_capture_estimate=0.99))), options=planner.options)
    s = around(0.2, (), goal_sigma=(0.02, 0.02, 0.2), samples=10)
    sure = floored.plan(s, seed=0, overrides={"min_capture_estimate": 0.0})
    assert sure.outcome is Outcome.SUCCESS and sure.capture_estimate >= 0.99, sure.message
    none = floored.plan(s, seed=0, overrides={"min_capture_estimate": 1.0})
    assert none.outcome is Outcome.NO_PLAN and "capture estimate below min_capture_estimate" in none.message
    with pytest.raises(ValueError, match="grasp.min_capture_estimate"):
        GraspMargins(min_capture_estimate=1.5)


def test_a_pre_stage_rejects_before_any_ik(planner):
    """Task.pre_stages run before the start IK (a sweep's mechanics): what they reject costs no IK, and
    their reject is the plan's; a pre-stage that passes leaves the plan as it was."""
    from pushgrasp_ros.planning.planner import Task
    from pushgrasp_ros.planning.stages import Stage

    class Refuse(Stage):
        name, title, reasons = "mechanics", "refusal", ("refused before any IK",)

        def check(self, ctx, draft):
            return self.reject(self.reasons[0])

    class Pass(Stage):
        name, title, reasons = "mechanics", "pass", ()

        def check(self, ctx, draft):
            assert draft.start_q is None, "a pre-stage runs before the start IK"
            return None

    s = around(0.05, (90,), sigma=(0.01, 0.01, 0.0))
    refused = planner.plan(s, seed=0, task=Task(pre_stages=(Refuse(),)))
    assert refused.outcome is Outcome.NO_PLAN and set(refused.rejects) == {"refused before any IK"}, refused.rejects
    assert refused.timing["ik"] == 0.0 and refused.timing["mechanics"] > 0.0
    plain, passed = planner.plan(s, seed=0), planner.plan(s, seed=0, task=Task(pre_stages=(Pass(),)))
    assert plain.ok and passed.ok
    np.testing.assert_array_equal(plain.trajectory.positions, passed.trajectory.positions)
