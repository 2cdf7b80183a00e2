"""Compiled (numba) damped least squares for many tool targets at once.

The kinematic chain arrives as plain arrays (from
:meth:`RobotModel.tool_chain`): each revolute joint's placement on its
parent [m, 4, 4], its unit axis [m, 3], the arm joint it reads [m], and the
tool frame's placement on the last joint [4, 4].  Per target and iteration,
the iteration of ``pushgrasp_ros.robot.ik._dls_python`` (which stays as the
reference and the fallback): forward kinematics and the tool Jacobian over
the chain, the error ``log6`` of the tool-to-target transform, its
derivative through ``Jlog6``, a damped Gauss-Newton step solved by
Cholesky, the step capped and the joints clamped to their limits.  ``log6``
and ``Jlog6`` follow Pinocchio's formulas, with Taylor series below 0.01 rad
where Pinocchio's closed forms lose digits (up to 1e-5 in Jlog6 at 2e-4
rad).  Compiled code is cached on disk (``cache=True``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _fk_jacobian(q, placements, axes, qidx, tool, p, R, J, origins, zs):
    """Tool position p [3], rotation R [3, 3] and Jacobian J [6, dof] (LOCAL_WORLD_ALIGNED) at arm q.

    ``origins``, ``zs`` [m, 3]: scratch for the joints' origins and axes in the base frame.
    """
    m = placements.shape[0]
    Rc = np.eye(3)  # the running frame: rotation Rc, origin t
    t = np.zeros(3)
    Rn = np.empty((3, 3))
    for j in range(m):
        P = placements[j]
        # Move onto the joint: (Rc, t) <- (Rc, t) * P.
        for r in range(3):
            t_r = t[r]
            for c in range(3):
                t_r += Rc[r, c] * P[c, 3]
            origins[j, r] = t_r
            for c in range(3):
                Rn[r, c] = Rc[r, 0] * P[0, c] + Rc[r, 1] * P[1, c] + Rc[r, 2] * P[2, c]
        for r in range(3):
            t[r] = origins[j, r]
        ax, ay, az = axes[j, 0], axes[j, 1], axes[j, 2]
        for r in range(3):
            zs[j, r] = Rn[r, 0] * ax + Rn[r, 1] * ay + Rn[r, 2] * az
        # Turn about the axis: Rc <- Rn * rot(axis, q) (Rodrigues).
        th = q[qidx[j]]
        c_, s_ = math.cos(th), math.sin(th)
        v = 1.0 - c_
        r00, r01, r02 = c_ + ax * ax * v, ax * ay * v - az * s_, ax * az * v + ay * s_
        r10, r11, r12 = ay * ax * v + az * s_, c_ + ay * ay * v, ay * az * v - ax * s_
        r20, r21, r22 = az * ax * v - ay * s_, az * ay * v + ax * s_, c_ + az * az * v
        for r in range(3):
            a0, a1, a2 = Rn[r, 0], Rn[r, 1], Rn[r, 2]
            Rc[r, 0] = a0 * r00 + a1 * r10 + a2 * r20
            Rc[r, 1] = a0 * r01 + a1 * r11 + a2 * r21
            Rc[r, 2] = a0 * r02 + a1 * r12 + a2 * r22
    for r in range(3):
        p_r = t[r]
        for c in range(3):
            p_r += Rc[r, c] * tool[c, 3]
        p[r] = p_r
        for c in range(3):
            R[r, c] = Rc[r, 0] * tool[0, c] + Rc[r, 1] * tool[1, c] + Rc[r, 2] * tool[2, c]
    for r in range(6):
        for c in range(J.shape[1]):
            J[r, c] = 0.0
    for j in range(m):
        k = qidx[j]
        rx, ry, rz = p[0] - origins[j, 0], p[1] - origins[j, 1], p[2] - origins[j, 2]
        zx, zy, zz = zs[j, 0], zs[j, 1], zs[j, 2]
        J[0, k] += zy * rz - zz * ry
        J[1, k] += zz * rx - zx * rz
        J[2, k] += zx * ry - zy * rx
        J[3, k] += zx
        J[4, k] += zy
        J[5, k] += zz


@njit(cache=True, nogil=True)
def _log3(R, w):
    """Rotation vector w [3] of R [3, 3]; returns the angle."""
    cos = min(1.0, max(-1.0, (R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0))
    theta = math.acos(cos)
    sin = math.sin(theta)
    if sin > 1e-6:
        f = theta / (2.0 * sin)
    elif cos > 0:
        f = 0.5 + theta * theta / 12.0
    else:  # near pi: R = 2 a a^T - I, the axis from the largest diagonal entry
        i = 0
        if R[1, 1] > R[i, i]:
            i = 1
        if R[2, 2] > R[i, i]:
            i = 2
        ai = math.sqrt(max(1e-12, (R[i, i] + 1.0) / 2.0))
        for j in range(3):
            w[j] = theta * (ai if j == i else (R[i, j] + R[j, i]) / (4.0 * ai))
        return theta
    w[0] = f * (R[2, 1] - R[1, 2])
    w[1] = f * (R[0, 2] - R[2, 0])
    w[2] = f * (R[1, 0] - R[0, 1])
    return theta


#: Below this angle (rad) the log's coefficients come from their Taylor series (the closed
#: forms lose digits to cancellation there: 1/t^4 terms).
TAYLOR_BELOW = 1e-2


@njit(cache=True, nogil=True)
def _beta(t):
    """1/t^2 - cot(t/2) / (2 t), the coefficient of [w]x^2 in Jlog3 (and beta in Jlog6)."""
    if t < TAYLOR_BELOW:
        t2 = t * t
        return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    s = math.sin(t)
    if s < 1e-12:  # at pi: cot(pi/2) = 0
        return 1.0 / (t * t)
    return 1.0 / (t * t) - (1.0 + math.cos(t)) / (2.0 * t * s)


@njit(cache=True, nogil=True)
def _jlog3(w, theta, out):
    """pinocchio's Jlog3 at rotation vector w [3] of angle theta, into out [3, 3]."""
    c = _beta(theta)
    x, y, z = w[0], w[1], w[2]
    # I + W/2 + c W^2 with W = [w]x, W^2 = w w^T - |w|^2 I.
    n2 = x * x + y * y + z * z
    out[0, 0], out[0, 1], out[0, 2] = 1.0 + c * (x * x - n2), -0.5 * z + c * x * y, 0.5 * y + c * x * z
    out[1, 0], out[1, 1], out[1, 2] = 0.5 * z + c * x * y, 1.0 + c * (y * y - n2), -0.5 * x + c * y * z
    out[2, 0], out[2, 1], out[2, 2] = -0.5 * y + c * x * z, 0.5 * x + c * y * z, 1.0 + c * (z * z - n2)


