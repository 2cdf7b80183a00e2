"""Quasi-static planar pushing with an ellipsoidal limit surface.

The object's twist ``V = (vx, vy, w)`` (world-aligned, at its centre of
friction) is normal to the limit surface at the wrench the table applies.
With Howe & Cutkosky's ellipsoid the normal is ``V ~ A W`` with
``A = diag(1, 1, 1/c^2)`` and ``c = m_max / f_max``: object mass and the
table's friction coefficient scale both ``m_max`` and ``f_max`` and cancel.

The hand touches the object at one or more contacts (finger and palm, both
fingers, a flat face on the palm gives two).  Each contact has a Coulomb
friction cone of half-angle ``atan(mu_c)``.  Sticking and sliding modes of
all contacts are decided together by a linear complementarity problem (the
Stewart-Trinkle velocity-level formulation), solved by Lemke's algorithm.
The problem is homogeneous in the contact forces, so ``V = A W`` with
unnormalised ``W`` gives the right motion without knowing the object's
weight.  For a single contact it reduces to Lynch & Mason's motion-cone
solution, and the sense of rotation agrees with Mason's voting theorem
(:func:`voting_rotation_sense`), which the pusher also uses to reject pushes
that roll the object out of the hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class LCPFailure(RuntimeError):
    """Lemke's algorithm ended on a ray (no solution found)."""


def lemke(M: np.ndarray, q: np.ndarray, max_pivots: int = 200) -> np.ndarray:
    """Solve the LCP ``w = M z + q``, ``w >= 0``, ``z >= 0``, ``w . z = 0``.

    Lemke's complementary pivoting with the covering vector of ones.
    Returns ``z``; raises :class:`LCPFailure` on ray termination.
    """
    n = q.shape[0]
    if np.all(q >= 0):
        return np.zeros(n)
    # Tableau for  I w - M z - e z0 = q ; columns: w (n), z (n), z0, rhs.
    T = np.empty((n, 2 * n + 2))
    T[:, :n] = np.eye(n)
    T[:, n : 2 * n] = -M
    T[:, 2 * n] = -1.0
    T[:, -1] = q
    basis = list(range(n))
    z0 = 2 * n

    def pivot(row: int, col: int) -> None:
        T[row] /= T[row, col]
        factors = T[:, col].copy()
        factors[row] = 0.0
        T[:] -= factors[:, None] * T[row][None, :]

    row = int(np.argmin(q))
    pivot(row, z0)
    leaving = basis[row]
    basis[row] = z0
    for _ in range(max_pivots):
        entering = leaving + n if leaving < n else leaving - n
        col = T[:, entering]
        pos = col > 1e-11
        if not np.any(pos):
            raise LCPFailure("Lemke's algorithm ended on a secondary ray")
        ratios = np.full(n, np.inf)
        ratios[pos] = T[pos, -1] / col[pos]
        best = ratios.min()
        ties = np.flatnonzero(ratios <= best + 1e-12)
        # Prefer letting z0 leave: it ends the algorithm with a solution.
        row = next((int(i) for i in ties if basis[i] == z0), int(ties[0]))
        pivot(row, entering)
        leaving = basis[row]
        basis[row] = entering
        if leaving == z0:
            break
    else:
        raise LCPFailure("Lemke's algorithm did not converge")
    sol = np.zeros(2 * n + 1)
    for i, b in enumerate(basis):
        sol[b] = T[i, -1]
    return np.maximum(sol[n : 2 * n], 0.0)


@dataclass(frozen=True)
class ContactSolution:
    """Object twist per unit hand travel and the contact forces.

    ``twist`` is ``(vx, vy, w)`` of the object in world-aligned axes, for a
    hand velocity of unit length; ``normal_force``/``friction_force`` are in
    arbitrary units (only ratios are physical); ``sliding`` flags contacts
    whose friction force lies on the cone's edge.
    """

    twist: np.ndarray  # [3]
    normal_force: np.ndarray  # [k]
    friction_force: np.ndarray  # [k]
    sliding: np.ndarray  # [k] bool


