"""Compiled (numba) push integrator: every line of a capture region, every parameter set.

The same mechanics as :mod:`pushgrasp_ros.mechanics.push` (the scalar
reference, kept for the tests), statement for statement: contacts of the
capsule hand against a disk or a convex polygon with the same margins and
de-duplication, Lynch & Mason's closed form for one contact, the
Stewart-Trinkle LCP solved by Lemke's algorithm (same tolerances and tie
rule) for several, Mason's voting theorem for objects rolling off a
fingertip, the same step-size rule and the same stop conditions.  What
differs is only the order of floating-point operations (loops instead of
BLAS), so a line can come out differently only on a knife edge.

Layout of the geometry arrays (hand frame, metres):

- ``cap`` [k, 5]: capsule ``x0, y0, x1, y1, radius``; ``sides`` [k]: +1
  left finger, -1 right finger, 0 palm;
- ``verts`` [m, 2]: the footprint's polygon (CCW, object frame), or one row
  ``(radius, 0)`` with ``radius_disk > 0`` for a disk;
- ``poly`` [p, 2]: the (shrunk) capture polygon, CCW;
- ``params`` [q, 2]: ``(mu_c, c)`` per parameter set of the worst case.

The functions release the GIL (``nogil``), so threads integrate chunks of
lines in parallel; compiled code is cached on disk (``cache=True``) and
loaded in well under a second by later processes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_MAXC = 96  # contact buffer size, at least; region_lines sizes it for the footprint

# Stop reasons, as in :class:`pushgrasp_ros.mechanics.push.Stop`.
DISTANCE, STABLE, ESCAPED, ROLLED_OUT, LCP_FAILURE = 0, 1, 2, 3, 4


@njit(cache=True, nogil=True)
def _inside(px, py, poly):
    n = poly.shape[0]
    for i in range(n):
        ax, ay = poly[i, 0], poly[i, 1]
        j = i + 1 if i + 1 < n else 0
        ex, ey = poly[j, 0] - ax, poly[j, 1] - ay
        if math.hypot(ex, ey) < 1e-12:
            continue
        if ex * (py - ay) - ey * (px - ax) < -1e-12:
            return False
    return True


@njit(cache=True, nogil=True)
def _seg_closest(px, py, ax, ay, bx, by):
    ex, ey = bx - ax, by - ay
    ee = max(ex * ex + ey * ey, 1e-300)
    t = ((px - ax) * ex + (py - ay) * ey) / ee
    t = min(max(t, 0.0), 1.0)
    return ax + t * ex, ay + t * ey


@njit(cache=True, nogil=True)
def min_gap(x, y, th, cap, verts, radius_disk):
    """Smallest signed gap between the object at (x, y, th) and any capsule; -1 if a capsule end is inside it."""
    k = cap.shape[0]
    best = np.inf
    if radius_disk > 0.0:
        for i in range(k):
            qx, qy = _seg_closest(x, y, cap[i, 0], cap[i, 1], cap[i, 2], cap[i, 3])
            g = math.hypot(x - qx, y - qy) - radius_disk - cap[i, 4]
            best = min(best, g)
        return best
    c, s = math.cos(th), math.sin(th)
    m = verts.shape[0]
    for a in range(m):
        vxa = c * verts[a, 0] - s * verts[a, 1] + x
        vya = s * verts[a, 0] + c * verts[a, 1] + y
        for i in range(k):
            qx, qy = _seg_closest(vxa, vya, cap[i, 0], cap[i, 1], cap[i, 2], cap[i, 3])
            best = min(best, math.hypot(vxa - qx, vya - qy) - cap[i, 4])
    for e in range(2 * k):
        i = e % k
        px = cap[i, 0] if e < k else cap[i, 2]
        py = cap[i, 1] if e < k else cap[i, 3]
        for a in range(m):
            b = a + 1 if a + 1 < m else 0
            ax = c * verts[a, 0] - s * verts[a, 1] + x
            ay = s * verts[a, 0] + c * verts[a, 1] + y
            bx = c * verts[b, 0] - s * verts[b, 1] + x
            by = s * verts[b, 0] + c * verts[b, 1] + y
            qx, qy = _seg_closest(px, py, ax, ay, bx, by)
            best = min(best, math.hypot(px - qx, py - qy) - cap[i, 4])
        # Capsule end inside the footprint (object frame).
        ox, oy = px - x, py - y
        lx, ly = ox * c + oy * s, -ox * s + oy * c
        if _inside(lx, ly, verts):
            return -1.0
    return best


@njit(cache=True, nogil=True)
def first_contact(x, y, th, cap, verts, radius_disk, x_end, max_travel):
    """Hand travel until the object first touches the hand; -1 for never (conservative advancement)."""
    travel = 0.0
    for _ in range(400):
        gap = min_gap(x, y, th, cap, verts, radius_disk)
        if gap < 1e-6:
            return travel
        travel += gap
        x -= gap
        if travel > max_travel or x < x_end:
            return -1.0
    return -1.0


@njit(cache=True, nogil=True)
def contacts(x, y, th, margin, cap, verts, radius_disk, ux, uy, elen, out_pts, out_n, out_gap, out_part, scratch, keep):
    """Contacts with gap below ``margin``, de-duplicated, in the reference's order: their count.

    ``scratch`` [4, m] and ``keep`` [_MAXC] are work space.
    """
    k = cap.shape[0]
    nc = 0
    if radius_disk > 0.0:
        for i in range(k):
            qx, qy = _seg_closest(x, y, cap[i, 0], cap[i, 1], cap[i, 2], cap[i, 3])
            dx, dy = x - qx, y - qy
            dist = math.hypot(dx, dy)
            g = dist - radius_disk - cap[i, 4]
            if g < margin:
                inv = 1.0 / max(dist, 1e-12)
                nx, ny = dx * inv, dy * inv
                out_n[nc, 0], out_n[nc, 1] = nx, ny
                out_pts[nc, 0], out_pts[nc, 1] = x - radius_disk * nx, y - radius_disk * ny
                out_gap[nc] = g
                out_part[nc] = i
                nc += 1
    else:
        c, s = math.cos(th), math.sin(th)
        m = verts.shape[0]
        vx, vy, eux, euy = scratch[0], scratch[1], scratch[2], scratch[3]
        for a in range(m):
            vx[a] = c * verts[a, 0] - s * verts[a, 1] + x
            vy[a] = s * verts[a, 0] + c * verts[a, 1] + y
            eux[a] = c * ux[a] - s * uy[a]
            euy[a] = s * ux[a] + c * uy[a]
        # Object vertices against capsule segments.
        for a in range(m):
            for i in range(k):
                ax, ay = cap[i, 0], cap[i, 1]
                ex, ey = cap[i, 2] - ax, cap[i, 3] - ay
                iee = 1.0 / max(ex * ex + ey * ey, 1e-300)
                dx, dy = vx[a] - ax, vy[a] - ay
                t = min(max((dx * ex + dy * ey) * iee, 0.0), 1.0)
                rx, ry = dx - t * ex, dy - t * ey
                dist = math.sqrt(rx * rx + ry * ry)
                g = dist - cap[i, 4]
                if g < margin:
                    inv = 1.0 / max(dist, 1e-12)
                    out_n[nc, 0], out_n[nc, 1] = rx * inv, ry * inv
                    out_pts[nc, 0], out_pts[nc, 1] = vx[a], vy[a]
                    out_gap[nc] = g
                    out_part[nc] = i
                    nc += 1
        # Capsule end caps against the interior of object edges.
        for e in range(2 * k):
            i = e % k
            px = cap[i, 0] if e < k else cap[i, 2]
            py = cap[i, 1] if e < k else cap[i, 3]
            r = cap[i, 4]
            for a in range(m):
                qx, qy = px - vx[a], py - vy[a]
                along = qx * eux[a] + qy * euy[a]
                h = qx * euy[a] - qy * eux[a]
                g = h - r
                if along > 1e-9 and along < elen[a] - 1e-9 and g < margin and h > -r:
                    out_pts[nc, 0], out_pts[nc, 1] = vx[a] + along * eux[a], vy[a] + along * euy[a]
                    out_n[nc, 0], out_n[nc, 1] = -euy[a], eux[a]
                    out_gap[nc] = g
                    out_part[nc] = i
                    nc += 1
    if nc < 2:
        return nc
    # De-duplicate: visit by increasing gap, drop later contacts at the same point and normal.
    order = np.argsort(out_gap[:nc])
    keep[:nc] = True
    for ii in range(nc):
        i = order[ii]
        if not keep[i]:
            continue
        for jj in range(ii + 1, nc):
            j = order[jj]
            if (
                keep[j]
                and math.hypot(out_pts[i, 0] - out_pts[j, 0], out_pts[i, 1] - out_pts[j, 1]) < 1e-5
                and out_n[i, 0] * out_n[j, 0] + out_n[i, 1] * out_n[j, 1] > 0.999
            ):
                keep[j] = False
    w = 0
    for i in range(nc):
        if keep[i]:
            out_pts[w, 0], out_pts[w, 1] = out_pts[i, 0], out_pts[i, 1]
            out_n[w, 0], out_n[w, 1] = out_n[i, 0], out_n[i, 1]
            out_gap[w] = out_gap[i]
            out_part[w] = out_part[i]
            w += 1
    return w


@njit(cache=True, nogil=True)
def lemke(M, q, z, T, basis, max_pivots=200):
    """Lemke's algorithm as :func:`pushgrasp_ros.mechanics.quasistatic.lemke`: fills ``z`` [n]; False on failure.

    ``T`` [n, 2n + 2] and ``basis`` [n] are work space.
    """
    n = q.shape[0]
    z[:] = 0.0
    if np.all(q >= 0):
        return True
    T[:, :] = 0.0
    for i in range(n):
        T[i, i] = 1.0
        for j in range(n):
            T[i, n + j] = -M[i, j]
        T[i, 2 * n] = -1.0
        T[i, 2 * n + 1] = q[i]
        basis[i] = i
    z0 = 2 * n
    ncol = 2 * n + 2
    row = int(np.argmin(q))
    col = z0
    leaving = -1
    for it in range(max_pivots + 1):
        if it > 0:
            entering = leaving + n if leaving < n else leaving - n
            best = np.inf
            anypos = False
            for i in range(n):
                if T[i, entering] > 1e-11:
                    anypos = True
                    best = min(best, T[i, ncol - 1] / T[i, entering])
            if not anypos:
                return False
            row = -1
            for i in range(n):
                if T[i, entering] > 1e-11 and T[i, ncol - 1] / T[i, entering] <= best + 1e-12:
                    if row < 0:
                        row = i
                    if basis[i] == z0:
                        row = i
                        break
            col = entering
        piv = T[row, col]
        for j in range(ncol):
            T[row, j] /= piv
        for i in range(n):
            if i == row:
                continue
            f = T[i, col]
            if f != 0.0:
                for j in range(ncol):
                    T[i, j] -= f * T[row, j]
        leaving = basis[row]
        basis[row] = col
        if it > 0 and leaving == z0:
            for i in range(n):
                b = basis[i]
                if n <= b < 2 * n:
                    z[b - n] = max(T[i, ncol - 1], 0.0)
            return True
    return False


@njit(cache=True, nogil=True)
def solve_contacts(k, rx, ry, nx, ny, gap_rate, c, mu, twist, fn, ws):
    """The multi-contact LCP (Stewart-Trinkle) of the first ``k`` contacts, as the reference.

    Fills ``twist`` [3] and ``fn`` [k]; False on failure.  ``ws``: a :func:`workspace`.
    """
    J, G, Mf, qf, zf, Tf, bf = ws
    if 4 * k > qf.shape[0]:  # more contacts than the work space holds: allocate
        J, G, Mf, qf, zf, Tf, bf = workspace(k)
    n4 = 4 * k
    M = Mf[:n4, :n4]
    q = qf[:n4]
    z = zf[:n4]
    T = Tf[:n4, : 2 * n4 + 2]
    basis = bf[:n4]
    for i in range(k):
        tx, ty = -ny[i], nx[i]
        J[i, 0], J[i, 1], J[i, 2] = nx[i], ny[i], rx[i] * ny[i] - ry[i] * nx[i]
        J[k + i, 0], J[k + i, 1], J[k + i, 2] = tx, ty, rx[i] * ty - ry[i] * tx
    A2 = 1.0 / (c * c)
    for i in range(2 * k):
        for j in range(2 * k):
            G[i, j] = J[i, 0] * J[j, 0] + J[i, 1] * J[j, 1] + J[i, 2] * A2 * J[j, 2]
    M[:, :] = 0.0
    for i in range(k):
        for j in range(k):
            nan_, nat, tat = G[i, j], G[i, k + j], G[k + i, k + j]
            M[i, j], M[i, k + j], M[i, 2 * k + j] = nan_, nat, -nat
            natt = G[k + i, j]  # NAT.T[i, j]
            M[k + i, j], M[k + i, k + j], M[k + i, 2 * k + j] = natt, tat, -tat
            M[2 * k + i, j], M[2 * k + i, k + j], M[2 * k + i, 2 * k + j] = -natt, -tat, tat
        M[k + i, 3 * k + i] = 1.0
        M[2 * k + i, 3 * k + i] = 1.0
        M[3 * k + i, i] = mu
        M[3 * k + i, k + i] = -1.0
        M[3 * k + i, 2 * k + i] = -1.0
    q[:] = 0.0
    for i in range(k):
        vn = nx[i]  # n . v_hand with v_hand = (1, 0)
        vt = -ny[i]
        q[i] = -vn + gap_rate[i]
        q[k + i] = -vt
        q[2 * k + i] = vt
    if not lemke(M, q, z, T, basis):
        return False
    w0 = w1 = w2 = 0.0
    for i in range(k):
        f_n = z[i]
        f_t = z[k + i] - z[2 * k + i]
        fn[i] = f_n
        w0 += J[i, 0] * f_n + J[k + i, 0] * f_t
        w1 += J[i, 1] * f_n + J[k + i, 1] * f_t
        w2 += J[i, 2] * f_n + J[k + i, 2] * f_t
    twist[0], twist[1], twist[2] = w0, w1, w2 * A2
    return True


@njit(cache=True, nogil=True)
def workspace(kmax):
    """Work space of :func:`solve_contacts` for up to ``kmax`` contacts."""
    n = 4 * kmax
    return (
        np.empty((2 * kmax, 3)),
        np.empty((2 * kmax, 2 * kmax)),
        np.empty((n, n)),
        np.empty(n),
        np.empty(n),
        np.empty((n, 2 * n + 2)),
        np.empty(n, dtype=np.int64),
    )


@njit(cache=True, nogil=True)
def solve_single(rx, ry, nx, ny, c, mu, gap_rate, twist):
    """Lynch & Mason's closed form, as :func:`~pushgrasp_ros.mechanics.quasistatic.solve_single_contact`: the normal force."""
    tx, ty = -ny, nx
    vx, vy = 1.0 - gap_rate * nx, 0.0 - gap_rate * ny
    vn = vx * nx + vy * ny
    if vn <= 0.0:
        twist[0] = twist[1] = twist[2] = 0.0
        return 0.0
    ic2 = 1.0 / (c * c)
    q11 = 1.0 + ry * ry * ic2
    q12 = -rx * ry * ic2
    q22 = 1.0 + rx * rx * ic2
    det = q11 * q22 - q12 * q12
    fx = (q22 * vx - q12 * vy) / det
    fy = (-q12 * vx + q11 * vy) / det
    f_n = fx * nx + fy * ny
    f_t = fx * tx + fy * ty
    if abs(f_t) > mu * f_n:
        sign = 1.0 if f_t > 0 else -1.0
        ex, ey = nx + sign * mu * tx, ny + sign * mu * ty
        un = (q11 * ex + q12 * ey) * nx + (q12 * ex + q22 * ey) * ny
        kappa = vn / un
        fx, fy = kappa * ex, kappa * ey
        f_n = kappa
    m = rx * fy - ry * fx
    twist[0], twist[1], twist[2] = fx, fy, m * ic2
    return f_n


