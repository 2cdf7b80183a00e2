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

_MAXC = 96  # most contacts one query can return (polygon: m*k + 2k*m)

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
    vx = np.empty(m)
    vy = np.empty(m)
    for a in range(m):
        vx[a] = c * verts[a, 0] - s * verts[a, 1] + x
        vy[a] = s * verts[a, 0] + c * verts[a, 1] + y
    for a in range(m):
        for i in range(k):
            qx, qy = _seg_closest(vx[a], vy[a], cap[i, 0], cap[i, 1], cap[i, 2], cap[i, 3])
            best = min(best, math.hypot(vx[a] - qx, vy[a] - qy) - cap[i, 4])
    for e in range(2 * k):
        i = e % k
        px = cap[i, 0] if e < k else cap[i, 2]
        py = cap[i, 1] if e < k else cap[i, 3]
        for a in range(m):
            b = a + 1 if a + 1 < m else 0
            qx, qy = _seg_closest(px, py, vx[a], vy[a], vx[b], vy[b])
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
def contacts(x, y, th, margin, cap, verts, radius_disk, ux, uy, elen, out_pts, out_n, out_gap, out_part):
    """Contacts with gap below ``margin``, de-duplicated, in the reference's order: their count."""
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
        vx = np.empty(m)
        vy = np.empty(m)
        eux = np.empty(m)
        euy = np.empty(m)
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
    keep = np.ones(nc, dtype=np.bool_)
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
def lemke(M, q, max_pivots=200):
    """Lemke's algorithm as :func:`pushgrasp_ros.mechanics.quasistatic.lemke`: (z, ok)."""
    n = q.shape[0]
    z = np.zeros(n)
    if np.all(q >= 0):
        return z, True
    T = np.zeros((n, 2 * n + 2))
    for i in range(n):
        T[i, i] = 1.0
        for j in range(n):
            T[i, n + j] = -M[i, j]
        T[i, 2 * n] = -1.0
        T[i, 2 * n + 1] = q[i]
    basis = np.arange(n)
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
                return z, False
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
            return z, True
    return z, False


@njit(cache=True, nogil=True)
def solve_contacts(rx, ry, nx, ny, gap_rate, c, mu, twist, fn):
    """The multi-contact LCP (Stewart-Trinkle), as the reference; fills ``twist`` [3], ``fn`` [k]; False on failure."""
    k = rx.shape[0]
    J = np.empty((2 * k, 3))
    for i in range(k):
        tx, ty = -ny[i], nx[i]
        J[i, 0], J[i, 1], J[i, 2] = nx[i], ny[i], rx[i] * ny[i] - ry[i] * nx[i]
        J[k + i, 0], J[k + i, 1], J[k + i, 2] = tx, ty, rx[i] * ty - ry[i] * tx
    A2 = 1.0 / (c * c)
    G = np.empty((2 * k, 2 * k))
    for i in range(2 * k):
        for j in range(2 * k):
            G[i, j] = J[i, 0] * J[j, 0] + J[i, 1] * J[j, 1] + J[i, 2] * A2 * J[j, 2]
    M = np.zeros((4 * k, 4 * k))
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
    q = np.zeros(4 * k)
    for i in range(k):
        vn = nx[i]  # n . v_hand with v_hand = (1, 0)
        vt = -ny[i]
        q[i] = -vn + gap_rate[i]
        q[k + i] = -vt
        q[2 * k + i] = vt
    z, ok = lemke(M, q)
    if not ok:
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


