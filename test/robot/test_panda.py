"""The Panda from example-robot-data: its description, its planar gripper against the URDF, a plan."""

import math

import numpy as np
import pinocchio as pin
import pytest

from pushgrasp_ros.config import ConfigError
from pushgrasp_ros.hand.parallel import EDGE_RADIUS
from pushgrasp_ros.robot.config import load_robot_config, robot_names
from pushgrasp_ros.robot.model import RobotModel

#: From panda.urdf: the rubber fingertip box of each finger (size y, z and its origin in the finger frame).
TIP_SIZE_Y, TIP_SIZE_Z, TIP_Y, TIP_Z = 15.2e-3, 18.5e-3, 7.58e-3, 45.25e-3


@pytest.fixture(scope="module")
def panda():
    return RobotModel(load_robot_config(robot="panda"))


def test_the_robots_and_a_clear_error_for_a_typo():
    assert {"wam_barrett", "panda"} <= set(robot_names())
    with pytest.raises(ConfigError, match="unknown robot 'pandaa'; robots: .*panda"):
        load_robot_config(robot="pandaa")


def test_panda_model_comes_from_example_robot_data(panda):
    assert "example-robot-data" in panda.urdf_path and panda.config.example_robot_data == "panda"
    assert panda.joint_names == (*(f"panda_joint{i}" for i in range(1, 8)), "panda_finger_joint1")
    assert panda.nq == 8  # the second finger is the first's mimic
    # Computed from the chain: the shoulder on joint 1's axis 0.333 m up, the flange joint
    # (joint 7) behind the palm: link 8's 0.107 m plus the hand's 0.066 m deep mesh.
    np.testing.assert_allclose(panda.shoulder, [0.0, 0.0, 0.333], atol=1e-12)
    assert panda.tool_to_wrist == pytest.approx(0.107 + 0.0660, abs=1e-3)
    # Reach: 0.316 + 0.0825 + |(-0.0825, 0.384)| + 0.088, the chain's rigid pieces.
    assert panda.arm_reach == pytest.approx(0.316 + 0.0825 + math.hypot(0.0825, 0.384) + 0.088, abs=1e-9)


def test_wam_geometry_from_the_chain_is_the_published_one():
    wam = RobotModel()
    np.testing.assert_allclose(wam.shoulder, [0.0, 0.0, 0.346], atol=1e-12)
    assert wam.tool_to_wrist == pytest.approx(0.0795 + 0.06, abs=1e-12)
    assert wam.arm_reach == math.hypot(0.55, 0.045) + math.hypot(0.30, 0.045)


def _urdf_tips(panda, q_finger):
    """The fingertip boxes' centres (tool frame) from Pinocchio's own placement of the URDF's shapes."""
    m = panda.model
    gm = pin.buildGeomFromUrdf(m, panda.urdf_path, pin.GeometryType.COLLISION, package_dirs=panda.config.package_dirs)
    d, gd = m.createData(), pin.GeometryData(gm)
    q = pin.neutral(m)
    q[panda.hand_q_idx[0]] = q_finger
    pin.framesForwardKinematics(m, d, q)
    pin.updateGeometryPlacements(m, d, gm, gd)
    X_T = d.oMf[panda.tool_id]
    tips = {}
    for i, go in enumerate(gm.geometryObjects):
        if go.name in ("panda_leftfinger_3", "panda_rightfinger_3"):
            assert np.allclose(go.geometry.halfSide * 2, [17.5e-3, TIP_SIZE_Y, TIP_SIZE_Z])
            tips[go.name.split("_")[1]] = X_T.actInv(gd.oMg[i]).translation
    return tips


