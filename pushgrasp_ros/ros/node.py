"""The ROS 2 node: detections in, push-grasp plans out.

Topics (names are parameters):
- subscribes ``detections`` (pushgrasp_msgs/DetectedObjectArray) and
  ``detections_3d`` (vision_msgs/Detection3DArray): the latest set from either
  wins (unless the request carries objects of its own, its ``detections``); a
  set older than ``detection_timeout`` is ignored; and
  ``joint_states`` (sensor_msgs/JointState, the default start);
- serves ``plan_push_grasp`` (pushgrasp_msgs/PlanPushGrasp), a service for quick
  calls, and the action of the same name (pushgrasp_msgs/action/PlanPushGrasp):
  the same request and answer, with feedback every 0.1 s and at each stage
  change seen (polled at 50 Hz), and cancel;
- publishes ``planned_sequence`` (pushgrasp_msgs/PlanPushGraspResponse, the
  answer with its actions) and ``markers`` (visualization_msgs/MarkerArray)
  after each successful plan, and ``planned_trajectory``
  (trajectory_msgs/JointTrajectory) after each one-action plan: a sequence
  (planner ``rearrange``) is run action by action from ``planned_sequence``.

Planning runs in the service callback on a multi-threaded executor, so the
node keeps receiving messages and answering while it plans; one plan at a
time: a service request that arrives meanwhile is answered at once with BUSY,
and an action goal is rejected (the log says why).
OMPL holds the GIL inside ``solve()`` but takes it back at each Python
validity check, so the other executor threads keep running.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import faulthandler
import gc
import math
import os
import queue
import signal
import sys
import threading
import time
import traceback
from pathlib import Path

import numpy as np
import rclpy
from pushgrasp_msgs.action import PlanPushGrasp as PlanAction
from pushgrasp_msgs.msg import DetectedObjectArray, PlanPushGraspResponse
from pushgrasp_msgs.srv import PlanPushGrasp
from rcl_interfaces.msg import SetParametersResult
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory
from vision_msgs.msg import Detection3DArray
from visualization_msgs.msg import MarkerArray

from pushgrasp_ros.capture.compute import warm_up_kernel
from pushgrasp_ros.capture.store import WARM
from pushgrasp_ros.deadline import Progress
from pushgrasp_ros.hand.barrett import planar_hand
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.options import PlannerKind
from pushgrasp_ros.planning.planner import Planner
from pushgrasp_ros.planning.rearrange import Rearranger
from pushgrasp_ros.robot.description import world_urdf
from pushgrasp_ros.ros.convert import (
    action_msg,
    detections3d_to_objects,
    detections_to_scene,
    plan_markers,
    push_grasp_msg,
    response_msg,
    trajectory_msg,
)
from pushgrasp_ros.ros.params import PARAMS, STATUS, check_params, descriptor
from pushgrasp_ros.ros.tools import rclpy_until_signal
from pushgrasp_ros.scene import Limits, SceneError

Response = PlanPushGrasp.Response


class PushGraspNode(Node):
    def __init__(self, **kwargs):
        super().__init__("pushgrasp", **kwargs)
        for name, (default, desc, rng) in PARAMS.items():
            self.declare_parameter(name, default, descriptor(name, default, desc, rng))
        self.add_on_set_parameters_callback(self._check_params)
        problem = self._check_params(self.get_parameters(list(PARAMS)))
        if not problem.successful:
            raise ValueError(f"invalid parameter: {problem.reason}")
        self._planner = self._build_planner()
        t = time.perf_counter()
        kernel_s = warm_up_kernel()  # ahead of time (pushgrasp_ros.compiled), else numba's JIT from its on-disk cache
        self._planner.seed_library()  # warm-up (a few seconds) before the first request, not during it
        self.get_logger().info(f"push kernel ready in {kernel_s:.2f} s, IK seed library in {time.perf_counter() - t - kernel_s:.2f} s")
        self._warm_catalog()
        self._lock = threading.Lock()
        self._cancel = threading.Event()  # set on shutdown: a plan in progress stops at its next check point
        self._detections: tuple[DetectedObjectArray, float] | None = None
        self._joint_state: tuple[JointState, float] | None = None
        self._data_lock = threading.Lock()
        p = self.get_parameter
        # The inputs live on a node of their own, spun by its own executor (main()): with the
        # subscriptions and the service in one multi-threaded executor, a request that arrived
        # together with a detection set waited tens to hundreds of milliseconds to be taken.
        self.inputs = Node("pushgrasp_inputs", context=self.context)
        topics = MutuallyExclusiveCallbackGroup()
        self.inputs.create_subscription(DetectedObjectArray, p("detections_topic").value, self._on_detections, 10, callback_group=topics)
        self.inputs.create_subscription(JointState, p("joint_states_topic").value, self._on_joint_state, 10, callback_group=topics)
        self.inputs.create_subscription(Detection3DArray, p("detections_3d_topic").value, self._on_detections, 10, callback_group=topics)
        self._prior_logged = False
        self._traj_pub = self.create_publisher(JointTrajectory, p("trajectory_topic").value, 10)
        self._marker_pub = self.create_publisher(MarkerArray, p("markers_topic").value, 10)
        self._seq_pub = self.create_publisher(PlanPushGraspResponse, p("sequence_topic").value, 10)
        # The robot description, latched: RViz and robot_state_publisher started later get it too.
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
        self._description_pub = self.create_publisher(String, p("robot_description_topic").value, latched)
        self._description_pub.publish(String(data=world_urdf(self._planner.robot.config, p("frame_id").value)))
        # Trajectory and markers are published by a worker after the response has gone out.
        self._outbox: queue.Queue = queue.Queue()
        self._views = 0
        threading.Thread(target=self._publish_worker, name="pushgrasp_publish", daemon=True).start()
        self.create_service(PlanPushGrasp, p("service_name").value, self._on_plan, callback_group=ReentrantCallbackGroup())
        self._goal_cancel = _Cancel("planning stopped: the goal was cancelled")
        self._goal_started = 0.0
        self._action = ActionServer(
            self, PlanAction, p("action_name").value, execute_callback=self._execute_goal, goal_callback=self._on_goal,
            cancel_callback=self._on_cancel, callback_group=ReentrantCallbackGroup(),
        )  # fmt: skip
        self.get_logger().info(f"ready: service and action {p('service_name').value} / {p('action_name').value}, detections on {p('detections_topic').value}")

    # ------------------------------------------------------------------
    def _check_params(self, params) -> SetParametersResult:
        return check_params(params)

    def _build_planner(self) -> Planner:
        p = self.get_parameter
        return build_planner(
            robot=p("robot").value, robot_config=p("robot_config").value or None, planner_config=p("planner_config").value or None,
            capture_config=p("capture_config").value or None, catalog=p("catalog").value or None,
            catalog_tolerance=float(p("catalog_tolerance").value), on_region_done=self._region_done,
        )  # fmt: skip

    def _warm_catalog(self) -> None:
        """Queue every catalog entry's regions (lowest priority: a request's own regions go first)."""
        catalog = self._planner.catalog
        if catalog is None or not self.get_parameter("warm_catalog").value:
            return
        self._warm_started = time.perf_counter()
        n = 0
        for e in catalog.entries:
            aps = self._planner.apertures(e.spec)
            self._planner.store.submit(e.spec, aps, WARM)
            n += len(aps)
        self.get_logger().info(f"capture regions: loading or computing {n} regions of {len(catalog.entries)} catalog objects in the background")

    def _region_done(self, info: dict) -> None:
        how = "loaded" if info["loaded"] else "computed"
        if info["error"]:
            self.get_logger().error(f"capture region of {info['object']} at {info['aperture']:.2f} m failed: {info['error']}")
            return
        self.get_logger().info(f"capture regions {info['done']}/{info['total']}: {info['object']} at {info['aperture']:.2f} m {how} in {info['seconds']:.2f} s")
        if info["done"] == info["total"]:
            since = time.perf_counter() - getattr(self, "_warm_started", time.perf_counter())
            self.get_logger().info(f"capture regions: all {info['total']} ready ({since:.1f} s after start-up)")

    def _publish_worker(self) -> None:
        while True:
            job = self._outbox.get()
            if job is None:
                return
            if job is _TRIM:
                _malloc_trim()
                continue
            try:
                res, marker_args = job
                if len(res.actions) <= 1:
                    self._traj_pub.publish(res.trajectory)
                self._seq_pub.publish(response_msg(res))
                self._marker_pub.publish(plan_markers(*marker_args))
            except Exception as exc:  # noqa: BLE001 - a failed visualization must not stop the node
                self.get_logger().warning(f"could not publish trajectory/markers: {exc!r}")
            view_dir = self.get_parameter("view_dir").value
            if view_dir:
                self._write_view(view_dir, marker_args[0], marker_args[1])

    def _write_view(self, view_dir: str, scene, result) -> None:
        """The plan's 3-D view as ``<view_dir>/plan-<time>-<n>.html`` (off the response path)."""
        from pushgrasp_ros.drawing.view import write_view  # meshcat: slow to import, used only with view_dir

        self._views += 1
        path = Path(view_dir) / f"plan-{time.strftime('%Y%m%d-%H%M%S')}-{self._views:04d}.html"
        try:
            write_view(scene, result.to_json(), path, self._planner.robot)
            self.get_logger().info(f"3-D view of the plan: {path}")
        except Exception as exc:  # noqa: BLE001 - a failed view must not stop the node
            self.get_logger().warning(f"could not write the 3-D view {path}: {exc!r}")
        # Keep the newest view_keep pages (their names sort by time): the directory stays bounded.
        pages = sorted(Path(view_dir).glob("plan-*-*.html"))
        for old in pages[: max(0, len(pages) - int(self.get_parameter("view_keep").value))]:
            try:
                old.unlink()
            except OSError as exc:
                self.get_logger().warning(f"could not delete the old 3-D view {old}: {exc!r}")

    def cancel_planning(self) -> None:
        """Stop a plan in progress at its next check point (TIMEOUT: the node is shutting down)."""
        self._cancel.set()

    def destroy_node(self):
        self._cancel.set()
        self._action.destroy()
        self._outbox.put(None)
        self.inputs.destroy_node()
        self._planner.store.close()  # the region being computed finishes (atomic write), nothing new starts
        return super().destroy_node()

    def _on_detections(self, msg: DetectedObjectArray | Detection3DArray) -> None:
        """The latest set from either topic is the scene (a Detection3DArray is converted when planned)."""
        with self._data_lock:
            self._detections = (msg, time.monotonic())

    def _on_joint_state(self, msg: JointState) -> None:
        with self._data_lock:
            self._joint_state = (msg, time.monotonic())

    # ------------------------------------------------------------------
    def _start_joints(self, state: JointState) -> np.ndarray | None:
        """The arm joints from a JointState by name; raises SceneError naming what is missing."""
        names = list(self._planner.robot.arm_joints)
        if len(state.name) != len(state.position):
            raise SceneError(f"start state has {len(state.name)} names but {len(state.position)} positions")
        twice = sorted({n for n in state.name if list(state.name).count(n) > 1})
        if twice:
            raise SceneError(f"start state names joint(s) {', '.join(twice)} more than once")
        lookup = dict(zip(state.name, state.position, strict=True))
        missing = [n for n in names if n not in lookup]
        if missing:
            raise SceneError(f"start state lacks joint(s) {', '.join(missing)}; expected {', '.join(names)}")
        q = np.array([lookup[n] for n in names], dtype=float)
        if not np.all(np.isfinite(q)):
            raise SceneError("start state has a non-finite joint position")
        return q

    def _on_plan(self, req: PlanPushGrasp.Request, res: PlanPushGrasp.Response) -> PlanPushGrasp.Response:
        started = time.perf_counter()
        if not self._lock.acquire(blocking=False):
            res.status = Response.BUSY
            res.message = "another plan is running; one plan at a time: retry when it is done"
            return res
        try:
            return self._plan(req, res, started)
        except Exception as exc:  # noqa: BLE001 - the node must answer and keep running
            self.get_logger().error(f"internal error while planning: {exc!r}\n{traceback.format_exc()}")
            res.status = Response.INTERNAL_ERROR
            res.message = f"internal error while planning (not a problem with the request; see the node's log): {exc!r}"
            return res
        finally:
            res.planning_time = time.perf_counter() - started
            res.timing.total = res.planning_time
            self._lock.release()
            self._outbox.put(_TRIM)  # after the answer has gone out

    # -- the action ----------------------------------------------------------------
    def _on_goal(self, goal) -> GoalResponse:
        """Accept a goal when nothing plans (the lock is held from here to the goal's end), else reject it at once."""
        if not self._lock.acquire(blocking=False):
            self.get_logger().warning(f"goal to plan {goal.goal_id!r} rejected: another plan is running; one plan at a time: retry when it is done")
            return GoalResponse.REJECT
        self._goal_started = time.perf_counter()
        self._goal_cancel.clear()
        return GoalResponse.ACCEPT

    def _on_cancel(self, goal_handle) -> CancelResponse:
        self._goal_cancel.set()  # the plan stops at its next check point
        return CancelResponse.ACCEPT

    def _execute_goal(self, goal_handle) -> PlanAction.Result:
        """Plan the goal (the service's checks and planners), publishing feedback meanwhile; SUCCESS
        succeeds, a cancel is CANCELED, every other status aborts with the status and message."""
        started = self._goal_started or time.perf_counter()
        res = PlanAction.Result()
        progress, done = Progress(), threading.Event()
        feeder = threading.Thread(target=self._feed, args=(goal_handle, progress, started, done), name="pushgrasp_feedback", daemon=True)
        feeder.start()
        try:
            self._plan(goal_handle.request, res, started, cancel=_Either(self._goal_cancel, self._cancel), progress=progress)
        except Exception as exc:  # noqa: BLE001 - the node must answer and keep running
            self.get_logger().error(f"internal error while planning: {exc!r}\n{traceback.format_exc()}")
            res.status = PlanAction.Result.INTERNAL_ERROR
            res.message = f"internal error while planning (not a problem with the goal; see the node's log): {exc!r}"
        finally:
            res.planning_time = time.perf_counter() - started
            res.timing.total = res.planning_time
            done.set()
            feeder.join()
            self._lock.release()
            self._outbox.put(_TRIM)
        if self._goal_cancel.is_set():
            res.status = PlanAction.Result.CANCELED
            res.message = f"cancelled after {res.planning_time:.3f} s ({res.message})"
            goal_handle.canceled()
        elif res.status == PlanAction.Result.SUCCESS:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return res

    @staticmethod
    def _feed(goal_handle, progress: Progress, started: float, done: threading.Event) -> None:
        """Feedback every 0.1 s and at each stage change seen, until the plan is done."""
        last_stage, last_t = None, 0.0
        while not done.wait(0.02):
            now = time.perf_counter()
            if progress.stage != last_stage or now - last_t >= 0.1:
                last_stage, last_t = progress.stage, now
                fb = PlanAction.Feedback(stage=last_stage, candidates_checked=int(progress.checked), best_estimate=float(progress.best), elapsed=now - started)
                try:
                    goal_handle.publish_feedback(fb)
                except Exception:  # noqa: BLE001 - the goal ended meanwhile
                    return

    # -- one plan, for the service and the action ---------------------------------------
    def _plan(self, req, res, started: float, cancel=None, progress: Progress | None = None):
        p = self.get_parameter
        with self._data_lock:
            det = self._detections
            js = self._joint_state
        if req.detections.objects:  # the request's own objects (an executive's fused looks)
            det = (req.detections, time.monotonic())
        if det is None:
            res.status, res.message = Response.NO_DETECTIONS, f"no detections received on {p('detections_topic').value} or {p('detections_3d_topic').value}"
            return res
        msg, received = det
        frame = p("frame_id").value
        if msg.header.frame_id != frame:
            res.status = Response.INVALID_INPUT
            res.message = f"detections are in frame {msg.header.frame_id!r}, the node plans in {frame!r} (parameter frame_id): transform them first"
            return res
        stamp = msg.header.stamp
        if stamp.sec or stamp.nanosec:  # the stamp says when the objects were seen
            age = (self.get_clock().now().nanoseconds - (stamp.sec * 1_000_000_000 + stamp.nanosec)) * 1e-9
            what = "stamped"
        else:  # no stamp: judged by arrival
            age = time.monotonic() - received
            what = "received"
        if age > p("detection_timeout").value:
            res.status, res.message = Response.NO_DETECTIONS, f"latest detections were {what} {age:.1f} s ago (detection_timeout {p('detection_timeout').value} s)"
            return res
        if isinstance(msg, Detection3DArray):
            try:
                msg, priors = detections3d_to_objects(
                    msg, self._planner.catalog, float(p("catalog_tolerance").value), float(p("min_score").value), list(p("default_sigma").value)
                )  # fmt: skip
            except SceneError as exc:
                res.status, res.message = Response.INVALID_INPUT, f"{p('detections_3d_topic').value}: {exc}"
                return res
            if priors and not self._prior_logged:
                self._prior_logged = True
                self.get_logger().info(f"vision_msgs detections with an all-zero pose covariance get the prior default_sigma {list(p('default_sigma').value)} (x m, y m, yaw rad); logged once")
        if not msg.objects:
            res.status, res.message = Response.NO_DETECTIONS, "the latest detection set is empty"
            return res
        ids = [o.id for o in msg.objects]
        if req.goal_id not in ids:
            res.status, res.message = Response.UNKNOWN_OBJECT, f"unknown object id {req.goal_id!r}; detected: {', '.join(ids)}"
            return res
        kind_name = req.planner or p("default_planner").value
        if kind_name not in ("pushgrasp", "tsr", "rearrange"):
            res.status, res.message = Response.INVALID_INPUT, f"planner must be 'pushgrasp', 'tsr' or 'rearrange', got {req.planner!r}"
            return res
        if not (math.isfinite(req.time_budget) and 0.0 <= req.time_budget <= 600.0):
            res.status, res.message = Response.INVALID_INPUT, f"time_budget must be in [0, 600] s, got {req.time_budget}"
            return res
        max_samples = int(p("max_samples").value)
        if req.samples > max_samples:
            res.status, res.message = Response.INVALID_INPUT, f"samples = {req.samples} is more than the limit of {max_samples} per object (parameter max_samples)"
            return res
        samples = int(req.samples) or min(int(p("default_samples").value), max_samples)
        limits = Limits(max_objects=int(p("max_objects").value), max_samples=max_samples)
        try:
            scene = detections_to_scene(list(msg.objects), req.goal_id, self._planner.robot.config.table, samples, limits)
            if req.start_state.name or req.start_state.position:
                start = self._start_joints(req.start_state)
            elif js is not None and time.monotonic() - js[1] <= p("joint_state_timeout").value:
                start = self._start_joints(js[0])
            else:
                start = None
        except SceneError as exc:
            res.status, res.message = Response.INVALID_INPUT, str(exc)
            return res
        budget = req.time_budget or p("time_budget").value
        planner = self._planner
        self.get_logger().info(f"planning {kind_name} for {req.goal_id!r} among {len(scene.objects)} objects, {samples} samples (capture regions are computed on first use of an object, then cached)")
        # This request's options: the planner's own are shared by every request and never written.
        overrides = {
            "time_budget": float(budget), "max_sample_poses": int(p("max_sample_poses").value),
            "max_collision_risk": float(p("max_collision_risk").value), "clearance": float(p("clearance").value), "checks": p("checks").value,
            "support_friction": float(p("support_friction").value), "min_capture_estimate": float(p("min_capture_estimate").value),
        }  # fmt: skip
        cancel = cancel or self._cancel
        if kind_name == "rearrange":
            result = Rearranger(planner).plan(
                scene, req.goal_id, seed=int(p("seed").value), start_joints=start, started=started, cancel=cancel, overrides=overrides, progress=progress,
            )  # fmt: skip
        else:
            result = planner.plan(
                scene, req.goal_id, kind=PlannerKind(kind_name), seed=int(p("seed").value), start_joints=start, started=started, cancel=cancel, overrides=overrides,
                progress=progress,
            )  # fmt: skip
        res.status = STATUS[result.outcome]
        res.message = result.message
        self.get_logger().info(f"{result.outcome.value} in {result.planning_time:.3f} s: {result.message}")
        for k, v in result.timing.items():
            setattr(res.timing, k, float(v))
        frame = p("frame_id").value
        stamp = self.get_clock().now().to_msg()
        if result.ok:
            res.push_grasp = push_grasp_msg(result, frame, stamp)
            res.trajectory = trajectory_msg(result.trajectory, frame, stamp)
            hand = planar_hand(result.push.aperture, planner.robot.hand)
            table_h = planner.robot.config.table.height
            res.actions = [action_msg(a, frame, stamp, table_h, res.trajectory if a.trajectory is result.trajectory else None) for a in result.actions]
            res.success_estimate = float(result.success_estimate or 0.0)
            self._outbox.put((res, (result.scene or scene, result, req.goal_id, hand, result.region, frame, stamp, table_h)))
        return res