def solve_contacts(
    r: np.ndarray,
    n: np.ndarray,
    c: float,
    mu: float,
    v_hand: np.ndarray,
    gap_rate: np.ndarray | None = None,
) -> ContactSolution:
    """Quasi-static object twist for hand contacts.

    Parameters
    ----------
    r : [k, 2] contact points relative to the object's centre of friction.
    n : [k, 2] unit contact normals, pointing from the hand into the object.
    c : limit-surface ratio ``m_max / f_max`` (m).
    mu : hand-object friction coefficient.
    v_hand : [2] hand velocity (world-aligned axes).
    gap_rate : [k] optional ``gap / step`` per contact: a contact with a
        positive gap may close by that much before it pushes (time-stepping
        form); negative values push penetrations back out.
    """
    k = r.shape[0]
    t = np.stack([-n[:, 1], n[:, 0]], axis=1)  # [k, 2] tangents
    Jn = np.column_stack([n, r[:, 0] * n[:, 1] - r[:, 1] * n[:, 0]])  # [k, 3]
    Jt = np.column_stack([t, r[:, 0] * t[:, 1] - r[:, 1] * t[:, 0]])  # [k, 3]
    A = np.array([1.0, 1.0, 1.0 / (c * c)])
    J = np.concatenate([Jn, Jt])  # [2k, 3]
    JA = J * A
    # G = (N;T) A (N;T)^T [2k, 2k], summed elementwise in a fixed order rather than by
    # BLAS: a BLAS product rounds differently from build to build (FMA kernels), and in a
    # degenerate LCP that decides whether Lemke's algorithm ends on a ray.  This way every
    # machine, and the compiled kernel (pushgrasp_ros.mechanics.kernel), gets the same bits.
    G = JA[:, None, 0] * J[None, :, 0] + JA[:, None, 1] * J[None, :, 1] + JA[:, None, 2] * J[None, :, 2]
    NAN, NAT, TAT = G[:k, :k], G[:k, k:], G[k:, k:]
    M = np.zeros((4 * k, 4 * k))
    i1, i2, i3 = slice(0, k), slice(k, 2 * k), slice(2 * k, 3 * k)
    M[i1, i1], M[i1, i2], M[i1, i3] = NAN, NAT, -NAT
    M[i2, i1], M[i2, i2], M[i2, i3] = NAT.T, TAT, -TAT
    M[i3, i1], M[i3, i2], M[i3, i3] = -NAT.T, -TAT, TAT
    eye = np.eye(k)
    M[i2, 3 * k :] = eye
    M[i3, 3 * k :] = eye
    M[3 * k :, i1] = mu * eye
    M[3 * k :, i2] = -eye
    M[3 * k :, i3] = -eye
    vn = n @ v_hand
    vt = t @ v_hand
    g = np.zeros(k) if gap_rate is None else gap_rate
    q = np.concatenate([-vn + g, -vt, vt, np.zeros(k)])
    z = lemke(M, q)
    fn = z[:k]
    ft = z[k : 2 * k] - z[2 * k : 3 * k]
    wrench = Jn.T @ fn + Jt.T @ ft
    twist = A * wrench
    sliding = (fn > 1e-12) & (np.abs(ft) >= mu * fn * (1 - 1e-6))
    return ContactSolution(twist=twist, normal_force=fn, friction_force=ft, sliding=sliding)


def solve_single_contact(
    r: np.ndarray, n: np.ndarray, c: float, mu: float, v_hand: np.ndarray, gap_rate: float = 0.0
) -> ContactSolution:
    """Closed form of :func:`solve_contacts` for one contact (Lynch & Mason).

    The contact sticks if the force that makes the object's contact point
    follow the pusher lies inside the friction cone; otherwise it slides and
    the force lies on the cone edge on that side, scaled so the normal
    velocities agree.  Same result as the LCP, about 20 times faster.
    """
    rx, ry = float(r[0]), float(r[1])
    nx, ny = float(n[0]), float(n[1])
    tx, ty = -ny, nx
    # Pusher velocity less the gap that closes in this step.
    vx, vy = float(v_hand[0]) - gap_rate * nx, float(v_hand[1]) - gap_rate * ny
    vn = vx * nx + vy * ny
    if vn <= 0.0:
        return ContactSolution(np.zeros(3), np.zeros(1), np.zeros(1), np.zeros(1, dtype=bool))
    ic2 = 1.0 / (c * c)
    # Q = J A J^T maps a contact force to the contact point's velocity.
    q11 = 1.0 + ry * ry * ic2
    q12 = -rx * ry * ic2
    q22 = 1.0 + rx * rx * ic2
    det = q11 * q22 - q12 * q12
    fx = (q22 * vx - q12 * vy) / det
    fy = (-q12 * vx + q11 * vy) / det
    fn = fx * nx + fy * ny
    ft = fx * tx + fy * ty
    sliding = abs(ft) > mu * fn
    if sliding:
        sign = 1.0 if ft > 0 else -1.0
        ex, ey = nx + sign * mu * tx, ny + sign * mu * ty
        un = (q11 * ex + q12 * ey) * nx + (q12 * ex + q22 * ey) * ny
        kappa = vn / un
        fx, fy = kappa * ex, kappa * ey
        fn, ft = kappa, sign * mu * kappa
    m = rx * fy - ry * fx
    twist = np.array([fx, fy, m * ic2])
    return ContactSolution(twist, np.array([fn]), np.array([ft]), np.array([sliding]))


def cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-component of the cross product of 2-vectors (broadcasting)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def voting_rotation_sense(r: np.ndarray, n: np.ndarray, mu: float, v_push: np.ndarray) -> int:
    """Mason's voting theorem: sense of rotation of a pushed object.

    ``r`` is the contact point relative to the centre of friction, ``n`` the
    unit normal into the object, ``v_push`` the pusher's velocity.  The two
    friction-cone edges and the pushing direction each vote with the sign of
    their moment about the centre of friction; the majority decides.
    Returns +1 (counter-clockwise), -1 (clockwise) or 0 (pure translation:
    all three lines pass through the centre).  Holds for any pressure
    distribution.
    """
    t = np.array([-n[1], n[0]])
    left = n + mu * t
    right = n - mu * t
    votes = np.sign([cross2(r, left), cross2(r, right), cross2(r, v_push)])
    total = int(votes.sum())
    return int(np.sign(total))


def limit_surface_ratio(points: np.ndarray, weights: np.ndarray | None = None) -> float:
    """``c = m_max / f_max`` for a pressure distribution on support points.

    ``points`` [n, 2] carry pressure ``weights`` [n] (uniform if omitted);
    moments are taken about the distribution's centre of friction (its
    weighted centroid).  ``f_max = mu_s sum(w)`` and ``m_max = mu_s sum(w |r|)``
    so ``c`` is the weighted mean distance to the centre of friction.
    """
    pts = np.asarray(points, dtype=float)
    w = np.ones(len(pts)) if weights is None else np.asarray(weights, dtype=float)
    if np.any(w < 0) or w.sum() <= 0:
        raise ValueError("pressure weights must be non-negative with a positive sum")
    centre = (w[:, None] * pts).sum(axis=0) / w.sum()
    return float((w * np.hypot(*(pts - centre).T)).sum() / w.sum())