@njit(cache=True, nogil=True)
def _sign(v):
    return 1 if v > 0 else (-1 if v < 0 else 0)


@njit(cache=True, nogil=True)
def voting_sense(rx, ry, nx, ny, mu):
    """Mason's voting theorem for a push along +x."""
    tx, ty = -ny, nx
    lx, ly = nx + mu * tx, ny + mu * ty
    qx, qy = nx - mu * tx, ny - mu * ty
    total = _sign(rx * ly - ry * lx) + _sign(rx * qy - ry * qx) + _sign(rx * 0.0 - ry * 1.0)
    return _sign(total)


# State of one push, a row of a float array: pose, hand travel, next hand step,
# whether the last sample was inside the polygon, whether any was outside, the
# travel at the sample after the last one outside, and the stop code (-1: running).
_X, _Y, _TH, _S, _DS, _PREV_IN, _ANY_OUT, _S_AFTER, _STOP = range(9)
RUNNING = -1


@njit(cache=True, nogil=True)
def push_start(st, x0, y0, th0, step, poly):
    st[_X], st[_Y], st[_TH], st[_S], st[_DS] = x0, y0, th0, 0.0, step
    inside = _inside(x0, y0, poly)
    st[_PREV_IN] = 1.0 if inside else 0.0
    st[_ANY_OUT] = 0.0 if inside else 1.0
    st[_S_AFTER] = 0.0
    st[_STOP] = RUNNING


