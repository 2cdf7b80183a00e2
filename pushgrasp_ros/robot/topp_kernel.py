"""TOPP-RA's two passes over the grid (:mod:`pushgrasp_ros.robot.topp`) as numba code.

Each pass is a loop over a path's few hundred intervals, each over its 2m acceleration bands:
about 4 ms a trajectory in Python floats, some microseconds here.  Compiled ahead of time with the
other kernels (:mod:`pushgrasp_ros.compiled`).  ``min`` and ``max`` are written as the comparisons
Python's builtins make (``min(a, b)`` is ``b`` only where ``b < a``), so the passes give what the
Python loops gave, bit for bit.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def backward(c, w, tops, d, lo, hi):
    """The controllable sets [lo_i, hi_i] of ``x = sdot^2``, from the path's end (at rest) back.

    ``c``, ``w`` [N, 2m]: each band's slope and half-width (``u in [c x - w, c x + w]``); ``tops``
    [N]: each interval's largest ``x`` from the velocity and pair bounds; ``d`` [N]: the intervals'
    lengths.  Fills ``lo``, ``hi`` [N + 1] (their last entries 0); returns -1, or the interval
    where no speed reaches the end at rest (the caller raises)."""
    lo_next = 0.0
    hi_next = 0.0
    n, nb = c.shape
    for i in range(n - 1, -1, -1):
        # u must also bring x into K_{i+1}: u in [(lo' - x) / 2d, (hi' - x) / 2d].  Per band j:
        # its lower edge below the transition's upper edge, e x <= hi' k + w_j, and the
        # transition's lower edge below its upper edge, e x >= lo' k - w_j (e = c_j + k).
        k = 0.5 / d[i]
        top = tops[i]
        bottom = 0.0
        for j in range(nb):
            wj = w[i, j]
            if wj == math.inf:
                continue
            e = c[i, j] + k
            upper = hi_next * k + wj
            lower = lo_next * k - wj
            if e > 0:
                v = upper / e
                if v < top:
                    top = v
                v = lower / e
                if v > bottom:
                    bottom = v
            elif e < 0:
                v = lower / e
                if v < top:
                    top = v
                v = upper / e
                if v > bottom:
                    bottom = v
            elif upper < 0 or lower > 0:
                top = -1.0
        if top < bottom - 1e-12:
            return i
        lo_next = bottom
        hi_next = bottom if bottom > top else top
        lo[i] = lo_next
        hi[i] = hi_next
    return -1


@njit(cache=True, nogil=True)
def forward(c, w, d, lo, hi, x):
    """The greedy forward pass: at each grid point the largest control the bands allow that stays
    in the next controllable set; fills ``x`` [N + 1] (``x[0]`` = 0, at rest)."""
    xi = 0.0
    x[0] = 0.0
    n, nb = c.shape
    for i in range(n):
        u = (hi[i + 1] - xi) / (2.0 * d[i])
        for j in range(nb):
            v = c[i, j] * xi + w[i, j]
            if v < u:
                u = v
        t = xi + 2.0 * d[i] * u
        if lo[i + 1] > t:
            t = lo[i + 1]
        if hi[i + 1] < t:
            t = hi[i + 1]
        xi = t
        x[i + 1] = xi