@njit(cache=True, nogil=True)
def _log6(R, p, out):
    """pinocchio's log6 of the rigid transform (R, p): out [6] = (linear, angular)."""
    w = np.empty(3)
    t = _log3(R, w)
    t2 = t * t
    beta = _beta(t)
    if t < TAYLOR_BELOW:
        alpha = 1.0 - t2 / 12.0 - t2 * t2 / 720.0
    else:
        st, ct = math.sin(t), math.cos(t)
        alpha = t * st / (2.0 * (1.0 - ct))
    wp = w[0] * p[0] + w[1] * p[1] + w[2] * p[2]
    cx = w[1] * p[2] - w[2] * p[1]
    cy = w[2] * p[0] - w[0] * p[2]
    cz = w[0] * p[1] - w[1] * p[0]
    out[0] = alpha * p[0] - 0.5 * cx + beta * wp * w[0]
    out[1] = alpha * p[1] - 0.5 * cy + beta * wp * w[1]
    out[2] = alpha * p[2] - 0.5 * cz + beta * wp * w[2]
    out[3], out[4], out[5] = w[0], w[1], w[2]


@njit(cache=True, nogil=True)
def _jlog6(R, p, out):
    """pinocchio's Jlog6 of the rigid transform (R, p), into out [6, 6]."""
    w = np.empty(3)
    t = _log3(R, w)
    A = np.empty((3, 3))
    _jlog3(w, t, A)
    t2 = t * t
    beta = _beta(t)
    if t < TAYLOR_BELOW:
        beta_dot = 1.0 / 360.0 + t2 / 7560.0 + t2 * t2 / 201600.0
    else:
        tinv = 1.0 / t
        t2inv = tinv * tinv
        st, ct = math.sin(t), math.cos(t)
        inv_2_2ct = 1.0 / (2.0 * (1.0 - ct))
        beta_dot = -2.0 * t2inv * t2inv + (1.0 + st * tinv) * t2inv * inv_2_2ct
    wp = w[0] * p[0] + w[1] * p[1] + w[2] * p[2]
    C = np.empty((3, 3))
    for r in range(3):
        v = beta_dot * wp * w[r] - (t2 * beta_dot + 2.0 * beta) * p[r]
        for c in range(3):
            C[r, c] = v * w[c] + beta * w[r] * p[c]
        C[r, r] += wp * beta
    # + skew(p / 2)
    C[0, 1] -= 0.5 * p[2]
    C[0, 2] += 0.5 * p[1]
    C[1, 0] += 0.5 * p[2]
    C[1, 2] -= 0.5 * p[0]
    C[2, 0] -= 0.5 * p[1]
    C[2, 1] += 0.5 * p[0]
    for r in range(6):
        for c in range(6):
            out[r, c] = 0.0
    for r in range(3):
        for c in range(3):
            out[r, c] = A[r, c]
            out[3 + r, 3 + c] = A[r, c]
            out[r, 3 + c] = C[r, 0] * A[0, c] + C[r, 1] * A[1, c] + C[r, 2] * A[2, c]


