"""Rearrangement: moves out of the negative goal region, the sequence search, risk-bounded checks."""

from __future__ import annotations

import collections
import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from pushgrasp_ros.planning.actions import ActionKind, PoseDistribution, sequence_estimate
from pushgrasp_ros.planning.negative import NegativeRegion
from pushgrasp_ros.planning.planner import Outcome, Planner, PlannerOptions
from pushgrasp_ros.planning.rearrange import RearrangeOptions, Rearranger
from pushgrasp_ros.planning.stages import upper_bound
from pushgrasp_ros.robot.collision import Obstacle
from pushgrasp_ros.scene import parse_scene

BOTTLE = {"shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}}
CAN = {"shape": "cylinder", "dims": {"radius": 0.033, "height": 0.12}}


@pytest.fixture(scope="module")
def planner():
    return Planner(options=replace(PlannerOptions(), apertures=(0.26, 0.22, 0.18), time_budget=5.0))


def ring(side_gap: float, front_gap: float = 0.02, x: float = 0.72, sigma: float = 0.003):
    """The bottle with a can in front of it (towards the robot) and a can on each side (``sigma``: theirs, m)."""
    d = BOTTLE["dims"]["radius"] + CAN["dims"]["radius"]
    objs = [dict(BOTTLE, id="bottle", pose=[x, 0.0, 0.0], sigma=[0.005, 0.005, 0.0])]
    objs.append(dict(CAN, id="front", pose=[x - d - front_gap, 0.0, 0.0], sigma=[sigma, sigma, 0.0]))
    for k, sgn in enumerate((1, -1)):
        objs.append(dict(CAN, id=f"side{k}", pose=[x + 0.01, sgn * (d + side_gap), 0.0], sigma=[sigma, sigma, 0.0]))
    return parse_scene({"objects": objs, "goal": "bottle", "samples": 30})


@pytest.fixture(scope="module")
def blocked(planner):
    scene = ring(0.09, front_gap=0.04)
    return scene, Rearranger(planner, RearrangeOptions(kinds=(ActionKind.PICK_AND_PLACE,))).plan(scene, overrides={"time_budget": 30.0})


def test_a_goal_with_its_own_push_grasp_is_one_action_read_as_today(planner):
    scene = ring(0.30, front_gap=0.25)
    alone = planner.plan(scene)
    seq = Rearranger(planner).plan(scene)
    assert alone.ok and seq.ok
    assert len(seq.actions) == 1 and seq.actions[0].kind is ActionKind.PUSH_GRASP
    a = seq.actions[0]
    assert a.object_id == "bottle" and a.trajectory is seq.trajectory and a.push == seq.push
    # The same push-grasp (OMPL's stream goes on between plans of one process: the approach may differ).
    assert seq.push == alone.push and seq.capture_estimate == alone.capture_estimate
    assert [n for n, _, _ in seq.trajectory.stages] == [n for n, _, _ in alone.trajectory.stages]
    doc = seq.to_json()
    assert doc["actions"][0]["trajectory"] == doc["trajectory"] and doc["actions"][0]["push"] == doc["push"]


def test_the_planar_checks_name_what_blocks_the_goal(planner):
    res = planner.plan(ring(0.09))
    assert res.outcome is Outcome.NO_PLAN
    assert "front" in res.planar_blockers and set(res.planar_blockers) <= {"front", "side0", "side1"}


def test_a_blocked_goal_is_freed_by_a_pick_and_place_of_its_blocker(planner, blocked):
    scene, res = blocked
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    assert res.ok, res.message
    kinds = [a.kind for a in res.actions]
    assert kinds[-1] is ActionKind.PUSH_GRASP and res.actions[-1].object_id == "bottle"
    assert ActionKind.PICK_AND_PLACE in kinds and 2 <= len(kinds) <= 4
    move = res.actions[0]
    assert [n for n, _, _ in move.trajectory.stages][-4:] == ["carry", "place", "release", "retreat"] or "release" in move.stages
    # Each action starts where the previous one left the arm.
    for a, b in zip(res.actions[:-1], res.actions[1:], strict=True):
        np.testing.assert_allclose(a.trajectory.positions[-1][:7], b.trajectory.positions[0][:7], atol=1e-9)
    # The sequence's estimate is the product of its actions'.
    assert res.success_estimate == pytest.approx(sequence_estimate(res.actions))
    assert 0 < res.success_estimate <= 1
    # The answer's scene is the one planned first: every object where it stood before the first move.
    assert {o.id: o.pose for o in res.scene.objects} == {o.id: o.pose for o in scene.objects}


def test_a_moved_object_stays_on_the_table_clear_of_the_base_and_of_every_later_action(planner, blocked):
    scene, res = blocked
    robot = planner.robot
    table = scene.table
    for k, a in enumerate(res.actions[:-1]):
        s = a.after.samples
        (cx, cy), (sx, sy) = table.center, table.size
        assert np.all(np.abs(s[:, 0] - cx) < sx / 2) and np.all(np.abs(s[:, 1] - cy) < sy / 2)
        assert np.min(np.linalg.norm(s[:, :2] - robot.X_WB.translation[:2], axis=1)) > 0.3
        # Every later action's trajectory keeps clear of where this one left its object.
        later = [b.trajectory for b in res.actions[k + 1 :]]
        paths = [np.array([robot.full_q(p[:7], p[7:]) for p in t.positions]) for t in later]
        region = NegativeRegion(robot, table, paths)
        obst = scene.object(a.object_id).obstacle()
        assert not np.any(region.hits(replace(obst, pose=a.after.mean), s))


def test_the_answer_says_what_it_tried(blocked):
    _, res = blocked
    assert res.tried and res.tried[0]["actions"] == [] and res.tried[0]["result"] == "no_plan"
    assert any("relaxed" in t for t in res.tried)
    doc = res.to_json()
    assert len(doc["actions"]) == len(res.actions) and doc["tried"] == res.tried
    assert doc["actions"][0]["kind"] == "pick_and_place" and len(doc["actions"][0]["after"]["covariance"]) == 3


def test_a_budget_too_small_for_the_sequence_is_timeout_naming_what_was_tried(planner):
    res = Rearranger(planner).plan(ring(0.09), overrides={"time_budget": 0.3})
    assert res.outcome is Outcome.TIMEOUT
    assert "tried" in res.message and res.tried
    assert res.planning_time < 0.3 + 0.5


def test_rearrange_options_name_a_bad_value():
    for bad in ({"max_actions": 4}, {"way_blockers": -1}, {"kinds": (ActionKind.PUSH_GRASP,)}):
        with pytest.raises(ValueError, match=next(iter(bad))):  # the message names the option
            RearrangeOptions(**bad)


def test_no_moves_allowed_is_the_planner_alone(planner):
    res = Rearranger(planner, RearrangeOptions(max_actions=0)).plan(ring(0.09))
    assert res.outcome is Outcome.NO_PLAN and res.actions == []


def test_the_upper_confidence_bound_of_a_rate():
    # Clopper-Pearson, 0 of n: 1 - 0.025 ** (1 / n).
    assert upper_bound(0.0, 1000) == pytest.approx(1 - 0.025 ** (1 / 1000), rel=1e-6)
    assert upper_bound(0.02, 1000) > 0.02 and upper_bound(1.0, 10) == 1.0


def test_risk_bounded_checks_report_the_upper_bound_and_keep_it_below_the_limit(planner):
    scene = ring(0.10, front_gap=0.3, sigma=0.01)
    res = planner.plan(scene, overrides={"checks": "risk"})
    assert res.ok, res.message  # the obstacles at their means in the checks...
    assert res.collision_estimate <= planner.options.max_collision_risk  # ...and the bound on the fresh draws holds
    assert res.collision_estimate >= upper_bound(0.0, planner.options.collision_draws) - 1e-12
    with pytest.raises(ValueError, match="checks must be one of"):
        PlannerOptions(checks="all")


def test_a_pose_distribution_and_its_ellipse():
    rng = np.random.default_rng(0)
    s = np.column_stack([rng.normal(0.5, 0.01, 400), rng.normal(0.1, 0.02, 400), rng.normal(math.pi - 0.01, 0.05, 400)])
    s[:, 2] = (s[:, 2] + np.pi) % (2 * np.pi) - np.pi  # some yaws wrap to -pi
    d = PoseDistribution.of(s)
    assert d.mean[0] == pytest.approx(0.5, abs=0.003) and abs(abs(d.mean[2]) - (math.pi - 0.01)) < 0.02
    assert math.sqrt(d.covariance[2, 2]) == pytest.approx(math.hypot(0.05, 0.05), rel=0.15)  # unwrapped, floor added
    assert d.contains((0.5, 0.1)) and d.contains((0.5, 0.1 + 2.4 * 0.02 + 0.015))
    assert not d.contains((0.5, 0.1 + 2.5 * 0.0206 + 0.03))


FUZE = {"shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}}
CRACKERS = {"shape": "box", "dims": {"x": 0.062, "y": 0.162, "z": 0.208}}


@pytest.fixture(scope="module")
def every_aperture():
    """The planner the commands build: every aperture of the robot's, down to 0.12 m."""
    from pushgrasp_ros.planning.factory import build_planner

    return build_planner()


def test_a_scene_that_only_a_sweep_frees(every_aperture):
    """A crackers box across the goal's front, two fuze bottles beside: no aperture carries it (16.2 cm across
    the hand is too wide; held end-on it reaches past the fingers), so it is swept aside."""
    planner = every_aperture
    objs = [dict(BOTTLE, id="bottle", pose=[0.78, 0.0, 0.0], sigma=[0.01, 0.01, 0.0]), dict(CRACKERS, id="front", pose=[0.66, 0.0, 0.0], sigma=[0.005, 0.005, 0.0])]
    objs += [dict(FUZE, id=f"side{k}", pose=[0.80, s * 0.15, 0.0], sigma=[0.005, 0.005, 0.0]) for k, s in enumerate((1, -1))]
    scene = parse_scene({"objects": objs, "goal": "bottle", "samples": 30})
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    carry = Rearranger(planner, RearrangeOptions(kinds=(ActionKind.PICK_AND_PLACE,))).plan(scene, overrides={"time_budget": 30.0})
    assert carry.outcome is Outcome.NO_PLAN, [a.kind for a in carry.actions]
    assert any("cannot be carried at any aperture" in t["message"] for t in carry.tried if t["actions"][-1:] == ["pick_and_place front"]), carry.tried
    res = Rearranger(planner).plan(scene, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    sweep = res.actions[0]
    assert sweep.kind is ActionKind.SWEEP and sweep.object_id == "front" and sweep.stages[-2:] == ["sweep", "retreat"]
    # The swept samples moved: the distribution afterwards is away from where the bottle stood.
    assert np.linalg.norm(np.asarray(sweep.after.mean[:2]) - [0.66, 0.0]) > 0.05
    assert 0 < sweep.capture_estimate <= 1


def _context(planner, scene, obj, seed: int = 0, options=None, needs_regions: bool = True):
    from pushgrasp_ros.deadline import Deadline
    from pushgrasp_ros.planning.options import PlannerKind

    opts = options or planner.options
    return planner.context(scene, obj, PlannerKind.PUSHGRASP, seed, None, opts, Deadline.after(30.0), collections.defaultdict(float), needs_regions=needs_regions)


def test_samples_are_the_poses_an_object_may_be_in_beside_a_known_obstacle(planner):
    """A can known exactly, beside a bottle whose Gaussian spreads into it: the bottle's samples are that
    Gaussian conditioned on not interpenetrating the can (and are the plain draws where nothing overlaps)."""
    from pushgrasp_ros.scene import possible_samples, possible_truth

    d = BOTTLE["dims"]["radius"] + CAN["dims"]["radius"]
    can = [0.7, d + 0.01]

    def scene(can_sigma, y=can[1]):
        objs = [dict(BOTTLE, id="bottle", pose=[0.7, 0.0, 0.0], sigma=[0.02, 0.02, 0.0]), dict(CAN, id="can", pose=[0.7, y, 0.0], sigma=can_sigma)]
        return parse_scene({"objects": objs, "goal": "bottle", "samples": 50})

    plain = scene([0.0] * 3).object("bottle").sample_poses(50, np.random.default_rng(3))
    got = possible_samples(scene([0.0] * 3), "bottle", 50, np.random.default_rng(3), np.random.default_rng(4))
    inside = np.linalg.norm(plain[:, :2] - can, axis=1) < d
    assert inside.sum() >= 3 and len(got) == 50
    assert np.all(np.linalg.norm(got[:, :2] - can, axis=1) >= d - 1e-6)
    assert np.array_equal(got[~inside], plain[~inside])  # the possible draws kept as drawn
    # The planner's samples and the capture estimate's fresh draws are those.
    ctx = _context(planner, scene([0.0] * 3), "bottle")
    assert np.all(np.linalg.norm(ctx.samples["bottle"][:, :2] - can, axis=1) >= d - 1e-6)
    assert np.all(np.linalg.norm(ctx.fresh[:, :2] - can, axis=1) >= d - 1e-6)
    # Nothing known to overlap (the can uncertain, or far): the plain draws.
    for sc in (scene([0.005, 0.005, 0.0]), scene([0.0] * 3, y=0.3)):
        assert np.array_equal(possible_samples(sc, "bottle", 50, np.random.default_rng(3), np.random.default_rng(4)), plain)
    # True poses for a simulator: no two objects interpenetrate.
    rng = np.random.default_rng(5)
    for _ in range(20):
        t = possible_truth(scene([0.01, 0.01, 0.0]), rng)
        assert np.linalg.norm(t["bottle"][:2] - t["can"][:2]) >= d - 1e-6


def test_clear_of_others_is_the_footprints_gap_to_every_other_objects_samples(planner):
    from pushgrasp_ros.planning.clearance import clear_of_others

    scene = parse_scene({"objects": [dict(BOTTLE, id="bottle", pose=[0.7, 0.0, 0.0]), dict(CAN, id="can", pose=[0.7, 0.2, 0.0])], "goal": "bottle"})
    ctx = _context(planner, scene, "can")
    d = BOTTLE["dims"]["radius"] + CAN["dims"]["radius"]
    poses = np.array([[0.7, d + 0.004, 0.0], [0.7, d + 0.006, 0.0], [0.7 + d + 0.01, 0.0, 1.0]])
    assert clear_of_others(ctx, ctx.goal, poses, 0.005).tolist() == [False, True, True]


def test_free_spots_are_every_spot_whose_placed_samples_keep_clear_of_every_other_object(planner):
    """Spots where the held can's samples, moved there, stand on the table, off the base and 2 cm from every
    disc of every other object's samples: each one measured, nearest first."""
    from pushgrasp_ros.planning.clearance import covering_discs
    from pushgrasp_ros.planning.place import PlaceOptions, free_spots

    scene = ring(0.03, sigma=0.01)
    ctx = _context(planner, scene, "front")
    opts = PlaceOptions()
    held = ctx.distinct["front"]
    spots = free_spots(ctx, held, None, opts)
    assert len(spots) > 50 and np.all(np.diff(np.linalg.norm(spots, axis=1)) >= -1e-12)
    r_obj = ctx.goal.solid.planar_radius
    discs = [covering_discs(o, ctx.distinct[o.id]) for o in scene.objects if o.id != "front"]

    def clear(delta):
        placed = held[:, :2] + delta
        return all((np.linalg.norm(placed[:, None] - xy[None], axis=2) - r[None] - r_obj).min() > opts.spacing for xy, r in discs)

    # Every spot of the grid, measured one at a time: the free ones are exactly those returned.
    table, base = scene.table, planner.robot.X_WB.translation[:2]
    (cx, cy), (sx, sy) = table.center, table.size
    xs = np.arange(cx - sx / 2 + opts.edge + r_obj, cx + sx / 2 - opts.edge - r_obj + 1e-9, opts.grid)
    ys = np.arange(cy - sy / 2 + opts.edge + r_obj, cy + sy / 2 - opts.edge - r_obj + 1e-9, opts.grid)
    mean = held[:, :2].mean(axis=0)
    want, refused = set(), 0
    for x in xs:
        for y in ys:
            d = np.array([x, y]) - mean
            placed = held[:, :2] + d
            if np.all(table.holds(placed, opts.edge + r_obj)) and np.linalg.norm(placed - base, axis=1).min() > opts.base_clearance:
                if clear(d):
                    want.add(tuple(np.round(d, 9)))
                else:
                    refused += 1
    assert refused > 0 and {tuple(np.round(d, 9)) for d in spots} == want


def test_the_negative_region_is_the_robot_paths_and_the_goals_push_not_its_samples(planner, blocked):
    scene, res = blocked
    region = NegativeRegion.of_plans(planner.robot, scene.table, [res])
    # The corridor runs from the goal's mean pose to where its push leaves it.
    assert np.allclose(region.corridor[0], scene.object("bottle").pose[:2]) and np.allclose(region.corridor[-1], res.push.goal_end[:2])
    assert len(region.corridor) == 8
    # The action alone, from the push on: the transit to its start (the hand opening, the approach) is
    # planned again in the scene that earlier moves leave, and is no part of what they must keep clear.
    traj, n_arm = res.trajectory, len(planner.robot.arm_q_idx)
    push_start = next(a for name, a, _ in traj.stages if name == "push")
    first = traj.positions[int(np.searchsorted(traj.times, push_start - 1e-9))]
    assert traj.stages[1][0] == "approach" and traj.stages[1][2] - traj.stages[1][1] > 0.5
    assert np.allclose(region.paths[0][0], planner.robot.full_q(first[:n_arm], first[n_arm:]))



def test_the_negative_regions_answer_for_many_poses_is_its_answer_for_each_alone(planner, blocked):
    """Many poses at once are bounded by one distance at a reference pose (``MANY_POSES``); each
    pose alone is tested in full: the same answers, hit and clear both, for a box and a can
    placed all over the goal's push and lift."""
    from pushgrasp_ros import planning

    scene, res = blocked
    region = NegativeRegion.of_plans(planner.robot, scene.table, [res])
    region.corridor = region.corridor[:0]  # the robot's paths alone (the corridor is one distance test)
    rng = np.random.default_rng(3)
    centre = np.asarray(scene.object("bottle").pose[:2])
    seen = []
    for obst in (Obstacle("box", "box", {"x": 0.062, "y": 0.162, "z": 0.208}, (0.0, 0.0, 0.0)), Obstacle("can", "cylinder", {"radius": 0.033, "height": 0.12}, (0.0, 0.0, 0.0))):
        for spread in (0.01, 0.04):
            for _ in range(6):
                c = centre + rng.uniform(-0.2, 0.2, 2)
                poses = np.column_stack([c + rng.normal(0.0, spread, (24, 2)), rng.uniform(-np.pi, np.pi, 24)])
                assert len(poses) >= planning.negative.MANY_POSES
                alone = np.array([region.hits(obst, p[None])[0] for p in poses])
                assert region.hits(obst, poses).tolist() == alone.tolist()
                seen += alone.tolist()
    assert 0.1 < np.mean(seen) < 0.9  # both answers, many times


def _shelf_row() -> dict:
    """The juice bottle behind a row of three boxes 1-4 cm apart (``bench clutter``'s shelf tier, seed 0, scene 0)."""
    box = lambda i, dims, y, yaw: {"id": i, "shape": "box", "dims": dims, "pose": [0.5938, y, yaw], "sigma": [0.005, 0.005, 0.034]}  # noqa: E731
    juicebox = {"x": 0.039, "y": 0.058, "z": 0.113}
    return {
        "goal": "juice_bottle", "samples": 30,
        "objects": [
            dict(BOTTLE, id="juice_bottle", pose=[0.718, 0.0498, 0.0], sigma=[0.005, 0.005, 0.034]),
            box("poptarts0", {"x": 0.093, "y": 0.097, "z": 0.141}, -0.0946, 1.2206), box("juicebox1", juicebox, 0.0374, 2.1408), box("juicebox2", juicebox, 0.1393, 2.7574),
        ],
    }  # fmt: skip


def test_a_move_that_its_neighbours_block_is_tried_again_with_one_of_them_moved_first(every_aperture):
    """The middle boxes must go, and every move of one is blocked by its neighbours: the search plans the
    blocked move as if a neighbour were gone, and where that works, tries to move the neighbour out of that
    move's way first (the 2012 paper's recursion).  Here it ends in NO_PLAN: the juice boxes cannot be
    carried (their narrower side, 3.9 cm, fills 0.28 of the aperture only at 0.12 m, and there, held turned,
    they are too wide across the hand), and the end box's sweep,
    freed that way, needs a juice box moved first.  Without the recursion none of it is tried."""
    from pushgrasp_ros.planning.place import Hold

    planner = every_aperture
    scene = parse_scene(_shelf_row())
    for o in scene.objects:
        planner.prepare_scene(scene, o.id)
    over = {"time_budget": 120.0}
    alone = Rearranger(planner, RearrangeOptions(blockers=1, way_blockers=0)).plan(scene, overrides=over)
    assert alone.outcome is Outcome.NO_PLAN
    assert not any("clears" in t or ("relaxed" in t and t["actions"]) for t in alone.tried)
    failed = [t for t in alone.tried if t["actions"] == ["pick_and_place juicebox1"]]
    assert failed and failed[0]["result"] == "no_plan" and "poptarts0" in failed[0]["blocked_by"], "the failed move names what blocked it"
    res = Rearranger(planner, RearrangeOptions(blockers=1)).plan(scene, overrides=over)
    assert res.outcome is Outcome.NO_PLAN, [a.object_id for a in res.actions]
    relaxed = [t for t in res.tried if t.get("relaxed") and t["actions"]]  # moves planned as if a neighbour were gone
    assert {tuple(t["relaxed"]) for t in relaxed if t["actions"][-1] == "pick_and_place juicebox1"} == {("poptarts0",), ("juicebox2",)}
    for t in [t for t in relaxed if t["result"] == "success"]:  # ... where that works, the neighbour is moved first
        clears = [u for u in res.tried if u.get("clears") == t["actions"][-1]]
        assert clears and all(u["actions"][-1].split()[1] == t["relaxed"][0] for u in clears)
    carry = [t for t in res.tried if t["actions"][-1:] == ["pick_and_place juicebox1"] and t.get("relaxed") == ["poptarts0"]]
    assert carry and Hold.WIDE in carry[0]["message"]


def test_a_box_is_carried_only_where_its_narrower_side_fills_enough_of_the_hand(every_aperture):
    """The closing fingers turn a box held corner-first until a pair of faces lies against them: in MuJoCo a
    juice box held diagonally at 0.22 m turned and fell out in the carry, 8 trials of 8.  Its narrower side
    (3.9 cm) counts: at 0.22 m it is refused; a Pop-Tarts box (9.3 cm) is not.  The rearrangement's
    pick-and-place searches only the apertures that can carry it, so no full check is spent on the others."""
    from pushgrasp_ros.planning.place import Hold, PlaceOptions, PlaceTask, holdable_apertures
    from pushgrasp_ros.planning.planner import Task

    planner = every_aperture
    stages = Rearranger(planner)._stages[ActionKind.PICK_AND_PLACE]  # the rearrangement's own stages
    juice_box, poptarts = {"x": 0.039, "y": 0.058, "z": 0.113}, {"x": 0.093, "y": 0.097, "z": 0.141}
    for dims, refused in ((juice_box, True), (poptarts, False)):
        scene = parse_scene({"objects": [{"id": "o", "shape": "box", "dims": dims, "pose": [0.6, -0.05, 0.785], "sigma": [0.003, 0.003, 0.0]}], "goal": "o"})
        over = {"apertures": (0.22,), "time_budget": 60.0, "max_full_checks": 6}
        res = planner.plan(scene, seed=0, overrides=over, task=Task(data=PlaceTask(None), **stages))
        assert res.ok is not refused, res.message
        if refused:
            assert res.full_checks == 0 and "an aperture that can carry it" in res.message, res.message
            # The hold check itself refuses it too, where a search offers it the aperture.
            plain = planner.plan(scene, seed=0, overrides=over, task=Task(data=PlaceTask(None), **{**stages, "generator": None}))
            assert not plain.ok and plain.rejects.get(Hold.NARROW, 0) > 0, (plain.rejects, plain.message)
    solid = parse_scene({"objects": [{"id": "o", "shape": "box", "dims": juice_box, "pose": [0.6, 0, 0]}], "goal": "o"}).object("o").solid
    assert holdable_apertures(solid, planner.robot.config.hand.apertures, PlaceOptions()) == [0.12]


def _sweep(planner, spec: dict, support_friction: float):
    """A sweep of a lone object in the open (no negative region), through every stage of the sweep action."""
    from pushgrasp_ros.planning.planner import Task
    from pushgrasp_ros.planning.sweep import SweepTask

    scene = parse_scene({"objects": [dict(spec, id="o", pose=[0.62, 0.05, 0.3], sigma=[0.003, 0.003, 0.0])], "goal": "o", "samples": 10})
    task = Task(data=SweepTask(None), **Rearranger(planner)._stages[ActionKind.SWEEP])  # the rearrangement's own stages
    return planner.plan(scene, seed=0, overrides={"support_friction": support_friction, "time_budget": 30.0}, task=task)


def _sweep_context(planner, spec: dict, support_friction: float, pose=(0.62, 0.05, 0.3)):
    """The context of a sweep of a lone object (:func:`_sweep`'s), its task set, for the sweep's generator and stages."""
    from pushgrasp_ros.planning.planner import Task
    from pushgrasp_ros.planning.sweep import SweepTask

    scene = parse_scene({"objects": [dict(spec, id="o", pose=list(pose), sigma=[0.003, 0.003, 0.0])], "goal": "o", "samples": 10})
    ctx = _context(planner, scene, "o", options=replace(planner.options, support_friction=support_friction), needs_regions=False)
    ctx.task = Task(data=SweepTask(None), **Rearranger(planner)._stages[ActionKind.SWEEP])
    return ctx


def test_a_sweep_that_meets_a_narrow_box_high_enough_to_tip_it_is_refused(every_aperture):
    """The hand's side meets objects where its fingers are, 3-5 cm up: a juice box 3.9 cm across tips there at
    table friction 0.6 (0.6 h > 1.95 cm), a soup can 6.6 cm across does not; sweeps that meet it lower pass.
    The sweeps that tip it are refused by the mechanics' first check, and tried after every other."""
    from pushgrasp_ros.mechanics.topple import push_heights
    from pushgrasp_ros.planning.stages import Draft
    from pushgrasp_ros.planning.sweep import SweepCandidates, SweepMechanics, side_of, side_parts, sweep_starts, sweep_tips

    planner = every_aperture
    parts = tuple(planner.robot.pusher_parts(0.18))
    for side in (1, -1):  # a quarter turn: the same parts at the same heights
        turned = side_parts(parts, side)
        assert [(p.bottom, p.top) for p in turned] == [(p.bottom, p.top) for p in parts]
        assert push_heights(turned, 0.113)[1] > 0.0195 / 0.6
    juice_box = {"shape": "box", "dims": {"x": 0.039, "y": 0.058, "z": 0.113}}
    ctx = _sweep_context(planner, juice_box, 0.6)
    cands, _ = SweepCandidates().candidates(ctx)
    samples = ctx.samples["o"]

    def tipping(c) -> bool:
        d = Draft.of(ctx, c)
        return sweep_tips(ctx, d.aperture, side_of(c), sweep_starts(samples[:8], d.h0, c.travel))

    flags = [tipping(c) for c in cands]
    n = ctx.options.max_full_checks
    assert any(flags) and not any(flags[:n]), flags  # some tip; the first full checks' none
    worst = cands[flags.index(True)]
    draft = Draft.of(ctx, worst)
    draft.at(ctx, worst.distance)
    out = SweepMechanics()(ctx, draft)
    assert getattr(out, "reason", None) == SweepMechanics.TIPS
    checked = _sweep(planner, juice_box, 0.6)
    assert checked.ok and SweepMechanics.TIPS not in checked.rejects
    can = _sweep(planner, CAN, 0.6)
    assert can.ok and SweepMechanics.TIPS not in can.rejects


def test_a_held_box_is_as_deep_in_the_hand_as_its_face_not_its_corners_circle():
    """Hold's palm gap is the outline's nearest point to the palm: a Pop-Tarts box square to the palm with
    its centre 6.15 cm out has its face 1.5 cm out (its corners' circle, 6.7 cm, would call it touching);
    turned by 45 deg, its corner leads.  MuJoCo flung out such a box 1.8 cm out; the limit is 1 cm."""
    from pushgrasp_ros.planning.place import PlaceOptions, palm_gaps
    from pushgrasp_ros.shapes import Box

    box = Box(0.093, 0.097, 0.141)
    palm, v = np.zeros(2), np.array([1.0, 0.0])
    held = np.array([[0.0465 + 0.015, 0.01, 0.0], [0.0465 + 0.005, -0.02, math.pi], [0.08, 0.0, math.pi / 4]])
    gaps = palm_gaps(box, held, palm, v)
    half_diagonal = math.hypot(0.0465, 0.0485)
    np.testing.assert_allclose(gaps, [0.015, 0.005, 0.08 - half_diagonal * math.cos(math.pi / 4 - math.atan2(0.0485, 0.0465))], atol=1e-9)
    assert gaps[0] > PlaceOptions().palm_gap > gaps[1]
    assert 0.0615 - box.planar_radius < 0 < gaps[0], "the corners' circle would have let the first through"


def test_a_sweep_that_only_the_hand_at_its_narrowest_fits(every_aperture):
    """Bench clutter's high sigma2 scene (every object uncertain) that a sweep of the crackers box frees: the
    hand at the middle aperture (0.18 m, 22 cm across) finds no sweep of it that keeps clear of the
    Pop-Tarts box and the goal, the hand at its narrowest (fingers folded in front of the palm, 12 cm) does."""
    from pushgrasp_ros.planning.sweep import SweepOptions

    planner = every_aperture
    s2 = [0.005, 0.005, 0.034]
    objs = [
        {"id": "juice_bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.59, 0.147, 0.0], "sigma": s2},
        {"id": "crackers0", "shape": "box", "dims": {"x": 0.062, "y": 0.162, "z": 0.208}, "pose": [0.463, 0.075, -0.284], "sigma": s2},
        {"id": "poptarts1", "shape": "box", "dims": {"x": 0.093, "y": 0.097, "z": 0.141}, "pose": [0.568, -0.075, 1.558], "sigma": s2},
    ]
    scene = parse_scene({"objects": objs, "goal": "juice_bottle", "samples": 30})
    for o in scene.objects:
        planner.prepare_scene(scene, o.id)
    over = {"time_budget": 60.0}
    res = Rearranger(planner).plan(scene, seed=0, overrides=over)
    assert res.ok, res.message
    sweeps = [a for a in res.actions if a.kind is ActionKind.SWEEP]
    assert sweeps and math.isclose(sweeps[0].push.aperture, planner.robot.hand.min_aperture), [(a.kind, a.object_id) for a in res.actions]
    wide = Rearranger(planner, RearrangeOptions(sweep=SweepOptions(narrowest=False))).plan(scene, seed=0, overrides=over)
    assert not any(a.kind is ActionKind.SWEEP for a in wide.actions), wide.message


def test_a_cylinder_is_carried_wider_across_the_hand_than_a_box():
    """Held against the palm, a fuze bottle 7.2 cm across was carried at 0.12 and 0.14 m in every MuJoCo trial (the
    fingers close along its normals); a box as wide turns on its corners, and is carried only up to half the aperture,
    and no narrower than 0.35 of it as it is held (a juice box held by its 3.9 cm side at 0.12 m fell out)."""
    from pushgrasp_ros.planning.place import PlaceOptions, holdable_apertures, widest_ratio

    doc = {"objects": [{"id": "c", "shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}, "pose": [0.6, 0.0, 0.0]},
                       {"id": "b", "shape": "box", "dims": {"x": 0.072, "y": 0.072, "z": 0.2}, "pose": [0.6, 0.3, 0.0]}], "goal": "c"}  # fmt: skip
    scene, opts = parse_scene(doc), PlaceOptions()
    cyl, box = scene.object("c").solid, scene.object("b").solid
    assert widest_ratio(cyl, opts) == opts.max_width_ratio_round > widest_ratio(box, opts) == opts.max_width_ratio
    apertures = (0.30, 0.26, 0.22, 0.18, 0.14, 0.12)
    assert holdable_apertures(cyl, apertures, opts) == [0.22, 0.18, 0.14, 0.12]
    assert holdable_apertures(box, apertures, opts) == [0.18]


def test_a_box_held_end_on_reaching_past_the_fingers_is_not_carried(every_aperture):
    """A crackers box pushed by its 6.2 cm end at 0.14 m is narrow enough across the hand, but 16.2 cm along it
    reaches past the fingers (0.125 m): MuJoCo turned it out of the hand, every trial.  The hold check refuses it
    where a search offers that aperture, and no aperture carries it."""
    from pushgrasp_ros.planning.place import Hold, PlaceOptions, PlaceTask, holdable_apertures
    from pushgrasp_ros.planning.planner import Task

    planner = every_aperture
    stages = {**Rearranger(planner)._stages[ActionKind.PICK_AND_PLACE], "generator": None}  # the hold check itself
    doc = {"objects": [dict(CRACKERS, id="o", pose=[0.55, -0.1, math.pi / 2], sigma=[0.003, 0.003, 0.0])], "goal": "o", "samples": 20}
    scene = parse_scene(doc)
    res = planner.plan(scene, seed=0, overrides={"apertures": (0.14,), "time_budget": 60.0, "max_full_checks": 6}, task=Task(data=PlaceTask(None), **stages))
    assert not res.ok and res.rejects.get(Hold.DEEP, 0) > 0, (res.rejects, res.message)
    assert holdable_apertures(scene.object("o").solid, planner.robot.config.hand.apertures, PlaceOptions()) == []


def test_a_held_box_counts_the_side_the_closing_fingers_turn_against_them():
    """7 degrees off its 3.9 cm side across, a juice box is 4.6 cm wide as pushed; the fingers turn it flush, 3.9 cm."""
    from pushgrasp_ros.planning.place import aligned_widths

    box = parse_scene({"objects": [{"id": "b", "shape": "box", "dims": {"x": 0.039, "y": 0.058, "z": 0.113}, "pose": [0.6, 0.0, 0.0]}], "goal": "b"}).object("b").solid
    left = np.array([0.0, 1.0])  # the hand pushes along +x
    held = np.array([[0.6, 0.0, math.pi / 2 + math.radians(7)], [0.6, 0.0, math.radians(-7)], [0.6, 0.0, math.pi / 4 + 0.01]])
    assert float(np.ptp(box.outline(held[0]) @ left)) == pytest.approx(0.046, abs=0.001)
    assert aligned_widths(box, held, left) == pytest.approx([0.039, 0.058, 0.039])


def test_a_box_end_on_against_the_goal_is_swept_aside_nudging_the_goal(every_aperture):
    """A cracker box pointing at the bottle, its end 1.6 cm from it, the bottle 1 cm uncertain: with
    seed 1's samples every sweep turns the box's far corners into the bottle's samples.  Within
    ``max_nudge`` the sweep stands, the bottle's samples it reaches moved away until ``spacing``
    clear, and the bottle's grasp is planned on that distribution."""
    from pushgrasp_ros.planning.sweep import SweepOptions

    planner = every_aperture
    box = {"shape": "box", "dims": {"x": 0.060, "y": 0.158, "z": 0.210}}
    objs = [dict(BOTTLE, id="bottle", pose=[0.62, -0.029, 0.0], sigma=[0.01, 0.01, 0.034]), dict(box, id="box", pose=[0.49, 0.002, -1.38], sigma=[0.005, 0.005, 0.034])]
    scene = parse_scene({"objects": objs, "goal": "bottle", "samples": 30})
    assert planner.plan(scene, seed=1).outcome is Outcome.NO_PLAN
    strict = Rearranger(planner, RearrangeOptions(sweep=SweepOptions(max_nudge=0.0))).plan(scene, seed=1, overrides={"time_budget": 30.0})
    assert strict.outcome is Outcome.NO_PLAN
    assert any("pushed into another object's samples" in t["message"] for t in strict.tried if t["actions"][-1:] == ["sweep box"]), strict.tried
    res = Rearranger(planner).plan(scene, seed=1, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    sweep, grasp = res.actions[0], res.actions[-1]
    assert sweep.kind is ActionKind.SWEEP and sweep.object_id == "box" and set(sweep.nudged) == {"bottle"}
    assert grasp.kind is ActionKind.PUSH_GRASP and grasp.object_id == "bottle"
    nudged = sweep.nudged["bottle"]
    before = _context(planner, scene, "box", seed=1).distinct["bottle"]  # the samples the sweep was planned on
    shift = np.linalg.norm(nudged.samples[:, :2] - before[:, :2], axis=1)
    assert 0.0 < shift.max() <= SweepOptions().max_nudge + 1e-9 and np.any(shift == 0.0)
    # Moved away from where the box goes: the nudged samples' mean is farther from the box's end pose.
    end = np.asarray(sweep.after.mean[:2])
    assert np.linalg.norm(np.mean(nudged.samples[:, :2], axis=0) - end) > np.linalg.norm(np.mean(before[:, :2], axis=0) - end)
    assert res.to_json()["actions"][0]["nudged"]["bottle"]["mean"] == list(nudged.mean)



def test_a_sweep_is_predicted_from_samples_across_its_objects_distribution():
    """A swept object's mechanics run on the first distinct samples in the order they were drawn: an
    unbiased subset (a box swept twice had been predicted from the 8 samples of least x, ``np.unique``'s
    order, and ended 5 cm from where that said); an exactly known object is its one pose."""
    from pushgrasp_ros.planning.context import first_distinct

    rng = np.random.default_rng(3)
    draws = np.column_stack([rng.normal(0.5, 0.04, 400), rng.normal(0.0, 0.04, 400), rng.normal(0.0, 0.2, 400)])
    picked = first_distinct(np.concatenate([draws, draws[:50]]), 8)
    assert np.array_equal(picked, draws[:8])
    assert abs(float(np.mean(first_distinct(draws, 100)[:, 0])) - 0.5) < 0.015
    assert float(np.mean(np.unique(draws, axis=0)[:8, 0])) < 0.5 - 0.08  # what it had been: the tail
    exact = np.tile([0.5, 0.0, 0.1], (30, 1))
    assert np.array_equal(first_distinct(exact, 8), exact[:1])


def _fuze_in_front() -> dict:
    """Bench clutter's seed 0, high sigma3 exact, its 2nd layout: a fuze bottle 10 cm from the uncertain goal (2 cm),
    a crackers box behind it.  Neither a pick-and-place nor a sweep of the fuze bottle frees the goal."""
    return {
        "goal": "juice_bottle", "samples": 50,
        "objects": [
            {"id": "juice_bottle", **BOTTLE, "pose": [0.553, -0.107, 0.0], "sigma": [0.02, 0.02, 0.175]},
            {"id": "fuze0", **FUZE, "pose": [0.600, -0.004, -0.656], "sigma": [0.0, 0.0, 0.0]},
            {"id": "crackers1", **CRACKERS, "pose": [0.684, -0.142, -2.360], "sigma": [0.0, 0.0, 0.0]},
        ],
    }  # fmt: skip


def test_a_scene_that_only_a_push_away_frees(every_aperture):
    """A push away pushes the blocker into the open hand as a push-grasp does and leaves it there: the fingers
    stay open from the push on and the hand rises clear.  Where it ends is the push's mechanics on each of its
    samples: on the table, away from the base, clear of every other object; and the goal is planned there."""
    from pushgrasp_ros.planning.clearance import clear_of_others
    from pushgrasp_ros.planning.push_away import PushAwayOptions

    planner = every_aperture
    scene = parse_scene(_fuze_in_front())
    for o in scene.objects:
        planner.prepare_scene(scene, o.id)
    over = {"time_budget": 30.0}
    without = Rearranger(planner, RearrangeOptions(kinds=(ActionKind.PICK_AND_PLACE, ActionKind.SWEEP))).plan(scene, seed=0, overrides=over)
    assert without.outcome is Outcome.NO_PLAN, [(a.kind, a.object_id) for a in without.actions]
    res = Rearranger(planner).plan(scene, seed=0, overrides=over)
    assert res.ok, res.message
    assert [(a.kind, a.object_id) for a in res.actions] == [(ActionKind.PUSH_AWAY, "fuze0"), (ActionKind.PUSH_GRASP, "juice_bottle")]
    away = res.actions[0]
    assert away.stages == ["open", "approach", "push", "retreat"] and "push away" in away.message
    traj = away.trajectory
    n_arm = len(planner.robot.arm_q_idx)
    push_from = dict((n, a) for n, a, _ in traj.stages)["push"]
    hand = traj.positions[traj.times >= push_from, n_arm:]
    np.testing.assert_allclose(hand, np.broadcast_to(hand[0], hand.shape), atol=1e-9)  # open throughout
    ends = away.after.samples
    assert len(ends) >= 1 and np.linalg.norm(np.asarray(away.after.mean[:2]) - [0.600, -0.004]) > 0.03  # exact: one pose
    opts, base = PushAwayOptions(), planner.robot.X_WB.translation[:2]
    assert scene.table.holds(ends[:, :2], scene.object("fuze0").solid.planar_radius + opts.edge).all()
    assert (np.linalg.norm(ends[:, :2] - base, axis=1) > opts.base_clearance).all()
    ctx = _context(planner, res.scene, "fuze0")
    assert clear_of_others(ctx, ctx.goal, ends, opts.spacing).all()
    assert res.to_json()["actions"][0]["kind"] == "push_away"


def test_a_push_away_is_tried_only_where_nothing_carries_or_sweeps_the_object(planner):
    """``RearrangeOptions.fallbacks``: a push away of an object is planned only where no pick-and-place or
    sweep of it was found from the same sequence (the cans of the blocked ring are carried: no push away
    is tried); with no fallbacks it is tried beside them."""
    scene = ring(0.09, front_gap=0.04)
    for fallbacks, tried_away in (((ActionKind.PUSH_AWAY,), False), ((), True)):
        res = Rearranger(planner, RearrangeOptions(fallbacks=fallbacks)).plan(scene, overrides={"time_budget": 60.0})
        assert res.ok, res.message
        moved = {  # (the sequence before, the object) of every carry or sweep found
            (tuple(t["actions"][:-1]), t["actions"][-1].split()[1]) for t in res.tried
            if t["actions"] and t["result"] == "success" and "relaxed" not in t and t["actions"][-1].split()[0] in ("pick_and_place", "sweep")
        }  # fmt: skip
        aways = [(tuple(t["actions"][:-1]), t["actions"][-1].split()[1]) for t in res.tried if t["actions"] and t["actions"][-1].startswith("push_away")]
        if tried_away:
            assert aways, [t["actions"] for t in res.tried]
        else:
            assert moved and not any(a in moved for a in aways), [t["actions"] for t in res.tried]


def test_a_sequence_found_again_from_another_region_is_expanded_once():
    """Two blockers' regions often lead to the same move (the same object swept to the same place):
    the search expands such a sequence once.  Sequences still clearing a region, and deferred steps,
    are told apart by what comes next and are never merged."""
    from types import SimpleNamespace

    from pushgrasp_ros.planning.rearrange import _Node, _Pending, _signature

    def move(kind, obj, mean):
        return SimpleNamespace(kind=kind, object_id=obj, after=SimpleNamespace(mean=np.array(mean)))

    a = _Node(None, [move(ActionKind.SWEEP, "crackers0", [0.61, 0.12, 0.3])], np.zeros(7))
    b = _Node(None, [move(ActionKind.SWEEP, "crackers0", [0.6104, 0.1196, 0.3])], np.ones(7))  # within 1 mm, from elsewhere
    c = _Node(None, [move(ActionKind.SWEEP, "crackers0", [0.63, 0.12, 0.3])], np.zeros(7))
    d = _Node(None, [move(ActionKind.PUSH_AWAY, "crackers0", [0.61, 0.12, 0.3])], np.zeros(7))
    assert _signature(a) == _signature(b) != _signature(c)
    assert _signature(a) != _signature(d)
    assert _signature(_Node(None, a.actions, a.start, pending=_Pending(None, ("fuze0",)))) is None
    assert _signature(_Node(None, a.actions, a.start, way=("fuze0",))) is None


def test_the_search_expands_no_sequence_twice(planner):
    """A bench layout (high clutter, sigma3, obstacles exact) whose blockers' regions lead to the
    same sweeps again and again: every sequence the search expands has moves of its own. (Seed 0's
    layout 2 was this test's until a moved object's samples came from the poses its move predicted:
    it is planned now, after two expansions.)"""
    from pushgrasp_ros.bench import clutter
    from pushgrasp_ros.planning import rearrange

    cell, doc = clutter.scenes(("high",), 10, 2)[41]
    assert cell == "high sigma3 exact"
    scene = parse_scene(doc)
    for o in scene.objects:
        planner.prepare_scene(scene, o.id)
    expanded = []
    rr = Rearranger(planner)
    inner = rr._moves

    def moves(node, *args):
        expanded.append(rearrange._signature(node))
        return inner(node, *args)

    rr._moves = moves
    res = rr.plan(scene, seed=2, overrides={"time_budget": 60.0})
    assert res.outcome in (Outcome.NO_PLAN, Outcome.SUCCESS)
    mine = [k for k in expanded if k is not None]
    assert len(mine) >= 3 and len(mine) == len(set(mine)), mine


def test_after_a_move_the_open_hand_rises_clear_of_the_moved_objects_top(every_aperture):
    """A crackers box (20.8 cm tall) 4 cm in front of the bottle, known exactly, is moved aside. The hand
    then rises until its lowest point (the BarrettHand's palm, 1 cm above the table while pushing, not
    its fingers, 2 cm) is 4 cm above the box's top: the next approach starts clear of the box wherever
    it ended. It rose 4.5 cm short before, and every approach of the goal started in collision with the
    box's predicted samples (NO_PLAN)."""
    from pushgrasp_ros.robot.collision import CollisionScene

    planner = every_aperture
    x = 0.72 - 0.034 - 0.031 - 0.04
    objs = [dict(BOTTLE, id="bottle", pose=[0.72, 0.0, 0.0], sigma=[0.003, 0.003, 0.0]), dict(CRACKERS, id="front", pose=[x, 0.0, 0.0], sigma=[0.0, 0.0, 0.0])]
    scene = parse_scene({"objects": objs, "goal": "bottle", "samples": 30})
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    res = Rearranger(planner).plan(scene, seed=14, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    robot = planner.robot
    for move in res.actions[:-1]:
        assert move.object_id == "front" and move.stages[-1] == "retreat"
        q = robot.full_q_batch(move.trajectory.positions[-1:])[0]
        hx, hy = robot.tool_pose(q).translation[:2]
        # The box anywhere under the risen hand, at any yaw (and 4 mm taller: it is still clear).
        boxes = [Obstacle(f"box{k}", "box", dict(CRACKERS["dims"], z=CRACKERS["dims"]["z"] + 0.004), (hx + dx, hy + dy, yaw)) for k, (dx, dy, yaw) in enumerate(itertools.product((-0.08, 0.0, 0.08), (-0.08, 0.0, 0.08), (0.0, 0.8, 1.6)))]
        assert not CollisionScene(robot, scene.table, boxes, include_table=False).in_collision(q), move.kind


def test_a_moved_objects_samples_are_drawn_from_the_poses_its_move_predicted():
    """Two clusters of predicted poses 10 cm apart (a sweep's two frictions): the object's samples lie
    about them, spread by the floor, and none where their Gaussian's mean is, between them."""
    from pushgrasp_ros.scene import PARTICLE_SPREAD

    left, right = np.array([0.6, 0.05, 0.2]), np.array([0.6, -0.05, 1.4])
    after = PoseDistribution.of(np.array([left] * 6 + [right] * 6))
    scene = parse_scene({"objects": [dict(CAN, id="can", pose=[0.6, 0.0, 0.0]), dict(BOTTLE, id="bottle", pose=[0.8, 0.0, 0.0])], "goal": "bottle"})
    from pushgrasp_ros.planning.rearrange import moved

    can = moved(scene, "can", after).object("can")
    assert np.allclose(can.pose, after.mean) and np.allclose(can.covariance, after.covariance)
    s = can.sample_poses(2000, np.random.default_rng(3))
    d = np.minimum(np.linalg.norm(s[:, :2] - left[:2], axis=1), np.linalg.norm(s[:, :2] - right[:2], axis=1))
    assert d.max() < 5 * math.sqrt(2) * PARTICLE_SPREAD[0]
    assert 0.4 < np.mean(s[:, 1] > 0) < 0.6
    assert np.std(s[s[:, 1] > 0, 0]) == pytest.approx(PARTICLE_SPREAD[0], rel=0.15)
    # Its Gaussian would put a fifth of them within 3 cm of the mean, where none of its poses is.
    assert not np.any(np.linalg.norm(s[:, :2] - np.asarray(after.mean[:2]), axis=1) < 0.03)
    # The other objects and a scene read from a file keep drawing from their Gaussians.
    assert scene.object("can").particles is None


def test_a_turned_juice_box_swept_aside_frees_the_goal_against_where_the_sweep_leaves_it(every_aperture):
    """A juice box turned across the bottle's front, 2 cm from it, known exactly: no aperture carries it
    (5.8 cm across is too narrow), so it is swept aside. Its two frictions leave it in clusters whose
    Gaussian (4.7 cm across) filled the bottle's way; against samples drawn from the predicted poses
    themselves the bottle's push-grasp is found (NO_PLAN before)."""
    planner = every_aperture
    box = {"shape": "box", "dims": {"x": 0.039, "y": 0.058, "z": 0.113}}
    objs = [dict(BOTTLE, id="bottle", pose=[0.72, 0.0, 0.0], sigma=[0.003, 0.003, 0.0]), dict(box, id="front", pose=[0.72 - 0.034 - 0.029 - 0.02, 0.0, math.pi / 2], sigma=[0.0, 0.0, 0.0])]
    scene = parse_scene({"objects": objs, "goal": "bottle", "samples": 30})
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    res = Rearranger(planner).plan(scene, seed=32, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    assert [a.kind for a in res.actions][0] is ActionKind.SWEEP and res.actions[-1].object_id == "bottle"


def test_a_sugar_box_that_most_sweeps_tip_is_swept_by_one_that_does_not(every_aperture):
    """A sugar box (3.8 cm thin, 17.5 cm tall) known exactly, turned across a fuze bottle's front 1.5 cm from it:
    no aperture carries it, a push away leaves it in the bottle's way, and the sweeps that rank first meet it
    with a finger high enough to tip it.  Those that do not are checked first, so one is found (NO_PLAN
    when the tipping sweeps filled the full checks)."""
    from pushgrasp_ros.planning.sweep import SweepMechanics

    planner = every_aperture
    sugar = {"shape": "box", "dims": {"x": 0.038, "y": 0.089, "z": 0.175}}
    objs = [dict(FUZE, id="fuze", pose=[0.734, 0.116, -1.15], sigma=[0.003, 0.003, 0.02]), dict(sugar, id="sugar", pose=[0.632, 0.113, 1.505], sigma=[0.0, 0.0, 0.0])]
    scene = parse_scene({"objects": objs, "goal": "fuze", "samples": 30})
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    res = Rearranger(planner).plan(scene, seed=302, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    assert [(a.kind, a.object_id) for a in res.actions] == [(ActionKind.SWEEP, "sugar"), (ActionKind.PUSH_GRASP, "fuze")]
    sweeps = [t for t in res.tried if t["actions"] == ["sweep sugar"]]
    assert sweeps and SweepMechanics.TIPS not in sweeps[0]["message"], sweeps


def test_moves_whose_mechanics_fail_before_any_ik_do_not_use_up_the_full_checks(every_aperture):
    """A sugar box behind two juice bottles 3-5 cm from it.  The first candidates of each bottle's moves fail
    the checks that need no IK (a hold that leaves it short of the palm, a push away that leaves it in the
    box's way): they are screened out before their IK and not counted as full checks, so later
    candidates are checked and the bottles are moved (NO_PLAN when the screened ones used up the 12)."""
    planner = every_aperture
    sugar = {"shape": "box", "dims": {"x": 0.038, "y": 0.089, "z": 0.175}}
    objs = [dict(sugar, id="sugar", pose=[0.715, 0.162, -2.656], sigma=[0.003, 0.003, 0.02])]
    objs += [dict(BOTTLE, id="b0", pose=[0.603, 0.2, 2.368], sigma=[0.0, 0.0, 0.0]), dict(BOTTLE, id="b1", pose=[0.648, 0.286, 0.257], sigma=[0.0, 0.0, 0.0])]
    scene = parse_scene({"objects": objs, "goal": "sugar", "samples": 30})
    assert planner.plan(scene).outcome is Outcome.NO_PLAN
    res = Rearranger(planner).plan(scene, seed=315, overrides={"time_budget": 30.0})
    assert res.ok, res.message
    assert {a.object_id for a in res.actions[:-1]} == {"b0", "b1"} and res.actions[-1].object_id == "sugar"
    assert any("screened out before their IK" in t["message"] for t in res.tried), [t["message"] for t in res.tried]
    assert all(len(a.trajectory.times) > 1 for a in res.actions)


def test_a_box_is_not_carried_where_the_push_leaves_it_against_the_goal(every_aperture):
    """A Pop-Tarts box 2.5 cm in front of the bottle: a push-grasp of it at 0.22 m that pushes it 10 cm on
    leaves it pressed against the bottle in the hand (in MuJoCo both were thrown off the table, 10 trials
    of 10).  The hold rejects every push that leaves the box, or the box centred by the close, within
    5 mm of another object's samples; the carry found (with room for 200 full checks) leaves it clear."""
    planner = every_aperture
    poptarts = {"shape": "box", "dims": {"x": 0.093, "y": 0.097, "z": 0.141}}
    objs = [dict(BOTTLE, id="bottle", pose=[0.736, 0.019, 0.0], sigma=[0.005, 0.005, 0.034]), dict(poptarts, id="box", pose=[0.615, 0.038, 1.172], sigma=[0.005, 0.005, 0.034])]
    scene = parse_scene({"objects": objs, "goal": "bottle", "samples": 30})
    res = Rearranger(planner, RearrangeOptions(kinds=(ActionKind.PICK_AND_PLACE,), move_full_checks=200)).plan(scene, seed=0, overrides={"time_budget": 60.0})
    carries = [a for a in res.actions if a.kind is ActionKind.PICK_AND_PLACE]
    assert carries, res.message
    x, y, yaw = carries[0].push.goal_end  # the box's nominal pose where the push leaves it in the hand
    c, s = math.cos(yaw), math.sin(yaw)
    rel = np.array([[c, s], [-s, c]]) @ (np.array([0.736, 0.019]) - [x, y])  # the bottle's centre in the box's frame
    gap = np.linalg.norm(rel - np.clip(rel, [-0.0465, -0.0485], [0.0465, 0.0485])) - 0.034
    # Both at sigma 5 mm: their 30 samples each reach about 1 cm from their means, plus the 5 mm spacing.
    # (The 10 cm push of the code before left the box 1.6 cm from the bottle at their means.)
    assert gap > 0.025, (gap, carries[0].message)