@pytest.mark.parametrize("q_finger", [0.004, 0.02, 0.04])
def test_planar_hand_matches_the_urdf_fingertips(panda, q_finger):
    hand = panda.hand
    aperture = 2 * (q_finger + TIP_Y)  # the tip boxes' centre lines
    assert hand.joint_positions(aperture)[0] == pytest.approx(q_finger, abs=1e-12)
    assert hand.aperture_from_joints([q_finger]) == pytest.approx(aperture, abs=1e-12)
    tips = _urdf_tips(panda, q_finger)
    left, right = tips["leftfinger"], tips["rightfinger"]
    # Planar frame: x = tool z (the push), y = tool y (left).  The tips stand at +-(q + 7.58 mm).
    assert left[1] == pytest.approx(q_finger + TIP_Y, abs=1e-9) and right[1] == pytest.approx(-(q_finger + TIP_Y), abs=1e-9)
    ph = hand.planar(aperture)
    poly = ph.captured_polygon
    front = left[2] + TIP_SIZE_Z / 2
    # The captured polygon: palm front (x = 0, the tool frame is on it) to the fingertips' front, between their centre lines.
    assert poly[:, 0].max() == pytest.approx(front, abs=1e-9) and poly[:, 0].min() == pytest.approx(0.0, abs=1e-9)
    assert poly[:, 1].max() == pytest.approx(left[1], abs=1e-9) and poly[:, 1].min() == pytest.approx(right[1], abs=1e-9)
    # The capsules of each fingertip trace its box: every corner on the capsules' outer surface.
    for side, c in (("left", left), ("right", right)):
        caps = [k for k in ph.capsules if k.name.startswith(f"{side}_3_")]
        assert len(caps) == 4
        corners = [(c[2] + sz * TIP_SIZE_Z / 2, c[1] + sy * TIP_SIZE_Y / 2) for sz in (-1, 1) for sy in (-1, 1)]
        for x, y in corners:
            gaps = []
            for k in caps:
                p0, p1 = np.array(k.p0), np.array(k.p1)
                t = np.clip(np.dot([x, y] - p0, p1 - p0) / np.dot(p1 - p0, p1 - p0), 0, 1)
                gaps.append(np.hypot(*([x, y] - (p0 + t * (p1 - p0)))) - k.radius)
            # A rounded corner: the capsules' surface passes within radius (sqrt 2 - 1) of it.
            assert -1e-9 <= min(gaps) <= EDGE_RADIUS * (math.sqrt(2) - 1) + 1e-9
    # An object of the jaws' gap fits: apertures_for's rule.
    assert hand.finger_radius == pytest.approx(TIP_SIZE_Y / 2, abs=1e-9)


def test_aperture_range_is_the_urdf_stroke(panda):
    assert panda.hand.min_aperture == pytest.approx(2 * TIP_Y, abs=1e-9)
    assert panda.hand.max_aperture == pytest.approx(2 * (0.04 + TIP_Y), abs=1e-9)
    with pytest.raises(ValueError, match="outside the gripper's range"):
        panda.hand.check_aperture(0.12)


