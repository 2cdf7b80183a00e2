"""vision_msgs input: our built interfaces hash as upstream's, and a Detection3DArray stream plans."""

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


def test_our_detection3darray_hashes_as_the_jazzy_release():
    import vision_msgs

    # The interface package the Python module was generated into: <prefix>/lib/python3.X/site-packages/vision_msgs.
    prefix = Path(vision_msgs.__file__).resolve().parents[4]
    desc = json.loads((prefix / "share" / "vision_msgs" / "msg" / "Detection3DArray.json").read_text())
    ours = {h["type_name"]: h["hash_string"] for h in desc["type_hashes"]}
    assert ours["vision_msgs/msg/Detection3DArray"] == UPSTREAM_DETECTION3DARRAY


def as_vision(scene, zero_covariance=True, classes=None, scores=None) -> Detection3DArray:
    """The scene's objects as a perception node would send them: no ids, a class and a score per hypothesis."""
    msg = Detection3DArray()
    msg.header.frame_id = "world"
    for k, o in enumerate(scene.objects):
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
