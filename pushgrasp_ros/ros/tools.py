"""Client-side tools: publish a scene's detections, call the plan service, the full demo loop."""

from __future__ import annotations

import contextlib
import copy
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import rclpy
from geometry_msgs.msg import PoseWithCovariance
from pushgrasp_msgs.msg import DetectedObject, DetectedObjectArray, ExecutionOutcome
from pushgrasp_msgs.srv import PlanPushGrasp
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Header

from pushgrasp_ros.scene import load_scene

STATUS_NAMES = {getattr(PlanPushGrasp.Response, n): n.lower() for n in ("SUCCESS", "NO_PLAN", "UNKNOWN_OBJECT", "NO_DETECTIONS", "INVALID_INPUT", "TIMEOUT", "BUSY", "INTERNAL_ERROR")}


@contextlib.contextmanager
def rclpy_until_signal(args: list[str] | None = None):
    """rclpy initialised with our own SIGINT/SIGTERM handlers: yields an Event they set.

    The processes' spin loops wait on it (``spin_once`` with a short timeout)
    rather than on rclpy's handlers: with a MultiThreadedExecutor those
    sometimes left ``spin()`` waiting after SIGTERM.  rclpy is shut down and
    the previous handlers restored on the way out.
    """
    stop = threading.Event()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


#: ``DetectedObject.shape`` of each shape kind (its dimensions in the shape's own order).
SHAPE_CODES = {"cylinder": DetectedObject.SHAPE_CYLINDER, "box": DetectedObject.SHAPE_BOX}


def scene_to_detections(scene, frame_id: str = "world", stamp=None) -> DetectedObjectArray:
    """A DetectedObjectArray for a scene's objects (means and covariances)."""
    msg = DetectedObjectArray(header=Header(frame_id=frame_id))
    if stamp is not None:
        msg.header.stamp = stamp
    for o in scene.objects:
        solid = o.solid
        d = DetectedObject(id=o.id, shape=SHAPE_CODES[solid.kind], dimensions=[float(v) for v in solid.dims.values()])
        h = solid.height
        pc = PoseWithCovariance()
        pc.pose.position.x, pc.pose.position.y = float(o.pose[0]), float(o.pose[1])
        pc.pose.position.z = scene.table.height + h / 2
        pc.pose.orientation.z, pc.pose.orientation.w = math.sin(o.pose[2] / 2), math.cos(o.pose[2] / 2)
        cov = np.zeros((6, 6))
        idx = [0, 1, 5]
        cov[np.ix_(idx, idx)] = o.covariance
        pc.covariance = [float(v) for v in cov.ravel()]
        d.pose = pc
        msg.objects.append(d)
    return msg


def response_to_json(res) -> dict:
    doc = {
        "status": STATUS_NAMES.get(res.status, str(res.status)),
        "message": res.message,
        "planning_time_s": res.planning_time,
        "timing_s": {k: getattr(res.timing, k) for k in res.timing.get_fields_and_field_types()},
        "push": None,
        "joint_names": list(res.trajectory.joint_names),
        "trajectory": [
            {"t": p.time_from_start.sec + p.time_from_start.nanosec * 1e-9, "positions": list(p.positions)} for p in res.trajectory.points
        ],
    }
    if res.status == PlanPushGrasp.Response.SUCCESS:
        g = res.push_grasp
        hs = g.hand_start.pose
        doc["push"] = {
            "direction": [g.direction.x, g.direction.y],
            "distance": g.distance,
            "aperture": g.aperture,
            "lateral_offset": g.lateral_offset,
            "hand_start": [hs.position.x, hs.position.y, hs.position.z, hs.orientation.x, hs.orientation.y, hs.orientation.z, hs.orientation.w],
            "frame_id": g.hand_start.header.frame_id,
        }
        doc["capture_estimate"] = g.capture_estimate
        doc["collision_estimate"] = g.collision_estimate
        doc["start_overlap"] = g.start_overlap
    return doc


#: How often :func:`wait_for_server` looks at the ROS graph (s).
GRAPH_POLL_S = 0.005