@njit(cache=True, nogil=True)
def _solve_spd6(A, b, x):
    """x = A^-1 b for a symmetric positive definite 6x6 A (Cholesky)."""
    L = np.zeros((6, 6))
    for i in range(6):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            if i == j:
                L[i, i] = math.sqrt(max(s, 1e-300))
            else:
                L[i, j] = s / L[j, j]
    y = np.empty(6)
    for i in range(6):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    for i in range(5, -1, -1):
        s = y[i]
        for k in range(i + 1, 6):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]


@njit(cache=True, nogil=True)
def dls_attempt(p_goal, R_goal, q, placements, axes, qidx, tool, lo, hi, pos_tol, rot_tol, max_iterations, damping, max_step, err):
    """One damped-least-squares attempt from arm ``q`` (updated in place): (iterations, reached).

    The iteration of ``pushgrasp_ros.robot.ik._dls_python``: the error is
    ``log6(oMtool^-1 target)`` in the tool frame, its Jacobian
    ``Jlog6(target^-1 oMtool)`` times the tool's local Jacobian; ``err`` [6]
    gets the last error computed.
    """
    dof = q.shape[0]
    m = placements.shape[0]
    p = np.empty(3)
    R = np.empty((3, 3))
    J = np.empty((6, dof))
    Jn = np.empty((6, dof))
    origins = np.empty((m, 3))
    zs = np.empty((m, 3))
    Re = np.empty((3, 3))
    pe = np.empty(3)
    Ri = np.empty((3, 3))
    pi = np.empty(3)
    L = np.empty((6, 6))
    A = np.empty((6, 6))
    y = np.empty(6)
    dq = np.empty(dof)
    for it in range(1, max_iterations + 1):
        _fk_jacobian(q, placements, axes, qidx, tool, p, R, J, origins, zs)
        # iMd = oMtool^-1 * target.
        for r in range(3):
            for c in range(3):
                Re[r, c] = R[0, r] * R_goal[0, c] + R[1, r] * R_goal[1, c] + R[2, r] * R_goal[2, c]
            pe[r] = R[0, r] * (p_goal[0] - p[0]) + R[1, r] * (p_goal[1] - p[1]) + R[2, r] * (p_goal[2] - p[2])
        _log6(Re, pe, err)
        if math.sqrt(err[0] ** 2 + err[1] ** 2 + err[2] ** 2) < pos_tol and math.sqrt(err[3] ** 2 + err[4] ** 2 + err[5] ** 2) < rot_tol:
            return it, True
        # The local Jacobian (rows rotated into the tool frame), then Jlog6 of iMd^-1.
        for r in range(3):
            for c in range(dof):
                Jn[r, c] = R[0, r] * J[0, c] + R[1, r] * J[1, c] + R[2, r] * J[2, c]
                Jn[3 + r, c] = R[0, r] * J[3, c] + R[1, r] * J[4, c] + R[2, r] * J[5, c]
        for r in range(3):
            for c in range(3):
                Ri[r, c] = Re[c, r]
        for r in range(3):
            pi[r] = -(Ri[r, 0] * pe[0] + Ri[r, 1] * pe[1] + Ri[r, 2] * pe[2])
        _jlog6(Ri, pi, L)
        for r in range(6):
            for c in range(dof):
                acc = 0.0
                for k in range(6):
                    acc += L[r, k] * Jn[k, c]
                J[r, c] = acc
        for r in range(6):
            for c in range(r + 1):
                acc = 0.0
                for k in range(dof):
                    acc += J[r, k] * J[c, k]
                A[r, c] = acc
                A[c, r] = acc
            A[r, r] += damping
        _solve_spd6(A, err, y)
        big = 0.0
        for k in range(dof):
            acc = 0.0
            for r in range(6):
                acc += J[r, k] * y[r]
            dq[k] = acc
            big = max(big, abs(acc))
        scale = max_step / big if big > max_step else 1.0
        for k in range(dof):
            q[k] = min(hi[k], max(lo[k], q[k] + scale * dq[k]))
    return max_iterations, False