_TRIM = object()  # outbox job: give freed heap memory back to the system


class _Cancel(threading.Event):
    """A cancel flag with the message a plan stopped by it reports (:meth:`Deadline.why`)."""

    def __init__(self, reason: str):
        super().__init__()
        self.reason = reason


class _Either:
    """Set when either flag is: a goal's cancel, or the node shutting down (its reason is the one set)."""

    def __init__(self, *flags):
        self.flags = flags

    def is_set(self) -> bool:
        return any(f.is_set() for f in self.flags)

    @property
    def reason(self) -> str | None:
        return next((getattr(f, "reason", None) for f in self.flags if f.is_set()), None)


def _malloc_trim() -> None:
    """glibc's ``malloc_trim(0)``: a plan's collision scenes and draws are freed, but the
    heap keeps the pages (the fuzz test's resident memory grew 70-130 MB over 1000
    requests without it).  A no-op off glibc."""
    try:
        ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass


def _limit_malloc_arenas(n: int = 2) -> None:
    """At most ``n`` glibc malloc arenas: every executor thread otherwise gets its own, and the
    collision scenes of successive plans, built in different threads, fragment them (the fuzz
    test's resident memory grew 80-107 MB over 1000 requests).  A no-op off glibc."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.mallopt(-8, n)  # M_ARENA_MAX
    except (OSError, AttributeError):
        pass


def _spin_inputs(executor) -> None:
    try:
        executor.spin()
    except ExternalShutdownException:
        pass


#: Seconds the node may take to shut down once asked before it exits regardless (stacks printed first).
SHUTDOWN_GRACE = 6.0


def _exit_if_stuck(grace: float) -> None:
    """Exit the process ``grace`` seconds from now unless it has ended by then: a stop request must
    stop the node even where a thread hangs in shutdown (seen once in CI, under load: the plan had
    stopped, the process had not).  Every thread's stack goes to stderr first, for the log."""

    def watchdog() -> None:
        time.sleep(grace)
        print(f"pushgrasp serve: shutdown took more than {grace:g} s; exiting (every thread's stack follows)", file=sys.stderr, flush=True)
        faulthandler.dump_traceback(all_threads=True)
        os._exit(0)

    threading.Thread(target=watchdog, name="pushgrasp_shutdown_watchdog", daemon=True).start()


