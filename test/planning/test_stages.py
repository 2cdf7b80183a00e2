"""Every stage of a plan is checked: closing, joint limits, clearance, and the collision estimate."""

from dataclasses import replace

import numpy as np
import pytest

from pushgrasp_ros.bench.table1 import run_table1
from pushgrasp_ros.mechanics.contacts import HandContactModel
from pushgrasp_ros.planning.planner import Outcome, Planner, PlannerOptions
from pushgrasp_ros.planning.risk import CollisionRisk, densify
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.scene import parse_scene

BOTTLE = {"shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}}
CAN = {"shape": "cylinder", "dims": {"radius": 0.033, "height": 0.12}}
CLOSING = "closing fingers hit an obstacle sample or the table"
RISK = "collision estimate above max_collision_risk"


@pytest.fixture(scope="module")
def planner():
    return Planner(options=replace(PlannerOptions(), apertures=(0.26, 0.22, 0.18), time_budget=5.0))


def around(gap: float, angles_deg, sigma=(0.0, 0.0, 0.0), goal_sigma=(0.005, 0.005, 0.0), samples=30):
    """The bottle at (0.6, 0) with a can ``gap`` m away (surface to surface) at each angle."""
    d = BOTTLE["dims"]["radius"] + CAN["dims"]["radius"] + gap
    objs = [dict(BOTTLE, id="bottle", pose=[0.6, 0.0, 0.0], sigma=list(goal_sigma))]
    for k, a in enumerate(np.radians(angles_deg)):
        objs.append(dict(CAN, id=f"can{k}", pose=[0.6 + d * np.cos(a), d * np.sin(a), 0.0], sigma=list(sigma)))
    return parse_scene({"objects": objs, "goal": "bottle", "samples": samples})


def stage(result, name):
    (start, end) = next((a, b) for n, a, b in result.trajectory.stages if n == name)
    sel = (result.trajectory.times >= start - 1e-9) & (result.trajectory.times <= end + 1e-9)
    return result.trajectory.positions[sel]


def test_closing_between_two_close_cans_is_checked(planner):
    s = around(0.04, (60, 270))
    res = planner.plan(s, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message
    # Earlier candidates closed their fingers into a can sample: each was rejected under its own count.
    assert res.rejects.get(CLOSING, 0) >= 1, res.rejects
    # Independently: the close stage misses every can at its mean pose and at every planning sample.
    robot = planner.robot
    cans = [Obstacle(f"{o.id}#{k}", o.shape, dict(o.dims), tuple(map(float, p))) for o in s.objects if o.id != "bottle" for k, p in enumerate([o.pose, *res.samples[o.id]])]
    cs = CollisionScene(robot, s.table, cans)
    Q = densify(np.array([robot.full_q(p[:7], p[7:]) for p in stage(res, "close")]), 0.005)
    assert not np.any(cs.in_collision_batch(Q))


def test_every_point_of_every_table1_trajectory_is_within_the_urdf_limits(planner):
    m, robot = planner.robot.model, planner.robot
    idx = np.concatenate([robot.arm_q_idx, robot.hand_q_idx])
    lo, hi, vmax = m.lowerPositionLimit[idx], m.upperPositionLimit[idx], m.velocityLimit[idx]
    worst = {"position": -np.inf, "velocity": -np.inf, "plans": 0}

    def check(_scene, res):
        if res.trajectory is None:
            return
        q, v = res.trajectory.positions, res.trajectory.velocities
        worst["position"] = max(worst["position"], float(np.max(np.maximum(q - hi, lo - q))))
        worst["velocity"] = max(worst["velocity"], float(np.max(np.abs(v) - vmax)))
        worst["plans"] += 1

    run_table1(scenes_per_cell=10, seed=0, planner=planner, obstacles="exact", on_result=check)
    assert worst["plans"] >= 100
    assert worst["position"] <= 0.0 and worst["velocity"] <= 0.0, worst


def test_static_grasp_keeps_its_clearance_from_every_sample(planner):
    s = parse_scene({"objects": [dict(BOTTLE, id="bottle", pose=[0.6, 0.0, 0.0], sigma=[0.005, 0.005, 0.0])], "goal": "bottle", "samples": 30})
    static_first = Planner(options=replace(planner.options, min_push=0.0), store=planner.store)  # the paper's order
    res = static_first.plan(s, seed=0)
    assert res.outcome is Outcome.SUCCESS and res.push.distance == 0.0, res.message
    p, clearance = res.push, planner.options.clearance
    v = np.array(p.direction)
    rel = res.samples["bottle"][:, :2] - np.array(p.hand_start[:2])
    poses = np.column_stack([rel @ v, rel @ np.array([-v[1], v[0]]), res.samples["bottle"][:, 2]])
    contact = HandContactModel(*res.region.planar_hand.segments(), res.region.object.footprint())
    assert min(contact.min_gap(q) for q in poses) >= clearance - 1e-6
    assert res.start_overlap is not None and res.start_overlap < 0.05


def test_collision_estimate_matches_a_brute_force_check(planner):
    s = around(0.15, (90,), sigma=(0.02, 0.02, 0.3), samples=10)
    res = Planner(options=replace(planner.options, max_collision_risk=1.0), store=planner.store).plan(s, seed=0)
    assert res.ok, res.message
    robot = planner.robot
    can = s.object("can0")
    draws = can.sample_poses(80, np.random.default_rng(4))
    risk = CollisionRisk(robot, s.table, [(can.obstacle(), draws)])
    Q = np.array([robot.full_q(p[:7], p[7:]) for p in res.trajectory.positions])
    hits = risk.hits(Q)
    dense = densify(Q, risk.resolution)
    brute = [bool(np.any(CollisionScene(robot, s.table, [Obstacle("can", can.shape, dict(can.dims), tuple(map(float, d)))]).in_collision_batch(dense))) for d in draws]
    assert hits.tolist() == brute
    assert 0 < hits.sum() < len(draws)  # the scene exercises both outcomes


def test_a_moved_objects_contacts_with_fresh_draws_count_in_its_collision_estimate(planner):
    """A move's estimate counts the draws where the moved object, on its way or where it ends, meets
    another object: a can that ends 6 cm from another can's draws at x = 0.5 (radii 3.3 cm) meets them,
    draws 20 cm away do not; each draw takes run j % r; a skipped (nudged) object never counts."""
    from pushgrasp_ros.shapes import shape_of

    can = shape_of(CAN["shape"], CAN["dims"])
    draws = np.array([[0.5, 0.0, 0.0] if j % 4 == 0 else [0.5, 0.2, 0.0] for j in range(40)])
    risk = CollisionRisk(planner.robot, planner.robot.config.table, [(Obstacle("other", CAN["shape"], dict(CAN["dims"]), (0.5, 0.1, 0.0)), draws)])
    near = np.array([[[0.3, 0.0, 0.0], [0.56, 0.0, 0.0]]])  # its way, then its end 6 cm from the near draws
    far = np.array([[[0.3, 0.0, 0.0], [0.3, 0.0, 0.0]]])
    assert risk.object_hits(can, near).tolist() == [j % 4 == 0 for j in range(40)]
    assert risk.object_hits(can, far).sum() == 0
    # Two runs: draw j takes run j % 2, so the near run meets the near draws of even j only (every 4th).
    assert risk.object_hits(can, np.concatenate([near, far])).tolist() == [j % 4 == 0 for j in range(40)]
    assert risk.object_hits(can, np.concatenate([far, near])).sum() == 0
    assert risk.object_hits(can, near, skip=("other",)).sum() == 0
    # The estimate of a move: the robot's draws or the object's (the robot at home touches neither).
    home = planner.robot.full_q(np.asarray(planner.robot.config.home_joints))[None]
    assert risk.estimate(home) == 0.0
    assert risk.estimate(home, moved=(can, near, ())) == pytest.approx(0.25)


def test_max_collision_risk_changes_the_chosen_plan(planner):
    s = around(0.083, (90,), sigma=(0.02, 0.02, 0.0), samples=10)  # the can 0.15 m from the bottle, 2 cm uncertain
    risky = Planner(options=replace(planner.options, max_collision_risk=1.0), store=planner.store).plan(s, seed=0)
    safe = planner.plan(s, seed=0)
    assert risky.ok and safe.ok, (risky.message, safe.message)
    assert risky.collision_estimate > 0.05
    assert safe.collision_estimate <= 0.05 and safe.rejects.get(RISK, 0) >= 1
    assert safe.push.direction != risky.push.direction or safe.push.aperture != risky.push.aperture
    doc = safe.to_json()
    assert doc["collision_estimate"] == safe.collision_estimate and doc["rejects"][RISK] >= 1


def test_min_push_turns_a_static_grasp_into_a_push(planner):
    # The default planner pushes at least min_push where it can: the same candidate, its hand
    # start and capture unchanged, the push long enough to centre the goal against the palm.
    s = parse_scene({"objects": [dict(BOTTLE, id="bottle", pose=[0.6, 0.0, 0.0], sigma=[0.005, 0.005, 0.0])], "goal": "bottle", "samples": 30})
    assert planner.options.min_push == 0.05
    pushed = planner.plan(s, seed=0)
    static = Planner(options=replace(planner.options, min_push=0.0), store=planner.store).plan(s, seed=0)
    assert pushed.ok and static.ok
    assert static.push.distance == 0.0 and pushed.push.distance == pytest.approx(0.05, abs=1e-9)
    assert pushed.push.hand_start == static.push.hand_start and pushed.capture_estimate >= static.capture_estimate
    assert pushed.trajectory.duration > static.trajectory.duration