@njit(cache=True, nogil=True)
def dls_batch(p_goal, R_goal, seeds, restarts_q, placements, axes, qidx, tool, lo, hi, pos_tol, rot_tol, max_iterations, damping, max_step):
    """Every target from its seed, then from its rows of ``restarts_q`` [n, r, dof] until reached.

    Returns arm q [n, dof], reached [n], position and rotation errors [n] (of the
    best configuration found, as ``solve_ik`` ranks them), attempts [n].
    """
    n = p_goal.shape[0]
    nr = restarts_q.shape[1]
    dof = seeds.shape[1]
    out_q = np.empty((n, dof))
    reached = np.zeros(n, dtype=np.bool_)
    out_pe = np.full(n, np.inf)
    out_re = np.full(n, np.inf)
    attempts = np.zeros(n, dtype=np.int64)
    err = np.empty(6)
    q = np.empty(dof)
    for t in range(n):
        for attempt in range(nr + 1):
            attempts[t] = attempt + 1
            for i in range(dof):
                v = seeds[t, i] if attempt == 0 else restarts_q[t, attempt - 1, i]
                q[i] = min(hi[i], max(lo[i], v))
            _, ok = dls_attempt(p_goal[t], R_goal[t], q, placements, axes, qidx, tool, lo, hi, pos_tol, rot_tol, max_iterations, damping, max_step, err)
            pe = math.sqrt(err[0] ** 2 + err[1] ** 2 + err[2] ** 2)
            re = math.sqrt(err[3] ** 2 + err[4] ** 2 + err[5] ** 2)
            if ok or pe + 0.1 * re < out_pe[t] + 0.1 * out_re[t]:
                out_q[t, :] = q
                out_pe[t], out_re[t] = pe, re
            if ok:
                reached[t] = True
                break
    return out_q, reached, out_pe, out_re, attempts
