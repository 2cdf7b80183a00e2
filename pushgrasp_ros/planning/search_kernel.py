"""The candidate search's obstacle checks on its captured placements, as numba code.

For each placement that captures the goal (a push direction and lateral offset: a row) and each
obstacle disc near it, :func:`pushgrasp_ros.planning.candidates.search_candidates` needs where
the disc clears the hand (the clearance table's front and back, with and without the clearance),
the push's back-up past the discs ahead, its length, and whether the hand at its start overlaps a
disc or its push sweeps into one.  As arrays of [rows, discs] that was half of the search; here
each row is one pass over its discs.  The same float operations in the same order as the array
code (the table's index truncated, then clipped; ``min``/``max`` as comparisons), so the same
answers; compiled ahead of time with the other kernels (:mod:`pushgrasp_ros.compiled`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _lookup(table, y0s, ns, width, dy, k, y):
    """A clearance table's entry for radius row ``k`` at lateral ``y`` (``ClearanceTable.__call__``)."""
    i = int((y - y0s[k]) / dy)
    top = ns[k] - 2
    if i < 0:
        i = 0
    if i > top:
        i = top
    return table[k * width + i]


@njit(cache=True, nogil=True)
def obstacle_rows(
    rows, off, ox0, oy0, k_r, k_r0, owner, front_tab, back_tab, y0s, ns, width, dy,
    lo, b_s, static_ok, margin, gx0, bl, dmax, n_owners, pushes,
    b_p, d_p, hit_s, hit_p, sweep_p, blocked,
):  # fmt: skip
    """Per captured row ``r`` (direction ``rows[r]``, offset ``off[r]``): the push's back-up ``b_p`` and
    length ``d_p``; ``hit_s``: the static grasp's hand (backed up ``b_s``) overlaps a disc; ``hit_p``,
    ``sweep_p``: the push's hand overlaps one at its start, its push sweeps into one.  ``blocked``
    [owners] counts, per obstacle, the valid candidates of either kind that its discs reject.

    ``ox0``, ``oy0`` [directions, discs]: each near disc with the hand at the goal's mean; ``k_r``,
    ``k_r0`` [discs]: its table rows with and without the clearance; ``owner`` [discs]: its obstacle;
    the tables flattened (``front_tab``, ``back_tab``, each row's first node ``y0s``, nodes ``ns``,
    ``width``, step ``dy``); ``lo`` [rows]: the least back-up; ``gx0`` [directions, samples] and
    ``bl`` [rows, samples] give the push that captures every sample; ``dmax`` the region's longest;
    ``pushes``: False for a search of static grasps alone (its push candidates count nowhere)."""
    m = rows.shape[0]
    nobs = ox0.shape[1]
    ns_goal = bl.shape[1]
    seen = np.zeros(n_owners, dtype=np.bool_)
    for r in range(m):
        d = rows[r]
        # The push's back-up: past every disc ahead of the hand at the least back-up.
        best = -math.inf
        for j in range(nobs):
            y = oy0[d, j] - off[r]
            front = _lookup(front_tab, y0s, ns, width, dy, k_r[j], y)
            back = _lookup(back_tab, y0s, ns, width, dy, k_r[j], y)
            if math.isfinite(front) and ox0[d, j] + lo[r] > back:
                v = front - ox0[d, j]
                if v > best:
                    best = v
        bp = best if best > lo[r] else lo[r]
        bp = bp + margin
        b_p[r] = bp
        # Its length: every sample captured.
        dp = -math.inf
        for s in range(ns_goal):
            v = gx0[d, s] + bp - bl[r, s]
            if v > dp:
                dp = v
        dp = dp if dp > 0.0 else 0.0
        d_p[r] = dp
        p_valid = dp <= dmax and not (static_ok[r] and dp == 0.0)
        # Overlap and sweep per kind, and the discs that reject a valid candidate.
        hs = False
        hp = False
        sp = False
        for j in range(nobs):
            y = oy0[d, j] - off[r]
            front = _lookup(front_tab, y0s, ns, width, dy, k_r[j], y)
            back = _lookup(back_tab, y0s, ns, width, dy, k_r[j], y)
            front0 = _lookup(front_tab, y0s, ns, width, dy, k_r0[j], y)
            ox = ox0[d, j] + b_s[r]
            if ox < front and ox > back:
                hs = True
            ox = ox0[d, j] + bp
            if ox < front and ox > back:
                hp = True
            if dp > 0 and ox >= front0 and ox - dp < front0:
                sp = True
        rejected_s = static_ok[r] and hs
        rejected_p = pushes and p_valid and (hp or sp)
        hit_s[r] = hs
        hit_p[r] = hp
        sweep_p[r] = sp
        for kind in range(2):
            if (kind == 0 and not rejected_s) or (kind == 1 and not rejected_p):
                continue
            for k in range(n_owners):
                seen[k] = False
            for j in range(nobs):
                y = oy0[d, j] - off[r]
                front = _lookup(front_tab, y0s, ns, width, dy, k_r[j], y)
                back = _lookup(back_tab, y0s, ns, width, dy, k_r[j], y)
                if kind == 0:
                    ox = ox0[d, j] + b_s[r]
                    by = ox < front and ox > back
                else:
                    front0 = _lookup(front_tab, y0s, ns, width, dy, k_r0[j], y)
                    ox = ox0[d, j] + bp
                    by = (ox < front and ox > back) or (dp > 0 and ox >= front0 and ox - dp < front0)
                if by:
                    seen[owner[j]] = True
            for k in range(n_owners):
                if seen[k]:
                    blocked[k] += 1