@njit(cache=True, nogil=True)
def _record(st, x, y, th, s, poly):
    """A new sample of the trajectory (the reference appends it to ``poses``)."""
    now_in = _inside(x, y, poly)
    if st[_PREV_IN] == 0.0:
        st[_S_AFTER] = s
    if not now_in:
        st[_ANY_OUT] = 1.0
    st[_PREV_IN] = 1.0 if now_in else 0.0
    st[_X], st[_Y], st[_TH], st[_S] = x, y, th, s


@njit(cache=True, nogil=True)
def _pushing(x, y, th, ds, mu, c, cap, sides, verts, radius_disk, ux, uy, elen, y_span, buf):
    """One step's contacts and forces (the reference's :meth:`Pusher.step`): the object's twist into
    ``buf``'s twist; returns (solved: False where the LCP failed, pushing contacts, rolls out, the palm pushes)."""
    pts, nrm, gaps, parts, scratch, keep, rxs, rys, nxs, nys, rate, fn, twist, ws = buf
    k = contacts(x, y, th, 1.5 * ds, cap, verts, radius_disk, ux, uy, elen, pts, nrm, gaps, parts, scratch, keep)
    nact = 0
    rolls_out = False
    palm = False
    if k == 0:
        twist[0] = twist[1] = twist[2] = 0.0
        return True, 0, False, False
    for i in range(k):
        rxs[i] = pts[i, 0] - x
        rys[i] = pts[i, 1] - y
    if k == 1:
        fn[0] = solve_single(rxs[0], rys[0], nrm[0, 0], nrm[0, 1], c, mu, gaps[0] / ds, twist)
    else:
        for i in range(k):
            nxs[i] = nrm[i, 0]
            nys[i] = nrm[i, 1]
            rate[i] = gaps[i] / ds
        if not solve_contacts(k, rxs, rys, nxs, nys, rate, c, mu, twist, fn, ws):
            return False, 0, False, False
    for i in range(k):
        if fn[i] > 1e-12:
            nact += 1
            if sides[parts[i]] == 0:
                palm = True
    if k == 1 and fn[0] > 1e-12:
        side = sides[parts[0]]
        if side != 0 and side * y > y_span:
            sense = voting_sense(rxs[0], rys[0], nrm[0, 0], nrm[0, 1], mu)
            rolls_out = sense * side > 0
    return True, nact, rolls_out, palm