def main(args: list[str] | None = None) -> int:
    """Run the node until SIGINT or SIGTERM (``pushgrasp serve`` and the ament entry point).

    The signals are handled here rather than by rclpy's handlers: with a
    MultiThreadedExecutor those sometimes left ``spin()`` waiting after
    SIGTERM (seen in CI: the process never exited).  A plan in progress is
    cancelled and stops at its next check point (the RRT's time limit, 1 s,
    bounds the longest stretch between two).
    """
    faulthandler.register(signal.SIGUSR1, all_threads=True)  # `kill -USR1 PID` prints every thread's stack
    _limit_malloc_arenas()
    with rclpy_until_signal(args) as stop:
        try:
            node = PushGraspNode()
        except Exception as exc:  # noqa: BLE001 - a bad configuration ends the process with the reason
            print(f"pushgrasp serve: error: {exc}", flush=True)
            return 2
        # What start-up built (the robot, the seed library, the kernels) lives as long as the node: out
        # of the collector's sight, a full collection during a plan (measured 110-130 ms with the GIL
        # held, a cancel request waiting meanwhile) scans only what planning allocates.
        gc.collect()
        gc.freeze()
        executor = MultiThreadedExecutor(num_threads=4)
        executor.add_node(node)
        inputs = SingleThreadedExecutor()
        inputs.add_node(node.inputs)
        input_thread = threading.Thread(target=_spin_inputs, args=(inputs,), name="pushgrasp_inputs", daemon=True)
        input_thread.start()
        try:
            while not stop.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=0.1)  # returns at least every 0.1 s so the signal handler runs
        except ExternalShutdownException:
            pass
        finally:
            node.cancel_planning()  # a plan in progress ends at its next check point, not at its budget
            _exit_if_stuck(SHUTDOWN_GRACE)
            executor.shutdown()
            inputs.shutdown()
            input_thread.join(timeout=5.0)
            node.destroy_node()
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
