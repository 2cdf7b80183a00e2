"""The planning action as a client meets it: a real `pushgrasp serve` process, feedback, cancel, one goal at a time."""

import os
import time

import pytest
import rclpy
from action_msgs.msg import GoalStatus
from live_node import call, serving
from pushgrasp_msgs.action import PlanPushGrasp as PlanAction
from pushgrasp_msgs.srv import PlanPushGrasp
from rclpy.action import ActionClient

from pushgrasp_ros.ros.tools import publish_detections, scene_to_detections
from pushgrasp_ros.scene import load_scene

R = PlanAction.Result
DOMAIN = str(40 + (os.getpid() + 77) % 150)


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("action")
    params = "    detection_timeout: 600.0\n    default_samples: 20\n    time_budget: 5.0\n    warm_catalog: false\n"
    with serving(tmp, params, DOMAIN, "pushgrasp_action_client") as node:
        client = ActionClient(node.node, PlanAction, "plan_push_grasp")
        assert client.wait_for_server(timeout_sec=60.0), "no action server within 60 s"
        yield node, client


def spin_until(node, fut, timeout: float):
    end = time.monotonic() + timeout
    while not fut.done() and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    assert fut.done(), f"nothing within {timeout} s"
    return fut.result()


def send(node, client, feedback=None, timeout=60.0, **goal):
    handle = spin_until(node, client.send_goal_async(PlanAction.Goal(**goal), feedback_callback=feedback), timeout)
    return handle


def detections(node, scene: str):
    publish_detections(scene_to_detections(load_scene(scene)), duration=1.0, rate=10.0, node=node)


def test_a_goal_succeeds_with_feedback_and_the_services_answer(live):
    live_node, client = live
    node = live_node.node
    detections(node, "config/scenes/default.yaml")
    fb = []
    handle = send(node, client, feedback=lambda m: fb.append(m.feedback), goal_id="bottle", samples=60)
    assert handle.accepted
    done = spin_until(node, handle.get_result_async(), 60.0)
    assert done.status == GoalStatus.STATUS_SUCCEEDED
    res = done.result
    assert res.status == R.SUCCESS and res.trajectory.points and len(res.actions) == 1, res.message
    # The same answer as the service gives (the planner's samples and seed are the request's).
    srv = call(node, live_node.client, goal_id="bottle", samples=60)
    assert srv.status == PlanPushGrasp.Response.SUCCESS and srv.push_grasp.distance == pytest.approx(res.push_grasp.distance)
    assert fb, "no feedback"
    stages = {f.stage for f in fb}
    assert stages <= {"regions", "search", "ik", "push_path", "push_sweep", "close", "lift", "approach", "timing", "risk"}, stages
    elapsed = [f.elapsed for f in fb]
    assert elapsed == sorted(elapsed) and 0.0 <= elapsed[0] <= res.planning_time + 0.5
    assert max(f.candidates_checked for f in fb) >= 1


def test_failures_abort_with_the_status_and_the_reason(live):
    live_node, client = live
    node = live_node.node
    detections(node, "config/scenes/default.yaml")
    handle = send(node, client, goal_id="teapot")
    done = spin_until(node, handle.get_result_async(), 30.0)
    assert done.status == GoalStatus.STATUS_ABORTED
    assert done.result.status == R.UNKNOWN_OBJECT and "'teapot'" in done.result.message


def test_a_cancel_stops_the_plan_and_one_goal_plans_at_a_time(live):
    """A long rearrangement: a second goal is rejected, a service call is BUSY, a cancel ends it CANCELED."""
    live_node, client = live
    node = live_node.node
    detections(node, "config/scenes/blocked.yaml")
    fb = []
    handle = send(node, client, feedback=lambda m: fb.append(m.feedback), goal_id="bottle", planner="rearrange", samples=200, time_budget=120.0)
    assert handle.accepted
    end = time.monotonic() + 60
    while not fb and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    assert fb, "no feedback within 60 s"
    second = send(node, client, goal_id="bottle")
    assert not second.accepted  # one plan at a time: rejected at once
    busy = call(node, live_node.client, goal_id="bottle")
    assert busy.status == PlanPushGrasp.Response.BUSY and "one plan at a time" in busy.message
    cancel = spin_until(node, handle.cancel_goal_async(), 10.0)
    assert cancel.goals_canceling, "the cancel was not accepted"
    done = spin_until(node, handle.get_result_async(), 20.0)  # generous: the 0.1 s is `bench service`'s
    assert done.status == GoalStatus.STATUS_CANCELED
    assert done.result.status == R.CANCELED and "cancelled" in done.result.message and done.result.planning_time < 120.0
    # Nothing is stuck: the next goal plans.
    detections(node, "config/scenes/default.yaml")
    again = send(node, client, goal_id="bottle")
    assert again.accepted
    assert spin_until(node, again.get_result_async(), 60.0).status == GoalStatus.STATUS_SUCCEEDED
    assert live_node.proc.poll() is None
