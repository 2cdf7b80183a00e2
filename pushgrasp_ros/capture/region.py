"""Capture regions of push-grasps and the minimum push distance (paper IV-B/C).

Definitions
-----------
*Captured*: at the end of the push the object's centre lies inside the hand
polygon bounded by the palm, the inner sides of both fingers and the segment
joining the fingertips (:attr:`PlanarHand.captured_polygon`), the paper's
conservative stand-in for the closing fingers.  The model asks for more: the
centre must end at least the hand's capture margin inside that polygon (the robot
file's ``grasp.capture_margin``; :data:`CAPTURE_MARGIN`, 10 mm, for both hands so
far), so that an object pushed "just to the fingertip line" is not counted on a
knife edge.

*Minimum push distance* ``d(p)`` of an object pose ``p = (x, y, theta)`` in
the hand frame: the shortest push after which the object is captured and
stays captured for every longer push up to ``D_max`` (so the planner may push
the largest ``d`` over all samples).  ``d = 0`` if the object is already in
the hand, ``None`` (NaN in arrays) if no push up to ``D_max`` captures it.
This is the paper's ``d = D_max - d_sub`` (Fig. 4).

How it is computed
------------------
Before the hand touches it, a pose ``(x, y, theta)`` only translates along -x
in the hand frame.  So every pose on the line ``{(x, y, theta) : x >= x_ref}``
follows the same trajectory once it reaches ``x_ref(y, theta)``, the place of
first contact, and the capture region of a ``D_max`` push is described
exactly along x by one simulated push per ``(y, theta)``:

    d(x) = max(0, x - b(y, theta))   if  x >= x_ref  and  x - b <= D_max

where ``b`` is where the object's final entry into the hand polygon happens,
mapped back along the line (``b = x_ref - s_in`` with ``s_in`` the push after
first contact at which it enters for good, or the polygon's far edge if it is
inside already on contact).  The grid is therefore over ``(y, theta)`` only,
and the x direction needs no interpolation.  Between grid nodes the lookup
takes the worst of the cell's corners (largest ``x_ref``, smallest ``b``, any
corner not capturable makes the pose not capturable): a conservative
interpolation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from pushgrasp_ros.hand.barrett import (
    BarrettHandGeometry,
    PlanarHand,
    planar_hand,
)
from pushgrasp_ros.mechanics.push import PushOptions, conservative_limit_ratio
from pushgrasp_ros.mechanics.topple import PusherPart, first_contact, footprint_of, toppling_lines
from pushgrasp_ros.objects import ObjectSpec

#: Bump when the mechanics or the meaning of the stored arrays change: it is
#: part of the cache key.
MODEL_VERSION = 7  # 7: half of a symmetric region's lines mirrored (their knife-edge lines may differ)

#: How far inside the hand polygon the model requires the object's centre to
#: end (m), unless the robot file says otherwise (``grasp.capture_margin``).  Validation (MuJoCo) uses the polygon itself.  In MuJoCo a box
#: pushed by a wide-open hand rests 6-9 mm further out than the quasi-static
#: model puts it (it has not finished turning flush when the push ends); with
#: 5 mm that gave false positives at a = 0.26 m, where the hand polygon is
#: only 6 cm deep.
CAPTURE_MARGIN = 0.010


@dataclass(frozen=True)
class GridOptions:
    """Grid of the precomputation.

    dmax: push distance D_max the region is computed for (m).
    dy: lateral spacing of the simulated push lines (m).
    dtheta: orientation spacing for non-round objects (rad); the grid covers
        one symmetry period of the footprint.
    """

    dmax: float = 1.0
    dy: float = 0.002
    dtheta: float = math.radians(7.5)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.dmax) and 0 < self.dmax <= 3.0):
            raise ValueError(f"dmax must be in (0, 3] m, got {self.dmax!r}")
        if not (math.isfinite(self.dy) and 0.0002 <= self.dy <= 0.05):
            raise ValueError(f"dy must be in [0.0002, 0.05] m, got {self.dy!r}")
        if not (math.isfinite(self.dtheta) and math.radians(0.5) <= self.dtheta <= math.radians(45)):
            raise ValueError(f"dtheta must be in [0.5, 45] deg, got {math.degrees(self.dtheta)!r} deg")


@dataclass(frozen=True)
class ParameterBounds:
    """The unknown physical parameters a region must hold for.

    The paper takes a high finger friction ``mu_c`` and pressure at the
    periphery as the conservative choice.  For the bottle our model agrees,
    but for a box near the fingertips it does not (lower friction lets the box
    slide off the fingertip; a more central pressure turns it the other way),
    so a region here is the worst case over a grid of both: ``mu_c`` at
    ``mu_levels`` evenly spaced values in ``[0, mu_max]`` and the limit-surface
    ratio ``c`` at ``c_fractions`` of its periphery bound (the footprint's
    largest radius).  A pose counts as capturable only if it is for every
    combination, with the largest push distance.

    mu_max: upper bound of the finger-object friction coefficient.
    mu_levels: number of friction values (>= 1; 1 means ``mu_max`` only).
    c_fractions: ratios c / c_max to simulate, each in (0, 1].
    step: integration step of the pushes (m).
    """

    mu_max: float = 0.5
    mu_levels: int = 3
    c_fractions: tuple[float, ...] = (0.4, 1.0)
    step: float = 0.002

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mu_max) and self.mu_max >= 0):
            raise ValueError(f"mu_max must be a non-negative friction coefficient, got {self.mu_max!r}")
        if not 1 <= self.mu_levels <= 10:
            raise ValueError(f"mu_levels must be in [1, 10], got {self.mu_levels!r}")
        if not self.c_fractions or any(not (0 < f <= 1) for f in self.c_fractions):
            raise ValueError(f"c_fractions must be values in (0, 1], got {self.c_fractions!r}")

    @property
    def mu_values(self) -> tuple[float, ...]:
        if self.mu_levels == 1:
            return (self.mu_max,)
        return tuple(float(v) for v in np.linspace(0.0, self.mu_max, self.mu_levels))

    def push_options(self, footprint) -> list[PushOptions]:
        c_max = conservative_limit_ratio(footprint)
        return [PushOptions(mu_c=mu, c=f * c_max, step=self.step) for mu in self.mu_values for f in self.c_fractions]

    def to_json(self) -> dict:
        return {"mu_max": self.mu_max, "mu_levels": self.mu_levels, "c_fractions": list(self.c_fractions), "step": self.step}


@dataclass(frozen=True)
class CaptureRegion:
    """Precomputed capture region of one object and aperture.

    Arrays are indexed ``[theta, y]``; ``thetas`` has one entry (0) for round
    objects.  ``x_ref`` is NaN on lines that never touch the hand.
    """

    object: ObjectSpec
    aperture: float
    bounds: ParameterBounds
    c: float  # periphery bound of the limit-surface ratio (m)
    grid: GridOptions
    hand: BarrettHandGeometry
    ys: np.ndarray  # [ny]
    thetas: np.ndarray  # [nt]
    period: float  # 0 for round objects
    x_ref: np.ndarray  # [nt, ny]
    b: np.ndarray  # [nt, ny]
    valid: np.ndarray  # [nt, ny] bool

    @property
    def dmax(self) -> float:
        return self.grid.dmax

    @property
    def mu_c(self) -> float:
        """The friction bound the region holds up to."""
        return self.bounds.mu_max

    @cached_property
    def planar_hand(self) -> PlanarHand:
        """The planar hand at this region's aperture (built once: every plan's candidate search asks for it)."""
        return planar_hand(self.aperture, self.hand)

    # ------------------------------------------------------------------
    @cached_property
    def _cell_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per grid cell [nt * (ny - 1)]: the worst of its four corners (max x_ref, min b, all valid).

        Where a cell's objects need a push (``b < x_ref``), ``b`` moves back by the hand's
        ``settle_push``: every push goes that much further than the quasi-static model needs."""
        nt = self.thetas.shape[0]
        k1 = (np.arange(nt) + 1) % nt if nt > 1 else np.zeros(1, dtype=np.int64)
        corners = lambda a: (a[:, :-1], a[:, 1:], a[k1, :-1], a[k1, 1:])  # noqa: E731
        x_ref = np.maximum.reduce(corners(self.x_ref)).ravel()
        b = np.minimum.reduce(corners(self.b)).ravel()
        settle = float(getattr(self.hand, "settle_push", 0.0))
        if settle:
            b = np.where(b < x_ref, b - settle, b)
        valid = np.logical_and.reduce(corners(self.valid)).ravel()
        return x_ref, b, valid

    def captures_at(self, y: np.ndarray, theta: np.ndarray, finite: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """Per row of ``y`` [n, m] and lateral offset [k]: whether every one of the row's m poses, its
        lateral position less the offset, is capturable (:meth:`line_bounds_at`'s third answer, all
        of a row): [n, k] bool.  The compiled kernel (:mod:`pushgrasp_ros.capture.lookup_kernel`)
        stops at a row's first pose that is not."""
        from pushgrasp_ros.compiled import LOOKUP, kernel

        y, theta = np.asarray(y, dtype=float), np.asarray(theta, dtype=float)
        out = np.empty((y.shape[0], len(offsets)), dtype=bool)
        kernel(LOOKUP).captures(
            y, theta, np.asarray(finite, dtype=bool), np.ascontiguousarray(offsets, dtype=float), float(self.ys[0]), float(self.grid.dy),
            int(self.ys.shape[0]), int(self.thetas.shape[0]), float(self.period), self._cell_bounds[2], out,
        )  # fmt: skip
        return out

    def line_bounds(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Conservative line parameters at object poses [n, 3]: (x_ref, b, capturable).

        ``x_ref``: smallest x at which the object does not overlap the hand;
        ``b``: a pose with ``x <= b`` needs no push, otherwise ``x - b``;
        ``capturable``: the line captures at all.  Worst of the cell's corners.
        """
        p = np.asarray(poses, dtype=float).reshape(-1, 3)
        return self.line_bounds_at(p[:, 1], p[:, 2], finite=np.isfinite(p[:, 0]))

    def line_bounds_at(self, y: np.ndarray, theta: np.ndarray, finite: np.ndarray | bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`line_bounds` for lateral positions ``y`` and yaws ``theta`` of any one shape.

        ``finite``: False where the pose's x is not finite (that pose is not capturable).
        """
        y = np.asarray(y, dtype=float)
        th = np.asarray(theta, dtype=float)
        ny = self.ys.shape[0]
        fy = (y - self.ys[0]) / self.grid.dy
        j0 = np.floor(np.where(np.isfinite(fy), fy, -1.0)).astype(np.int64)
        in_grid = (j0 >= 0) & (j0 + 1 < ny)
        np.clip(j0, 0, ny - 2, out=j0)
        nt = self.thetas.shape[0]
        if nt == 1:
            cell = j0
        else:
            dth = self.period / nt
            ft = np.mod(np.where(np.isfinite(th), th, 0.0), self.period) / dth
            cell = (np.floor(ft).astype(np.int64) % nt) * (ny - 1) + j0
        x_ref, b, valid = self._cell_bounds
        ok = in_grid & valid[cell] & np.isfinite(y) & np.isfinite(th) & finite
        return x_ref[cell], b[cell], ok

    def outline(self, theta: float = 0.0, distance: float | None = None) -> np.ndarray:
        """Boundary of the object positions at yaw ``theta`` that a push of ``distance`` (default
        ``dmax``) captures, hand frame: a polygon [m, 2].

        Per lateral grid cell (the same conservative look-up as :meth:`line_bounds`):
        from ``x_ref`` (nearer, the object would overlap the hand) to ``b + distance``
        (farther, the push ends before it is captured); the longest run of
        capturable cells.  Empty [0, 2] when nothing is capturable.
        """
        distance = self.grid.dmax if distance is None else min(float(distance), self.grid.dmax)
        y = self.ys[:-1] + self.grid.dy / 2
        x_ref, b, ok = self.line_bounds_at(y, np.full(y.shape, float(theta)))
        ok = ok & (b + distance >= x_ref)
        best, start = (0, 0), None
        for j, v in enumerate([*ok, False]):
            if v and start is None:
                start = j
            elif not v and start is not None:
                if j - start > best[1] - best[0]:
                    best = (start, j)
                start = None
        if best[1] - best[0] < 2:
            return np.zeros((0, 2))
        sl = slice(*best)
        near = np.column_stack([x_ref[sl], y[sl]])
        far = np.column_stack([b[sl] + distance, y[sl]])[::-1]
        return np.concatenate([near, far])

    def min_push_distance(self, poses: np.ndarray) -> np.ndarray:
        """Minimum push distance for object poses in the hand frame.

        poses: [n, 3] (x, y, theta), metres and radians.
        Returns [n] distances in metres, NaN where no push up to ``dmax``
        captures the object.  One vectorized call for any number of poses.
        """
        p = np.asarray(poses, dtype=float).reshape(-1, 3)
        x_ref, b, valid = self.line_bounds(p)
        x = p[:, 0]
        d = np.maximum(0.0, x - b)
        ok = valid & (x >= x_ref) & (d <= self.grid.dmax)
        return np.where(ok, d, np.nan)

    def _footprint(self) -> np.ndarray | float:
        return footprint_of(self.object.solid)

    def contact_heights(self, parts: list[PusherPart]) -> np.ndarray:
        """How high above the table (m) the hand (``parts``, the robot's ``pusher_parts`` at this
        aperture) first meets the object along each line [nt, ny]; NaN where it never does."""
        return first_contact(parts, self._footprint(), self.object.height, self.ys, self.thetas)

    def toppling(self, parts: list[PusherPart], support_friction: float) -> np.ndarray:
        """Which of its capturing lines [nt, ny] tip the object over on a table of friction up to
        ``support_friction`` where the hand first meets it (:mod:`pushgrasp_ros.mechanics.topple`)."""
        return self.valid & toppling_lines(parts, self._footprint(), self.object.height, self.ys, self.thetas, support_friction)

    def without_toppling(self, parts: list[PusherPart], support_friction: float) -> CaptureRegion:
        """This region less the lines that :meth:`toppling` names."""
        tipping = self.toppling(parts, support_friction)
        return replace(self, valid=self.valid & ~tipping) if tipping.any() else self

    def dense(self, xs: np.ndarray, theta: float = 0.0) -> np.ndarray:
        """Minimum push distance on the grid ``xs`` x ``self.ys`` at one theta: [ny, nx]."""
        X, Y = np.meshgrid(xs, self.ys)
        poses = np.stack([X.ravel(), Y.ravel(), np.full(X.size, theta)], axis=1)
        return self.min_push_distance(poses).reshape(X.shape)

    def to_json(self, xs: np.ndarray | None = None) -> dict:
        """Summary and, on an x grid, the minimum push distances (null: not capturable)."""
        xs = np.arange(-0.05, self.grid.dmax + 0.2, 0.01) if xs is None else xs
        slices = []
        for th in self.thetas:
            dd = self.dense(xs, float(th))
            slices.append(
                {"theta": float(th), "d": [[None if np.isnan(v) else round(float(v), 5) for v in row] for row in dd]}
            )
        return {
            "object": self.object.to_json(),
            "aperture": self.aperture,
            "mu_c": self.mu_c,
            "c": self.c,
            "bounds": self.bounds.to_json(),
            "dmax": self.grid.dmax,
            "frame": "hand: x = pushing direction, y = left, theta = object yaw; metres, radians",
            "captured_definition": "object centre inside the polygon of palm, finger inner sides and fingertip segment",
            "hand": self.planar_hand.to_json(),
            "xs": [round(float(v), 5) for v in xs],
            "ys": [round(float(v), 5) for v in self.ys],
            "slices": slices,
            "capturable_fraction_of_lines": float(self.valid.mean()),
        }


def apertures_for(obj: ObjectSpec, apertures, hand: BarrettHandGeometry | None = None) -> list[float]:
    """The apertures of ``apertures`` whose hand can hold ``obj``: wide enough for it and within the hand's range."""
    g = hand or BarrettHandGeometry()
    width = obj.solid.min_width
    return [float(a) for a in apertures if a >= width + 2 * g.finger_radius and g.min_aperture <= a <= g.max_aperture]


def region_grid(hand: PlanarHand, obj: ObjectSpec, grid: GridOptions) -> tuple[np.ndarray, np.ndarray, float]:
    """The simulated lines: ``ys`` [ny] (m), ``thetas`` [nt] (rad) and the symmetry period.

    The y range covers every line on which the object can touch the hand.
    """
    footprint = obj.footprint()
    p0, p1, r = hand.segments()
    y_lim = float(np.max(np.abs(np.concatenate([p0[:, 1], p1[:, 1]])) + r.max())) + footprint.bounding_radius + grid.dy
    ny = int(math.ceil(2 * y_lim / grid.dy)) + 1
    ys = (np.arange(ny) - (ny - 1) / 2.0) * grid.dy
    period = footprint.symmetry_period
    if period == 0.0:
        return ys, np.zeros(1), 0.0
    nt = max(1, int(round(period / grid.dtheta)))
    return ys, np.arange(nt) * (period / nt), float(period)
