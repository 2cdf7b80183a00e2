"""The URDF against the published DH table and against the planar hand."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pushgrasp_ros.hand.barrett import planar_hand
from pushgrasp_ros.robot.model import ARM_JOINTS, RobotModel

DH = [  # a, alpha, d (Barrett WAM manual, Table 5)
    (0.0, -math.pi / 2, 0.0),
    (0.0, math.pi / 2, 0.0),
    (0.045, -math.pi / 2, 0.55),
    (-0.045, math.pi / 2, 0.0),
    (0.0, -math.pi / 2, 0.30),
    (0.0, math.pi / 2, 0.0),
    (0.0, 0.0, 0.06),
]


def dh_tool_plate(q):
    """Independent standard-DH product: base -> tool plate."""
    T = np.eye(4)
    T[2, 3] = 0.346  # shoulder above the base bottom
    for (a, alpha, d), th in zip(DH, q, strict=True):
        ct, st, ca, sa = math.cos(th), math.sin(th), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    return T


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


def test_fk_matches_dh(robot):
    rng = np.random.default_rng(0)
    qs = [np.zeros(7), np.array([0.5, -0.3, 0.2, 1.0, -0.4, 0.7, 0.1])] + [robot.random_arm_q(rng) for _ in range(5)]
    for q in qs:
        X = robot.X_BW * robot.frame_pose(robot.full_q(q, 0.2), "wam_tool_plate")
        np.testing.assert_allclose(X.homogeneous, dh_tool_plate(q), atol=1e-9)
    # Zero pose: the arm straight up, tool plate 0.91 m above the shoulder.
    X0 = robot.X_BW * robot.frame_pose(robot.full_q(np.zeros(7)), "wam_tool_plate")
    np.testing.assert_allclose(X0.translation, [0, 0, 0.346 + 0.91], atol=1e-12)


def test_limits_and_mimic_coupling(robot):
    np.testing.assert_allclose(robot.limits.lower, [-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0])
    np.testing.assert_allclose(robot.limits.upper, [2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0])
    np.testing.assert_allclose(robot.limits.velocity, [0.75, 0.75, 2.0, 2.0, 2.5, 2.5, 2.5])
    root = ET.parse(robot.urdf_path).getroot()
    mimic = {j.get("name"): j.find("mimic") for j in root.iter("joint") if j.find("mimic") is not None}
    for f in ("f1", "f2", "f3"):
        m = mimic[f"bh_{f}_distal"]
        assert m.get("joint") == f"bh_{f}_proximal"
        assert float(m.get("multiplier")) == pytest.approx(robot.hand.coupling)
    assert mimic["bh_f2_spread"].get("joint") == "bh_f1_spread"
    assert robot.joint_names[:7] == ARM_JOINTS


@pytest.mark.parametrize("aperture", [0.08, 0.15, 0.2, 0.28])
def test_urdf_fingers_match_the_planar_hand(robot, aperture):
    """One source of truth: FK of the URDF fingertips = the mechanics' planar hand."""
    q = robot.full_q(np.zeros(7), aperture)
    X_WT = robot.tool_pose(q)
    ph = {c.name: c for c in planar_hand(aperture, robot.hand).capsules}
    for finger, side in (("f3", "left"), ("f1", "right"), ("f2", "right")):
        X = robot.frame_pose(q, f"bh_{finger}_distal_link")
        tip_world = X.act(np.array([0.0, robot.hand.distal_length - robot.hand.finger_radius, 0.0]))
        knuckle_world = X.translation
        tip_T = X_WT.actInv(tip_world)
        knuckle_T = X_WT.actInv(knuckle_world)
        # planar (x_H, y_H) = (z_T, y_T)
        np.testing.assert_allclose([tip_T[2], tip_T[1]], ph[f"{side}_distal"].p1, atol=1e-9)
        np.testing.assert_allclose([knuckle_T[2], knuckle_T[1]], ph[f"{side}_distal"].p0, atol=1e-9)
    # Spread 0: F1 and F2 stack along tool x, 0.05 m apart.
    f1 = X_WT.actInv(robot.frame_pose(q, "bh_f1_distal_link").translation)
    f2 = X_WT.actInv(robot.frame_pose(q, "bh_f2_distal_link").translation)
    assert f2[0] - f1[0] == pytest.approx(0.05)


def test_robot_config_rejects_bad_values(tmp_path):
    from pushgrasp_ros.config import ConfigError
    from pushgrasp_ros.robot.config import load_robot_config

    cfg = load_robot_config()
    assert cfg.base == (-0.25, 0.0, 0.564, 0.0) and cfg.table.height == 0.74
    bad = tmp_path / "r.yaml"
    bad.write_text("robot: {base: [0, 0, 0]}\n")
    with pytest.raises(ConfigError, match="robot.base must have 4 values"):
        load_robot_config(bad)
    bad.write_text("robot: {home: [0]}\n")
    with pytest.raises(ConfigError, match="unknown key"):
        load_robot_config(bad)
    bad.write_text("table: {size: [1.0, -1.0]}\n")
    with pytest.raises(ConfigError, match="table.size"):
        load_robot_config(bad)


def test_where_the_barretthand_pushes_from(robot):
    """The palm (a disc of r 4.45 cm about the tool, 5.5 cm up) pushes from 1 cm at its centre; F1
    above F2 push together from F2, a round finger whose axis is 2.5 cm below the tool's, F3 alone
    from its own axis at the tool's height (less what lies within 1 mm of a round front)."""
    from pushgrasp_ros.mechanics.topple import hand_front, push_heights

    parts = robot.pusher_parts(0.22)
    front, height = hand_front(parts, 0.2, np.array([-0.07, 0.0, 0.07]))  # F1/F2's side, the palm, F3's side
    assert height[1] == pytest.approx(0.0105, abs=5e-4)
    assert 0.025 <= height[0] <= 0.030 and 0.050 <= height[2] <= 0.055, height
    assert front[0] > front[1] and front[2] > front[1]  # the fingers reach ahead of the palm
    # An object 4 cm tall passes under F3 (and F1): only F2 and the palm meet it, below its top.
    front, height = hand_front(parts, 0.04, np.array([-0.07, 0.0, 0.07]))
    assert np.isfinite(front[:2]).all() and front[2] == -np.inf
    assert push_heights(parts, 0.04)[1] < 0.04
