"""Inverse kinematics of the tool frame: damped least squares with joint limits.

:func:`solve_ik` reaches an SE(3) target from a seed, with bounded random
restarts (seeded ``rng``); each attempt runs in a numba kernel
(:mod:`pushgrasp_ros.robot.ik_kernel`, compiled ahead of time where
:mod:`pushgrasp_ros.compiled` built it) when the tool hangs on a chain of
revolute joints, in Python with Pinocchio otherwise.  :func:`solve_ik_batch`
reaches many targets in one compiled call.  :func:`cartesian_path_ik` follows a straight
Cartesian line (the push) with consecutive configurations close together:
the paper's "smooth inverse-kinematic solution".
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pushgrasp_ros.robot.model import RobotModel


@dataclass(frozen=True)
class IKOptions:
    """Options of the IK solver.

    pos_tol: position tolerance (m); rot_tol: orientation tolerance (rad).
    max_iterations: DLS iterations per attempt.
    restarts: random restarts after the seeded attempt fails.
    damping: DLS damping lambda^2.
    max_step: largest joint change per iteration (rad).
    """

    pos_tol: float = 1e-4
    rot_tol: float = 1e-3
    max_iterations: int = 60
    restarts: int = 20
    damping: float = 1e-6
    max_step: float = 0.5

    def __post_init__(self) -> None:
        for name in ("pos_tol", "rot_tol", "damping", "max_step"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"IKOptions.{name} must be positive, got {v!r}")
        if self.max_iterations < 1 or self.restarts < 0:
            raise ValueError("IKOptions.max_iterations must be >= 1 and restarts >= 0")


class IKStatus(enum.Enum):
    REACHED = "reached"
    NOT_REACHED = "not_reached"


@dataclass(frozen=True)
class IKResult:
    status: IKStatus
    arm_q: np.ndarray  # [n_arm], the best configuration found
    position_error: float  # m
    rotation_error: float  # rad
    iterations: int
    attempts: int
    message: str

    @property
    def reached(self) -> bool:
        return self.status is IKStatus.REACHED

    def to_json(self, joint_names) -> dict:
        return {
            "status": self.status.value,
            "message": self.message,
            "joint_names": list(joint_names),
            "positions": [float(v) for v in self.arm_q],
            "position_error": self.position_error,
            "rotation_error": self.rotation_error,
            "iterations": self.iterations,
            "attempts": self.attempts,
        }


def _chain_arrays(robot: RobotModel):
    """The robot's tool chain as the compiled kernel takes it, or None (then IK runs in Python)."""
    if not hasattr(robot, "_ik_chain_arrays"):
        chain = robot.tool_chain()
        if chain is None:
            robot._ik_chain_arrays = None
        else:
            joints, tool = chain
            robot._ik_chain_arrays = (
                np.ascontiguousarray([j[0] for j in joints], dtype=float),
                np.ascontiguousarray([j[1] for j in joints], dtype=float),
                np.array([j[2] for j in joints], dtype=np.int64),
                np.ascontiguousarray(tool, dtype=float),
            )
    return robot._ik_chain_arrays


def _dls(robot: RobotModel, X_BT_target: pin.SE3, arm_q: np.ndarray, hand_q: np.ndarray, opts: IKOptions):
    """One attempt from ``arm_q``: (arm q, last error [6], iterations, reached); compiled when the chain allows."""
    chain = _chain_arrays(robot)
    if chain is None:
        return _dls_python(robot, X_BT_target, arm_q, hand_q, opts)
    from pushgrasp_ros.compiled import IK, kernel

    q = np.clip(np.array(arm_q, dtype=float), robot.limits.lower, robot.limits.upper)
    err = np.empty(6)
    it, ok = kernel(IK).dls_attempt(
        X_BT_target.translation, X_BT_target.rotation, q, *chain, robot.limits.lower, robot.limits.upper,
        opts.pos_tol, opts.rot_tol, opts.max_iterations, opts.damping, opts.max_step, err,
    )
    return q, err, it, ok


def warm_up(robot: RobotModel) -> float:
    """Load (or compile, the first time after an install) the kernel of :func:`solve_ik`: seconds it took."""
    t = time.perf_counter()
    if _chain_arrays(robot) is not None:
        home = np.array(robot.config.home_joints)
        X = robot.X_BW * robot.tool_pose(robot.full_q(home, None))
        _dls(robot, X, home, robot.hand_q(None), IKOptions(max_iterations=2))
    return time.perf_counter() - t


