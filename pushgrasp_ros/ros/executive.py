"""``pushgrasp run``: an executive that closes the loop over ROS.

Per attempt, up to ``max_attempts``:

1. **Detect:** wait for a detection set that arrived after the last execution
   (and retreat) ended; it goes with the goal (its ``detections``), so the plan
   is made on what the executive saw.  ``fuse`` (the default): where the arm
   has not moved since the last attempt (a NO_PLAN), this look is fused with
   the earlier ones (:class:`pushgrasp_ros.looks.LookFusion`: a still object
   seen k times, with independent errors, is known k times better).
2. **Plan:** the node's ``plan_push_grasp`` action (feedback logged).  A
   NO_PLAN or any other failure counts as an attempt.
3. **Execute:** every action of the answer in order, each trajectory sent to
   the arm controller's ``follow_joint_trajectory`` action
   (control_msgs/FollowJointTrajectory), as to ros2_control's joint trajectory
   controller.  A result other than SUCCESSFUL ends the attempt.
4. **Check:** ``outcome``: the simulated robot's ``execution_outcome`` for the
   last action (its judge: the goal lifted and held, nothing else moved);
   ``detections``: the next detection set either no longer holds the goal on
   the table or sees it at least ``lift_check`` metres higher than before.

On failure it goes back to 1: the world is not reset, so the next attempt
plans from what the last one left.  Before it does, ``retreat`` (the default)
backs the arm out along the trajectory it last ran (reversed from where the arm
stopped: the fingers open, the hand leaves the way it came), so that the next
plan does not start with the hand among the goal's pose samples.
"""

from __future__ import annotations

import collections
import copy
import math
import time
from dataclasses import dataclass, field

import rclpy
from pushgrasp_msgs.action import PlanPushGrasp as PlanAction
from pushgrasp_msgs.msg import DetectedObjectArray, ExecutionOutcome
from rclpy.action import ActionClient
from sensor_msgs.msg import JointState

from pushgrasp_ros.looks import LookFusion
from pushgrasp_ros.robot.config import TableConfig
from pushgrasp_ros.ros.convert import XY_YAW, detections_to_scene
from pushgrasp_ros.ros.tools import STATUS_NAMES, follow_joint_trajectory, reversed_trajectory
from pushgrasp_ros.scene import SceneError


@dataclass
class ExecutiveOptions:
    goal: str
    planner: str = ""
    max_attempts: int = 3
    time_budget: float = 0.0
    check: str = "outcome"  # outcome | detections
    lift_check: float = 0.05
    plan_action: str = "plan_push_grasp"
    controller_action: str = "joint_trajectory_controller/follow_joint_trajectory"
    detections_topic: str = "detections"
    fuse: bool = True  # fuse the looks taken while the arm stood still (module docstring)
    retreat: bool = True  # after a failed execution, back out along the last trajectory run
    wait: float = 60.0  # seconds to wait for detections, a plan's result, an execution's outcome

    def __post_init__(self) -> None:
        if self.check not in ("outcome", "detections"):
            raise ValueError(f"check must be 'outcome' or 'detections', got {self.check!r}")
        if not 1 <= self.max_attempts <= 100:
            raise ValueError(f"max_attempts must be in [1, 100], got {self.max_attempts}")


@dataclass
class Attempt:
    plan: str  # the plan's status name
    message: str
    actions: int = 0
    execution: str = ""  # the controller's result, per action, the last's
    outcome: str = ""
    success: bool = False
    retreat: str = ""  # the controller's result for the way back, where there was one
    ran: object = field(default=None, repr=False)  # the last trajectory sent (not in the JSON)

    def to_json(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k != "ran"}


@dataclass
class Run:
    attempts: list[Attempt] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return bool(self.attempts) and self.attempts[-1].success

    def to_json(self) -> dict:
        return {"success": self.success, "attempts": [a.to_json() for a in self.attempts]}


