"""A robot's kinematic model (Pinocchio) and hand configurations, for any ``config/robots/*.yaml``.

Frames: ``W`` world (table frame, z up), ``B`` robot base (Pinocchio's
universe), ``T`` tool frame (palm centre, z out of the palm, y towards the
left finger: F3 on the BarrettHand).  Configuration ``q`` (Pinocchio, mimic
joints folded): the arm joints, then the hand's.  The WAM + BarrettHand: 7 arm
joints, the spread (F1, F2 together), and the proximal joints of F1, F2, F3;
each distal joint follows its proximal at 1/3 (URDF ``mimic``).  The Panda: 7
arm joints and one finger joint (the other finger its mimic).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pushgrasp_ros.hand.barrett import BarrettHandGeometry
from pushgrasp_ros.hand.parallel import GripperShapes, ParallelGripper
from pushgrasp_ros.mechanics.topple import PusherPart
from pushgrasp_ros.robot.config import BARRETT_JOINTS, WAM_ARM_JOINTS, RobotConfig
from pushgrasp_ros.shapes import convex_hull_2d, geometry_points, surface_points

#: The WAM's joints (the default robot); a model's own are ``RobotModel.arm_joints`` / ``hand_joints``.
ARM_JOINTS = WAM_ARM_JOINTS
HAND_JOINTS = BARRETT_JOINTS


def se3_from_matrix(T: np.ndarray) -> pin.SE3:
    return pin.SE3(np.asarray(T[:3, :3], dtype=float), np.asarray(T[:3, 3], dtype=float))


def se3_from_pose(xyz_quat) -> pin.SE3:
    """SE3 from (x, y, z, qx, qy, qz, qw); the quaternion is normalised."""
    x, y, z, qx, qy, qz, qw = map(float, xyz_quat)
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if not all(math.isfinite(v) for v in (x, y, z, qx, qy, qz, qw)) or n < 1e-9:
        raise ValueError(f"pose {xyz_quat!r} needs finite values and a non-zero quaternion")
    return pin.SE3(pin.Quaternion(qw / n, qx / n, qy / n, qz / n).matrix(), np.array([x, y, z]))


def pose_from_se3(X: pin.SE3) -> list[float]:
    q = pin.Quaternion(X.rotation)
    return [*map(float, X.translation), float(q.x), float(q.y), float(q.z), float(q.w)]


def push_tool_pose(x: float, y: float, yaw: float, z: float) -> pin.SE3:
    """Tool pose in the world for pushing along ``yaw`` with the palm at (x, y, z).

    The palm normal (tool z) is horizontal along (cos yaw, sin yaw), tool y
    points left of the push (towards F3) and tool x points down, so F1 and F2
    stack vertically: exactly the planar hand of the mechanics.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    z_t = np.array([c, s, 0.0])
    y_t = np.array([-s, c, 0.0])
    x_t = np.cross(y_t, z_t)
    return pin.SE3(np.column_stack([x_t, y_t, z_t]), np.array([x, y, z]))


@dataclass(frozen=True)
class JointLimits:
    lower: np.ndarray  # [n_arm]
    upper: np.ndarray  # [n_arm]
    velocity: np.ndarray  # [n_arm] rad/s


