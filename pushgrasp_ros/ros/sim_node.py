"""A simulated robot for the ROS loop (`pushgrasp sim`): a MuJoCo world of the robot
(parameter ``robot``, default the WAM with its BarrettHand; ``panda``: built from its URDF), the
table and a scene's objects at true poses drawn from their covariances.

- publishes ``joint_states`` (100 Hz) from the simulation;
- publishes ``detections`` (2 Hz): each object's true pose plus fresh noise
  drawn from its covariance, with that covariance in the message, as a
  perception node would (parameter ``noise`` false: the true poses, the
  covariance still in the message);
- serves ``joint_trajectory_controller/follow_joint_trajectory``
  (control_msgs/action/FollowJointTrajectory) as ros2_control's joint
  trajectory controller does: a goal with unknown or missing joints, no
  points, times that do not increase, non-finite numbers, a multi-DOF part or
  a stamp too old to start is rejected (the log says why); path and goal
  tolerances (the goal's, else ``path_tolerance`` / ``goal_tolerance`` for the
  arm joints; the fingers stall on what they hold and are unconstrained unless
  the goal names them); feedback of desired, actual and error; the result
  codes SUCCESSFUL, PATH_TOLERANCE_VIOLATED and GOAL_TOLERANCE_VIOLATED with
  the joint and the amount named; one goal at a time;
- unless ``execute_topics`` is false (``pushgrasp sim --controller-only``),
  executes every ``planned_trajectory`` it receives as it is, its close and
  lift included (the planner plans and checks both), in a worker thread,
  faster than real time; the fingers close until they stall, as the
  BarrettHand's do;
- executes every ``planned_sequence`` (pushgrasp_msgs/PlanPushGraspResponse)
  of two or more actions action by action, one trajectory per action in
  order, judged by :func:`pushgrasp_ros.validation.mujoco_sequence.execute_sequence`
  (a one-action plan arrives on ``planned_trajectory`` too and runs from there);
- publishes ``execution_outcome`` (``pushgrasp_msgs/ExecutionOutcome``):
  success, the reason, every object's final pose; then draws new true poses
  for the next round (parameter ``redraw``; ``pushgrasp sim --keep-world``: the
  world stays as the execution left it, and the detections report where the
  objects are now);
- ``disturb`` (m, ``--disturb``): at the start of the next execution, once,
  the goal is moved that far sideways (+y), after it was detected and
  planned for: a failure to re-plan from.

The judging (what success means, the failure reasons) is
:func:`pushgrasp_ros.validation.mujoco_arm.execute`'s.
"""

from __future__ import annotations

import dataclasses
import threading
from types import SimpleNamespace

import numpy as np
import rclpy
from control_msgs.action import FollowJointTrajectory
from geometry_msgs.msg import Pose
from pushgrasp_msgs.msg import DetectedObjectArray, ExecutionOutcome, PlanPushGraspResponse
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from pushgrasp_ros.robot.config import load_robot_config
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.robot.trajectory import JointTrajectory as Traj
from pushgrasp_ros.ros.tools import rclpy_until_signal, scene_to_detections
from pushgrasp_ros.scene import load_scene, possible_truth
from pushgrasp_ros.validation.mujoco_arm import build_world, execute, set_configuration