@njit(cache=True, nogil=True)
def _work(m, ncap):
    """The work space of :func:`_pushing` for a footprint of ``m`` vertices and ``ncap`` capsules: room for
    every contact one query can return (vertices x capsules + capsule ends x edges)."""
    nmax = max(_MAXC, 3 * m * ncap + ncap)
    return (
        np.empty((nmax, 2)), np.empty((nmax, 2)), np.empty(nmax), np.empty(nmax, dtype=np.int64),
        np.empty((4, m)), np.empty(nmax, dtype=np.bool_),
        np.empty(nmax), np.empty(nmax), np.empty(nmax), np.empty(nmax), np.empty(nmax), np.zeros(nmax), np.zeros(3),
        workspace(8),
    )  # fmt: skip


@njit(cache=True, nogil=True)
def push_step(st, distance, mu, c, step, max_step_factor, cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_end, buf):
    """One pass of the reference's loop (:meth:`Pusher.simulate` with rolling-out rejection and the settled-in stop).

    Updates the state row ``st``; sets ``st[_STOP]`` when the push ends.
    """
    x, y, th, s, ds = st[_X], st[_Y], st[_TH], st[_S], st[_DS]
    if not s < distance - 1e-12:
        st[_STOP] = DISTANCE
        return
    h = min(ds, distance - s)
    solved, nact, rolls_out, palm = _pushing(x, y, th, ds, mu, c, cap, sides, verts, radius_disk, ux, uy, elen, y_span, buf)
    if not solved:
        st[_STOP] = LCP_FAILURE
        return
    twist = buf[12]
    if nact == 0:
        travel = first_contact(x, y, th, cap, verts, radius_disk, x_end, distance - s)
        if travel < 0.0:  # free for the rest of the push
            _record(st, x - (distance - s), y, th, distance, poly)
            st[_STOP] = ESCAPED
            return
        if travel > 0.0:
            _record(st, x - travel, y, th, s + travel, poly)
            return
        twist[0] = twist[1] = twist[2] = 0.0
    if rolls_out:
        st[_STOP] = ROLLED_OUT
        return
    if palm and _inside(x, y, poly):
        # Settled: the reference appends the same pose (inside) at s = distance.
        st[_PREV_IN] = 1.0
        st[_STOP] = STABLE
        return
    r0, r1, r2 = twist[0] - 1.0, twist[1], twist[2]
    if nact > 0 and (abs(r0) + abs(r1) + abs(r2) * rb) < 1e-7:
        # Moves with the hand: the repeated pose keeps the last sample's flag.
        st[_STOP] = STABLE
        return
    _record(st, x + h * r0, y + h * r1, th + h * r2, s + h, poly)
    speed = math.hypot(r0, r1) + abs(r2) * rb
    st[_DS] = min(max_step_factor * step, max(step, step / max(speed, 1e-9)))