def run_executive(opts: ExecutiveOptions, node=None, log=print) -> Run:
    """The loop of the module's docstring; ``node``: an rclpy node to use (default: one of its own)."""
    own = node is None
    if own:
        rclpy.init()
        node = rclpy.create_node("pushgrasp_executive")
    sets: list[tuple[float, DetectedObjectArray]] = []
    outcomes: list[tuple[float, ExecutionOutcome]] = []
    joints: collections.deque[JointState] = collections.deque(maxlen=1)  # the latest
    subs = [
        node.create_subscription(JointState, "joint_states", lambda m: joints.append(m), 10),
        node.create_subscription(DetectedObjectArray, opts.detections_topic, lambda m: sets.append((time.monotonic(), m)), 10),
        node.create_subscription(ExecutionOutcome, "execution_outcome", lambda m: outcomes.append((time.monotonic(), m)), 10),
    ]
    planner = ActionClient(node, PlanAction, opts.plan_action)
    run = Run()
    try:
        if not planner.wait_for_server(timeout_sec=opts.wait):
            raise RuntimeError(f"no {opts.plan_action} action server within {opts.wait:g} s (is `pushgrasp serve` running?)")
        since = time.monotonic()
        looks = LookFusion()
        for k in range(opts.max_attempts):
            before = _fresh(node, sets, since, opts.wait, n=1)
            fused = _fused(looks, before, opts.goal, log) if opts.fuse else None
            att = _attempt(node, planner, opts, log, fused or before)
            if att.execution:
                looks.reset()  # the arm moved: the world may have changed
            run.attempts.append(att)
            if att.plan == "SUCCESS" and att.execution == "SUCCESSFUL":
                ended = time.monotonic()
                att.success, att.outcome = _check(node, opts, outcomes, sets, before, ended)
            log(f"attempt {k + 1}: plan {att.plan} ({att.actions} actions) -> execution {att.execution or '-'} -> {att.outcome or att.message}")
            if att.success:
                break
            if opts.retreat and att.ran is not None and k + 1 < opts.max_attempts:
                att.retreat = _retreat(node, att.ran, joints, opts, log)
            since = time.monotonic()
    finally:
        for s in subs:
            node.destroy_subscription(s)
        planner.destroy()
        if own:
            node.destroy_node()
            rclpy.try_shutdown()
    return run


def _fresh(node, sets: list, since: float, wait: float, n: int) -> DetectedObjectArray:
    """The ``n``-th detection set that arrived after ``since`` (monotonic)."""
    end = time.monotonic() + wait
    while sum(t > since for t, _ in sets) < n:
        if time.monotonic() > end:
            raise RuntimeError(f"no fresh detection set within {wait:g} s")
        rclpy.spin_once(node, timeout_sec=0.05)
    return [m for t, m in sets if t > since][n - 1]


#: A table that holds every detection: the executive does not know the robot's.
_ANY_TABLE = TableConfig(size=(1e3, 1e3), center=(0.0, 0.0))


def _fused(looks: LookFusion, msg: DetectedObjectArray, goal: str, log) -> DetectedObjectArray | None:
    """``msg`` with each object's (x, y, yaw) and its covariance block fused with the looks
    held (everything else as detected); ``None`` where no object was fused (or the set does not
    read as a scene: the planning node says what is wrong with it), so ``msg`` will do."""
    try:  # read as a scene only for its poses and covariances: any table will do (the node checks against its own)
        scene = detections_to_scene(list(msg.objects), goal, _ANY_TABLE, None)
    except (SceneError, ValueError):
        looks.reset()
        return None
    seen = looks.add(scene)
    if all(n == 1 for n in looks.looks.values()):
        return None
    out = copy.deepcopy(msg)
    for d, o in zip(out.objects, seen.objects, strict=True):
        pose = d.pose.pose
        pose.position.x, pose.position.y = o.pose[0], o.pose[1]
        pose.orientation.x = pose.orientation.y = 0.0
        pose.orientation.z, pose.orientation.w = math.sin(o.pose[2] / 2), math.cos(o.pose[2] / 2)
        cov = list(d.pose.covariance)
        for i, a in enumerate(XY_YAW):
            for j, b in enumerate(XY_YAW):
                cov[6 * a + b] = float(o.covariance[i, j])
        d.pose.covariance = cov
    sd = math.sqrt(max(seen.object(goal).covariance[0, 0], 0.0))
    log(f"planning on {looks.looks[goal]} fused looks of {goal!r} (x std {100 * sd:.1f} cm): the arm has not moved since")
    return out


