"""The node as a user meets it: a real `pushgrasp serve` process, called over ROS with bounded waits."""

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from live_node import call, serving
from pushgrasp_msgs.srv import PlanPushGrasp
from sensor_msgs.msg import JointState

from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.ros.tools import publish_detections, scene_to_detections
from pushgrasp_ros.scene import load_scene

R = PlanPushGrasp.Response
DOMAIN = str(40 + os.getpid() % 150)  # keep test graphs apart
VIEWS = {}  # the node's view_dir


@pytest.fixture(scope="module")
def node_process(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("node")
    VIEWS["dir"] = tmp / "views"
    params = f"    detection_timeout: 30.0\n    default_samples: 20\n    time_budget: 5.0\n    warm_catalog: false\n    view_dir: {tmp / 'views'}\n"
    with serving(tmp, params, DOMAIN, "pushgrasp_test_client") as live:
        yield live.node, live.client, live.proc

def publish(node, msg):
    publish_detections(msg, duration=1.0, rate=10.0, node=node)


def test_no_detections_yet(node_process):
    node, client, _ = node_process
    res = call(node, client, goal_id="bottle")
    assert res.status == R.NO_DETECTIONS and "no detections" in res.message


def test_robot_description_reaches_a_late_subscriber(node_process):
    # Latched (transient local): a subscriber that joins after the node is ready still gets it,
    # and it is the world-rooted URDF of the planner's robot.
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from pushgrasp_ros.robot.description import world_urdf

    node, _, _ = node_process
    got = []
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
    sub = node.create_subscription(String, "robot_description", lambda m: got.append(m.data), qos)
    deadline = time.monotonic() + 30.0
    while not got and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.2)
    node.destroy_subscription(sub)
    assert got, "no robot_description within 30 s"
    assert got[0] == world_urdf(RobotModel().config, "world")


def test_plan_over_ros(node_process):
    node, client, proc = node_process
    from trajectory_msgs.msg import JointTrajectory
    from visualization_msgs.msg import MarkerArray

    got_traj, got_markers = [], []
    node.create_subscription(JointTrajectory, "planned_trajectory", got_traj.append, 10)
    node.create_subscription(MarkerArray, "markers", got_markers.append, 10)
    scene = load_scene("config/scenes/default.yaml")
    publish(node, scene_to_detections(scene))
    res = call(node, client, goal_id="bottle")
    assert res.status == R.SUCCESS, res.message
    end = time.monotonic() + 10
    while (not got_traj or not got_markers) and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.1)
    assert got_traj and len(got_traj[-1].points) == len(res.trajectory.points)
    namespaces = {m.ns for m in got_markers[-1].markers}
    assert {"objects", "samples", "hand_start", "hand_end", "swept_region", "capture_region"} <= namespaces
    robot = RobotModel()
    traj = res.trajectory
    assert list(traj.joint_names) == list(robot.joint_names)
    t = np.array([p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in traj.points])
    assert np.all(np.diff(t) > 0)
    q = np.array([p.positions for p in traj.points])
    assert np.all(q[:, :7] >= robot.limits.lower - 1e-6) and np.all(q[:, :7] <= robot.limits.upper + 1e-6)
    v = np.array([p.velocities for p in traj.points])
    assert np.all(np.abs(v[:, :7]) <= robot.limits.velocity * 1.02)
    g = res.push_grasp
    assert math.hypot(g.direction.x, g.direction.y) == pytest.approx(1.0)
    assert g.hand_start.header.frame_id == "world" and 0 < g.capture_estimate <= 1
    assert 0 <= g.collision_estimate <= 0.05 and 0 <= g.start_overlap <= 1  # the default max_collision_risk holds
    assert res.planning_time > 0
    # One action: the plan as it always was, and the same as its only action.
    assert len(res.actions) == 1 and res.actions[0].kind == res.actions[0].PUSH_GRASP and res.actions[0].object_id == "bottle"
    assert len(res.actions[0].trajectory.points) == len(traj.points) and res.success_estimate > 0
    # view_dir set: the node writes the plan's 3-D page after the answer (wait for the file, bounded).
    end = time.monotonic() + 60
    pages = []
    while not pages and time.monotonic() < end:  # the page appears whole (written beside, then renamed)
        pages = sorted(VIEWS["dir"].glob("plan-*.html"))
        if not pages:
            time.sleep(0.1)
    assert pages, "no 3-D view written within 60 s of the answer"
    assert "three" in pages[-1].read_text()[:2_000_000].lower()
    # The TSR baseline cannot grasp this bottle statically under its uncertainty.
    res = call(node, client, goal_id="bottle", planner="tsr")
    assert res.status == R.NO_PLAN and "static" in res.message
    assert proc.poll() is None


