"""The node with ``robot: panda``: a real `pushgrasp serve` process planning for the Panda over ROS."""

import os
import time

import numpy as np
import pytest
import rclpy
from live_node import call, serving
from pushgrasp_msgs.srv import PlanPushGrasp

from pushgrasp_ros.robot.config import load_robot_config
from pushgrasp_ros.robot.description import world_urdf
from pushgrasp_ros.ros.tools import publish_detections, scene_to_detections
from pushgrasp_ros.scene import parse_scene

R = PlanPushGrasp.Response
DOMAIN = str(20 + os.getpid() % 20)

SOUP = {"id": "tomato_soup_can", "shape": "cylinder", "dims": {"radius": 0.033, "height": 0.101}, "pose": [0.5, 0.1, 0.0], "sigma": [0.004, 0.004, 0.0]}


@pytest.fixture(scope="module")
def panda_node(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("panda-node")
    params = f"    robot: panda\n    detection_timeout: 60.0\n    time_budget: 20.0\n    warm_catalog: false\n    view_dir: {tmp / 'views'}\n"
    with serving(tmp, params, DOMAIN, "pushgrasp_panda_client", PUSHGRASP_CACHE_DIR=str(tmp / "cache")) as live:
        yield live, tmp


def test_panda_node_describes_and_plans_for_the_panda(panda_node):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    live, tmp = panda_node
    node, client = live.node, live.client
    got = []
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(String, "robot_description", lambda m: got.append(m.data), qos)
    deadline = time.monotonic() + 30.0
    while not got and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.2)
    config = load_robot_config(robot="panda")
    assert got and got[0] == world_urdf(config, "world") and "panda_link0" in got[0]

    scene = parse_scene({"objects": [SOUP], "goal": "tomato_soup_can"})
    publish_detections(scene_to_detections(scene), duration=1.0, rate=10.0, node=node)
    res = call(node, client, timeout=120.0, goal_id="tomato_soup_can")
    if res.status == R.NO_DETECTIONS:  # the detections reached us before the node's subscription matched
        publish_detections(scene_to_detections(scene), duration=1.0, rate=10.0, node=node)
        res = call(node, client, timeout=120.0, goal_id="tomato_soup_can")
    assert res.status == R.SUCCESS, res.message
    names = list(res.trajectory.joint_names)
    assert names == [*(f"panda_joint{i}" for i in range(1, 8)), "panda_finger_joint1"]
    q = np.array([p.positions for p in res.trajectory.points])
    assert np.all(q[:, 7] >= 0.0) and np.all(q[:, 7] <= 0.04 + 1e-9)  # the finger joint within its stroke
    assert res.push_grasp.aperture in config.hand.apertures
    # The 3-D page of the plan draws the Panda (its mesh files), written after the answer.
    end = time.monotonic() + 60
    pages = []
    while not pages and time.monotonic() < end:
        pages = sorted((tmp / "views").glob("plan-*.html"))
        rclpy.spin_once(node, timeout_sec=0.1)
    assert pages, "no 3-D page within 60 s"