def _attempt(node, planner: ActionClient, opts: ExecutiveOptions, log, detections: DetectedObjectArray | None = None) -> Attempt:
    goal = PlanAction.Goal(goal_id=opts.goal, planner=opts.planner, time_budget=float(opts.time_budget))
    if detections is not None:
        goal.detections = detections
    fut = planner.send_goal_async(goal)
    rclpy.spin_until_future_complete(node, fut, timeout_sec=opts.wait)
    handle = fut.result()
    if handle is None or not handle.accepted:
        return Attempt("REJECTED", "the planning node refused the goal (busy, or shutting down: see its log)")
    done = handle.get_result_async()
    rclpy.spin_until_future_complete(node, done, timeout_sec=opts.wait + max(opts.time_budget, 5.0))
    if not done.done():
        handle.cancel_goal_async()
        return Attempt("TIMEOUT", "no plan within the wait")
    res = done.result().result
    att = Attempt(STATUS_NAMES.get(res.status, str(res.status)).upper(), res.message, len(res.actions))
    if res.status != res.SUCCESS:
        return att
    for a in res.actions or []:
        att.ran = a.trajectory
        code, why = follow_joint_trajectory(node, a.trajectory, action=opts.controller_action, timeout=opts.wait + 120.0)
        att.execution = code
        if code != "SUCCESSFUL":
            att.message = why
            break
    return att


def _retreat(node, trajectory, joints, opts: ExecutiveOptions, log) -> str:
    """Back out along ``trajectory`` from where the arm stands (its latest joint_states); the controller's result."""
    current = None
    if joints:
        js = joints[-1]
        pos = dict(zip(js.name, js.position, strict=False))
        if all(n in pos for n in trajectory.joint_names):
            current = [pos[n] for n in trajectory.joint_names]
    back = reversed_trajectory(trajectory, current)
    if back is None:
        return "NONE"
    code, why = follow_joint_trajectory(node, back, action=opts.controller_action, timeout=opts.wait + 120.0)
    log(f"retreat along the last trajectory ({len(back.points)} points): {code}{'' if code == 'SUCCESSFUL' else f' ({why})'}")
    return code


def _check(node, opts: ExecutiveOptions, outcomes: list, sets: list, before: DetectedObjectArray, ended: float) -> tuple[bool, str]:
    """Whether the goal was lifted: the simulated robot's judgement, or what the next detections see."""
    end = time.monotonic() + opts.wait
    if opts.check == "outcome":
        while not any(t >= ended - 1.0 for t, _ in outcomes):  # the controller's result and the outcome race
            if time.monotonic() > end:
                return False, f"no execution_outcome within {opts.wait:g} s"
            rclpy.spin_once(node, timeout_sec=0.05)
        o = [m for t, m in outcomes if t >= ended - 1.0][-1]
        return bool(o.success), f"outcome: {o.reason}"
    after = _fresh(node, sets, ended, opts.wait, n=1)
    z0 = next((o.pose.pose.position.z for o in before.objects if o.id == opts.goal), None)
    z1 = next((o.pose.pose.position.z for o in after.objects if o.id == opts.goal), None)
    if z1 is None:
        return True, "the goal is no longer detected on the table"
    if z0 is not None and z1 - z0 >= opts.lift_check:
        return True, f"the goal is detected {100 * (z1 - z0):.1f} cm higher"
    return False, "the goal is still detected where it stood"
