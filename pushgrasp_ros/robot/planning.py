"""Approach planning (OMPL RRTConnect) and time parameterization.

:func:`plan_approach` plans a collision-free joint path from a start
configuration to the pre-push configuration with OMPL's RRTConnect, bounded
by time and by planner iterations, seeded for repeatable runs, and shortened
with OMPL's path simplifier.  The validity checker is the Coal collision
check of :class:`CollisionScene`; OMPL's discrete motion validator checks
edges at ``resolution`` (a fraction of the joint space's extent, 0.002 of
about 12.4 rad, i.e. about 0.025 rad between checks).

:func:`build_trajectory` joins the open-hand, approach, push and close
stages into one :class:`JointTrajectory` (arm and hand joints, positions,
velocities, time from start).  The approach is time-parameterized with
toppra (time-optimal under the joint velocity and acceleration limits); the
push follows the Cartesian push at a constant speed with a trapezoidal
profile, slowed where a joint would exceed its limits; the fingers open and
close with trapezoidal profiles at the hand's velocity limit.
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass, field

import numpy as np

from pushgrasp_ros.robot.collision import CollisionScene

_OMPL_SEED: list[int] = []


def seed_ompl(seed: int) -> int:
    """Seed OMPL's process-wide RNG; returns the seed in effect.

    OMPL accepts a seed only before its first random number, so the first
    call in a process wins: a seeded run is repeatable from a fresh process
    (the CLI, the benchmark, a subprocess in the tests); later plans in the
    same process continue that seeded stream.
    """
    from ompl import util as ou

    if not _OMPL_SEED:
        ou.setLogLevel(ou.LOG_WARN)
        ou.RNG.setSeed(int(seed) + 1)  # OMPL rejects 0
        _OMPL_SEED.append(int(seed))
    return _OMPL_SEED[0]


class ApproachStatus(enum.Enum):
    SUCCESS = "success"
    START_INVALID = "start_invalid"
    GOAL_INVALID = "goal_invalid"
    NO_PATH = "no_path"


@dataclass(frozen=True)
class ApproachOptions:
    """RRTConnect options.

    time_limit: planning time bound (s); max_iterations: planner iteration
    bound; range: RRTConnect's extension step (rad, 0 = OMPL's default);
    resolution: edge checking resolution (fraction of the space extent);
    simplify: shorten the path (OMPL PathSimplifier: reduceVertices, then
    ropeShortcutPath); seed: OMPL RNG seed
    (see :func:`seed_ompl`: it takes effect once per process).
    """

    time_limit: float = 1.0
    max_iterations: int = 20000
    range: float = 0.0
    resolution: float = 0.002
    simplify: bool = True
    seed: int = 0

    def __post_init__(self) -> None:
        if not (self.time_limit > 0 and self.max_iterations > 0 and 0 < self.resolution <= 0.05):
            raise ValueError("ApproachOptions: time_limit and max_iterations must be > 0, resolution in (0, 0.05]")


@dataclass(frozen=True)
class ApproachResult:
    status: ApproachStatus
    path: np.ndarray  # [n, 7] arm waypoints, start to goal (empty if none)
    solve_time: float  # s
    simplify_time: float  # s
    message: str

    @property
    def ok(self) -> bool:
        return self.status is ApproachStatus.SUCCESS


def plan_approach(
    scene: CollisionScene,
    start: np.ndarray,
    goal: np.ndarray,
    hand_q: np.ndarray | float | None,
    options: ApproachOptions | None = None,
    should_stop=None,
) -> ApproachResult:
    """RRTConnect from arm configuration ``start`` to ``goal`` (7 each).

    ``should_stop()``: asked by OMPL's termination condition (every planner
    iteration) beside the time and iteration limits; True ends the search
    (e.g. a request's deadline or a node shutting down).

    ``hand_q`` is the hand state held during the approach (an aperture or
    the 4 hand angles).  Start and goal are checked first so that an invalid
    one is reported as such, not as "no path".
    """
    from ompl import base as ob
    from ompl import geometric as og

    opts = options or ApproachOptions()
    robot = scene.robot
    hq = robot.full_q(np.zeros(7), hand_q)[robot.hand_q_idx]
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    for name, q, status in (("start", start, ApproachStatus.START_INVALID), ("goal", goal, ApproachStatus.GOAL_INVALID)):
        if not robot.within_limits(q):
            return ApproachResult(status, np.zeros((0, 7)), 0.0, 0.0, f"{name} configuration is outside the joint limits")
        hits = scene.collisions(robot.full_q(q, hq))
        if hits:
            return ApproachResult(status, np.zeros((0, 7)), 0.0, 0.0, f"{name} configuration in collision: " + ", ".join(f"{a}-{b}" for a, b in hits))

    seed_ompl(opts.seed)
    space = ob.RealVectorStateSpace(7)
    bounds = ob.RealVectorBounds(7)
    for i in range(7):
        bounds.setLow(i, float(robot.limits.lower[i]))
        bounds.setHigh(i, float(robot.limits.upper[i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    q_full = robot.full_q(np.zeros(7), hq)
    idx = robot.arm_q_idx

    def valid(state) -> bool:
        q_full[idx] = [state[i] for i in range(7)]
        return not scene.in_collision(q_full)

    ss.setStateValidityChecker(valid)
    ss.getSpaceInformation().setStateValidityCheckingResolution(opts.resolution)
    planner = og.RRTConnect(ss.getSpaceInformation())
    if opts.range > 0:
        planner.setRange(opts.range)
    ss.setPlanner(planner)
    s0, s1 = space.allocState(), space.allocState()
    for i in range(7):
        s0[i] = float(start[i])
        s1[i] = float(goal[i])
    ss.setStartAndGoalStates(s0, s1)
    ss.setup()
    calls = [0]
    deadline = time.perf_counter() + opts.time_limit

    def stop() -> bool:
        calls[0] += 1
        return calls[0] > opts.max_iterations or time.perf_counter() > deadline or (should_stop is not None and should_stop())

    t0 = time.perf_counter()
    solved = ss.solve(ob.PlannerTerminationCondition(stop))
    t_solve = time.perf_counter() - t0
    if not solved or not ss.haveExactSolutionPath():
        return ApproachResult(ApproachStatus.NO_PATH, np.zeros((0, 7)), t_solve, 0.0, f"RRTConnect found no path within {opts.time_limit} s / {opts.max_iterations} iterations")
    t1 = time.perf_counter()
    path = ss.getSolutionPath()
    if opts.simplify:
        # Vertex reduction then rope shortcutting: on the benchmark scenes a
        # shorter path than SimpleSetup.simplifySolution in a sixth of the time.
        ps = og.PathSimplifier(ss.getSpaceInformation())
        ps.reduceVertices(path)
        ps.ropeShortcutPath(path)
    t_simp = time.perf_counter() - t1
    pts = np.array([[path.getState(k)[i] for i in range(7)] for k in range(path.getStateCount())])
    return ApproachResult(ApproachStatus.SUCCESS, pts, t_solve, t_simp, f"{len(pts)} waypoints")


# ---------------------------------------------------------------------------
@dataclass
class JointTrajectory:
    """A trajectory in the shape of ``trajectory_msgs/JointTrajectory``.

    joint_names: [m]; times: [n] s from start, increasing; positions,
    velocities: [n, m] rad, rad/s.  ``stages`` names the time ranges
    (``open``, ``approach``, ``push``, ``close``).
    """

    joint_names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    stages: list[tuple[str, float, float]] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return float(self.times[-1]) if len(self.times) else 0.0

    def to_json(self) -> dict:
        return {
            "joint_names": list(self.joint_names),
            "stages": [{"name": n, "start": a, "end": b} for n, a, b in self.stages],
            "points": [
                {"t": float(t), "positions": [float(v) for v in p], "velocities": [float(v) for v in w]}
                for t, p, w in zip(self.times, self.positions, self.velocities, strict=True)
            ],
        }


def _trapezoid(length: float, vmax: float, amax: float, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, positions and speeds of a rest-to-rest trapezoidal profile over ``length``."""
    if length <= 0:
        return np.zeros(1), np.zeros(1), np.zeros(1)
    t_acc = vmax / amax
    if amax * t_acc**2 > length:  # triangular
        t_acc = math.sqrt(length / amax)
        vmax = amax * t_acc
    t_flat = (length - amax * t_acc**2) / vmax
    T = 2 * t_acc + t_flat
    t = np.linspace(0.0, T, max(2, int(math.ceil(T / dt)) + 1))
    s = np.where(
        t < t_acc,
        0.5 * amax * t**2,
        np.where(t < t_acc + t_flat, 0.5 * amax * t_acc**2 + vmax * (t - t_acc), length - 0.5 * amax * (T - t) ** 2),
    )
    v = np.where(t < t_acc, amax * t, np.where(t < t_acc + t_flat, vmax, amax * (T - t)))
    return t, np.clip(s, 0.0, length), np.maximum(v, 0.0)


def _along_polyline(points: np.ndarray, s_query: np.ndarray, s_knots: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(s_query, s_knots, points[:, j]) for j in range(points.shape[1])], axis=1)