def test_a_panda_plan_for_a_lone_soup_can(panda, tmp_path):
    from pushgrasp_ros.planning.planner import Outcome, Planner
    from pushgrasp_ros.robot.collision import CollisionScene
    from pushgrasp_ros.scene import parse_scene

    planner = Planner(panda, cache_dir=tmp_path)
    doc = {
        "objects": [{"id": "soup", "shape": "cylinder", "dims": {"radius": 0.033, "height": 0.101}, "pose": [0.5, 0.1, 0.0], "sigma": [0.004, 0.004, 0.0]}],
        "goal": "soup",
        "samples": 20,
    }
    scene = parse_scene(doc)
    planner.prepare(scene.object("soup").spec)  # regions and IK seeds, outside the budget
    res = planner.plan(scene, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message
    traj = res.trajectory
    assert traj.joint_names == panda.joint_names
    assert res.push.aperture in panda.config.hand.apertures
    # IK: the push starts and ends where the plan says, palm at the push height, hand at the aperture.
    push_end = {name: b for name, _, b in traj.stages}["push"]
    q_end_push = traj.positions[np.searchsorted(traj.times, push_end - 1e-9)]
    X = panda.tool_pose(panda.full_q(q_end_push[:7], q_end_push[7:]))
    np.testing.assert_allclose(X.translation, res.push.hand_end[:3], atol=2e-3)
    assert X.translation[2] == pytest.approx(panda.config.table.height + panda.config.push_height, abs=2e-3)
    assert q_end_push[7] == pytest.approx(panda.hand.joint_positions(res.push.aperture)[0], abs=1e-9)
    # Collisions: no configuration of the trajectory touches the table (the goal is pushed: left out).
    table = CollisionScene(panda)
    assert not any(table.in_collision(panda.full_q(p[:7], p[7:])) for p in traj.positions[::5])
    assert res.capture_estimate > 0.8


def test_table1_for_the_panda(panda, tmp_path):
    from pushgrasp_ros.bench.table1 import run_table1
    from pushgrasp_ros.planning.planner import Planner

    out = run_table1(scenes_per_cell=1, seed=0, planner=Planner(panda, cache_dir=tmp_path), obstacles="exact", goal="tomato_soup_can")
    assert out["table"].startswith("Robot: panda, goal: tomato_soup_can") and out["targets"] == {}  # the paper's targets are the WAM's
    rows = out["rows"]
    assert len(rows) == 3 * 4 * 2 and {r["planner"] for r in rows} == {"TSR", "PG"}
    assert all(r["aperture"] in panda.config.hand.apertures for r in rows if r["status"] == "success")
    assert any(r["status"] == "success" for r in rows if r["planner"] == "PG")


def test_a_robot_file_with_a_typo_is_a_clear_usage_error(tmp_path):
    import subprocess
    import sys

    from pushgrasp_ros.robot.config import ROBOTS_DIR

    bad = tmp_path / "panda_typo.yaml"
    bad.write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("panda_joint7]", "panda_joint77]"))
    p = subprocess.run([sys.executable, "-m", "pushgrasp_ros.cli.main", "hand", "--robot-config", str(bad)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "no joint 'panda_joint77'" in p.stderr, p.stderr
    bad.write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("kind: parallel", "kind: suction"))
    p = subprocess.run([sys.executable, "-m", "pushgrasp_ros.cli.main", "hand", "--robot-config", str(bad)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "hand.kind must be barrett, parallel or jaw" in p.stderr, p.stderr


def test_grasp_margins_live_in_the_robot_file(tmp_path):
    """Each hand's margins are its robot file's; the WAM's are the values it always had; a bad one is named."""
    from pushgrasp_ros.robot.config import ROBOTS_DIR, GraspMargins

    wam, panda = load_robot_config(), load_robot_config(robot="panda")
    assert wam.grasp == GraspMargins(palm_clearance=0.005, centre_depth=0.010, capture_margin=0.010, settle_push=0.0)
    assert panda.grasp == GraspMargins(palm_clearance=0.002, centre_depth=0.008, capture_margin=0.010, settle_push=0.04, min_capture_estimate=0.93)
    m = RobotModel(panda)
    assert m.hand.capture_margin == 0.010 and m.hand.settle_push == 0.04 and m.hand.planar(0.095).capture_margin == 0.010
    bad = tmp_path / "panda_bad.yaml"
    bad.write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("centre_depth: 0.008", "centre_depth: -0.008"))
    with pytest.raises(ConfigError, match=r"grasp.centre_depth must be a distance in \[0, 0.05\] m"):
        load_robot_config(bad)
    bad.write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("min_capture_estimate: 0.93", "min_capture_estimate: 1.3"))
    with pytest.raises(ConfigError, match=r"grasp.min_capture_estimate must be a share in \[0, 1\]"):
        load_robot_config(bad)
    bad.write_text((ROBOTS_DIR / "panda.yaml").read_text().replace("settle_push: 0.04", "settle_pushh: 0.04"))
    with pytest.raises(ConfigError, match="unknown key.*'grasp': settle_pushh"):
        load_robot_config(bad)


def test_settle_push_lengthens_every_push_not_a_static_grasp(panda, tmp_path):
    """A region looked up through a hand with ``settle_push`` asks that much more push of every pose
    that enters the hand only after the hand meets it (the regions' arrays, and so their cache
    files, are the same); on a line whose object is in the hand on contact nothing changes."""
    import dataclasses

    from pushgrasp_ros.capture.store import RegionStore
    from pushgrasp_ros.catalog import load_catalog
    from pushgrasp_ros.robot.config import GraspMargins

    spec = load_catalog().by_name("tomato_soup_can").spec
    plain = RobotModel(dataclasses.replace(panda.config, grasp=GraspMargins(0.002, 0.008, 0.010, 0.0)))
    from pushgrasp_ros.config import load_capture_config

    bounds, grid = load_capture_config()
    r0 = RegionStore(bounds, grid, plain.hand, tmp_path).regions(spec, [0.095])[0.095]
    r1 = RegionStore(bounds, grid, panda.hand, tmp_path).regions(spec, [0.095])[0.095]  # loaded: the same file
    np.testing.assert_array_equal(r0.b, r1.b)
    x_ref, b, ok = r0.line_bounds_at(np.array([0.0, 0.03]), np.zeros(2))
    assert ok.all() and b[0] >= x_ref[0] and b[1] < x_ref[1]  # the centre line holds the can on contact, 3 cm off it does not
    poses = np.array([[0.2, 0.0, 0.0], [0.036, 0.0, 0.0], [0.2, 0.03, 0.0], [0.5, 0.03, 0.0]])
    d0, d1 = r0.min_push_distance(poses), r1.min_push_distance(poses)
    np.testing.assert_array_equal(d1[:2], d0[:2])
    assert d0[1] == 0.0  # in the hand where it stands: a static grasp
    np.testing.assert_allclose(d1[2:], d0[2:] + 0.04, atol=1e-12)


def test_the_pandas_static_grasp_holds_a_lone_soup_can(panda, tmp_path):
    """With the Panda's own margins the TSR baseline grasps a soup can whose pose is known: the
    can's centre 2 mm from the palm (plus the clearance table's) to 8 mm inside the fingertips."""
    from pushgrasp_ros.planning.planner import Outcome, Planner, PlannerKind
    from pushgrasp_ros.scene import parse_scene

    planner = Planner(panda, cache_dir=tmp_path)
    for k, (x, y) in enumerate([(0.5, 0.0), (0.55, 0.15), (0.45, -0.2)]):
        doc = {"objects": [{"id": "soup", "shape": "cylinder", "dims": {"radius": 0.033, "height": 0.101}, "pose": [x, y, 0.0], "sigma": [0.0, 0.0, 0.0]}], "goal": "soup", "samples": 1}
        scene = parse_scene(doc)
        planner.prepare(scene.object("soup").spec)
        res = planner.plan(scene, kind=PlannerKind.TSR, seed=k)
        assert res.outcome is Outcome.SUCCESS, res.message
        assert res.push.distance == 0.0
        # The can's centre in the hand: between the palm clearance and the centre depth.
        v = np.asarray(res.push.direction)
        depth = float(np.dot(np.array([x, y]) - np.asarray(res.push.hand_start[:2]), v))
        tip = float(panda.hand.planar(res.push.aperture).captured_polygon[:, 0].max())
        assert 0.033 + 0.002 <= depth <= tip - 0.008 + 1e-9


def test_the_pandas_fingertips_push_higher_than_its_palm(panda):
    from pushgrasp_ros.mechanics.topple import hand_front, push_heights

    # The palm's lower edge 3.2 cm below the tool (5.5 cm up): 2.3 cm; the fingertip pads' (flat
    # faces) lower edge, at the tool's height less half the pad's height (panda.urdf's TIP_SIZE_Z):
    # 4.6 cm, on either side.
    parts = panda.pusher_parts(0.095)
    _, height = hand_front(parts, 0.2, np.array([-0.05, 0.0, 0.05]))
    assert height == pytest.approx([panda.config.push_height - TIP_SIZE_Z / 2, 0.023, panda.config.push_height - TIP_SIZE_Z / 2], abs=1e-3)
    assert push_heights(parts, 0.2)[0] == pytest.approx(0.023, abs=1e-3)
    assert push_heights(parts, 0.03)[1] < 0.03  # a short object passes under the pads


def test_a_push_that_would_tip_the_goal_over_is_not_planned(panda, tmp_path):
    """A rod 5 cm across: the palm (2.3 cm up) pushes it without tipping it on a table of friction 0.6
    (0.6 * 0.023 < 0.025), a fingertip pad (4.6 cm up) tips it (0.6 * 0.046 > 0.025)."""
    from pushgrasp_ros.planning.planner import Outcome, Planner
    from pushgrasp_ros.scene import parse_scene

    planner = Planner(panda, cache_dir=tmp_path)

    def plan(radius, sigma, **overrides):
        rod = {"id": "rod", "shape": "cylinder", "dims": {"radius": radius, "height": 0.2}, "pose": [0.5, 0.1, 0.0], "sigma": [sigma, sigma, 0.0]}
        return planner.plan(parse_scene({"objects": [rod], "goal": "rod", "samples": 20}), seed=0, overrides=overrides)

    # Its samples within a few millimetres: every push meets it with the palm first.
    res = plan(0.025, 0.004)
    assert res.outcome is Outcome.SUCCESS, res.message
    assert "capturing lines left out" in res.message and "support_friction 0.6" in res.message
    # 2 cm of spread: some sample meets a fingertip first, wherever the hand goes.  On a table of
    # friction 0.3 (0.3 * 0.046 < 0.025) nothing tips it and it plans, as in the planar world (0).
    res = plan(0.025, 0.02)
    assert res.outcome is Outcome.NO_PLAN and "meets it first 0.046 m above the table along them" in res.message, res.message
    for mu in (0.3, 0.0):
        res = plan(0.025, 0.02, support_friction=mu)
        assert res.outcome is Outcome.SUCCESS and "left out" not in res.message, res.message
    # Thinner than even the palm's push allows (0.6 * 0.023 > 0.012): a clear answer that says why.
    res = plan(0.012, 0.004)
    assert res.outcome is Outcome.NO_PLAN, res.message
    assert res.message.startswith("goal 'rod' tips over under every push that captures it") and "(it is 0.024 m)" in res.message