def test_a_blocked_goal_is_planned_as_a_sequence_over_ros(node_process):
    """planner "rearrange": the answer's actions in order, each its own trajectory; the sequence on planned_sequence."""
    from pushgrasp_msgs.msg import PlanPushGraspResponse

    from pushgrasp_ros.scene import parse_scene

    node, client, proc = node_process
    got = []
    node.create_subscription(PlanPushGraspResponse, "planned_sequence", got.append, 10)
    bottle, can = {"shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}}, {"shape": "cylinder", "dims": {"radius": 0.033, "height": 0.12}}
    d = 0.067
    objs = [dict(bottle, id="bottle", pose=[0.72, 0.0, 0.0], sigma=[0.005, 0.005, 0.0]), dict(can, id="front", pose=[0.72 - d - 0.04, 0.0, 0.0], sigma=[0.003, 0.003, 0.0])]
    objs += [dict(can, id=f"side{k}", pose=[0.73, s * (d + 0.09), 0.0], sigma=[0.003, 0.003, 0.0]) for k, s in enumerate((1, -1))]
    publish(node, scene_to_detections(parse_scene({"objects": objs, "goal": "bottle", "samples": 30})))
    assert call(node, client, goal_id="bottle").status == R.NO_PLAN
    res = call(node, client, goal_id="bottle", planner="rearrange", samples=30, time_budget=120.0, timeout=200.0)
    assert res.status == R.SUCCESS, res.message
    assert len(res.actions) >= 2 and res.actions[-1].kind == res.actions[-1].PUSH_GRASP and res.actions[-1].object_id == "bottle"
    for a in res.actions[:-1]:
        assert a.kind in (a.SWEEP, a.PICK_AND_PLACE, a.PUSH_AWAY) and a.object_id in {"front", "side0", "side1"}
        assert len(a.trajectory.points) > 2 and len(a.stage_names) == len(a.stage_starts) == len(a.stage_ends)
        assert a.stage_names[-1] == "retreat" and 0 < a.success_estimate <= 1
        cov = np.array(a.pose_after.covariance).reshape(6, 6)
        assert np.all(np.linalg.eigvalsh(cov[np.ix_([0, 1, 5], [0, 1, 5])]) > 0)
    assert res.success_estimate == pytest.approx(np.prod([a.success_estimate for a in res.actions]))
    end = time.monotonic() + 10
    while not any(len(m.actions) == len(res.actions) for m in got) and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.1)
    assert any(len(m.actions) == len(res.actions) for m in got), "the sequence did not reach planned_sequence"
    assert proc.poll() is None


def bad_detections(mutate):
    msg = scene_to_detections(load_scene("config/scenes/default.yaml"))
    mutate(msg.objects[0])
    return msg


def nan_pose(o):
    o.pose.pose.position.x = float("nan")


def nan_z(o):
    o.pose.pose.position.z = float("nan")


def inf_orientation(o):
    o.pose.pose.orientation.x = float("inf")


def nan_outside_the_block(o):
    c = list(o.pose.covariance)
    c[14] = float("nan")  # (z, z): a block the planner does not read
    o.pose.covariance = c


def asymmetric(o):
    c = list(o.pose.covariance)
    c[1], c[6] = 1e-4, 2e-4  # (x, y) and (y, x)
    o.pose.covariance = c


def asymmetric_outside_the_block(o):
    c = list(o.pose.covariance)
    c[3] = 1e-6  # (x, rot x); (rot x, x) stays 0
    o.pose.covariance = c


def not_psd(o):
    c = list(o.pose.covariance)
    c[0] = -0.01
    o.pose.covariance = c


def negative_dims(o):
    o.dimensions = [-0.03, 0.17]


def bad_shape(o):
    o.shape = 7


def off_table(o):
    o.pose.pose.position.x = -1.0  # behind the robot


def huge_box(o):
    o.shape = 1
    o.dimensions = [1000.0, 1000.0, 0.2]


def plank(o):
    o.shape = 1
    o.dimensions = [10.0, 0.001, 0.2]


def wild_variance(o):
    c = list(o.pose.covariance)
    c[0] = 1e100
    o.pose.covariance = c