class SimNode(Node):
    def __init__(self, scene_path: str, **kwargs):
        super().__init__("pushgrasp_sim", **kwargs)
        for name, default in (
            ("frame_id", "world"), ("goal", ""), ("seed", 0), ("detection_rate", 2.0), ("joint_state_rate", 100.0), ("redraw", True), ("noise", True),
            ("controller_action", "joint_trajectory_controller/follow_joint_trajectory"), ("path_tolerance", 0.1), ("goal_tolerance", 0.05),
            ("execute_topics", True), ("disturb", 0.0), ("robot", "wam_barrett"),
        ):  # fmt: skip
            self.declare_parameter(name, default)
        p = lambda n: self.get_parameter(n).value  # noqa: E731
        self.scene = load_scene(scene_path)
        self.goal = p("goal") or self.scene.goal
        if self.goal not in {o.id for o in self.scene.objects}:
            raise ValueError(f"goal {self.goal!r} is not an object of {scene_path}")
        self.robot = RobotModel(load_robot_config(robot=str(p("robot"))))
        self.rng = np.random.default_rng([int(p("seed")), 2_718_281])
        self._lock = threading.Lock()
        self._busy = threading.Event()
        self._new_world()
        self._joint_pub = self.create_publisher(JointState, "joint_states", 10)
        self._det_pub = self.create_publisher(DetectedObjectArray, "detections", 10)
        self._out_pub = self.create_publisher(ExecutionOutcome, "execution_outcome", 10)
        self.create_subscription(JointTrajectory, "planned_trajectory", self._on_trajectory, 10)
        self.create_subscription(PlanPushGraspResponse, "planned_sequence", self._on_sequence, 10)
        self._fjt = ActionServer(
            self, FollowJointTrajectory, p("controller_action"), execute_callback=self._follow, goal_callback=self._check_goal, callback_group=ReentrantCallbackGroup()
        )  # fmt: skip
        self.create_timer(1.0 / float(p("joint_state_rate")), self._publish_joints)
        self.create_timer(1.0 / float(p("detection_rate")), self._publish_detections)
        self.executed = 0
        self.get_logger().info(f"sim ready: {len(self.scene.objects)} objects, goal {self.goal}; true poses drawn with seed {p('seed')}")

    # ------------------------------------------------------------------
    def _new_world(self) -> None:
        with self._lock:
            self.true_poses = possible_truth(self.scene, self.rng)
            self.world = build_world(self.robot, self.scene, self.true_poses, self.rng)
            set_configuration(self.world, self.robot.full_q(np.array(self.robot.config.home_joints), None), self.robot)
            self._q = self._read_q()

    def _read_q(self) -> np.ndarray:
        d, w = self.world.data, self.world
        return np.concatenate([d.qpos[w.arm_qpos], d.qpos[w.hand_qpos]]).copy()

    def _publish_joints(self) -> None:
        with self._lock:
            q = self._q.copy()
        msg = JointState(name=list(self.robot.joint_names), position=[float(v) for v in q])
        msg.header.stamp = self.get_clock().now().to_msg()
        self._joint_pub.publish(msg)

    def _publish_detections(self) -> None:
        if self._busy.is_set():
            return  # the scene is being manipulated: no detections of it
        objects = []
        with self._lock:  # the generator and the true poses are shared with the executing thread
            noisy = self.get_parameter("noise").value
            for o in self.scene.objects:
                noise = self.rng.multivariate_normal(np.zeros(3), o.covariance) if noisy and np.any(o.covariance) else np.zeros(3)
                objects.append(dataclasses.replace(o, pose=tuple(float(v) for v in np.asarray(self.true_poses[o.id]) + noise)))
        seen = dataclasses.replace(self.scene, objects=tuple(objects))
        self._det_pub.publish(scene_to_detections(seen, self.get_parameter("frame_id").value, self.get_clock().now().to_msg()))

    def _on_trajectory(self, msg: JointTrajectory) -> None:
        if self.get_parameter("execute_topics").value:
            self._start(self._execute, msg, "pushgrasp_sim_execute")

    def _on_sequence(self, msg: PlanPushGraspResponse) -> None:
        if len(msg.actions) >= 2 and self.get_parameter("execute_topics").value:  # a one-action plan is executed from planned_trajectory
            self._start(self._execute_sequence, msg, "pushgrasp_sim_sequence")

    def _start(self, run, msg, name: str) -> None:
        """``run(msg)`` in a worker thread, or a rejection while another execution runs."""
        if self._busy.is_set():
            self._outcome(False, "rejected: a trajectory is already executing")
            return
        self._busy.set()
        threading.Thread(target=run, args=(msg,), name=name, daemon=True).start()

    def _execute_sequence(self, msg: PlanPushGraspResponse) -> None:
        from pushgrasp_ros.ros.convert import action_json
        from pushgrasp_ros.validation.mujoco_sequence import execute_sequence

        told = None
        try:
            plan = {"actions": [action_json(a) for a in msg.actions]}
            goal = plan["actions"][-1]["object"] or self.goal
            out = execute_sequence(self.world, self.robot, plan, goal)
            with self._lock:
                self._q = self._read_q()
            self.executed += 1
            summary = SimpleNamespace(goal_rise=out["goal_rise"], obstacle_moved=out["others_moved"], max_tracking_error=out["max_tracking_error"])
            told = self._outcome(out["success"], f"{out['reason']} ({len(msg.actions)} actions)", summary, publish=False)
        except Exception as exc:  # noqa: BLE001 - a failed execution is an outcome, not a dead simulator
            self.get_logger().error(f"sequence execution failed: {exc!r}")
            told = self._outcome(False, f"rejected: {exc}", publish=False)
        finally:
            self._done(told)

    def _trajectory(self, msg: JointTrajectory) -> tuple[Traj, float]:
        """The message as the executor's trajectory (stages found from the hand's motion) and its
        aperture; ValueError naming what is wrong (the first reason ros2_control's controller would give)."""
        names = list(msg.joint_names)
        unknown = [n for n in names if n not in self.robot.joint_names]
        missing = [n for n in self.robot.joint_names if n not in names]
        if unknown or missing or len(set(names)) != len(names):
            raise _Invalid(
                f"the trajectory's joints do not match the controller's {list(self.robot.joint_names)}: "
                f"unknown {unknown}, missing {missing}{', some named twice' if len(set(names)) != len(names) else ''}",
                FollowJointTrajectory.Result.INVALID_JOINTS,
            )
        if len(msg.points) < 2:
            raise _Invalid(f"a trajectory of two or more points is needed, got {len(msg.points)}")
        if any(len(pt.positions) != len(names) for pt in msg.points):
            raise _Invalid("every point needs one position per joint")
        order = [names.index(n) for n in self.robot.joint_names]
        t = np.array([pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec for pt in msg.points])
        q = np.array([list(pt.positions) for pt in msg.points])[:, order]
        if not (np.all(np.isfinite(q)) and np.all(np.diff(t) > 0)):
            raise _Invalid("non-finite positions, or times from start that do not increase")
        v = np.gradient(q, t, axis=0)
        # The stages are not in the message: the close is the last stretch of hand motion, the
        # lift (the hand held, the arm rising) what follows it.
        n_arm = len(self.robot.arm_joints)
        moving = np.any(np.abs(np.diff(q[:, n_arm:], axis=0)) > 1e-6, axis=1)  # per interval
        end = int(np.flatnonzero(moving)[-1]) + 1 if moving.any() else len(t) - 1
        k = end - 1
        while k > 0 and moving[k - 1]:
            k -= 1
        aperture = self.robot.hand.aperture_from_joints(q[k, n_arm:])  # the push's aperture, just before closing
        if not moving.any() or self.robot.hand.aperture_from_joints(q[end, n_arm:]) >= aperture:
            return Traj(tuple(self.robot.joint_names), t, q, v, []), aperture  # the hand does not close: a motion, not a grasp
        stages = [("close", float(t[k]), float(t[end]))]
        if end < len(t) - 1:
            stages.append(("lift", float(t[end]), float(t[-1])))
        return Traj(tuple(self.robot.joint_names), t, q, v, stages), aperture

    # -- FollowJointTrajectory ---------------------------------------------------------
    def _check_goal(self, goal) -> GoalResponse:
        """Reject at once what ros2_control's controller rejects, and anything while another execution runs."""
        try:
            if self._busy.is_set():
                raise _Invalid("another trajectory is executing")
            if goal.multi_dof_trajectory.points or goal.multi_dof_trajectory.joint_names:
                raise _Invalid("multi-DOF trajectories are not supported")
            traj, _ = self._trajectory(goal.trajectory)
            stamp = goal.trajectory.header.stamp
            if stamp.sec or stamp.nanosec:
                ends = stamp.sec + 1e-9 * stamp.nanosec + traj.duration
                if ends < self.get_clock().now().nanoseconds * 1e-9:
                    raise _Invalid("the trajectory's header stamp plus its duration is in the past", FollowJointTrajectory.Result.OLD_HEADER_TIMESTAMP)
            for tol in (*goal.path_tolerance, *goal.goal_tolerance):
                if tol.name not in self.robot.joint_names:
                    raise _Invalid(f"a tolerance names the unknown joint {tol.name!r}", FollowJointTrajectory.Result.INVALID_JOINTS)
        except _Invalid as exc:
            self.get_logger().warning(f"follow_joint_trajectory goal rejected ({exc.code_name}): {exc}")
            return GoalResponse.REJECT
        self._busy.set()
        return GoalResponse.ACCEPT

    def _disturb(self) -> None:
        """Move the goal ``disturb`` metres along +y in the world, once (the parameter is then 0)."""
        dy = float(self.get_parameter("disturb").value)
        if dy == 0.0:
            return
        import mujoco

        with self._lock:
            a = self.world.object_qpos[self.goal]
            self.world.data.qpos[a + 1] += dy
            mujoco.mj_forward(self.world.model, self.world.data)
        self.set_parameters([Parameter("disturb", value=0.0)])
        self.get_logger().info(f"disturbed: the goal {self.goal!r} moved {dy:+.3f} m in y before this execution")

    def _settled(self) -> None:
        """After an execution: new true poses (``redraw``), or the world as it is, seen where the objects now stand."""
        from pushgrasp_ros.validation.mujoco_sequence import _pose

        if self.get_parameter("redraw").value:
            self._new_world()
            return
        with self._lock:
            self.true_poses = {oid: _pose(self.world, oid)[0] for oid in self.world.objects}
            self._q = self._read_q()

    def _tolerances(self, given, default: float) -> np.ndarray:
        """Per joint (the robot's order): the goal's position tolerance, else ``default`` for the arm
        joints and none (0: unchecked) for the hand's; -1 erases one."""
        n_arm = len(self.robot.arm_joints)
        tol = np.array([default if i < n_arm else 0.0 for i in range(len(self.robot.joint_names))])
        for t in given:
            i = list(self.robot.joint_names).index(t.name)
            if t.position > 0:
                tol[i] = t.position
            elif t.position < 0:
                tol[i] = 0.0
        return tol

    def _follow(self, goal_handle) -> FollowJointTrajectory.Result:
        Result = FollowJointTrajectory.Result
        goal = goal_handle.request
        res = Result()
        names = list(self.robot.joint_names)
        after = []  # said once the world has settled and the simulator is free: the outcome, the goal's end
        try:
            traj, aperture = self._trajectory(goal.trajectory)
            path_tol = self._tolerances(goal.path_tolerance, float(self.get_parameter("path_tolerance").value))
            goal_tol = self._tolerances(goal.goal_tolerance, float(self.get_parameter("goal_tolerance").value))
            frames = list(np.arange(0.0, traj.duration, 0.01))

            def frame(t, world):  # every 10 ms of simulated time: joint_states, feedback, the path tolerance
                with self._lock:
                    self._q = self._read_q()
                    actual = self._q.copy()
                desired = np.array([np.interp(t, traj.times, traj.positions[:, j]) for j in range(len(names))])
                err = desired - actual
                if int(round(t / 0.01)) % 5 == 0:
                    fb = FollowJointTrajectory.Feedback(joint_names=names)
                    fb.header.stamp = self.get_clock().now().to_msg()
                    fb.desired, fb.actual, fb.error = (JointTrajectoryPoint(positions=[float(v) for v in x]) for x in (desired, actual, err))
                    goal_handle.publish_feedback(fb)
                bad = np.flatnonzero((path_tol > 0) & (np.abs(err) > path_tol))
                if bad.size:
                    j = int(bad[0])
                    raise _PathViolation(f"joint {names[j]} off its path by {abs(err[j]):.4f} (path tolerance {path_tol[j]:g}) at t = {t:.2f} s")

            self._disturb()
            try:
                e = execute(self.world, self.robot, traj, self.goal, aperture, on_frame=frame, frame_times=frames)
            except _PathViolation as exc:
                res.error_code, res.error_string = Result.PATH_TOLERANCE_VIOLATED, str(exc)
                told = self._outcome(False, f"aborted: {res.error_string}", publish=False)
                after += [lambda: self._out_pub.publish(told), goal_handle.abort]
                return res
            with self._lock:
                self._q = self._read_q()
                final = self._q.copy()
            off = np.abs(traj.positions[-1] - final)
            bad = np.flatnonzero((goal_tol > 0) & (off > goal_tol))
            self.executed += 1
            if not traj.stages and e.reason in ("not captured", "dropped on lift"):
                e = dataclasses.replace(e, reason="moved (the trajectory closes no fingers: no grasp to judge)")
            told = self._outcome(e.success, e.reason, e, publish=False)  # the objects as this execution left them
            after.append(lambda: self._out_pub.publish(told))
            if bad.size:
                j = int(bad[0])
                res.error_code = Result.GOAL_TOLERANCE_VIOLATED
                res.error_string = f"joint {names[j]} ended {off[j]:.4f} from its goal (goal tolerance {goal_tol[j]:g})"
                after.append(goal_handle.abort)
                return res
            res.error_code, res.error_string = Result.SUCCESSFUL, f"executed; the grasp: {e.reason}"
            after.append(goal_handle.succeed)
            return res
        except Exception as exc:  # noqa: BLE001 - a failed execution is an outcome, not a dead simulator
            self.get_logger().error(f"follow_joint_trajectory execution failed: {exc!r}")
            res.error_code, res.error_string = Result.INVALID_GOAL, f"execution failed: {exc}"
            after.append(goal_handle.abort)
            return res
        finally:
            self._settled()
            self._busy.clear()
            for say in after:
                say()

    # -- planned_trajectory ------------------------------------------------------------
    def _execute(self, msg: JointTrajectory) -> None:
        told = None
        try:
            try:
                traj, aperture = self._trajectory(msg)
            except _Invalid as exc:
                told = self._outcome(False, f"rejected: {exc}", publish=False)
                return

            def frame(_t, world):  # every 10 ms of simulated time: what joint_states reports
                with self._lock:
                    self._q = self._read_q()

            self._disturb()
            e = execute(self.world, self.robot, traj, self.goal, aperture, on_frame=frame, frame_times=list(np.arange(0.0, traj.duration, 0.01)))
            self.executed += 1
            told = self._outcome(e.success, e.reason, e, publish=False)
        except Exception as exc:  # noqa: BLE001 - a failed execution is an outcome, not a dead simulator
            self.get_logger().error(f"execution failed: {exc!r}")
            told = self._outcome(False, f"rejected: {exc}", publish=False)
        finally:
            self._done(told)

    def _done(self, told: ExecutionOutcome | None) -> None:
        """An execution's end: the world settled (or drawn anew), the simulator free, then the outcome said
        (so that whoever reacts to it finds the simulator ready for the next trajectory)."""
        self._settled()
        self._busy.clear()
        if told is not None:
            self._out_pub.publish(told)

    def _outcome(self, success: bool, reason: str, e=None, publish: bool = True) -> ExecutionOutcome:
        """The execution's outcome, the objects where the world holds them now; published unless ``publish`` is false."""
        out = ExecutionOutcome(success=success, reason=reason, goal_id=self.goal)
        out.header.frame_id = self.get_parameter("frame_id").value
        out.header.stamp = self.get_clock().now().to_msg()
        if e is not None:
            w = self.world
            for oid, body in w.objects.items():
                pose = Pose()
                pose.position.x, pose.position.y, pose.position.z = (float(v) for v in w.data.xpos[body])
                qw, qx, qy, qz = (float(v) for v in w.data.xquat[body])
                pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z = qw, qx, qy, qz
                out.object_ids.append(oid)
                out.final_poses.append(pose)
            out.goal_rise, out.obstacle_moved, out.max_tracking_error = float(e.goal_rise), float(e.obstacle_moved), float(e.max_tracking_error)
        self.get_logger().info(f"execution outcome: {'success' if success else 'failure'} ({reason})")
        if publish:
            self._out_pub.publish(out)
        return out


