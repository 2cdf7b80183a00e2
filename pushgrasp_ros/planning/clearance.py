"""Planar clearance between the hand and discs: the covering discs of objects, the hand's
clearance profile and its tabulated form (the candidate search's cheap, vectorized checks)."""

from __future__ import annotations

import math
import threading

import numpy as np

from pushgrasp_ros.hand.barrett import PlanarHand
from pushgrasp_ros.scene import SceneObject

#: The closest two clearance discs along a capsule (m): :func:`clearance_points`.
MIN_STEP = 0.002


def clearance_points(hand: PlanarHand, spacing: float = 0.01) -> np.ndarray:
    """Discs covering the planar hand and the body behind its palm: [m, 3] (x, y, r).

    Discs every ``s = min(spacing, max(2 r, MIN_STEP))`` along each capsule
    with radius ``hypot(r, s / 2)``: the smallest for which the chain of discs
    covers the whole capsule of radius ``r``.  A capsule of 1 mm or more is at
    most ``(sqrt 2 - 1) r`` wider than itself, a thinner one at most 0.75 mm (a
    parallel gripper's 0.3 mm edge capsules would otherwise grow by 4.7 mm on a
    finger's inner face, closing a 7.98 cm gap to 7.0 cm).
    """
    pts = []
    segs = [(c.p0, c.p1, c.radius) for c in hand.capsules + hand.body]
    for p0, p1, r in segs:
        p0, p1 = np.asarray(p0), np.asarray(p1)
        step = min(spacing, max(2.0 * r, MIN_STEP))
        n = max(2, int(math.ceil(np.linalg.norm(p1 - p0) / step)) + 1)
        for t in np.linspace(0, 1, n):
            q = p0 + t * (p1 - p0)
            pts.append((q[0], q[1], math.hypot(r, step / 2)))
    return np.array(pts)