@njit(cache=True, nogil=True)
def push_line(x0, y0, th0, distance, mu, c, step, max_step_factor, cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_end):
    """One push from (x0, y0, th0) with rolling-out rejection and the settled-in stop.

    Returns ``(stop, final_inside, any_outside, s_after_last_outside)``:
    ``s_after_last_outside`` is the hand travel at the sample that follows
    the last sample outside ``poly`` (the reference's ``s[outside[-1] + 1]``).
    """
    pts = np.empty((_MAXC, 2))
    nrm = np.empty((_MAXC, 2))
    gaps = np.empty(_MAXC)
    parts = np.empty(_MAXC, dtype=np.int64)
    twist = np.zeros(3)
    fn = np.zeros(_MAXC)
    x, y, th = x0, y0, th0
    s = 0.0
    ds = step
    prev_in = _inside(x, y, poly)
    any_out = not prev_in
    s_after = 0.0
    stop = DISTANCE
    while s < distance - 1e-12:
        h = min(ds, distance - s)
        k = contacts(x, y, th, 1.5 * ds, cap, verts, radius_disk, ux, uy, elen, pts, nrm, gaps, parts)
        nact = 0
        rolls_out = False
        palm = False
        if k == 0:
            twist[0] = twist[1] = twist[2] = 0.0
        else:
            rxs = pts[:k, 0] - x
            rys = pts[:k, 1] - y
            if k == 1:
                fn[0] = solve_single(rxs[0], rys[0], nrm[0, 0], nrm[0, 1], c, mu, gaps[0] / ds, twist)
            else:
                rate = gaps[:k] / ds
                if not solve_contacts(rxs, rys, nrm[:k, 0].copy(), nrm[:k, 1].copy(), rate, c, mu, twist, fn):
                    stop = LCP_FAILURE
                    break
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
        if nact == 0:
            travel = first_contact(x, y, th, cap, verts, radius_disk, x_end, distance - s)
            if travel < 0.0:
                x -= distance - s
                s = distance
                now_in = _inside(x, y, poly)
                if not prev_in:
                    s_after = s
                any_out = any_out or not now_in
                prev_in = now_in
                stop = ESCAPED
                break
            if travel > 0.0:
                x -= travel
                s += travel
                now_in = _inside(x, y, poly)
                if not prev_in:
                    s_after = s
                any_out = any_out or not now_in
                prev_in = now_in
                continue
            twist[0] = twist[1] = twist[2] = 0.0
        if rolls_out:
            stop = ROLLED_OUT
            break
        if palm and _inside(x, y, poly):
            # Settled: the appended sample repeats the pose (inside) at s = distance.
            if not prev_in:
                s_after = distance
            prev_in = True
            stop = STABLE
            break
        r0, r1, r2 = twist[0] - 1.0, twist[1], twist[2]
        if nact > 0 and (abs(r0) + abs(r1) + abs(r2) * rb) < 1e-7:
            if not prev_in:
                s_after = distance
            # The repeated pose has the previous sample's flag.
            stop = STABLE
            break
        x += h * r0
        y += h * r1
        th += h * r2
        s += h
        now_in = _inside(x, y, poly)
        if not prev_in:
            s_after = s
        any_out = any_out or not now_in
        prev_in = now_in
        speed = math.hypot(r0, r1) + abs(r2) * rb
        ds = min(max_step_factor * step, max(step, step / max(speed, 1e-9)))
    return stop, prev_in, any_out, s_after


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
def region_lines(
    ys, ths, dmax, params, step, max_step_factor, cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_min, x_max, out
):
    """``(x_ref, b, valid)`` into ``out`` [n, 3] for the lines ``(ys[i], ths[i])``: worst case over ``params``."""
    x_end = x_min - rb
    x_far = x_max + rb + 0.01
    for li in range(ys.shape[0]):
        y, th = ys[li], ths[li]
        travel = first_contact(x_far, y, th, cap, verts, radius_disk, x_end, np.inf)
        if travel < 0.0:
            out[li, 0], out[li, 1], out[li, 2] = np.nan, np.nan, 0.0
            continue
        x_ref = x_far - travel
        b = np.inf
        for pi in range(params.shape[0]):
            stop, fin, any_out, s_after = push_line(
                x_ref, y, th, dmax, params[pi, 0], params[pi, 1], step, max_step_factor,
                cap, sides, verts, radius_disk, ux, uy, elen, poly, y_span, rb, x_end,
            )  # fmt: skip
            if (stop != DISTANCE and stop != STABLE) or not fin:
                b = np.nan
                break
            bi = x_ref - s_after if any_out else _polygon_far_x(poly, y)
            b = min(b, bi)
        out[li, 0], out[li, 1], out[li, 2] = x_ref, b, 0.0 if np.isnan(b) else 1.0
