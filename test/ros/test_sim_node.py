"""The simulated robot closes the ROS loop: joint states and detections out, a trajectory in, an outcome out."""

import os
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from control_msgs.action import FollowJointTrajectory
from control_msgs.msg import JointTolerance
from live_node import stop_all
from pushgrasp_msgs.msg import DetectedObjectArray, ExecutionOutcome
from sensor_msgs.msg import JointState

from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.ros.tools import call_service
from pushgrasp_ros.scene import load_scene

DOMAIN = str(100 + os.getpid() % 90)
CLI = [sys.executable, "-m", "pushgrasp_ros.cli.main"]


def _spin_until(node, done, timeout: float, what: str):
    end = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < end, f"no {what} within {timeout} s"
        rclpy.spin_once(node, timeout_sec=0.1)


@pytest.fixture(params=[[]])
def loop(tmp_path, request):
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN)
    (tmp_path / "params.yaml").write_text("pushgrasp:\n  ros__parameters:\n    warm_catalog: false\n    time_budget: 20.0\n")
    logs = [open(tmp_path / n, "w") for n in ("sim.log", "node.log")]  # noqa: SIM115 - closed below
    procs = [
        subprocess.Popen([*CLI, "sim", "--seed", "3", *request.param], stdout=logs[0], stderr=subprocess.STDOUT, env=env),
        subprocess.Popen([*CLI, "serve", "--params", str(tmp_path / "params.yaml")], stdout=logs[1], stderr=subprocess.STDOUT, env=env),
    ]
    os.environ["ROS_DOMAIN_ID"] = DOMAIN
    rclpy.init()
    node = rclpy.create_node("pushgrasp_sim_test")
    try:
        yield node, procs, tmp_path
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop_all(procs, logs)


def _plan_once_detected(node, detections):
    """The node's answer for the bottle, asked again after each new detection set while it has none
    (its subscription matches on its own time)."""
    res = call_service("bottle", "", timeout=120, node=node)
    end = time.monotonic() + 60
    while res.status == res.NO_DETECTIONS and time.monotonic() < end:
        seen = len(detections)
        _spin_until(node, lambda seen=seen: len(detections) > seen, 30, "the next detection set")
        res = call_service("bottle", "", timeout=120, node=node)
    return res


def _listen(node) -> tuple[list, list, list]:
    """What the simulator publishes, collected: joint states, detection sets, execution outcomes."""
    states, detections, outcomes = [], [], []
    node.create_subscription(JointState, "joint_states", states.append, 50)
    node.create_subscription(DetectedObjectArray, "detections", detections.append, 10)
    node.create_subscription(ExecutionOutcome, "execution_outcome", outcomes.append, 10)
    return states, detections, outcomes


