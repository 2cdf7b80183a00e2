"""Which hand placements capture every goal sample: the candidate search's capture test, as numba code.

For each push direction and lateral offset the search asks whether every goal sample's line is
capturable (:meth:`~pushgrasp_ros.capture.region.CaptureRegion.line_bounds_at`).  Done as arrays
of every (direction, offset, sample) it was a fifth of the search; here a placement stops at its
first sample that is not captured.  The same float operations as the array code (a subtraction,
a division, a floor, Python's float and int modulo), so the same answers; compiled ahead of time
with the other kernels (:mod:`pushgrasp_ros.compiled`).
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def captures(gy, gth, finite, offsets, y0, dy, ny, nt, period, valid, out):
    """``out[d, o]``: every sample ``s`` captured with the hand at offset ``offsets[o]`` in direction ``d``.

    ``gy``, ``gth`` [nd, ns]: each sample's lateral position and yaw in the hand frame at offset 0;
    ``finite`` [nd, ns]: its x is finite; the region's grid: first lateral node ``y0``, step ``dy``,
    ``ny`` nodes, ``nt`` yaw slices over ``period``; ``valid`` [nt * (ny - 1)]: each cell's four
    corners capture.  A sample's cell: ``floor((y - y0) / dy)`` laterally (inside the grid), its yaw
    slice ``floor((theta mod period) / (period / nt)) mod nt``."""
    nd, ns = gy.shape
    no = offsets.shape[0]
    dth = period / nt if nt > 1 else 1.0
    for d in range(nd):
        for o in range(no):
            ok = True
            for s in range(ns):
                if not finite[d, s]:
                    ok = False
                    break
                y = gy[d, s] - offsets[o]
                fy = (y - y0) / dy
                if not (math.isfinite(y) and math.isfinite(fy)):
                    ok = False
                    break
                f = math.floor(fy)
                if not (f >= 0.0 and f + 1.0 < ny):
                    ok = False
                    break
                cell = int(f)
                if nt > 1:
                    th = gth[d, s]
                    if not math.isfinite(th):
                        ok = False
                        break
                    cell += (int(math.floor((th % period) / dth)) % nt) * (ny - 1)
                if not valid[cell]:
                    ok = False
                    break
            out[d, o] = ok