def parameterize_joint_path(path: np.ndarray, vlim: np.ndarray, alim: np.ndarray, dt: float = 0.02) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-optimal parameterization of a joint path with toppra: (t, q, qd).

    The path is densified along its straight segments (every 0.05 rad) and
    interpolated by a cubic spline through those points, which stays within
    a few milliradians of the polyline; falls back to rest-to-rest
    trapezoids along each segment if toppra fails.
    """
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    toppra.setup_logging("WARNING")
    path = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate([[True], seg > 1e-9])
    path = path[keep]
    if len(path) < 2:
        return np.zeros(1), path[:1].copy(), np.zeros((1, path.shape[1]))
    dense = [path[0]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(1, int(math.ceil(np.max(np.abs(b - a)) / 0.05)))
        dense.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    dense = np.array(dense)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    s /= s[-1]
    try:
        spline = toppra.SplineInterpolator(s, dense, bc_type="clamped")
        cons = [
            constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])),
            constraint.JointAccelerationConstraint(np.column_stack([-alim, alim])),
        ]
        inst = algo.TOPPRA(cons, spline, parametrizer="ParametrizeConstAccel")
        traj = inst.compute_trajectory(0.0, 0.0)
        if traj is None:
            raise RuntimeError("toppra found no parameterization")
        T = float(traj.duration)
        t = np.linspace(0.0, T, max(2, int(math.ceil(T / dt)) + 1))
        return t, traj(t), traj(t, 1)
    except Exception:  # noqa: BLE001 - toppra failure: fall back to exact rest-to-rest segments
        ts, qs, vs = [np.zeros(1)], [path[:1]], [np.zeros((1, path.shape[1]))]
        for a, b in zip(path[:-1], path[1:], strict=True):
            d = b - a
            L = float(np.max(np.abs(d) / vlim))  # in "time at full speed" units
            tt, ss, vv = _trapezoid(1.0, 1.0 / max(L, 1e-9), float(np.min(alim / np.maximum(np.abs(d), 1e-12))), dt)
            ts.append(ts[-1][-1] + tt[1:])
            qs.append(a + ss[1:, None] * d)
            vs.append(vv[1:, None] * d)
        return np.concatenate(ts), np.concatenate(qs), np.concatenate(vs)


@dataclass(frozen=True)
class TrajectoryOptions:
    """Limits for the combined trajectory.

    accel_limits: arm joint accelerations (rad/s^2); the WAM's are not
    published in our sources, these are conservative choices.
    push_speed / push_accel: hand speed and acceleration along the push
    (m/s, m/s^2), slow for the quasi-static assumption.
    hand_accel: finger joint acceleration (rad/s^2).  dt: sample period (s).
    """

    accel_limits: tuple[float, ...] = (1.5, 1.5, 2.0, 2.0, 3.0, 3.0, 3.0)
    push_speed: float = 0.05
    push_accel: float = 0.25
    hand_accel: float = 2.0
    dt: float = 0.02


def build_trajectory(
    robot,
    start_hand_q: np.ndarray,
    approach_path: np.ndarray,
    push_path: np.ndarray,
    push_points: np.ndarray,
    aperture: float,
    close_hand_q: np.ndarray,
    options: TrajectoryOptions | None = None,
) -> JointTrajectory:
    """One trajectory: open the hand at the start, approach, push, close.

    approach_path: [n, 7] from the start to the pre-push configuration.
    push_path / push_points: [m, 7] joints and [m, 3] tool positions along
    the push (from :func:`cartesian_path_ik`).
    """
    opts = options or TrajectoryOptions()
    dt = opts.dt
    vlim = robot.limits.velocity
    alim = np.asarray(opts.accel_limits, dtype=float)
    hand_open = robot.hand_q(aperture)
    names = robot.joint_names
    T, P, V, stages = [], [], [], []
    t0 = 0.0

    def add(name: str, t: np.ndarray, arm: np.ndarray, arm_v: np.ndarray, hand: np.ndarray, hand_v: np.ndarray) -> None:
        nonlocal t0
        skip = 1 if T else 0  # the first sample of a stage repeats the last of the previous one
        T.append(t0 + t[skip:])
        P.append(np.column_stack([arm[skip:], hand[skip:]]))
        V.append(np.column_stack([arm_v[skip:], hand_v[skip:]]))
        stages.append((name, float(t0), float(t0 + t[-1])))
        t0 += float(t[-1])

    def hand_move(q_from: np.ndarray, q_to: np.ndarray):
        d = q_to - q_from
        L = float(np.max(np.abs(d)))
        vmax = float(np.min(robot.hand_velocity))
        t, sfrac, v = _trapezoid(max(L, 1e-9), vmax, opts.hand_accel, dt)
        f = sfrac / max(L, 1e-9)
        return t, q_from + f[:, None] * d, (v / max(L, 1e-9))[:, None] * d

    a0 = approach_path[0]
    t, hq, hv = hand_move(np.asarray(start_hand_q, dtype=float), hand_open)
    add("open", t, np.repeat(a0[None], len(t), 0), np.zeros((len(t), 7)), hq, hv)
    t, q, qd = parameterize_joint_path(approach_path, vlim, alim, dt)
    add("approach", t, q, qd, np.repeat(hand_open[None], len(t), 0), np.zeros((len(t), len(hand_open))))
    # Push: trapezoidal speed along the Cartesian arc length, slowed to respect joint limits.
    s_knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(push_points, axis=0), axis=1))])
    length = float(s_knots[-1])
    dq_ds = np.max(np.abs(np.diff(push_path, axis=0)) / np.maximum(np.diff(s_knots), 1e-12)[:, None], axis=0) if length > 0 else np.zeros(7)
    speed = min(opts.push_speed, float(np.min(vlim / np.maximum(dq_ds, 1e-9))))
    t, s, v = _trapezoid(length, speed, opts.push_accel, dt)
    q = _along_polyline(push_path, s, s_knots) if length > 0 else np.repeat(push_path[:1], len(t), 0)
    qd = np.gradient(q, t, axis=0) if len(t) > 1 else np.zeros_like(q)
    add("push", t, q, qd, np.repeat(hand_open[None], len(t), 0), np.zeros((len(t), len(hand_open))))
    t, hq, hv = hand_move(hand_open, np.asarray(close_hand_q, dtype=float))
    a1 = push_path[-1]
    add("close", t, np.repeat(a1[None], len(t), 0), np.zeros((len(t), 7)), hq, hv)
    positions, velocities = clamp_to_limits(robot, np.concatenate(P), np.concatenate(V))
    return JointTrajectory(names, np.concatenate(T), positions, velocities, stages)


class LiftError(RuntimeError):
    """The lift after closing cannot be planned: no smooth IK, or it hits something."""


def add_lift(robot, trajectory: JointTrajectory, scene: CollisionScene, height: float = 0.10, options: TrajectoryOptions | None = None, speed: float = 0.05) -> JointTrajectory:
    """The trajectory with a ``lift`` stage: the closed hand straight up ``height`` metres.

    Planned like the push: Cartesian IK every centimetre (one IK branch),
    every configuration and the segments between them checked against
    ``scene`` (the table and the obstacles: the goal is in the hand and moves
    with it, so it is not in ``scene``), a trapezoidal speed profile at
    ``speed`` (m/s).  Raises :class:`LiftError` naming the problem.
    """
    from pushgrasp_ros.robot.ik import cartesian_path_ik

    opts = options or TrajectoryOptions()
    last = trajectory.positions[-1]
    arm, hand = last[:7], last[7:]
    X0 = robot.tool_pose(robot.full_q(arm, hand))
    X1 = X0.copy()
    X1.translation = X0.translation + np.array([0.0, 0.0, height])
    path = cartesian_path_ik(robot, X0, X1, arm, hand_q=hand, resolution=0.01)
    if not path.ok:
        raise LiftError(f"lift of {height} m: {path.message}")
    Q = np.array([robot.full_q(q, hand) for q in path.path])
    if any(scene.segment_in_collision(a, b) for a, b in zip(Q[:-1], Q[1:], strict=True)):
        raise LiftError(f"lift of {height} m: the arm or hand would hit the table or an obstacle")
    s_knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path.waypoints, axis=0), axis=1))])
    t, sv, _ = _trapezoid(float(s_knots[-1]), speed, opts.push_accel, opts.dt)
    q = _along_polyline(path.path, sv, s_knots)
    qd = np.gradient(q, t, axis=0) if len(t) > 1 else np.zeros_like(q)
    t0 = trajectory.duration
    pos = np.column_stack([q[1:], np.repeat(hand[None], len(t) - 1, 0)])
    vel = np.column_stack([qd[1:], np.zeros((len(t) - 1, len(hand)))])
    pos, vel = clamp_to_limits(robot, pos, vel)
    return JointTrajectory(
        trajectory.joint_names,
        np.concatenate([trajectory.times, t0 + t[1:]]),
        np.concatenate([trajectory.positions, pos]),
        np.concatenate([trajectory.velocities, vel]),
        [*trajectory.stages, ("lift", t0, t0 + float(t[-1]))],
    )


def clamp_to_limits(robot, positions: np.ndarray, velocities: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions [n, 11] within the URDF's position limits and velocities within its velocity limits, exactly.

    The spline through the approach's waypoints can overshoot a limit the
    path rides by a fraction of a milliradian (toppra interpolates, OMPL's
    waypoints are inside); a clamped joint has no velocity out of its range.
    """
    m = robot.model
    idx = np.concatenate([robot.arm_q_idx, robot.hand_q_idx])
    lo, hi = m.lowerPositionLimit[idx], m.upperPositionLimit[idx]
    vmax = m.velocityLimit[idx]
    q = np.clip(positions, lo, hi)
    v = np.clip(velocities, -vmax, vmax)
    v = np.where(((q <= lo) & (v < 0)) | ((q >= hi) & (v > 0)), 0.0, v)
    return q, v