class RobotModel:
    """Pinocchio model of the arm and hand, mounted as ``config`` says.

    ``hand``: the BarrettHand's geometry (a ``barrett`` hand; default its published
    numbers).  A ``parallel`` hand is built from the model's collision shapes.
    """

    def __init__(self, config: RobotConfig | None = None, hand: BarrettHandGeometry | None = None):
        self.config = config or RobotConfig()
        c = self.config
        self.urdf_path = str(c.urdf)
        self.arm_joints = tuple(c.arm_joints)
        self.hand_joints = tuple(c.hand.joints)
        self.hand_links = tuple(c.hand.links)
        if len(self.arm_joints) < 6:
            raise ValueError(f"robot {c.name!r}: {len(self.arm_joints)} arm joints; a push-grasp needs a 6-DoF arm at least (the tool's pose)")
        self.model = pin.buildModelFromUrdf(self.urdf_path, mimic=True)
        for n in self.arm_joints + self.hand_joints:
            if not self.model.existJointName(n):
                raise ValueError(f"robot {c.name!r}: no joint {n!r} in {self.urdf_path}")
        self.arm_q_idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in self.arm_joints])
        #: The arm's joint count: every arm path is [k, n_arm].
        self.n_arm = len(self.arm_q_idx)
        self.hand_q_idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in self.hand_joints])
        if c.tool_parent:
            self._add_tool_frame(c.tool_frame, c.tool_parent, c.tool_origin)
        if not self.model.existFrame(c.tool_frame):
            raise ValueError(f"robot {c.name!r}: no tool frame {c.tool_frame!r} in {self.urdf_path} (robot.tool_frame)")
        self.tool_id = self.model.getFrameId(c.tool_frame)
        self.data = self.model.createData()
        if c.hand.kind == "barrett":
            self.hand = hand or BarrettHandGeometry(capture_margin=c.grasp.capture_margin, settle_push=c.grasp.settle_push)
        else:
            if len(self.hand_q_idx) != 1:
                raise ValueError(f"a parallel gripper has one actuated finger joint, got {len(self.hand_q_idx)}")
            shapes = GripperShapes(
                self.model, self.collision_model(), self.tool_id, int(self.hand_q_idx[0]), self.hand_joints[0], str(self.urdf_path), (_gripper_of, (c,)),
            )  # fmt: skip
            self.hand = ParallelGripper(
                shapes, c.hand.palm, tuple(c.hand.fingers), capture_margin=c.grasp.capture_margin, settle_push=c.grasp.settle_push, split=dict(c.hand.split), open_limit=c.hand.open_limit, hold_friction=c.hand.hold_friction,
            )  # fmt: skip
        lo = self.model.lowerPositionLimit[self.arm_q_idx].copy()
        hi = self.model.upperPositionLimit[self.arm_q_idx].copy()
        vel = self.model.velocityLimit[self.arm_q_idx].copy()
        self.limits = JointLimits(lo, hi, vel)
        self.hand_velocity = self.model.velocityLimit[self.hand_q_idx].copy()
        self.X_WB = se3_from_matrix(self.config.X_WB)
        self.X_BW = self.X_WB.inverse()
        self.shoulder, self.tool_to_wrist, self.arm_reach = self._arm_geometry()

    def _add_tool_frame(self, name: str, parent: str, origin=()) -> None:
        """A tool frame on ``parent``'s z axis at the front of the parent link's collision shapes (the palm),
        or at ``origin`` (x, y, z, roll, pitch, yaw) on ``parent`` where given."""
        m = self.model
        if not m.existFrame(parent, pin.FrameType.BODY) and not m.existFrame(parent):
            raise ValueError(f"robot {self.config.name!r}: no frame {parent!r} (robot.tool_parent) in {self.urdf_path}")
        pid = m.getFrameId(parent, pin.FrameType.BODY) if m.existFrame(parent, pin.FrameType.BODY) else m.getFrameId(parent)
        P = m.frames[pid].placement  # in the parent joint's frame
        if len(origin):
            X = P * pin.SE3(pin.rpy.rpyToMatrix(*origin[3:]), np.array(origin[:3], dtype=float))
            m.addFrame(pin.Frame(name, m.frames[pid].parentJoint, pid, X, pin.FrameType.OP_FRAME))
            self._collision_model = None
            return
        front = -np.inf
        for go in self.collision_model().geometryObjects:
            if go.parentFrame == pid:
                v = geometry_points(go.geometry)
                X = P.actInv(go.placement)
                front = max(front, float(np.max(v @ X.rotation[2] + X.translation[2])))
        if not np.isfinite(front):
            raise ValueError(f"robot {self.config.name!r}: {parent!r} has no collision shapes to find the palm on")
        X = P * pin.SE3(np.eye(3), np.array([0.0, 0.0, front]))
        m.addFrame(pin.Frame(name, m.frames[pid].parentJoint, pid, X, pin.FrameType.OP_FRAME))
        self._collision_model = None  # parsed again with the new frame in the model

    def _arm_geometry(self) -> tuple[np.ndarray, float, float]:
        """Shoulder (base frame [3]), tool-to-wrist distance and shoulder-to-wrist reach (m), from the chain.

        Shoulder: the second arm joint's origin, which must not move with the joints (it lies on
        the first joint's axis).  Wrist: the first of the last arm joints whose origins lie on the
        tool's z axis (the WAM's wrist centre; the Panda's flange joint), ``tool_to_wrist`` behind
        the tool.  Reach: an upper bound of the shoulder-to-wrist distance over every
        configuration, the lengths of the chain's rigid pieces added up (a vector that lies along
        the next joint's axis turns with nothing and stays one piece).
        """
        m, d = self.model, self.model.createData()
        joints = [m.getJointId(n) for n in self.arm_joints]
        rng = np.random.default_rng(0)
        qs = [pin.neutral(m)] + [self.full_q(self.random_arm_q(rng)) for _ in range(2)]
        origins = []
        for q in qs:
            pin.framesForwardKinematics(m, d, q)
            X_T = d.oMf[self.tool_id]
            origins.append(([d.oMi[j].translation.copy() for j in joints], [X_T.actInv(d.oMi[j].translation) for j in joints]))
        shoulder = origins[0][0][1]
        if any(np.linalg.norm(o[0][1] - shoulder) > 1e-9 for o in origins):
            raise ValueError(f"robot {self.config.name!r}: the second arm joint's origin moves with the first; no fixed shoulder")
        wrist = None
        for k in range(len(joints) - 1, 1, -1):
            if all(np.hypot(o[1][k][0], o[1][k][1]) < 1e-9 and abs(o[1][k][2] - origins[0][1][k][2]) < 1e-9 for o in origins):
                wrist = k
            else:
                break
        if wrist is None:
            raise ValueError(f"robot {self.config.name!r}: no arm joint's origin lies on the tool's z axis (a wrist)")
        tool_to_wrist = float(-origins[0][1][wrist][2])
        reach, v = 0.0, np.zeros(3)  # v: the wrist in joint k's frame, while it is one rigid piece
        for k in range(wrist, 1, -1):
            jm = m.joints[joints[k]]
            axis = {"JointModelRX": (1, 0, 0), "JointModelRY": (0, 1, 0), "JointModelRZ": (0, 0, 1)}.get(jm.shortname())
            axis = np.array(axis, dtype=float) if axis is not None else np.asarray(getattr(jm, "axis", (0, 0, 0)), dtype=float)
            n = float(np.linalg.norm(v))
            if n > 1e-12 and np.linalg.norm(np.cross(v / n, axis)) > 1e-9:
                reach += math.hypot(*v)
                v = np.zeros(3)
            M = m.jointPlacements[joints[k]]
            v = M.translation + M.rotation @ v
        reach += math.hypot(*v)
        return shoulder, tool_to_wrist, reach

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the arm and hand joints (the trajectories' order)."""
        return self.arm_joints + self.hand_joints

    def hand_q(self, aperture: float | None) -> np.ndarray:
        """The hand joints for a push aperture (m); ``None``: the hand's zero pose (the WAM: all angles 0; the Panda: closed)."""
        return self.hand.joint_positions(aperture)

    def full_q(self, arm_q: np.ndarray, hand_q: np.ndarray | float | None = None) -> np.ndarray:
        """Pinocchio ``q`` from the arm joints and a hand state (its joint values or an aperture)."""
        q = np.zeros(self.model.nq)
        q[self.arm_q_idx] = arm_q
        if hand_q is None or np.isscalar(hand_q):
            hand_q = self.hand_q(None if hand_q is None else float(hand_q))
        q[self.hand_q_idx] = hand_q
        return q

    def full_q_batch(self, positions: np.ndarray) -> np.ndarray:
        """Pinocchio ``q`` [n, nq] of trajectory positions [n, n_arm + hand joints] (arm, then hand), as :meth:`full_q` of each."""
        P = np.asarray(positions, dtype=float)
        n_arm = len(self.arm_q_idx)
        Q = np.zeros((len(P), self.model.nq))
        Q[:, self.arm_q_idx] = P[:, :n_arm]
        Q[:, self.hand_q_idx] = P[:, n_arm:]
        return Q

    def within_limits(self, arm_q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(arm_q >= self.limits.lower - tol) and np.all(arm_q <= self.limits.upper + tol))

    def tool_pose(self, q: np.ndarray) -> pin.SE3:
        """Tool frame in the world for a full ``q``."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.X_WB * self.data.oMf[self.tool_id]

    def frame_pose(self, q: np.ndarray, frame: str) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        m = self.model  # a link's own frame where a fixed joint of the same name has one too (the Z1's gripperStator)
        fid = m.getFrameId(frame, pin.FrameType.BODY) if m.existFrame(frame, pin.FrameType.BODY) else m.getFrameId(frame)
        return self.X_WB * self.data.oMf[fid]

    def collision_model(self) -> pin.GeometryModel:
        """A fresh copy of the URDF's collision shapes (parsed once per robot model)."""
        if getattr(self, "_collision_model", None) is None:
            self._collision_model = pin.buildGeomFromUrdf(self.model, self.urdf_path, pin.GeometryType.COLLISION, package_dirs=self.config.package_dirs)
        return self._collision_model.copy()

    def tool_chain(self) -> tuple[list[tuple[np.ndarray, np.ndarray, int]], np.ndarray] | None:
        """The joints from the root to the tool frame (:func:`revolute_chain`), once."""
        if not hasattr(self, "_tool_chain"):
            self._tool_chain = revolute_chain(self.model, self.tool_id, self.arm_q_idx)
        return self._tool_chain

    def random_arm_q(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.limits.lower, self.limits.upper)

    def pusher_parts(self, aperture: float) -> list[PusherPart]:
        """The hand's collision shapes while it pushes open at ``aperture``: each one's section in the
        hand plane (x along the push, y left) and its lowest and highest points above the table, the
        tool at ``push_height`` (:mod:`pushgrasp_ros.mechanics.topple`).  Computed once per aperture."""
        cache = self.__dict__.setdefault("_pusher_parts", {})
        key = round(float(aperture), 9)
        if key not in cache:
            m = self.model
            d, gm = m.createData(), self.collision_model()
            gd = pin.GeometryData(gm)
            pin.framesForwardKinematics(m, d, self.full_q(np.zeros(self.n_arm), float(aperture)))
            pin.updateGeometryPlacements(m, d, gm, gd)
            X_T = d.oMf[self.tool_id]
            parts = []
            for i, go in enumerate(gm.geometryObjects):
                if m.frames[go.parentFrame].name not in self.hand_links:
                    continue
                X = X_T.actInv(gd.oMg[i])
                p = geometry_points(go.geometry) @ X.rotation.T + X.translation  # tool frame: x down while pushing
                height = self.config.push_height - p[:, 0]
                f = surface_points(go.geometry) @ X.rotation.T + X.translation
                surface = np.column_stack([f[:, 2], f[:, 1], self.config.push_height - f[:, 0]])
                parts.append(PusherPart(convex_hull_2d(np.column_stack([p[:, 2], p[:, 1]])), float(height.min()), float(height.max()), surface))
            cache[key] = parts
        return cache[key]


def revolute_chain(model: pin.Model, frame_id: int, arm_q_idx) -> tuple[list[tuple[np.ndarray, np.ndarray, int]], np.ndarray] | None:
    """The joints from the root to frame ``frame_id`` as (placement [4, 4], unit axis [3], arm
    index) each, and the frame's placement on the last one [4, 4]; ``None`` unless every one is a
    revolute joint of ``arm_q_idx`` (what :func:`~pushgrasp_ros.robot.ik.solve_ik_batch` handles).
    The chain is as long as the arm: 7 joints for the WAM and the Panda, 6 for a 6-DoF arm."""
    frame = model.frames[frame_id]
    axes = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}
    arm = {int(q): k for k, q in enumerate(arm_q_idx)}
    chain, j = [], frame.parentJoint
    while j > 0:
        jm = model.joints[j]
        kind = jm.shortname()
        if kind in axes:
            axis = np.array(axes[kind])
        elif kind == "JointModelRevoluteUnaligned":
            axis = np.asarray(jm.axis, dtype=float)
        else:
            return None
        if jm.idx_q not in arm:
            return None
        chain.append((model.jointPlacements[j].homogeneous, axis / np.linalg.norm(axis), arm[jm.idx_q]))
        j = model.parents[j]
    return chain[::-1], frame.placement.homogeneous


@functools.lru_cache(maxsize=4)
def _gripper_of(config: RobotConfig) -> ParallelGripper:
    """The parallel gripper of a robot config (a worker process's copy of a pickled gripper)."""
    return RobotModel(config).hand
