"""Time-optimal path parameterisation under joint velocity and acceleration bounds, in numpy.

The method is TOPP-RA's (Pham & Pham, "A New Approach to Time-Optimal Path
Parameterization Based on Reachability Analysis", IEEE T-RO 2018), which the
planner took from the ``toppra`` package before; this module does the same
for the one case we use, box bounds on every joint's velocity and
acceleration, without toppra's import of scipy (about 0.4 s of a command's
start-up, see the README's "Speed").

- The path ``q(s)``, ``s`` in [0, 1]: a cubic spline through the points with
  zero slope at both ends (:class:`ClampedCubicSpline`, scipy's
  ``CubicSpline(bc_type="clamped")``, the same coefficients).
- On a grid ``s_0 .. s_N``, the state ``x = sdot^2`` and the control
  ``u = sddot``, constant between grid points: ``x_{i+1} = x_i + 2 d_i u_i``.
  Joint ``j``'s bounds are ``|q'_j| sdot <= v_j`` and
  ``|q'_j u + q''_j x| <= a_j``.
- For box bounds each joint's acceleration bound, at both ends of an
  interval (TOPP-RA's interpolation scheme, toppra's default), is a band of
  ``u`` whose edges are linear in ``x``, so the controllable set at each grid point (the
  states from which the path's end can be reached at rest) is an interval
  found in closed form, from the end backwards; the forward pass then takes
  the largest control that stays in the next controllable set.
- Between grid points the acceleration along the path is constant (toppra's
  ``ParametrizeConstAccel``).
"""

from __future__ import annotations

import numpy as np

#: |q'_j| below this counts as zero: the joint's acceleration bound is then on ``x`` alone.
_FLAT = 1e-9


class ClampedCubicSpline:
    """The C2 cubic spline through ``values`` [n, m] at increasing ``knots`` [n], zero slope at both ends."""

    def __init__(self, knots: np.ndarray, values: np.ndarray):
        s = np.asarray(knots, dtype=float)
        y = np.asarray(values, dtype=float)
        if y.ndim != 2 or len(s) != len(y) or len(s) < 2 or np.any(np.diff(s) <= 0):
            raise ValueError("knots must increase strictly and match the values' rows (at least 2)")
        h = np.diff(s)  # [n-1]
        delta = np.diff(y, axis=0) / h[:, None]  # [n-1, m] chord slopes
        n = len(s)
        slope = np.zeros_like(y)  # [n, m] the first derivative at each knot, 0 at both ends
        if n > 2:
            # Continuity of the second derivative at the interior knots, a tridiagonal system in the
            # interior slopes, solved by the Thomas algorithm (rows i = 1 .. n-2).
            lower = h[1:]  # coefficient of slope[i-1] in row i
            diag = 2.0 * (h[:-1] + h[1:])
            upper = h[:-1]  # coefficient of slope[i+1]
            rhs = 3.0 * (h[1:, None] * delta[:-1] + h[:-1, None] * delta[1:])  # [n-2, m]
            k = n - 2
            c, d = np.empty(k), np.empty_like(rhs)
            c[0], d[0] = upper[0] / diag[0], rhs[0] / diag[0]
            for i in range(1, k):
                den = diag[i] - lower[i] * c[i - 1]
                c[i] = upper[i] / den
                d[i] = (rhs[i] - lower[i] * d[i - 1]) / den
            inner = np.empty_like(rhs)
            inner[-1] = d[-1]
            for i in range(k - 2, -1, -1):
                inner[i] = d[i] - c[i] * inner[i + 1]
            slope[1:-1] = inner
        # Per interval, y = c0 + c1 t + c2 t^2 + c3 t^3 with t = s - s_i (Hermite form).
        self.knots = s
        self.c0, self.c1 = y[:-1], slope[:-1]
        self.c2 = (3.0 * delta - 2.0 * slope[:-1] - slope[1:]) / h[:, None]
        self.c3 = (slope[:-1] + slope[1:] - 2.0 * delta) / (h**2)[:, None]

    @property
    def path_interval(self) -> tuple[float, float]:
        return float(self.knots[0]), float(self.knots[-1])

    def __call__(self, s, order: int = 0) -> np.ndarray:
        """The spline's ``order``-th derivative (0-2) at ``s`` (scalar or [k]): [m] or [k, m]."""
        s_arr = np.atleast_1d(np.asarray(s, dtype=float))
        i = np.clip(np.searchsorted(self.knots, s_arr, side="right") - 1, 0, len(self.knots) - 2)
        t = (s_arr - self.knots[i])[:, None]
        c0, c1, c2, c3 = self.c0[i], self.c1[i], self.c2[i], self.c3[i]
        if order == 0:
            out = c0 + t * (c1 + t * (c2 + t * c3))
        elif order == 1:
            out = c1 + t * (2.0 * c2 + 3.0 * t * c3)
        elif order == 2:
            out = 2.0 * c2 + 6.0 * t * c3
        else:
            raise ValueError(f"order must be 0, 1 or 2, got {order}")
        return out[0] if np.ndim(s) == 0 else out


