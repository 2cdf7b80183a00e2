"""Toppling: which pushes tip an upright object over instead of sliding it.

The planar mechanics (the paper's) take every object to stay upright.  A push
at height ``h`` above the table moves an object once its horizontal force
reaches the table's friction, at most ``mu_s m g``.  That force and the
table's friction, at the table top, are a couple of moment up to
``mu_s m g h``: it moves the centre of pressure under the object by up to
``mu_s h`` along the push.  The object stays upright while that point stays
inside its footprint, so a push cannot tip an object whose footprint reaches
at least ``mu_s h`` from its centre in every direction: its half-width, for a
box or a cylinder, whichever way it turns while pushed.  The hand's own
friction on the object, which holds it down as it would tip, is taken as
zero (the paper's lower bound of the finger friction): conservative.

Where it is pushed from: the part of the hand that meets the object first
as the hand moves along the push, at the lowest edge of that part (an object
that starts to tip turns about its front edge, and its back face leaves the
hand everywhere but at the hand's lowest contact).  Parts stacked one above the
other in the plane (the BarrettHand's two fingers on one side) meet it together:
the lowest of them counts.  A part above the object's top never meets it.
A capture-region line along which the first contact tips the object captures
nothing (:func:`toppling_lines`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Lateral bins (m) the hand's front and an object's back are compared on.
BIN = 0.001
#: Parts whose fronts lie within this (m) of each other at a bin meet an object together.
STACKED = 0.001
#: A part's surface points this close (m) behind its front at a lateral line are where it pushes.
FRONT = 0.001


@dataclass(frozen=True, eq=False)
class PusherPart:
    """One collision shape of the hand while it pushes: its section in the hand plane and its heights.

    ``polygon`` [k, 2]: convex, in the hand frame (x along the push, y left); ``bottom``, ``top``:
    its lowest and highest points above the table (m); ``surface`` [n, 3]: points on its surface
    (x, y, height above the table), where known.  Where it meets an object at a lateral line is its
    front there, at the lowest of its surface points within :data:`FRONT` of that front: a flat
    vertical face pushes from its lower edge, a round finger from about its axis.  Without surface
    points there (a mesh's face between its corners), from its lowest edge.
    """

    polygon: np.ndarray
    bottom: float
    top: float
    surface: np.ndarray | None = None

    def front(self, ys: np.ndarray, below: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
        """(its front x [m], the height it pushes from there [m]) on the lateral lines ``ys`` [m], for
        an object whose top is at ``below`` (m; what of the part lies higher never meets it); -inf off it."""
        ys = np.asarray(ys, dtype=float)
        y0, gx, gh = self._profile(float(below))
        k = np.rint((ys - y0) / BIN).astype(np.int64)
        on = (k >= 0) & (k < len(gx))
        kk = np.clip(k, 0, len(gx) - 1)
        return np.where(on, gx[kk], -np.inf), np.where(on, gh[kk], 0.0)

    def _profile(self, below: float) -> tuple[float, np.ndarray, np.ndarray]:
        """(first lateral line, front x, push height) on :data:`BIN` lines across the part, once per ``below``."""
        cache = self.__dict__.setdefault("_profiles", {})  # the frozen dataclass's own dict: one per part
        if below not in cache:
            cache[below] = self._compute_profile(below)
        return cache[below]

    def _compute_profile(self, below: float) -> tuple[float, np.ndarray, np.ndarray]:
        y = self.polygon[:, 1]
        y0 = float(np.floor(y.min() / BIN) * BIN)
        grid = y0 + BIN * np.arange(int(np.ceil((y.max() - y0) / BIN)) + 1)
        fx = x_range_at(self.polygon, grid)[1]
        fh = np.full(grid.shape, self.bottom)
        if self.surface is not None and len(self.surface):
            sx, sy, sz = self.surface[self.surface[:, 2] < below].T
            # The (lane, point) pairs with the point within BIN of the lane's line: each point's
            # nearest lane and two either side, each pair tested as written (a point is in three lanes
            # at most), then each lane's largest x and lowest height over its points.
            near = np.rint((sy - y0) / BIN).astype(np.int64)
            lane = (near[None, :] + np.arange(-2, 3)[:, None]).ravel()
            pt = np.tile(np.arange(len(sy)), 5)
            keep = (lane >= 0) & (lane < len(grid))
            lane, pt = lane[keep], pt[keep]
            keep = np.abs(sy[pt] - grid[lane]) <= BIN
            lane, pt = lane[keep], pt[keep]
            # Where the part reaches below the object's top in this lane, its front is that of what
            # lies below (what lies higher never meets the object).
            if self.top > below:
                top = np.full(grid.shape, -np.inf)
                np.maximum.at(top, lane, sx[pt])
                fx = np.where(np.isfinite(top), top, fx)  # a lane with points: their largest x
            front = sx[pt] >= fx[lane] - FRONT
            low = np.full(grid.shape, np.inf)
            np.minimum.at(low, lane[front], sz[pt[front]])
            fh = np.where(np.isfinite(low), low, self.bottom)
        return y0, fx, np.maximum(fh, 0.0)


def x_range_at(polygon: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(smallest, largest) x of a convex polygon [k, 2] on each line y = ``ys`` [m] ((inf, -inf) off it).

    ``polygon`` may be [..., k, 2] with ``ys`` [..., m]: one set of lines per polygon.
    """
    p0 = np.asarray(polygon, dtype=float)
    p1 = np.roll(p0, -1, axis=-2)
    y0, y1 = p0[..., None, :, 1], p1[..., None, :, 1]  # [..., 1, k]
    x0, x1 = p0[..., None, :, 0], p1[..., None, :, 0]
    y = np.asarray(ys, dtype=float)[..., :, None]  # [..., m, 1]
    lo, hi = np.minimum(y0, y1), np.maximum(y0, y1)
    span = y1 - y0
    on = (y >= lo) & (y <= hi) & (hi > lo)
    t = (y - y0) / np.where(span != 0, span, 1.0)
    x = x0 + t * (x1 - x0)
    return np.min(np.where(on, x, np.inf), axis=-1), np.max(np.where(on, x, -np.inf), axis=-1)


def hand_front(parts: list[PusherPart], object_height: float, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hand's front along the push on the lateral lines ``ys`` [m]: (front x [m], height it pushes at [m]).

    Only parts that reach below ``object_height`` count.  ``front`` is -inf where no part is;
    the height is the lowest (at least 0) that the parts whose fronts lie within :data:`STACKED`
    of the front there push from (:meth:`PusherPart.front`).
    """
    ys = np.asarray(ys, dtype=float)
    low = [p for p in parts if p.bottom < object_height and p.top > 0.0]
    if not low:
        return np.full(ys.shape, -np.inf), np.zeros(ys.shape)
    fronts, heights = (np.stack(a) for a in zip(*(p.front(ys, object_height) for p in low), strict=True))  # [parts, ...]
    front = fronts.max(axis=0)
    meets = fronts >= front[None] - STACKED
    height = np.min(np.where(meets, heights, np.inf), axis=0)
    return front, np.where(np.isfinite(front), height, 0.0)


def push_heights(parts: list[PusherPart], object_height: float) -> tuple[float, float]:
    """The lowest and highest the hand's front pushes an object of ``object_height`` at, anywhere across it (m)."""
    if not parts:
        return 0.0, 0.0
    ys = np.concatenate([p.polygon[:, 1] for p in parts])
    bins = np.arange(ys.min(), ys.max() + BIN, BIN)
    front, height = hand_front(parts, object_height, bins)
    h = height[np.isfinite(front)]
    return (float(h.min()), float(h.max())) if h.size else (0.0, 0.0)


def first_contact_heights(front: np.ndarray, height: np.ndarray, back: np.ndarray) -> np.ndarray:
    """The height at which the hand first meets each object, on lateral lines [..., m]: ``front``
    and ``height`` the hand's there (:func:`hand_front`), ``back`` the object's smallest x on them
    (inf off it), relative to a common x.  NaN: never met."""
    gap = np.where(np.isfinite(front), back - front, np.inf)
    first = gap.min(axis=-1)
    together = gap <= first[..., None] + STACKED
    h = np.min(np.where(together, height, np.inf), axis=-1)
    return np.where(np.isfinite(first), h, np.nan)


def tips(half_width: float, push_height: np.ndarray, support_friction: float) -> np.ndarray:
    """Whether a push at ``push_height`` (m above the table) may tip over an object of ``half_width``
    on a table of friction up to ``support_friction``: ``support_friction * h > half_width``."""
    h = np.asarray(push_height, dtype=float)
    return np.isfinite(h) & (support_friction * np.nan_to_num(h) > half_width)


def half_width(footprint: np.ndarray | float) -> float:
    """How far a footprint (a box's centred corners [k, 2], or a radius) reaches from its centre at least."""
    if np.ndim(footprint) == 0:
        return float(footprint)
    return float(np.min(np.abs(np.asarray(footprint, dtype=float)).max(axis=0)))


def footprint_of(solid) -> np.ndarray | float:
    """What the functions here take as an object's footprint: a box's corners [k, 2] in its own frame, a cylinder's radius."""
    corners = solid.footprint_vertices()
    return solid.planar_radius if corners is None else corners


def _contact_lines(parts: list[PusherPart], footprint: np.ndarray | float, object_height: float, ys: np.ndarray, thetas: np.ndarray):
    """The hand's front and push height [ny, m] on the lateral lines about each of ``ys`` (:data:`BIN`
    apart, across the object's reach), and the object's smallest x on them [nt or 1, m] at each of ``thetas``."""
    ys, thetas = np.asarray(ys, dtype=float), np.asarray(thetas, dtype=float)
    round_ = np.ndim(footprint) == 0
    if round_:
        r = reach = float(footprint)
    else:
        corners = np.asarray(footprint, dtype=float)
        reach = float(np.max(np.hypot(corners[:, 0], corners[:, 1])))
    offs = np.arange(-np.ceil(reach / BIN), np.ceil(reach / BIN) + 1) * BIN  # lateral lines about the object's centre
    front, height = hand_front(parts, object_height, (ys[:, None] + offs[None, :]).ravel())
    front, height = front.reshape(len(ys), -1), height.reshape(len(ys), -1)  # [ny, m]
    if round_:
        back = np.where(np.abs(offs) <= r, -np.sqrt(np.clip(r * r - offs * offs, 0.0, None)), np.inf)[None, :]  # [1, m]
    else:
        c, s = np.cos(thetas), np.sin(thetas)
        R = np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)  # [nt, 2, 2]: corners @ R turns them by theta
        back = x_range_at(corners @ R, np.broadcast_to(offs, (len(thetas), len(offs))))[0]  # [nt, m]
    return front, height, back


def first_contact(parts: list[PusherPart], footprint: np.ndarray | float, object_height: float, ys: np.ndarray, thetas: np.ndarray) -> np.ndarray:
    """The height [nt, ny] (m) at which the hand first meets the object along each capture-region
    line, NaN where it never does.

    ``footprint``: a box's corners [k, 2] in its own frame, or a cylinder's radius; ``ys``,
    ``thetas``: the lines' lateral positions (hand frame) and yaws relative to the hand.
    """
    front, height, back = _contact_lines(parts, footprint, object_height, ys, thetas)
    h = first_contact_heights(front[None, :, :], height[None, :, :], back[:, None, :])  # [nt or 1, ny]
    return np.broadcast_to(h, (len(thetas), len(ys))).copy()


def first_contact_paired(parts: list[PusherPart], footprint: np.ndarray | float, object_height: float, ys: np.ndarray, thetas: np.ndarray) -> np.ndarray:
    """:func:`first_contact` for the object at ``ys[k]`` turned ``thetas[k]``, each k alone: [n], its diagonal."""
    front, height, back = _contact_lines(parts, footprint, object_height, ys, thetas)
    return first_contact_heights(front, height, np.broadcast_to(back, front.shape))


def toppling_lines(parts: list[PusherPart], footprint: np.ndarray | float, object_height: float, ys: np.ndarray, thetas: np.ndarray, support_friction: float) -> np.ndarray:
    """Which capture-region lines [nt, ny] tip the object over at the first contact (:func:`first_contact`)."""
    half = half_width(footprint)
    if not tips(half, push_heights(parts, object_height)[1], support_friction):
        return np.zeros((len(thetas), len(ys)), dtype=bool)  # no part it can meet pushes it high enough to tip it
    return tips(half, first_contact(parts, footprint, object_height, ys, thetas), support_friction)