class _Invalid(ValueError):
    """A trajectory ros2_control's controller would refuse; ``code``: the FollowJointTrajectory result code."""

    def __init__(self, why: str, code: int = FollowJointTrajectory.Result.INVALID_GOAL):
        super().__init__(why)
        self.code = code

    @property
    def code_name(self) -> str:
        R = FollowJointTrajectory.Result
        return {R.INVALID_GOAL: "INVALID_GOAL", R.INVALID_JOINTS: "INVALID_JOINTS", R.OLD_HEADER_TIMESTAMP: "OLD_HEADER_TIMESTAMP"}.get(self.code, str(self.code))


class _PathViolation(RuntimeError):
    """Raised from the execution's frame callback: the arm left its path tolerance, the goal aborts."""


def main(scene_path: str, args: list[str] | None = None) -> int:
    """Run the simulated robot until SIGINT or SIGTERM."""
    with rclpy_until_signal(args) as stop:
        try:
            node = SimNode(scene_path)
        except Exception as exc:  # noqa: BLE001 - a bad scene or parameter ends the process with the reason
            print(f"pushgrasp sim: error: {exc}", flush=True)
            return 2
        executor = MultiThreadedExecutor(num_threads=2)
        executor.add_node(node)
        try:
            while not stop.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=0.1)
        finally:
            executor.shutdown()
            node.destroy_node()
        return 0