def planar_clearance(points: np.ndarray, y: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For discs of ``radius`` at lateral ``y`` (hand frame) [n]: (x_front, x_back).

    A disc at x >= x_front is clear of the hand in front of it, at x <= x_back
    clear behind it; in between it overlaps.  -inf / +inf: laterally clear.
    """
    front = np.full(y.shape, -np.inf)
    back = np.full(y.shape, np.inf)
    reach = float(np.max(np.abs(points[:, 1]) + points[:, 2]))
    near = np.flatnonzero(np.abs(y) < reach + radius)
    if near.size == 0:
        return front, back
    dy = y[near, None] - points[None, :, 1]  # [k, m]
    rr = radius[near, None] + points[None, :, 2]
    h2 = rr**2 - dy**2
    hit = h2 > 0
    h = np.sqrt(np.where(hit, h2, 0.0))
    front[near] = np.where(hit, points[None, :, 0] + h, -np.inf).max(axis=1)
    back[near] = np.where(hit, points[None, :, 0] - h, np.inf).min(axis=1)
    return front, back


class ClearanceTable:
    """:func:`planar_clearance` tabulated over lateral position, per disc radius.

    The profile is evaluated every ``dy`` metres; a query takes the worse of
    its two neighbouring nodes and a further ``margin`` (conservative).
    ``cache``: a dict shared between tables of the same ``points`` (one hand
    aperture), so that a radius seen before is not tabulated again.
    """

    def __init__(self, points: np.ndarray, radii: np.ndarray, dy: float = 0.0005, margin: float = 0.001, cache: dict | None = None):
        self.points = points
        self.dy = dy
        self.margin = margin
        self.reach = float(np.max(np.abs(points[:, 1]) + points[:, 2]))
        cache = {} if cache is None else cache
        self.radii = np.unique(radii)
        rows = []
        for r in self.radii:
            key = (float(r), dy)
            row = cache.get(key)  # read once: another request's table may clear the shared cache
            if row is None:
                lim = self.reach + r + 2 * dy
                ys = np.arange(-lim, lim + dy, dy)
                f, b = planar_clearance(points, ys, np.full(ys.shape, r))
                row = cache[key] = (ys[0], f, b)
            rows.append(row)
        # One row per radius, each with its own origin, padded to the longest (never read there);
        # entry i holds the worse of nodes i and i + 1 with the margin: the answer for y in between.
        width = max((len(f) - 1 for _, f, _ in rows), default=1)
        self._y0 = np.array([y0 for y0, _, _ in rows])
        self._n = np.array([len(f) for _, f, _ in rows], dtype=np.int64)
        self._front = np.full((len(rows), width), -np.inf)
        self._back = np.full((len(rows), width), np.inf)
        for i, (_, f, b) in enumerate(rows):
            self._front[i, : len(f) - 1] = np.maximum(f[:-1], f[1:]) + margin
            self._back[i, : len(b) - 1] = np.minimum(b[:-1], b[1:]) - margin

    def rows_of(self, radius: np.ndarray) -> np.ndarray:
        """Each radius's row of the table (int64), as :meth:`__call__` finds it; every radius must be one the table was built for."""
        radius = np.asarray(radius, dtype=float)
        k = np.searchsorted(self.radii, radius)
        if np.any(k >= len(self.radii)) or np.any(self.radii[np.minimum(k, len(self.radii) - 1)] != radius):
            raise ValueError("ClearanceTable queried with a radius it was not built for")
        return k.astype(np.int64)

    @property
    def flat(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, float]:
        """The table as a compiled lookup reads it: (front, back) flattened, each row's first node and
        node count, the row width and the step: entry ``k * width + clip(int((y - y0[k]) / dy), 0, n[k] - 2)``."""
        return self._front.ravel(), self._back.ravel(), self._y0, self._n, int(self._front.shape[1]), float(self.dy)

    def __call__(self, y: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_front, x_back) of discs at lateral ``y`` with ``radius`` (broadcast against ``y``,
        e.g. one radius per column); every radius must be one the table was built for."""
        y = np.asarray(y, dtype=float)
        k = self.rows_of(radius)
        # Per radius (broadcast, not gathered per element): its row's origin, last node and offset.
        # Truncation then clipping at 0 gives the same index as floor for every y.
        i = ((y - self._y0[k]) / self.dy).astype(np.int64)
        np.clip(i, 0, self._n[k] - 2, out=i)
        i += k * self._front.shape[1]
        return self._front.ravel()[i], self._back.ravel()[i]
def bounding_radius(o: SceneObject) -> float:
    """Radius of the object's footprint's bounding circle about its centre (m)."""
    return o.solid.planar_radius


def covering_discs(o: SceneObject, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Discs that cover the object's footprint at each pose: centres [m, 2], radii [m]
    (:meth:`~pushgrasp_ros.shapes.Box.covering_discs`)."""
    return o.solid.covering_discs(poses)


def nearest_other(ctx, pose: np.ndarray, skip: str | None = None, of: str | None = None) -> str | None:
    """The other object (than ``of``, default the plan's object, and ``skip``) whose samples lie nearest ``pose``."""
    best, name = np.inf, None
    of = ctx.goal.id if of is None else of
    for o in ctx.scene.objects:
        if o.id not in (of, skip):
            d = float(np.min(np.linalg.norm(ctx.distinct[o.id][:, :2] - pose[:2], axis=1)))
            if d < best:
                best, name = d, o.id
    return name


def clear_of_others(ctx, obj: SceneObject, poses: np.ndarray, spacing: float, skip: str | None = None) -> np.ndarray:
    """Per pose [n, 3] of ``obj``: its footprint more than ``spacing`` (m) from every sample of every other object of the scene (but ``skip``)."""
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    xy, r = covering_discs(obj, poses)
    k = len(xy) // max(1, len(poses))  # discs per pose
    ok = np.ones(len(poses), dtype=bool)
    for o in ctx.scene.objects:
        if o.id in (obj.id, skip):
            continue
        oxy, orad = covering_discs(o, ctx.distinct[o.id])
        if len(oxy):
            d = np.linalg.norm(xy[:, None] - oxy[None], axis=2) - r[:, None] - orad[None]
            ok &= d.min(axis=1).reshape(len(poses), k).min(axis=1) > spacing
    return ok


#: Tabulated disc radii kept per aperture between plans (about 16 kB each).
CLEARANCE_CACHE_RADII = 64
#: Whole tables kept between plans, by aperture and set of radii (a scene's objects give one set;
#: about 16 kB a radius).
CLEARANCE_CACHE_TABLES = 32


class ClearanceCache:
    """Per aperture: the hand's clearance discs and the tabulated radii, shared by every plan of a planner.

    At most ``CLEARANCE_CACHE_RADII`` radii are kept per aperture (a node that
    sees objects of ever new sizes starts that aperture's cache afresh).  Safe
    to share between requests on several threads: a table reads each row once.
    """

    def __init__(self):
        self._by_aperture: dict[float, tuple[np.ndarray, dict]] = {}
        self._tables: dict[tuple, ClearanceTable] = {}  # oldest first
        self._lock = threading.Lock()

    def table(self, aperture: float, hand: PlanarHand, radii: np.ndarray) -> ClearanceTable:
        """The :class:`ClearanceTable` of the hand at ``aperture`` for ``radii``, built once for each set of radii
        (the last ``CLEARANCE_CACHE_TABLES`` sets kept): a table is only read after it is built."""
        radii = np.unique(np.asarray(radii, dtype=float))
        key = (round(float(aperture), 9), radii.tobytes())
        with self._lock:
            table = self._tables.pop(key, None)
            if table is not None:
                self._tables[key] = table  # now the newest
                return table
        points, cache = self.get(aperture, hand)
        table = ClearanceTable(points, radii, cache=cache)
        with self._lock:
            self._tables[key] = table
            while len(self._tables) > CLEARANCE_CACHE_TABLES:
                self._tables.pop(next(iter(self._tables)))
        return table

    def get(self, aperture: float, hand: PlanarHand) -> tuple[np.ndarray, dict]:
        key = round(float(aperture), 9)
        with self._lock:
            if key not in self._by_aperture:
                self._by_aperture[key] = (clearance_points(hand), {})
            points, cache = self._by_aperture[key]
            if len(cache) > CLEARANCE_CACHE_RADII:
                cache.clear()
        return points, cache