@pytest.mark.parametrize("loop", [["--exact-detections"]], indirect=True)
def test_sim_publishes_states_and_detections_and_executes_a_plan(loop):
    # Exact detections: every set the same, so the plan (seeded) and its execution repeat; with
    # noisy ones the node plans on whichever set it holds, and that plan fails now and then.
    node, procs, tmp = loop
    states, detections, outcomes = _listen(node)
    _spin_until(node, lambda: len(states) >= 20 and len(detections) >= 2, 120, "joint states and detections from the simulator")
    robot = RobotModel()
    assert list(states[-1].name) == list(robot.joint_names)
    np.testing.assert_allclose(states[-1].position[:7], robot.config.home_joints, atol=1e-3)
    scene = load_scene("config/scenes/default.yaml")
    # Exact detections: the same true pose every time, with the scene's covariance.
    d0, d1 = detections[-2].objects, detections[-1].objects
    assert [o.id for o in d0] == [o.id for o in scene.objects]
    assert d0[0].pose.pose.position.x == d1[0].pose.pose.position.x
    cov = np.array(d0[0].pose.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
    np.testing.assert_allclose(cov, scene.objects[0].covariance, atol=1e-12)
    # Plan through the node: it publishes the trajectory, the simulator executes it.
    res = _plan_once_detected(node, detections)
    assert res.status == res.SUCCESS, res.message
    _spin_until(node, lambda: outcomes, 240, "execution outcome")
    o = outcomes[0]
    assert o.reason in ("success", "not captured", "dropped on lift", "obstacle moved", "arm hit something", "tracking error"), o.reason
    assert o.success, f"the default scene's plan failed in the simulator: {o.reason}; " + (tmp / "sim.log").read_text()[-2000:]
    assert list(o.object_ids) == [ob.id for ob in scene.objects] and len(o.final_poses) == len(scene.objects)
    assert o.goal_rise > 0.05
    # While it executed, joint_states followed the simulated arm (it moved away from home).
    moved = max(np.max(np.abs(np.array(s.position[:7]) - robot.config.home_joints)) for s in states)
    assert moved > 0.1
    assert all(p.poll() is None for p in procs)


@pytest.mark.parametrize("loop", [["--exact-detections", "--scene", "config/scenes/blocked.yaml"]], indirect=True)
def test_sim_executes_a_rearrangement_action_by_action(loop):
    """A blocked goal: the node plans a sequence (planner rearrange), the simulator runs every action in turn."""
    node, procs, tmp = loop
    states, detections, outcomes = _listen(node)
    _spin_until(node, lambda: len(detections) >= 2, 120, "detections from the simulator")
    res = call_service("bottle", "rearrange", timeout=420, time_budget=300.0, node=node)  # generous: both cores may be busy
    end = time.monotonic() + 60
    while res.status == res.NO_DETECTIONS and time.monotonic() < end:
        seen = len(detections)
        _spin_until(node, lambda seen=seen: len(detections) > seen, 30, "the next detection set")
        res = call_service("bottle", "rearrange", timeout=420, time_budget=300.0, node=node)  # generous: both cores may be busy
    assert res.status == res.SUCCESS, res.message
    assert len(res.actions) >= 2
    _spin_until(node, lambda: outcomes, 600, "execution outcome of the sequence")
    o = outcomes[0]
    assert o.reason.endswith(f"({len(res.actions)} actions)"), o.reason
    assert o.success, f"the blocked scene's sequence failed in the simulator: {o.reason}; " + (tmp / "sim.log").read_text()[-2000:]
    assert o.goal_rise > 0.05
    assert all(p.poll() is None for p in procs)


def test_a_trajectory_of_other_joints_is_rejected_with_a_reason(loop):
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    node, _, _ = loop
    states, detections, outcomes = _listen(node)
    _spin_until(node, lambda: states and len(detections) >= 2, 120, "joint states and detections from the simulator")
    # Default detections: the true pose plus fresh noise from the covariance each time.
    assert detections[-2].objects[0].pose.pose.position.x != detections[-1].objects[0].pose.pose.position.x
    pub = node.create_publisher(JointTrajectory, "planned_trajectory", 10)
    _spin_until(node, lambda: pub.get_subscription_count() > 0, 60, "the simulator's trajectory subscription")
    bad = JointTrajectory(joint_names=["a", "b"], points=[JointTrajectoryPoint(positions=[0.0, 0.0]), JointTrajectoryPoint(positions=[1.0, 1.0])])
    pub.publish(bad)
    _spin_until(node, lambda: outcomes, 60, "an outcome for the bad trajectory")
    assert not outcomes[0].success and outcomes[0].reason.startswith("rejected")
    # The controller's action refuses the same at once, as ros2_control's joint trajectory controller does.
    client = _fjt_client(node)
    handle = _send(node, client, FollowJointTrajectory.Goal(trajectory=bad))
    assert not handle.accepted


def _fjt_client(node):
    from rclpy.action import ActionClient

    client = ActionClient(node, FollowJointTrajectory, "joint_trajectory_controller/follow_joint_trajectory")
    assert client.wait_for_server(timeout_sec=60.0), "no follow_joint_trajectory server within 60 s"
    return client


def _send(node, client, goal, feedback=None):
    fut = client.send_goal_async(goal, feedback_callback=feedback)
    _spin_until(node, fut.done, 60, "the goal's response")
    return fut.result()


@pytest.mark.parametrize("loop", [["--exact-detections"]], indirect=True)
def test_follow_joint_trajectory_executes_a_plan_and_aborts_off_its_path(loop):
    """A plan sent to the simulator's controller action: executed with feedback, SUCCESSFUL; the same
    plan with a path tolerance no servo can keep aborts PATH_TOLERANCE_VIOLATED naming the joint."""
    from action_msgs.msg import GoalStatus

    node, procs, tmp = loop
    states, detections, outcomes = _listen(node)
    _spin_until(node, lambda: len(detections) >= 2, 120, "detections from the simulator")
    res = _plan_once_detected(node, detections)
    assert res.status == res.SUCCESS, res.message
    _spin_until(node, lambda: outcomes, 240, "the outcome of the published trajectory")  # the topic's execution first
    client = _fjt_client(node)
    fb = []
    res.trajectory.header.stamp.sec = res.trajectory.header.stamp.nanosec = 0  # start on arrival, not at planning time
    handle = _send(node, client, FollowJointTrajectory.Goal(trajectory=res.trajectory), feedback=lambda m: fb.append(m.feedback))
    assert handle.accepted
    done = handle.get_result_async()
    _spin_until(node, done.done, 240, "the controller's result")
    r = done.result()
    assert r.status == GoalStatus.STATUS_SUCCEEDED and r.result.error_code == r.result.SUCCESSFUL, r.result.error_string
    assert fb and list(fb[-1].joint_names) == list(RobotModel().joint_names)
    last = fb[-1]
    np.testing.assert_allclose(np.array(last.desired.positions) - np.array(last.actual.positions), last.error.positions, atol=1e-9)
    tol = JointTolerance(name="wam_j2", position=1e-6)
    handle = _send(node, client, FollowJointTrajectory.Goal(trajectory=res.trajectory, path_tolerance=[tol]))
    assert handle.accepted
    done = handle.get_result_async()
    _spin_until(node, done.done, 240, "the controller's result")
    r = done.result()
    assert r.status == GoalStatus.STATUS_ABORTED and r.result.error_code == r.result.PATH_TOLERANCE_VIOLATED
    assert "wam_j2" in r.result.error_string and "path tolerance 1e-06" in r.result.error_string, r.result.error_string
    assert all(p.poll() is None for p in procs)


def test_the_panda_loop_plans_and_executes_in_its_own_world(tmp_path):
    """`pushgrasp sim --robot panda` (its MuJoCo world from the Panda's URDF) beside a planning
    node with robot: panda: the plan comes back executed, the bottle lifted."""
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN)
    (tmp_path / "params.yaml").write_text("pushgrasp:\n  ros__parameters:\n    warm_catalog: false\n    time_budget: 20.0\n    robot: panda\n")
    logs = [open(tmp_path / n, "w") for n in ("sim.log", "node.log")]  # noqa: SIM115 - closed below
    procs = [
        subprocess.Popen([*CLI, "sim", "--robot", "panda", "--seed", "1", "--exact-detections", "--scene", "config/scenes/panda.yaml"], stdout=logs[0], stderr=subprocess.STDOUT, env=env),
        subprocess.Popen([*CLI, "serve", "--params", str(tmp_path / "params.yaml")], stdout=logs[1], stderr=subprocess.STDOUT, env=env),
    ]  # fmt: skip
    os.environ["ROS_DOMAIN_ID"] = DOMAIN
    rclpy.init()
    node = rclpy.create_node("pushgrasp_sim_panda_test")
    try:
        states, detections, outcomes = _listen(node)
        _spin_until(node, lambda: len(states) >= 5 and len(detections) >= 1, 120, "joint states and detections from the Panda's simulator")
        from pushgrasp_ros.robot.config import load_robot_config

        panda = RobotModel(load_robot_config(robot="panda"))
        assert list(states[-1].name) == list(panda.joint_names)
        res = _plan_once_detected(node, detections)
        assert res.status == res.SUCCESS, res.message
        _spin_until(node, lambda: outcomes, 240, "execution outcome")
        assert outcomes[0].success and outcomes[0].goal_rise > 0.05, f"{outcomes[0].reason}; " + (tmp_path / "sim.log").read_text()[-2000:]
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop_all(procs, logs)