def _dls_python(robot: RobotModel, X_BT_target: pin.SE3, arm_q: np.ndarray, hand_q: np.ndarray, opts: IKOptions):
    """The reference iteration with Pinocchio's kinematics (any joint types; hand joints held at ``hand_q``)."""
    model, data, fid = robot.model, robot.data, robot.tool_id
    lo, hi = robot.limits.lower, robot.limits.upper
    q = robot.full_q(arm_q, hand_q)
    idx = robot.arm_q_idx
    err = np.zeros(6)
    for it in range(1, opts.max_iterations + 1):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacement(model, data, fid)
        iMd = data.oMf[fid].actInv(X_BT_target)
        err = pin.log6(iMd).vector  # [6] in the tool frame: (linear, angular)
        if np.linalg.norm(err[:3]) < opts.pos_tol and np.linalg.norm(err[3:]) < opts.rot_tol:
            return q[idx].copy(), err, it, True
        J = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL)[:, idx]  # [6, n_arm]
        J = pin.Jlog6(iMd.inverse()) @ J
        dq = J.T @ np.linalg.solve(J @ J.T + opts.damping * np.eye(6), err)
        n = np.max(np.abs(dq))
        if n > opts.max_step:
            dq *= opts.max_step / n
        q[idx] = np.clip(q[idx] + dq, lo, hi)
    return q[idx].copy(), err, opts.max_iterations, False


def solve_ik(
    robot: RobotModel,
    X_WT_target: pin.SE3,
    seed: np.ndarray,
    *,
    hand_q: np.ndarray | float | None = None,
    rng: np.random.Generator | None = None,
    options: IKOptions | None = None,
    accept=None,
    seeds=(),
) -> IKResult:
    """Arm joints that put the tool frame at ``X_WT_target`` (world frame).

    Starts from ``seed`` (the arm's joints), then up to ``options.restarts``
    random configurations drawn from ``rng`` (``default_rng(0)`` if omitted,
    so results are repeatable).  ``accept(arm_q) -> bool``, if given, must
    also hold for a solution (e.g. collision-free); rejected solutions count
    as failed attempts.  ``seeds``: further starting configurations tried
    after ``seed`` and before the random restarts.  Never raises for an unreachable target: returns
    ``NOT_REACHED`` with the smallest error found.
    """
    opts = options or IKOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    X_BT = robot.X_BW * X_WT_target
    hq = robot.full_q(np.zeros(robot.n_arm), hand_q)[robot.hand_q_idx]
    seed = np.clip(np.asarray(seed, dtype=float), robot.limits.lower, robot.limits.upper)
    best = None
    total_it = 0
    rejected = 0
    extra = [np.asarray(q, dtype=float) for q in seeds]
    n_attempts = opts.restarts + 1 + len(extra)
    for attempt in range(n_attempts):
        if attempt == 0:
            start = seed
        elif attempt <= len(extra):
            start = extra[attempt - 1]
        else:
            start = robot.random_arm_q(rng)
        q, err, it, ok = _dls(robot, X_BT, start, hq, opts)
        total_it += it
        pe, re = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
        if ok and accept is not None and not accept(q):
            rejected += 1
            ok = False
        if best is None or pe + 0.1 * re < best[1] + 0.1 * best[2]:
            best = (q, pe, re)
        if ok:
            return IKResult(IKStatus.REACHED, q, pe, re, total_it, attempt + 1, "reached")
    q, pe, re = best
    why = f"best position error {pe:.4f} m, rotation error {re:.4f} rad"
    if rejected:
        why = f"{rejected} solution(s) reached the target but were rejected (in collision); " + why
    return IKResult(IKStatus.NOT_REACHED, q, pe, re, total_it, n_attempts, f"target not reached after {n_attempts} attempts: {why}")


@dataclass(frozen=True)
class BatchIKResult:
    """Per target: arm joints [n, n_arm], whether reached [n], position (m) and rotation (rad) errors [n], attempts [n]."""

    arm_q: np.ndarray
    reached: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    attempts: np.ndarray