@pytest.mark.parametrize(
    "mutate, message",
    [
        (nan_pose, "non-finite"),
        (nan_z, "pose.pose.position.z is non-finite"),
        (inf_orientation, "pose.pose.orientation.x is non-finite"),
        (nan_outside_the_block, "pose.covariance[14] (row 2, column 2) is non-finite"),
        (asymmetric, "pose.covariance is not symmetric: row 0, column 1"),
        (asymmetric_outside_the_block, "pose.covariance is not symmetric: row 0, column 3"),
        (not_psd, "not positive semi-definite"),
        (negative_dims, "must be positive"),
        (bad_shape, "unknown shape"),
        (off_table, "is off the table"),
        (huge_box, "outside [0.005, 2] m"),
        (plank, "outside [0.005, 2] m"),
        (wild_variance, "more than the limit of 1 m"),
    ],
)
def test_bad_detections_are_invalid_input(node_process, mutate, message):
    node, client, proc = node_process
    publish(node, bad_detections(mutate))
    res = call(node, client, goal_id="bottle")
    assert res.status == R.INVALID_INPUT and message in res.message, res.message
    assert proc.poll() is None


def test_bad_requests(node_process):
    node, client, proc = node_process
    publish(node, scene_to_detections(load_scene("config/scenes/default.yaml")))
    res = call(node, client, goal_id="teapot")
    assert res.status == R.UNKNOWN_OBJECT and "'teapot'" in res.message and "bottle" in res.message
    res = call(node, client, goal_id="bottle", start_state=JointState(name=["j1", "j2"], position=[0.0, 0.0]))
    assert res.status == R.INVALID_INPUT and "lacks joint" in res.message
    res = call(node, client, goal_id="bottle", planner="rrt")
    assert res.status == R.INVALID_INPUT and "planner must be" in res.message
    res = call(node, client, goal_id="bottle", start_state=JointState(name=[f"wam_j{i}" for i in (1, 2, 2, 3, 4, 5, 6, 7)], position=[0.0] * 8))
    assert res.status == R.INVALID_INPUT and "wam_j2 more than once" in res.message
    res = call(node, client, goal_id="bottle", samples=100000)
    assert res.status == R.INVALID_INPUT and "limit of 500" in res.message
    many = scene_to_detections(load_scene("config/scenes/default.yaml"))
    many.objects = [many.objects[0]] * 65
    publish(node, many)
    res = call(node, client, goal_id="bottle")
    assert res.status == R.INVALID_INPUT and "65 objects" in res.message and "max_objects" in res.message
    publish(node, scene_to_detections(load_scene("config/scenes/default.yaml"), frame_id="camera_optical_frame"))
    res = call(node, client, goal_id="bottle")
    assert res.status == R.INVALID_INPUT and "'camera_optical_frame'" in res.message and "'world'" in res.message
    empty = scene_to_detections(load_scene("config/scenes/default.yaml"))
    empty.objects = []
    publish(node, empty)
    res = call(node, client, goal_id="bottle")
    assert res.status == R.NO_DETECTIONS and "empty" in res.message
    assert proc.poll() is None


def test_a_request_plans_on_its_own_detections_when_it_has_them(node_process):
    node, client, proc = node_process
    renamed = scene_to_detections(load_scene("config/scenes/default.yaml"))
    for o in renamed.objects:
        o.id = f"other_{o.id}"
    publish(node, renamed)  # the latest set has no bottle
    own = scene_to_detections(load_scene("config/scenes/default.yaml"))
    res = call(node, client, goal_id="bottle", detections=own)
    assert res.status == R.SUCCESS, res.message
    bad = scene_to_detections(load_scene("config/scenes/default.yaml"))
    bad.objects[0].pose.pose.position.x = math.nan
    res = call(node, client, goal_id="bottle", detections=bad)
    assert res.status == R.INVALID_INPUT and "non-finite" in res.message, res.message
    res = call(node, client, goal_id="bottle")  # no detections of its own: the latest set
    assert res.status == R.UNKNOWN_OBJECT and "other_bottle" in res.message
    assert proc.poll() is None