def wait_for_server(client, timeout: float, alive=None) -> bool:
    """Whether the client's service is offered within ``timeout`` s, looked for every ``GRAPH_POLL_S``.

    rclpy's ``Client.wait_for_service`` sleeps 0.25 s between looks (rclpy issue 58), even when
    asked to wait 0.01 s: a client that polls it finds a server up to 0.25 s after the graph has it.
    ``alive``: called between looks; returning False stops the wait (a server process that died).
    """
    end = time.monotonic() + timeout
    while client.context.ok():
        if client.service_is_ready():
            return True
        if time.monotonic() >= end or (alive is not None and not alive()):
            return False
        time.sleep(GRAPH_POLL_S)
    return False


def handshake(node, client, timeout: float = 60.0, retry: float = 2.0) -> bool:
    """Ask the plan service (an empty goal: answered at once, no plan is made) until one answer arrives.

    DDS matches a service's request and response channels separately: a request
    sent as soon as ``wait_for_service`` returns can be lost while the server's
    response writer has not yet matched this client, and then nothing answers
    it.  After one answer both are matched, so the real request is not lost.
    """
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        fut = client.call_async(PlanPushGrasp.Request(goal_id=""))
        rclpy.spin_until_future_complete(node, fut, timeout_sec=min(retry, max(0.0, end - time.monotonic())))
        if fut.done():
            return True
        client.remove_pending_request(fut)
    return False


def call_service(goal: str, planner: str = "", *, service: str = "plan_push_grasp", timeout: float = 30.0, samples: int = 0, time_budget: float = 0.0, node=None):
    """Call the plan service once; returns the response or raises TimeoutError naming what timed out."""
    own = node is None
    if own:
        rclpy.init()
        node = rclpy.create_node("pushgrasp_call")
    try:
        client = node.create_client(PlanPushGrasp, service)
        if not wait_for_server(client, min(timeout, 10.0)):
            raise TimeoutError(f"service {service} not available after {min(timeout, 10.0):.0f} s: is `pushgrasp serve` running?")
        if not handshake(node, client, timeout=min(timeout, 10.0)):
            raise TimeoutError(f"service {service} is offered but answered nothing within {min(timeout, 10.0):.0f} s")
        req = PlanPushGrasp.Request(goal_id=goal, planner=planner, samples=samples, time_budget=time_budget)
        fut = client.call_async(req)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=timeout)
        if not fut.done():
            raise TimeoutError(f"no answer from {service} within {timeout} s")
        return fut.result()
    finally:
        if own:
            node.destroy_node()
            rclpy.try_shutdown()


def publish_detections(msg, *, topic: str = "detections", duration: float = 2.0, rate: float = 5.0, node=None, counter=None) -> int:
    """Publish ``msg`` at ``rate`` Hz for ``duration`` s (``math.inf``: until interrupted); returns the count.

    ``counter``: a one-element list kept at the count as it goes (read it after an interrupt).
    """
    own = node is None
    if own:
        rclpy.init()
        node = rclpy.create_node("pushgrasp_publish")
    try:
        pub = node.create_publisher(type(msg), topic, 10)  # DetectedObjectArray, or a vision_msgs Detection3DArray
        end = time.monotonic() + duration
        n = 0
        while time.monotonic() < end:
            msg.header.stamp = node.get_clock().now().to_msg()
            pub.publish(msg)
            n += 1
            if counter is not None:
                counter[0] = n
            rclpy.spin_once(node, timeout_sec=1.0 / rate)
        return n
    finally:
        if own:
            node.destroy_node()
            rclpy.try_shutdown()


FJT_CODES = {0: "SUCCESSFUL", -1: "INVALID_GOAL", -2: "INVALID_JOINTS", -3: "OLD_HEADER_TIMESTAMP", -4: "PATH_TOLERANCE_VIOLATED", -5: "GOAL_TOLERANCE_VIOLATED"}