@njit(cache=True, nogil=True)
def _polygon_far_x(poly, y):
    n = poly.shape[0]
    best = -np.inf
    for i in range(n):
        j = i + 1 if i + 1 < n else 0
        x0, y0, x1, y1 = poly[i, 0], poly[i, 1], poly[j, 0], poly[j, 1]
        if min(y0, y1) <= y <= max(y0, y1):
            if abs(y1 - y0) < 1e-15:
                best = max(best, x0, x1)
            else:
                best = max(best, x0 + (y - y0) * (x1 - x0) / (y1 - y0))
    return best


@njit(cache=True, nogil=True)
def hold_angle(x, y, th, verts, radius_disk, hold):
    """:func:`pushgrasp_ros.hand.barrett.jaw_hold_angle`, compiled: the angle a hinged jaw first touches the object at."""
    hx, hy, delta = hold[0], hold[1], hold[2]
    best = -np.inf
    if radius_disk > 0.0:
        dx, dy = x - hx, y - hy
        rho = max(math.hypot(dx, dy), 1e-12)
        return math.atan2(dy, dx) - math.asin(min(1.0, max(-1.0, (delta - radius_disk) / rho)))
    c, s = math.cos(th), math.sin(th)
    for i in range(verts.shape[0]):
        px = x + c * verts[i, 0] - s * verts[i, 1]
        py = y + s * verts[i, 0] + c * verts[i, 1]
        dx, dy = px - hx, py - hy
        rho = max(math.hypot(dx, dy), 1e-12)
        a = math.atan2(dy, dx) - math.asin(min(1.0, max(-1.0, delta / rho)))
        if a > best:
            best = a
    return best


