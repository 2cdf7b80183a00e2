"""Time parameterisation: one :class:`JointTrajectory` from a plan's segments.

:func:`build_trajectory` joins the open-hand, approach, push, close and
lift stages into one :class:`JointTrajectory` (arm and hand joints,
positions, velocities, time from start).  The approach is time-optimal
under the joint velocity and acceleration limits (TOPP-RA,
:mod:`pushgrasp_ros.robot.topp`); the push and the lift follow their Cartesian lines at a constant speed with a
trapezoidal profile, slowed where a joint would exceed its limits; the
fingers open and close with trapezoidal profiles at the hand's velocity limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pushgrasp_ros.robot.topp import ClampedCubicSpline, InfeasiblePath, parameterize


@dataclass
class JointTrajectory:
    """A trajectory in the shape of ``trajectory_msgs/JointTrajectory``.

    joint_names: [m]; times: [n] s from start, increasing; positions,
    velocities: [n, m] rad, rad/s.  ``stages`` names the time ranges
    (``open``, ``approach``, ``push``, ``close``, ``lift``).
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


def _gridpoints(spline, max_err: float = 1e-3, max_seg: float = 0.05, min_points: int = 100, max_iter: int = 100) -> np.ndarray:
    """toppra's own choice of grid points along ``spline`` (``interpolator.propose_gridpoints`` with
    the thresholds TOPPRA passes it), the same points, found a whole pass at a time with numpy.

    Each pass halves every segment longer than ``max_seg`` or whose mid-point error estimate
    ``0.5 |p''(mid)| ds^2`` exceeds ``max_err``; then the grid is halved until it has ``min_points``.
    toppra makes one Python call per segment per pass, 15-20 ms a path here.
    """
    lo, hi = spline.path_interval
    grid = np.array([lo, hi], dtype=float)
    for _ in range(max_iter):
        mid = 0.5 * (grid[:-1] + grid[1:])
        ds = np.diff(grid)
        err = np.max(np.abs(0.5 * np.asarray(spline(mid, 2)).reshape(len(mid), -1) * (ds**2)[:, None]), axis=1)
        split = (ds > max_seg) | (err > max_err)
        if not split.any():
            break
        grid = np.sort(np.concatenate([grid, mid[split]]))
    else:
        raise ValueError("Unable to find a good gridpoint for this path.")
    while len(grid) < min_points:
        grid = np.sort(np.concatenate([grid, 0.5 * (grid[:-1] + grid[1:])]))
    return grid


