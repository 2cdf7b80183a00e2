"""The interface packages built here hash as upstream's (vision_msgs, control_msgs), and a Detection3DArray stream plans."""

import json
import math
import os
from pathlib import Path

import pytest
from geometry_msgs.msg import PoseWithCovariance
from live_node import call, serving
from pushgrasp_msgs.srv import PlanPushGrasp
from vision_msgs.msg import Detection3D, Detection3DArray, ObjectHypothesisWithPose

from pushgrasp_ros.ros.tools import publish_detections
from pushgrasp_ros.scene import load_scene

R = PlanPushGrasp.Response
DOMAIN = str(40 + (os.getpid() + 113) % 150)
#: RIHS01 of vision_msgs/msg/Detection3DArray, computed once with rosbags' ``hash_rihs01`` from the
#: .msg files of ros-perception/vision_msgs at tag 4.1.1 (vision_msgs/msg/, the Jazzy release) and
#: rosbags' ROS2_JAZZY store for std_msgs and geometry_msgs, not from our build.
UPSTREAM_DETECTION3DARRAY = "RIHS01_793f5eab9595ac1c0da07873cc859db42eae51f0ee76056db8562515d830e018"


#: RIHS01 of FollowJointTrajectory's goal, result and feedback, computed once the same way from
#: ros-controls/control_msgs at branch jazzy (5.8.0): control_msgs/action/FollowJointTrajectory.action
#: and msg/JointTolerance.msg, msg/JointComponentTolerance.msg, with rosbags' ROS2_JAZZY store.
UPSTREAM_FJT = {
    "control_msgs/action/FollowJointTrajectory_Goal": "RIHS01_8a9060704b269608f5a340934cc26e66869dd14bdac29e2e7fd9ec8b9882d205",
    "control_msgs/action/FollowJointTrajectory_Result": "RIHS01_8002e99ed2c14c6faa522f2a93c26d744c5982f254f9e98ff9c6f19789bdb220",
    "control_msgs/action/FollowJointTrajectory_Feedback": "RIHS01_3fd0aaecf71725121ae1ff7f01098a5e0da581e672be18a6b2c286cb43d96b49",
    "control_msgs/msg/JointTolerance": "RIHS01_c254f9cece0f3b733017b6990fd46d1326e25242d6b8844398c97d9a88e7d648",
}


def _hashes(module, rel: str) -> dict:
    """The type hashes rosidl wrote for an interface of ``module``'s package (``<prefix>/share/<pkg>/<rel>.json``;
    the Python module lives in ``<prefix>/lib/python3.X/site-packages/<pkg>``)."""
    prefix = Path(module.__file__).resolve().parents[4]
    desc = json.loads((prefix / "share" / module.__name__ / f"{rel}.json").read_text())
    return {h["type_name"]: h["hash_string"] for h in desc["type_hashes"]}


def test_our_detection3darray_hashes_as_the_jazzy_release():
    import vision_msgs

    assert _hashes(vision_msgs, "msg/Detection3DArray")["vision_msgs/msg/Detection3DArray"] == UPSTREAM_DETECTION3DARRAY


def test_our_follow_joint_trajectory_hashes_as_the_jazzy_branch():
    import control_msgs

    ours = _hashes(control_msgs, "action/FollowJointTrajectory")
    assert {k: ours.get(k) for k in UPSTREAM_FJT} == UPSTREAM_FJT


def as_vision(scene, zero_covariance=True, classes=None, scores=None) -> Detection3DArray:
    """The scene's objects as a perception node would send them: no ids, a class and a score per hypothesis."""
    msg = Detection3DArray()
    msg.header.frame_id = "world"
    for o in scene.objects:
        d = Detection3D()
        h = ObjectHypothesisWithPose()
        h.hypothesis.class_id = (classes or {}).get(o.id, o.id)
        h.hypothesis.score = (scores or {}).get(o.id, 0.9)
        pc = PoseWithCovariance()
        pc.pose.position.x, pc.pose.position.y = float(o.pose[0]), float(o.pose[1])
        pc.pose.position.z = scene.table.height + o.solid.height / 2
        pc.pose.orientation.z, pc.pose.orientation.w = math.sin(o.pose[2] / 2), math.cos(o.pose[2] / 2)
        if not zero_covariance:
            c = [0.0] * 36
            c[0] = c[7] = 1e-4
            c[35] = 0.01
            pc.covariance = c
        h.pose = pc
        low = ObjectHypothesisWithPose()
        low.hypothesis.class_id, low.hypothesis.score = "teapot", 0.05  # a weaker hypothesis, ignored
        d.results = [low, h]
        dims = o.solid.dims
        if o.solid.kind == "cylinder":
            d.bbox.size.x = d.bbox.size.y = 2 * dims["radius"]
        else:
            d.bbox.size.x, d.bbox.size.y = dims["x"], dims["y"]
        d.bbox.size.z = o.solid.height
        d.bbox.center = pc.pose
        msg.detections.append(d)
    return msg


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("vision")
    params = "    detection_timeout: 600.0\n    default_samples: 20\n    time_budget: 10.0\n    warm_catalog: false\n    min_score: 0.5\n"
    with serving(tmp, params, DOMAIN, "pushgrasp_vision_client") as node:
        yield node


def publish(node, msg):
    publish_detections(msg, topic="detections_3d", duration=1.0, rate=10.0, node=node)


def test_a_detection3darray_stream_with_zero_covariances_plans(live):
    scene = load_scene("config/scenes/default.yaml")
    # Classes as a detector names them: the bottle a catalog entry, the others unknown.
    publish(live.node, as_vision(scene, classes={"bottle": "juice_bottle", "poptarts": "box_thing", "fuze": "can_thing"}))
    res = call(live.node, live.client, goal_id="juice_bottle_0")
    assert res.status == R.SUCCESS, res.message
    log = live.log_path.read_text()
    assert "default_sigma" in log and "logged once" in log  # the prior, logged
    # The prior makes the goal uncertain: its push is longer than the exact pose needs (the default 0.01 m).
    assert res.push_grasp.capture_estimate > 0.9


def test_vision_detections_below_min_score_are_dropped_and_bad_numbers_are_named(live):
    scene = load_scene("config/scenes/default.yaml")
    publish(live.node, as_vision(scene, zero_covariance=False, scores={"bottle": 0.3}))
    res = call(live.node, live.client, goal_id="bottle_0")
    assert res.status == R.UNKNOWN_OBJECT and "poptarts_0" in res.message, res.message
    bad = as_vision(scene)
    bad.detections[0].results[1].pose.pose.position.z = float("nan")
    publish(live.node, bad)
    res = call(live.node, live.client, goal_id="bottle_0")
    assert res.status == R.INVALID_INPUT and "detections_3d" in res.message and "position.z is non-finite" in res.message, res.message
    assert live.proc.poll() is None