def test_staleness_is_judged_by_the_stamp(node_process):
    node, client, proc = node_process
    from pushgrasp_ros.ros.tools import publish_detections

    msg = scene_to_detections(load_scene("config/scenes/default.yaml"))
    pub = node.create_publisher(type(msg), "detections", 10)
    try:
        while pub.get_subscription_count() == 0:
            rclpy.spin_once(node, timeout_sec=0.05)
        now = node.get_clock().now().nanoseconds
        old = now - 3600 * 1_000_000_000  # an hour ago: older than detection_timeout (30 s here)
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(old, 1_000_000_000)
        end = time.monotonic() + 60.0
        while True:  # until the node holds the stale set (under load it may take a while to arrive)
            for _ in range(3):
                pub.publish(msg)
                rclpy.spin_once(node, timeout_sec=0.1)
            res = call(node, client, goal_id="bottle")
            if "stamped 3600" in res.message or time.monotonic() > end:
                break
        assert res.status == R.NO_DETECTIONS and "stamped 3600" in res.message, res.message
    finally:
        node.destroy_publisher(pub)
    publish_detections(scene_to_detections(load_scene("config/scenes/default.yaml")), duration=1.0, rate=10.0, node=node)
    assert call(node, client, goal_id="bottle").status != R.NO_DETECTIONS
    assert proc.poll() is None


def test_second_request_while_planning_is_busy(node_process):
    node, client, proc = node_process
    publish(node, scene_to_detections(load_scene("config/scenes/default.yaml")))
    futs = [client.call_async(PlanPushGrasp.Request(goal_id="bottle", samples=150)) for _ in range(2)]
    deadline = time.monotonic() + 90
    while not all(f.done() for f in futs) and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    statuses = sorted(f.result().status for f in futs)
    assert R.BUSY in statuses, statuses
    busy = next(f.result() for f in futs if f.result().status == R.BUSY)
    assert "one plan at a time" in busy.message
    # And the node still plans afterwards.
    assert call(node, client, goal_id="bottle").status == R.SUCCESS
    assert proc.poll() is None


def test_invalid_parameters_are_rejected_with_the_reason(tmp_path):
    params = tmp_path / "bad.yaml"
    params.write_text("pushgrasp:\n  ros__parameters:\n    default_planner: rrt\n")
    env = dict(os.environ, ROS_DOMAIN_ID=str(int(DOMAIN) + 1))
    p = subprocess.run([sys.executable, "-m", "pushgrasp_ros.cli.main", "serve", "--params", str(params)], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2
    assert "default_planner" in p.stdout + p.stderr and "pushgrasp, tsr" in p.stdout + p.stderr
    params.write_text("pushgrasp:\n  ros__parameters:\n    detection_timeout: -1.0\n")
    p = subprocess.run([sys.executable, "-m", "pushgrasp_ros.cli.main", "serve", "--params", str(params)], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2 and "detection_timeout" in p.stdout + p.stderr


def test_ctrl_c_stops_the_node_cleanly(tmp_path):
    env = dict(os.environ, ROS_DOMAIN_ID=str(int(DOMAIN) + 2))
    log = open(tmp_path / "node.log", "w")  # noqa: SIM115
    proc = subprocess.Popen([sys.executable, "-m", "pushgrasp_ros.cli.main", "serve"], stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        deadline = time.monotonic() + 60
        while "ready: service" not in (tmp_path / "node.log").read_text() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert proc.poll() is None, (tmp_path / "node.log").read_text()
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=10) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
        log.close()


def test_planner_parameters_set_at_run_time_reach_the_next_plan(node_process):
    """``min_capture_estimate`` and ``support_friction``, set over ROS while the node runs, are
    this node's next request's options (and set back, the plan is as before)."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    node, client, proc = node_process
    params = AsyncParameterClient(node, "pushgrasp")
    assert params.wait_for_services(timeout_sec=30.0)

    def set_params(**values):
        future = params.set_parameters([Parameter(k, value=float(v)) for k, v in values.items()])
        rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
        assert future.done() and all(r.successful for r in future.result().results), future.result()

    publish(node, scene_to_detections(load_scene("config/scenes/default.yaml")))
    base = call(node, client, goal_id="bottle")
    assert base.status == R.SUCCESS and base.push_grasp.capture_estimate < 0.999, base.message
    try:
        set_params(min_capture_estimate=0.999)
        sure = call(node, client, goal_id="bottle")
        if sure.status == R.SUCCESS:
            assert sure.push_grasp.capture_estimate >= 0.999, sure.message
        else:
            assert sure.status == R.NO_PLAN and "capture estimate below min_capture_estimate" in sure.message, sure.message
        set_params(min_capture_estimate=0.0, support_friction=0.0)
        flat = call(node, client, goal_id="bottle")  # the planar world: nothing tips (the bottle never did)
        assert flat.status == R.SUCCESS and flat.push_grasp.capture_estimate == pytest.approx(base.push_grasp.capture_estimate)
    finally:
        set_params(min_capture_estimate=0.0, support_friction=0.6)
    assert proc.poll() is None