def reversed_trajectory(trajectory, current=None):
    """The way back along ``trajectory`` (a trajectory_msgs/JointTrajectory): its points in reverse
    order, retimed (``t' = T - t``, velocities negated), from the point nearest ``current`` (joint
    positions in the trajectory's joint order: where the arm stopped) back to its first point.
    A retreat after a failed grasp: it opens the fingers the close closed and backs the hand out
    the way it came.  ``None`` where fewer than two points are left."""
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    pts = list(trajectory.points)
    if current is not None and pts:
        q = np.asarray(current, dtype=float)
        dist = [float(np.max(np.abs(np.asarray(p.positions, dtype=float) - q))) if len(p.positions) == len(q) else math.inf for p in pts]
        pts = pts[: int(np.argmin(dist)) + 1]
    if len(pts) < 2:
        return None

    def secs(d):
        return d.sec + 1e-9 * d.nanosec

    end = secs(pts[-1].time_from_start)
    out = JointTrajectory(header=copy.copy(trajectory.header), joint_names=list(trajectory.joint_names))
    for p in reversed(pts):
        t = end - secs(p.time_from_start)
        back = JointTrajectoryPoint(positions=list(p.positions), velocities=[-v for v in p.velocities], accelerations=list(p.accelerations))
        back.time_from_start.sec, back.time_from_start.nanosec = divmod(int(round(t * 1e9)), 1_000_000_000)
        out.points.append(back)
    return out


def follow_joint_trajectory(node, trajectory, *, action: str = "joint_trajectory_controller/follow_joint_trajectory", timeout: float = 180.0) -> tuple[str, str]:
    """Send ``trajectory`` to an arm controller's FollowJointTrajectory action and wait for its end:
    (the result code's name, or REJECTED / NO_SERVER / TIMEOUT; its error string or the reason)."""
    from control_msgs.action import FollowJointTrajectory
    from rclpy.action import ActionClient

    client = ActionClient(node, FollowJointTrajectory, action)
    try:
        if not client.wait_for_server(timeout_sec=30.0):
            return "NO_SERVER", f"no {action} action server within 30 s"
        # A zero stamp: start on arrival.  The plan's stamp says when it was planned; a controller reads a
        # stamp as the start time and would skip what lies before now.
        start_now = copy.copy(trajectory)
        start_now.header = copy.copy(trajectory.header)
        start_now.header.stamp = type(trajectory.header.stamp)()
        fut = client.send_goal_async(FollowJointTrajectory.Goal(trajectory=start_now))
        rclpy.spin_until_future_complete(node, fut, timeout_sec=30.0)
        handle = fut.result()
        if handle is None or not handle.accepted:
            return "REJECTED", "the controller refused the goal (its log says why)"
        done = handle.get_result_async()
        rclpy.spin_until_future_complete(node, done, timeout_sec=timeout)
        if not done.done():
            return "TIMEOUT", f"no result within {timeout:g} s"
        r = done.result().result
        return FJT_CODES.get(r.error_code, str(r.error_code)), r.error_string
    finally:
        client.destroy()