def densified(path: np.ndarray, step: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """The polyline ``path`` [n, m] (no two points equal) with points inserted along each segment so
    that no joint moves more than ``step`` rad between two, and its arc length at each point scaled to
    [0, 1]: (s [k], points [k, m]), the knots of the approach's spline."""
    dense = [path[0]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(1, int(math.ceil(np.max(np.abs(b - a)) / step)))
        dense.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    dense = np.array(dense)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    return s / s[-1], dense


def parameterize_joint_path(path: np.ndarray, vlim: np.ndarray, alim: np.ndarray, dt: float = 0.02) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-optimal parameterization of a joint path, from rest to rest: (t, q, qd).

    The path is densified along its straight segments (every 0.05 rad) and
    interpolated by a cubic spline through those points, which stays within
    a few milliradians of the polyline; TOPP-RA on toppra's own grid
    (:mod:`pushgrasp_ros.robot.topp`); falls back to rest-to-rest trapezoids
    along each segment where no parameterisation meets the bounds.
    """
    path = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate([[True], seg > 1e-9])
    path = path[keep]
    if len(path) < 2:
        return np.zeros(1), path[:1].copy(), np.zeros((1, path.shape[1]))
    s, dense = densified(path)
    try:
        spline = ClampedCubicSpline(s, dense)
        traj = parameterize(spline, _gridpoints(spline), vlim, alim)
        T = traj.duration
        t = np.linspace(0.0, T, max(2, int(math.ceil(T / dt)) + 1))
        return t, traj(t), traj(t, 1)
    except (InfeasiblePath, ValueError):  # no parameterisation (or no grid): exact rest-to-rest segments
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
class Segment:
    """A stage appended after the lift: a Cartesian line (``path`` [n, 7] with tool ``points`` [n, 3],
    the hand held at ``hand``) or, with ``points`` ``None``, the hand moving from ``hand`` to
    ``hand_to`` with the arm still at ``path[-1]``."""

    name: str
    path: np.ndarray
    points: np.ndarray | None
    hand: np.ndarray
    hand_to: np.ndarray | None = None


@dataclass(frozen=True)
class TrajectoryOptions:
    """Limits for the combined trajectory.

    accel_limits: arm joint accelerations (rad/s^2); the WAM's are not
    published in our sources, these are conservative choices (an arm of another
    joint count gets the lowest of them for every joint).
    push_speed / push_accel: hand speed and acceleration along the push
    (m/s, m/s^2), slow for the quasi-static assumption.
    hand_accel: finger joint acceleration (rad/s^2).  lift_speed: hand speed
    of the lift (m/s), with ``push_accel``.  dt: sample period (s).
    """

    accel_limits: tuple[float, ...] = (1.5, 1.5, 2.0, 2.0, 3.0, 3.0, 3.0)
    push_speed: float = 0.05
    push_accel: float = 0.25
    hand_accel: float = 2.0
    lift_speed: float = 0.05
    dt: float = 0.02


def build_trajectory(
    robot,
    start_hand_q: np.ndarray,
    approach_path: np.ndarray,
    push_path: np.ndarray,
    push_points: np.ndarray,
    aperture: float,
    close_hand_q: np.ndarray,
    lift_path: np.ndarray | None = None,
    lift_points: np.ndarray | None = None,
    options: TrajectoryOptions | None = None,
    after: tuple[Segment, ...] = (),
) -> JointTrajectory:
    """One trajectory: open the hand at the start, approach, push, close, lift, then ``after``.

    approach_path: [n, n_arm] from the start to the pre-push configuration.
    push_path / push_points: [m, n_arm] joints and [m, 3] tool positions along
    the push (from :func:`~pushgrasp_ros.robot.ik.cartesian_path_ik`); the
    lift's likewise, from the end of the push up (``None``: no lift stage).
    close_hand_q: the hand joints where the close ends; ``None``: no close (a sweep: the
    hand stays open).  ``after``: the stages that follow (the place of a pick-and-place).
    """
    opts = options or TrajectoryOptions()
    dt = opts.dt
    vlim = robot.limits.velocity
    alim = np.asarray(opts.accel_limits, dtype=float)
    if len(alim) != len(vlim):  # another arm than the 7-joint ones these are for: the lowest for every joint
        alim = np.full(len(vlim), float(alim.min()))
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

    def line(name: str, path: np.ndarray, points: np.ndarray, speed: float, hand: np.ndarray) -> None:
        # Trapezoidal speed along the Cartesian arc length, slowed to respect the joints' limits.
        s_knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        length = float(s_knots[-1])
        dq_ds = np.max(np.abs(np.diff(path, axis=0)) / np.maximum(np.diff(s_knots), 1e-12)[:, None], axis=0) if length > 0 else np.zeros(path.shape[1])
        speed = min(speed, float(np.min(vlim / np.maximum(dq_ds, 1e-9))))
        t, s, _ = _trapezoid(length, speed, opts.push_accel, dt)
        q = _along_polyline(path, s, s_knots) if length > 0 else np.repeat(path[:1], len(t), 0)
        qd = np.gradient(q, t, axis=0) if len(t) > 1 else np.zeros_like(q)
        add(name, t, q, qd, np.repeat(hand[None], len(t), 0), np.zeros((len(t), len(hand))))

    a0 = approach_path[0]
    n_arm = len(a0)
    t, hq, hv = hand_move(np.asarray(start_hand_q, dtype=float), hand_open)
    add("open", t, np.repeat(a0[None], len(t), 0), np.zeros((len(t), n_arm)), hq, hv)
    t, q, qd = parameterize_joint_path(approach_path, vlim, alim, dt)
    add("approach", t, q, qd, np.repeat(hand_open[None], len(t), 0), np.zeros((len(t), len(hand_open))))
    line("push", push_path, push_points, opts.push_speed, hand_open)
    held = hand_open
    if close_hand_q is not None:
        held = np.asarray(close_hand_q, dtype=float)
        t, hq, hv = hand_move(hand_open, held)
        a1 = push_path[-1]
        add("close", t, np.repeat(a1[None], len(t), 0), np.zeros((len(t), n_arm)), hq, hv)
    if lift_path is not None:
        line("lift", lift_path, lift_points, opts.lift_speed, held)
    for seg in after:
        if seg.points is not None:
            line(seg.name, seg.path, seg.points, opts.lift_speed, np.asarray(seg.hand, dtype=float))
        else:
            t, hq, hv = hand_move(np.asarray(seg.hand, dtype=float), np.asarray(seg.hand_to, dtype=float))
            add(seg.name, t, np.repeat(seg.path[-1][None], len(t), 0), np.zeros((len(t), n_arm)), hq, hv)
    positions, velocities = clamp_to_limits(robot, np.concatenate(P), np.concatenate(V))
    return JointTrajectory(names, np.concatenate(T), positions, velocities, stages)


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