def solve_ik_batch(
    robot: RobotModel,
    X_WT_targets,
    seeds: np.ndarray,
    *,
    rng: np.random.Generator | None = None,
    options: IKOptions | None = None,
) -> BatchIKResult:
    """Arm joints for many tool targets (world frame) at once, compiled.

    ``X_WT_targets``: a sequence of ``pin.SE3`` (n of them); ``seeds``: one
    arm configuration [n_arm] for all, or one per target [n, n_arm].  Each target
    runs :func:`solve_ik`'s iteration from its seed, then from up to
    ``options.restarts`` random configurations drawn from ``rng``
    (``default_rng(0)`` if omitted) until it is reached, all inside the numba
    kernel of :mod:`pushgrasp_ros.robot.ik_kernel` (one call, no Python per
    iteration or attempt).  The tool frame must hang on a chain of revolute
    arm joints (the hand's joints do not move it).  Never raises for an
    unreachable target: ``reached`` is False with the smallest error found.
    """
    from pushgrasp_ros.compiled import IK, kernel

    opts = options or IKOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    chain = _chain_arrays(robot)
    if chain is None:
        raise ValueError("solve_ik_batch needs a chain of revolute arm joints from the root to the tool frame")
    X_BT = [robot.X_BW * X for X in X_WT_targets]
    n = len(X_BT)
    p_goal = np.array([X.translation for X in X_BT], dtype=float).reshape(n, 3)
    R_goal = np.array([X.rotation for X in X_BT], dtype=float).reshape(n, 3, 3)
    dof = len(robot.arm_q_idx)
    seeds = np.ascontiguousarray(np.broadcast_to(np.asarray(seeds, dtype=float), (n, dof)))
    lo, hi = robot.limits.lower, robot.limits.upper
    restarts = rng.uniform(lo, hi, size=(n, opts.restarts, dof))
    q, reached, pe, re, attempts = kernel(IK).dls_batch(
        p_goal, R_goal, seeds, restarts, *chain, lo, hi, opts.pos_tol, opts.rot_tol, opts.max_iterations, opts.damping, opts.max_step,
    )
    return BatchIKResult(q, reached, pe, re, attempts)


@dataclass(frozen=True)
class PathIKResult:
    ok: bool
    path: np.ndarray  # [n, n_arm] arm joints at the waypoints (empty when not ok)
    waypoints: np.ndarray  # [n, 3] tool positions in the world
    max_joint_step: float  # rad, largest change between consecutive configurations
    message: str


def cartesian_path_ik(
    robot: RobotModel,
    X_WT_start: pin.SE3,
    X_WT_end: pin.SE3,
    seed: np.ndarray,
    *,
    hand_q: np.ndarray | float | None = None,
    resolution: float = 0.01,
    max_joint_step: float = 0.3,
    options: IKOptions | None = None,
    accept=None,
) -> PathIKResult:
    """Joint path along the straight line from ``X_WT_start`` to ``X_WT_end``.

    Waypoints every ``resolution`` metres (orientation interpolated on SE(3));
    each is solved from the previous configuration without random restarts,
    so the solution follows one IK branch.  Rejected, with the reason, if a
    waypoint is not reached (or fails ``accept``) or two consecutive
    configurations differ by more than ``max_joint_step`` radians in any joint
    (a branch jump).
    """
    opts = options or IKOptions()
    local = IKOptions(opts.pos_tol, opts.rot_tol, opts.max_iterations, 0, opts.damping, min(opts.max_step, max_joint_step))
    length = float(np.linalg.norm(X_WT_end.translation - X_WT_start.translation))
    n = max(2, int(math.ceil(length / resolution)) + 1)
    delta = pin.log6(X_WT_start.actInv(X_WT_end))
    q = np.asarray(seed, dtype=float)
    path, pts = [], []
    worst = 0.0
    for i in range(n):
        X = X_WT_start * pin.exp6(delta * (i / (n - 1)))
        res = solve_ik(robot, X, q, hand_q=hand_q, options=local, accept=accept)
        if not res.reached:
            return PathIKResult(False, np.zeros((0, robot.n_arm)), np.zeros((0, 3)), worst, f"push path waypoint {i} of {n} not reachable: {res.message}")
        if path:
            step = float(np.max(np.abs(res.arm_q - path[-1])))
            worst = max(worst, step)
            if step > max_joint_step:
                return PathIKResult(
                    False, np.zeros((0, robot.n_arm)), np.zeros((0, 3)), worst,
                    f"push path not smooth: joint step {step:.3f} rad at waypoint {i} of {n} exceeds {max_joint_step} rad (IK branch change)",
                )
        path.append(res.arm_q)
        pts.append(X.translation.copy())
        q = res.arm_q
    return PathIKResult(True, np.array(path), np.array(pts), worst, f"{n} waypoints, largest joint step {worst:.3f} rad")