class InfeasiblePath(RuntimeError):
    """No parameterisation of the path from rest to rest meets the bounds (a joint's acceleration at
    a sharp turn of the path exceeds its bound at any speed)."""


def _kernel():
    """The passes' kernel: compiled ahead of time where built (:mod:`pushgrasp_ros.compiled`), else numba's JIT."""
    from pushgrasp_ros.compiled import TOPP, kernel

    return kernel(TOPP)


def _bands(grid: np.ndarray, dq: np.ndarray, ddq: np.ndarray, alim: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per interval i [N]: the acceleration bounds as bands of ``u`` with edges linear in ``x``.

    TOPP-RA's interpolation scheme: the control ``u_i`` of interval i must keep every joint's
    acceleration within its bound at both ends of the interval, at ``s_i`` (``x_i``) and at
    ``s_{i+1}`` (``x_i + 2 d_i u_i``).  Each bound ``|A u + B x| <= a`` is the band
    ``u in [c x - w, c x + w]`` with ``c = -B / A``, ``w = a / |A|``; where ``A`` is 0 it bounds
    ``x`` alone (returned as ``xcap`` [N]).  Returns c, w [N, 2m] and xcap."""
    d = np.diff(grid)[:, None]  # [N, 1]
    A = np.concatenate([dq[:-1], dq[1:] + 2.0 * d * ddq[1:]], axis=1)  # [N, 2m]
    B = np.concatenate([ddq[:-1], ddq[1:]], axis=1)
    a = np.concatenate([alim, alim])[None]
    flat = np.abs(A) < _FLAT
    safe = np.where(flat, 1.0, A)
    c = np.where(flat, 0.0, -B / safe)
    w = np.where(flat, np.inf, a / np.abs(safe))
    with np.errstate(divide="ignore"):
        xcap = np.min(np.where(flat & (np.abs(B) > 0), a / np.maximum(np.abs(B), 1e-300), np.inf), axis=1)
    return c, w, xcap


def controllable_sets(grid: np.ndarray, dq: np.ndarray, ddq: np.ndarray, vlim: np.ndarray, alim: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The controllable set [lo_i, hi_i] of ``x = sdot^2`` at every grid point [N+1], the path's end at rest.

    ``dq``, ``ddq`` [N+1, m]: the path's first and second derivatives at the grid points."""
    grid = np.asarray(grid, dtype=float)
    dq, ddq = np.asarray(dq, dtype=float), np.asarray(ddq, dtype=float)
    d = np.diff(grid)  # [N]
    flat_v = np.abs(dq) < _FLAT
    with np.errstate(divide="ignore"):
        xvel = np.min(np.where(flat_v, np.inf, (vlim / np.where(flat_v, 1.0, np.abs(dq))) ** 2), axis=1)  # [N+1] the velocity bounds
    c, w, xcap = _bands(grid, dq, ddq, alim)
    # Two bands meet only where (c_j - c_k) x <= w_j + w_k.
    dc = c[:, :, None] - c[:, None, :]  # [N, 2m, 2m]
    wsum = w[:, :, None] + w[:, None, :]
    pair = np.where((dc > 0) & np.isfinite(wsum), wsum / np.where(dc > 0, dc, 1.0), np.inf)
    xmax = np.minimum(np.minimum(xvel[:-1], xcap), pair.reshape(len(d), -1).min(axis=1))  # [N]
    lo, hi = np.zeros(len(grid)), np.zeros(len(grid))  # K_N = {0}: at rest at the end
    # Per interval, backwards (the compiled kernel: a loop over a few hundred intervals of 2m bands).
    bad = _kernel().backward(np.ascontiguousarray(c), np.ascontiguousarray(w), np.ascontiguousarray(xmax), np.ascontiguousarray(d), lo, hi)
    if bad >= 0:
        raise InfeasiblePath(f"no speed along the path at s = {grid[bad]:.4f} reaches its end at rest within the bounds")
    return lo, hi


def parameterize(spline: ClampedCubicSpline, grid: np.ndarray, vlim: np.ndarray, alim: np.ndarray) -> ConstAccelPath:
    """The time-optimal parameterisation of ``spline`` on ``grid`` from rest to rest (TOPP-RA's two passes)."""
    grid = np.asarray(grid, dtype=float)
    vlim, alim = np.asarray(vlim, dtype=float), np.asarray(alim, dtype=float)
    dq, ddq = spline(grid, 1), spline(grid, 2)
    lo, hi = controllable_sets(grid, dq, ddq, vlim, alim)
    if lo[0] > 0.0:
        raise InfeasiblePath("the path cannot start at rest within the bounds")
    d = np.diff(grid)
    c, w, _ = _bands(grid, dq, ddq, alim)
    x = np.zeros(len(grid))
    # The largest control the bands allow at x_i that stays in K_{i+1} (greedy, forward).
    _kernel().forward(np.ascontiguousarray(c), np.ascontiguousarray(w), np.ascontiguousarray(d), lo, hi, x)
    return ConstAccelPath(spline, grid, x)


class ConstAccelPath:
    """The path timed with a constant acceleration along it between grid points."""

    def __init__(self, spline: ClampedCubicSpline, grid: np.ndarray, x: np.ndarray):
        self.spline, self.grid = spline, grid
        self.sd = np.sqrt(np.maximum(x, 0.0))  # [N+1] sdot at the grid points
        d = np.diff(grid)
        mean = self.sd[:-1] + self.sd[1:]
        if np.any(mean <= 0):
            raise InfeasiblePath("the parameterisation stands still between two grid points")
        dt = 2.0 * d / mean
        self.t = np.concatenate([[0.0], np.cumsum(dt)])  # [N+1] time at each grid point
        self.u = (self.sd[1:] ** 2 - self.sd[:-1] ** 2) / (2.0 * d)  # [N] sddot per interval

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def __call__(self, t, order: int = 0) -> np.ndarray:
        """Joint positions (``order`` 0) or velocities (1) at times ``t`` [k]: [k, m]."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.grid) - 2)
        tau = t - self.t[i]
        s = self.grid[i] + self.sd[i] * tau + 0.5 * self.u[i] * tau**2
        s = np.minimum(s, self.grid[i + 1])
        if order == 0:
            return self.spline(s, 0)
        if order == 1:
            return self.spline(s, 1) * (self.sd[i] + self.u[i] * tau)[:, None]
        raise ValueError(f"order must be 0 or 1, got {order}")


__all__ = ["ClampedCubicSpline", "ConstAccelPath", "InfeasiblePath", "controllable_sets", "parameterize"]
