"""Our TOPP-RA (robot/topp.py) against toppra, which the planner used before: the same spline, grid and trajectory."""

import numpy as np
import pytest

from pushgrasp_ros.robot.topp import ClampedCubicSpline, controllable_sets, parameterize
from pushgrasp_ros.robot.trajectory import _gridpoints, densified, parameterize_joint_path
from pushgrasp_ros.shapes import convex_hull_2d

VLIM = np.array([2.0, 2.0, 2.0, 2.0, 2.5, 2.5, 2.5])
ALIM = np.array([1.5, 1.5, 2.0, 2.0, 3.0, 3.0, 3.0])


def _paths(seed: int, n: int):
    """Random joint polylines densified as parameterize_joint_path does, with their arc-length knots in [0, 1]."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield densified(np.cumsum(rng.normal(0.0, 0.6, (int(rng.integers(2, 6)), 7)), axis=0))


def _toppra():
    pytest.importorskip("toppra")
    import matplotlib

    matplotlib.use("Agg")
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    toppra.setup_logging("WARNING")
    return toppra, algo, constraint


def test_the_spline_is_scipys_clamped_cubic_spline():
    from scipy.interpolate import CubicSpline

    for s, dense in _paths(0, 5):
        ours, theirs = ClampedCubicSpline(s, dense), CubicSpline(s, dense, bc_type="clamped")
        q = np.linspace(0.0, 1.0, 501)
        for order in (0, 1, 2):
            np.testing.assert_allclose(ours(q, order), theirs(q, order), atol=1e-9)
    two = ClampedCubicSpline(np.array([0.0, 1.0]), np.array([[0.0], [1.0]]))  # no interior knot
    np.testing.assert_allclose(two(np.array([0.0, 0.5, 1.0])), [[0.0], [0.5], [1.0]])
    with pytest.raises(ValueError, match="increase"):
        ClampedCubicSpline(np.array([0.0, 0.0, 1.0]), np.zeros((3, 2)))


def test_the_grid_and_the_trajectory_are_toppras():
    """toppra's grid proposal and TOPPRA (interpolation scheme, constant acceleration between grid
    points) on the same spline: the same grid, durations within 0.1 %, positions within 5 mrad."""
    toppra, algo, constraint = _toppra()
    from toppra import interpolator

    cons = [
        constraint.JointVelocityConstraint(np.column_stack([-VLIM, VLIM])),
        constraint.JointAccelerationConstraint(np.column_stack([-ALIM, ALIM])),
    ]
    for s, dense in _paths(1, 8):
        theirs_spline = toppra.SplineInterpolator(s, dense, bc_type="clamped")
        ours_spline = ClampedCubicSpline(s, dense)
        grid = np.array(interpolator.propose_gridpoints(theirs_spline, max_err_threshold=1e-3, min_nb_points=100))
        np.testing.assert_array_equal(_gridpoints(theirs_spline), grid)
        np.testing.assert_array_equal(_gridpoints(ours_spline), grid)
        theirs = algo.TOPPRA(cons, theirs_spline, gridpoints=grid, parametrizer="ParametrizeConstAccel").compute_trajectory(0.0, 0.0)
        ours = parameterize(ours_spline, grid, VLIM, ALIM)
        assert ours.duration == pytest.approx(theirs.duration, rel=1e-3)
        t = np.linspace(0.0, min(ours.duration, theirs.duration), 200)
        np.testing.assert_allclose(ours(t), theirs(t), atol=5e-3)


def test_the_bounds_hold_at_both_ends_of_every_interval_and_the_path_runs_rest_to_rest():
    for s, dense in _paths(2, 6):
        spline = ClampedCubicSpline(s, dense)
        grid = _gridpoints(spline)
        path = parameterize(spline, grid, VLIM, ALIM)
        x, u = path.sd**2, path.u
        dq, ddq = spline(grid, 1), spline(grid, 2)
        assert x[0] == 0.0 and x[-1] == 0.0
        assert np.all(np.abs(dq) * path.sd[:, None] <= VLIM * (1 + 1e-9))
        start = dq[:-1] * u[:, None] + ddq[:-1] * x[:-1, None]  # each interval's control at its start ...
        end = dq[1:] * u[:, None] + ddq[1:] * x[1:, None]  # ... and at its end
        assert np.all(np.abs(start) <= ALIM * (1 + 1e-9)) and np.all(np.abs(end) <= ALIM * (1 + 1e-9))
        lo, hi = controllable_sets(grid, dq, ddq, VLIM, ALIM)
        assert np.all(lo - 1e-12 <= x) and np.all(x <= hi + 1e-12)
        np.testing.assert_allclose(path(np.array([0.0, path.duration])), dense[[0, -1]], atol=1e-12)
        assert np.all(np.diff(path.t) > 0)


def test_a_joint_path_is_timed_within_its_limits_from_rest_to_rest():
    path = np.array([[0.0] * 7, [0.4, -0.3, 0.2, 0.5, -0.1, 0.3, 0.0], [0.8, 0.0, 0.0, 0.2, 0.4, 0.0, -0.5]])
    t, q, qd = parameterize_joint_path(path, VLIM, ALIM, dt=0.01)
    np.testing.assert_allclose(q[[0, -1]], path[[0, -1]], atol=1e-9)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-9)
    assert np.all(np.abs(qd) <= VLIM * (1 + 1e-6))
    # Between grid points the constant acceleration along the path lets a joint's acceleration
    # drift a little past its bound (toppra's too); finite differences of the sampled velocity:
    acc = np.diff(qd, axis=0) / np.diff(t)[:, None]
    assert np.max(np.abs(acc) / ALIM) < 1.5


def test_the_hull_is_scipys():
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(3)
    for k in range(60):
        pts = rng.normal(size=(int(rng.integers(3, 40)), 2))
        if k % 3 == 0:
            pts = np.round(pts, 1)  # collinear points on the hull's edges: left out, as Qhull does
        ours, theirs = convex_hull_2d(pts), pts[ConvexHull(pts).vertices]
        assert len(ours) == len(theirs)
        first = int(np.argmin(np.linalg.norm(theirs - ours[0], axis=1)))
        np.testing.assert_allclose(ours, np.roll(theirs, -first, axis=0))
    with pytest.raises(ValueError, match="collinear|3 points"):
        convex_hull_2d(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))