@njit(cache=True, nogil=True)
def region_lines(
    ys, ths, dmax, params, step, max_step_factor, cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_min, x_max, hold, out
):
    """``(x_ref, b, valid)`` into ``out`` [n, 3] for the lines ``(ys[i], ths[i])``: worst case over ``params``.

    ``hold`` [4] (a hinged jaw's, :attr:`PlanarHand.hold`) or [0]: where given, a line also fails
    where the jaw, closing on where a push leaves the object, first touches it wider than ``hold[3]``."""
    x_end = x_min - rb
    x_far = x_max + rb + 0.01
    buf = _work(verts.shape[0], cap.shape[0])
    # Every parameter set of the worst case is pushed in lock-step, one step each in
    # turn, and the line is given up as soon as one of them fails: a rejected line
    # costs (sets) x (steps to the first failure), not a full push of each set.
    q = params.shape[0]
    st = np.empty((q, 9))
    for li in range(ys.shape[0]):
        y, th = ys[li], ths[li]
        travel = first_contact(x_far, y, th, cap, verts, radius_disk, x_end, np.inf)
        if travel < 0.0:
            out[li, 0], out[li, 1], out[li, 2] = np.nan, np.nan, 0.0
            continue
        x_ref = x_far - travel
        for pi in range(q):
            push_start(st[pi], x_ref, y, th, step, poly)
        failed = False
        running = q
        while running > 0 and not failed:
            running = 0
            for pi in range(q):
                row = st[pi]
                if row[_STOP] != RUNNING:
                    continue
                push_step(
                    row, dmax, params[pi, 0], params[pi, 1], step, max_step_factor,
                    cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_end, buf,
                )  # fmt: skip
                stop = row[_STOP]
                if stop == RUNNING:
                    running += 1
                elif (stop != DISTANCE and stop != STABLE) or row[_PREV_IN] == 0.0:
                    failed = True
                    break
        if not failed and hold.shape[0] == 4:
            for pi in range(q):
                if hold_angle(st[pi, _X], st[pi, _Y], st[pi, _TH], verts, radius_disk, hold) > hold[3]:
                    failed = True
                    break
        b = np.inf
        if failed:
            b = np.nan
        else:
            for pi in range(q):
                bi = x_ref - st[pi, _S_AFTER] if st[pi, _ANY_OUT] != 0.0 else _polygon_far_x(poly, y)
                b = min(b, bi)
        if params.shape[0] == 0:  # no parameter set: nothing is simulated, nothing captured
            b = np.nan
        out[li, 0], out[li, 1], out[li, 2] = x_ref, b, 0.0 if np.isnan(b) else 1.0


