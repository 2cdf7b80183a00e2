"""The WAM + BarrettHand kinematic model (Pinocchio) and hand configurations.

Frames: ``W`` world (table frame, z up), ``B`` robot base (Pinocchio's
universe), ``T`` tool frame (palm centre, z out of the palm, y towards F3).
Configuration ``q`` (Pinocchio, mimic joints folded): 7 arm joints, the
spread (F1, F2 together), and the proximal joints of F1, F2, F3; each distal
joint follows its proximal at 1/3 (URDF ``mimic``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pushgrasp_ros.hand.barrett import BarrettHandGeometry
from pushgrasp_ros.robot.config import RobotConfig

ARM_JOINTS = ("wam_j1", "wam_j2", "wam_j3", "wam_j4", "wam_j5", "wam_j6", "wam_j7")
HAND_JOINTS = ("bh_f1_spread", "bh_f1_proximal", "bh_f2_proximal", "bh_f3_proximal")
TOOL_FRAME = "bh_tool"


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
    lower: np.ndarray  # [7]
    upper: np.ndarray  # [7]
    velocity: np.ndarray  # [7] rad/s


class RobotModel:
    """Pinocchio model of the arm and hand, mounted as ``config`` says."""

    def __init__(self, config: RobotConfig | None = None, hand: BarrettHandGeometry | None = None):
        self.config = config or RobotConfig()
        self.hand = hand or BarrettHandGeometry()
        self.urdf_path = str(self.config.urdf)
        self.model = pin.buildModelFromUrdf(self.urdf_path, mimic=True)
        self.data = self.model.createData()
        self.tool_id = self.model.getFrameId(TOOL_FRAME)
        self.arm_q_idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in ARM_JOINTS])
        self.hand_q_idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in HAND_JOINTS])
        lo = self.model.lowerPositionLimit[self.arm_q_idx].copy()
        hi = self.model.upperPositionLimit[self.arm_q_idx].copy()
        vel = self.model.velocityLimit[self.arm_q_idx].copy()
        self.limits = JointLimits(lo, hi, vel)
        self.hand_velocity = self.model.velocityLimit[self.hand_q_idx].copy()
        self.X_WB = se3_from_matrix(self.config.X_WB)
        self.X_BW = self.X_WB.inverse()

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the configuration's entries, in ``q`` order."""
        return ARM_JOINTS + HAND_JOINTS

    def hand_q(self, aperture: float | None) -> np.ndarray:
        """Spread and proximal angles [4] for a push aperture (m); ``None``: closed-fingers pose 0."""
        if aperture is None:
            return np.zeros(4)
        q2 = self.hand.q2_from_aperture(aperture)
        return np.array([0.0, q2, q2, q2])

    def full_q(self, arm_q: np.ndarray, hand_q: np.ndarray | float | None = None) -> np.ndarray:
        """Pinocchio ``q`` from 7 arm joints and a hand state (4 angles or an aperture)."""
        q = np.zeros(self.model.nq)
        q[self.arm_q_idx] = arm_q
        if hand_q is None or np.isscalar(hand_q):
            hand_q = self.hand_q(None if hand_q is None else float(hand_q))
        q[self.hand_q_idx] = hand_q
        return q

    def within_limits(self, arm_q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(arm_q >= self.limits.lower - tol) and np.all(arm_q <= self.limits.upper + tol))

    def tool_pose(self, q: np.ndarray) -> pin.SE3:
        """Tool frame in the world for a full ``q``."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.X_WB * self.data.oMf[self.tool_id]

    def frame_pose(self, q: np.ndarray, frame: str) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.X_WB * self.data.oMf[self.model.getFrameId(frame)]

    def collision_model(self) -> pin.GeometryModel:
        """A fresh copy of the URDF's collision shapes (parsed once per robot model)."""
        if getattr(self, "_collision_model", None) is None:
            self._collision_model = pin.buildGeomFromUrdf(self.model, self.urdf_path, pin.GeometryType.COLLISION)
        return self._collision_model.copy()

    def tool_chain(self) -> tuple[list[tuple[np.ndarray, np.ndarray, int]], np.ndarray] | None:
        """The joints from the root to the tool frame as (placement [4, 4], unit axis [3], arm
        index) each, and the tool's placement on the last one [4, 4]; ``None`` unless every one
        is a revolute arm joint (what :func:`~pushgrasp_ros.robot.ik.solve_ik_batch` handles)."""
        if not hasattr(self, "_tool_chain"):
            m = self.model
            frame = m.frames[self.tool_id]
            axes = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}
            arm = {int(q): k for k, q in enumerate(self.arm_q_idx)}
            chain, j, ok = [], frame.parentJoint, True
            while j > 0:
                jm = m.joints[j]
                kind = jm.shortname()
                if kind in axes:
                    axis = np.array(axes[kind])
                elif kind == "JointModelRevoluteUnaligned":
                    axis = np.asarray(jm.axis, dtype=float)
                else:
                    ok = False
                    break
                if jm.idx_q not in arm:
                    ok = False
                    break
                chain.append((m.jointPlacements[j].homogeneous, axis / np.linalg.norm(axis), arm[jm.idx_q]))
                j = m.parents[j]
            self._tool_chain = (chain[::-1], frame.placement.homogeneous) if ok else None
        return self._tool_chain

    def random_arm_q(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.limits.lower, self.limits.upper)
