"""The world-rooted robot description RViz and robot_state_publisher read."""

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from pushgrasp_ros.robot.config import RobotConfig
from pushgrasp_ros.robot.description import world_urdf
from pushgrasp_ros.robot.model import RobotModel


@pytest.mark.parametrize("base", [(-0.25, 0.0, 0.564, 0.0), (0.1, -0.3, 0.7, 2.5)])
def test_world_rooted_urdf_puts_the_tool_where_the_planner_has_it(base):
    config = dataclasses.replace(RobotConfig(), base=base)
    text = world_urdf(config, "table_frame")
    root = ET.fromstring(text.split("?>", 1)[1])
    joint = root.find("joint[@name='table_frame_to_wam_base']")
    assert joint.get("type") == "fixed" and joint.find("parent").get("link") == "table_frame"
    # Pinocchio reads it as a URDF whose universe is the world: the tool lands where RobotModel says.
    model = pin.buildModelFromXML(text, mimic=True)
    data = model.createData()
    robot = RobotModel(config)
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = robot.full_q(robot.random_arm_q(rng), 0.1)
        q_w = np.zeros(model.nq)
        for name in robot.joint_names:
            q_w[model.joints[model.getJointId(name)].idx_q] = q[robot.model.joints[robot.model.getJointId(name)].idx_q]
        pin.framesForwardKinematics(model, data, q_w)
        np.testing.assert_allclose(data.oMf[model.getFrameId(robot.config.tool_frame)].homogeneous, robot.tool_pose(q).homogeneous, atol=1e-9)


def test_bad_world_frame_names_are_refused():
    with pytest.raises(ValueError, match="non-empty word"):
        world_urdf(world_frame="")
    with pytest.raises(ValueError, match="already has a link"):
        world_urdf(world_frame="wam_base")


def test_a_urdf_rooted_in_its_own_world_link_is_mounted_under_ours():
    """example-robot-data's Z1 starts at a link named "world": that root becomes "z1_world", mounted
    under the node's world frame where the robot file puts the base."""
    from pushgrasp_ros.robot.config import load_robot_config

    config = load_robot_config(robot="z1")
    text = world_urdf(config, "world")
    root = ET.fromstring(text.split("?>", 1)[1])
    assert [link.get("name") for link in root.findall("link")].count("world") == 1
    joint = root.find("joint[@name='world_to_z1_world']")
    assert joint.find("parent").get("link") == "world" and joint.find("child").get("link") == "z1_world"
    model = pin.buildModelFromXML(text, mimic=True)
    data = model.createData()
    robot = RobotModel(config)
    q = robot.full_q(np.array(config.home_joints), 0.06)
    q_w = np.zeros(model.nq)
    for name in robot.joint_names:
        q_w[model.joints[model.getJointId(name)].idx_q] = q[robot.model.joints[robot.model.getJointId(name)].idx_q]
    pin.framesForwardKinematics(model, data, q_w)
    stator = data.oMf[model.getFrameId("gripperStator", pin.FrameType.BODY)]
    np.testing.assert_allclose(stator.homogeneous, robot.frame_pose(q, "gripperStator").homogeneous, atol=1e-9)