#: :func:`push_paths`' stop code of a push whose path outgrew its buffer (the caller pushes it again
#: with the scalar reference).
OVERFLOW = -2


@njit(cache=True, nogil=True)
def push_paths(
    poses0, distance, mu, c, step, max_step_factor, cap, sides, verts, radius_disk, ux, uy, elen, y_span, rb, x_end,
    stop_when_stable, reject_rolling_out, out_s, out_poses, out_contact, out_len, out_stop,
):  # fmt: skip
    """:meth:`Pusher.simulate <pushgrasp_ros.mechanics.push.Pusher.simulate>` of every pose of ``poses0`` [n, 3]
    (without ``settled_in``), statement for statement: each push's path into ``out_s`` [n, m],
    ``out_poses`` [n, m, 3] and ``out_contact`` [n, m], its length into ``out_len`` and its stop code
    (:data:`DISTANCE` ...; :data:`OVERFLOW` where ``m`` points were not enough) into ``out_stop``."""
    buf = _work(verts.shape[0], cap.shape[0])
    twist = buf[12]
    size = out_s.shape[1]
    for pi in range(poses0.shape[0]):
        x, y, th = poses0[pi, 0], poses0[pi, 1], poses0[pi, 2]
        s, ds = 0.0, step
        out_s[pi, 0], out_poses[pi, 0, 0], out_poses[pi, 0, 1], out_poses[pi, 0, 2], out_contact[pi, 0] = 0.0, x, y, th, False
        n = 1
        stop = DISTANCE
        while s < distance - 1e-12:
            if n + 1 > size:
                stop = OVERFLOW
                break
            h = min(ds, distance - s)
            solved, nact, rolls_out, _ = _pushing(x, y, th, ds, mu, c, cap, sides, verts, radius_disk, ux, uy, elen, y_span, buf)
            if not solved:
                stop = LCP_FAILURE
                break
            if nact == 0:
                travel = first_contact(x, y, th, cap, verts, radius_disk, x_end, distance - s)
                if travel < 0.0:  # free for the rest of the push
                    x -= distance - s
                    s = distance
                    out_s[pi, n], out_poses[pi, n, 0], out_poses[pi, n, 1], out_poses[pi, n, 2], out_contact[pi, n] = s, x, y, th, False
                    n += 1
                    stop = ESCAPED
                    break
                if travel > 0.0:
                    x -= travel
                    s += travel
                    out_s[pi, n], out_poses[pi, n, 0], out_poses[pi, n, 1], out_poses[pi, n, 2], out_contact[pi, n] = s, x, y, th, False
                    n += 1
                    continue
                twist[0] = twist[1] = twist[2] = 0.0
            if reject_rolling_out and rolls_out:
                stop = ROLLED_OUT
                break
            r0, r1, r2 = twist[0] - 1.0, twist[1], twist[2]
            if stop_when_stable and nact > 0 and (abs(r0) + abs(r1) + abs(r2) * rb) < 1e-7:
                out_s[pi, n], out_poses[pi, n, 0], out_poses[pi, n, 1], out_poses[pi, n, 2], out_contact[pi, n] = distance, x, y, th, True
                n += 1
                stop = STABLE
                break
            x, y, th = x + h * r0, y + h * r1, th + h * r2
            s += h
            out_s[pi, n], out_poses[pi, n, 0], out_poses[pi, n, 1], out_poses[pi, n, 2], out_contact[pi, n] = s, x, y, th, nact > 0
            n += 1
            speed = math.hypot(r0, r1) + abs(r2) * rb
            ds = min(max_step_factor * step, max(step, step / max(speed, 1e-9)))
        out_len[pi] = n
        out_stop[pi] = stop