def run_demo(scene_path: str, out_dir: str, *, timeout: float = 120.0) -> int:
    """The full loop: start the node, publish the scene's detections, call, print, draw, stop."""
    scene = load_scene(scene_path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    node_log = open(out / "node.log", "w")  # noqa: SIM115 - closed below
    sim_log = open(out / "sim.log", "w")  # noqa: SIM115 - closed below
    proc = subprocess.Popen([sys.executable, "-m", "pushgrasp_ros.cli.main", "serve"], stdout=node_log, stderr=subprocess.STDOUT, env=env)
    # The simulated robot: joint states, detections (true poses plus noise), executes the plan.
    # It executes what a real arm's controller would be sent: the plan, through its follow_joint_trajectory action.
    sim = subprocess.Popen(
        [sys.executable, "-m", "pushgrasp_ros.cli.main", "sim", "--scene", scene_path, "--controller-only"], stdout=sim_log, stderr=subprocess.STDOUT, env=env
    )  # fmt: skip
    rclpy.init()
    node = rclpy.create_node("pushgrasp_demo")
    outcomes, detections = [], []
    node.create_subscription(ExecutionOutcome, "execution_outcome", outcomes.append, 10)
    node.create_subscription(DetectedObjectArray, "detections", detections.append, 10)
    try:
        client = node.create_client(PlanPushGrasp, "plan_push_grasp")
        deadline = time.monotonic() + 120.0
        while not client.wait_for_service(timeout_sec=1.0):
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"the node did not come up (see {out / 'node.log'})")
        while not detections:  # the simulator's first detection set
            if sim.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"the simulated robot published no detections (see {out / 'sim.log'})")
            rclpy.spin_once(node, timeout_sec=0.2)
        print("node up, simulated robot publishing detections; calling the service", file=sys.stderr)
        res = call_service(scene.goal, "", timeout=timeout, node=node)
        while res.status == PlanPushGrasp.Response.NO_DETECTIONS and time.monotonic() < deadline:
            # The sets reached us before the node's subscription matched: ask again after the next.
            seen = len(detections)
            while len(detections) == seen and time.monotonic() < deadline:
                rclpy.spin_once(node, timeout_sec=0.2)
            res = call_service(scene.goal, "", timeout=timeout, node=node)
        doc = response_to_json(res)
        (out / "plan_service.json").write_text(json.dumps(doc, indent=2) + "\n")
        summary = {k: doc[k] for k in ("status", "message", "planning_time_s", "push")}
        summary["trajectory_points"] = len(doc["trajectory"])
        print(json.dumps(summary, indent=2))
        if doc["status"] == "success":
            from pushgrasp_ros.drawing.plots import plot_plan
            from pushgrasp_ros.hand.barrett import planar_hand
            from pushgrasp_ros.planning.options import Outcome, PlannerKind
            from pushgrasp_ros.planning.result import PlanResult, PushGrasp

            p = doc["push"]
            hs = p["hand_start"]
            v = np.array(p["direction"])
            he = [hs[0] + p["distance"] * v[0], hs[1] + p["distance"] * v[1], *hs[2:]]
            push = PushGrasp(tuple(p["direction"]), p["distance"], p["aperture"], p["lateral_offset"], hs, he)
            result = PlanResult(
                Outcome.SUCCESS, doc["message"], PlannerKind.PUSHGRASP, doc["planning_time_s"], push=push, capture_estimate=doc.get("capture_estimate"),
                collision_estimate=doc.get("collision_estimate"), start_overlap=doc.get("start_overlap"),
            )  # fmt: skip
            from pushgrasp_ros.robot.config import load_robot_config

            # The service answer carries no samples: the figure draws 30 per object from the scene's covariances.
            rng = np.random.default_rng(0)
            result.samples = {o.id: o.sample_poses(30, rng) for o in scene.objects if np.any(o.covariance)}
            b = load_robot_config().base
            plot_plan(scene, result, str(out / "plan_service.png"), planar_hand(p["aperture"]), scene.goal, base=(b[0], b[1], b[3]))
            print(f"wrote {out / 'plan_service.png'} and {out / 'plan_service.json'}", file=sys.stderr)
        from pushgrasp_ros.drawing.view import write_view

        view = write_view(scene, doc, out / "plan.html")
        print(f"3-D view (open in a browser): {Path(view['html']).resolve()}")
        line = f"closed loop: detections -> plan {doc['status']} ({doc['planning_time_s']:.2f} s)"
        if doc["status"] == "success":
            code, why = follow_joint_trajectory(node, res.trajectory, timeout=180.0)
            line += f" -> follow_joint_trajectory: {code} ({why})"
            end = time.monotonic() + 30.0
            while not outcomes and time.monotonic() < end and sim.poll() is None:
                rclpy.spin_once(node, timeout_sec=0.2)
            if outcomes:
                o = outcomes[0]
                line += f" -> executed in MuJoCo: {'success' if o.success else 'failure'} ({o.reason}; goal rose {o.goal_rise * 100:.1f} cm)"
                (out / "outcome.json").write_text(json.dumps({"success": o.success, "reason": o.reason, "goal_rise": o.goal_rise, "obstacle_moved": o.obstacle_moved}, indent=2) + "\n")
            else:
                line += f" -> no execution outcome within 180 s (see {out / 'sim.log'})"
        print(line)
        return 0 if doc["status"] == "success" and outcomes and outcomes[0].success else 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        for p in (proc, sim):
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        node_log.close()
        sim_log.close()
