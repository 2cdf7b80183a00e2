"""Capture regions of push-grasps and the minimum push distance (paper IV-B/C).

Definitions
-----------
*Captured*: at the end of the push the object's centre lies inside the hand
polygon bounded by the palm, the inner sides of both fingers and the segment
joining the fingertips (:attr:`PlanarHand.captured_polygon`), the paper's
conservative stand-in for the closing fingers.  The model asks for more: the
centre must end at least :data:`CAPTURE_MARGIN` (10 mm) inside that polygon, so
that an object pushed "just to the fingertip line" is not counted on a knife edge.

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
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pushgrasp_ros.hand.barrett import (
    BarrettHandGeometry,
    PlanarHand,
    planar_hand,
    points_in_convex_polygon,
    shrink_convex_polygon,
)
from pushgrasp_ros.mechanics.push import Pusher, PushOptions, Stop, conservative_limit_ratio
from pushgrasp_ros.objects import ObjectSpec

#: Bump when the mechanics or the meaning of the stored arrays change: it is
#: part of the cache key.
MODEL_VERSION = 6

#: How far inside the hand polygon the model requires the object's centre to
#: end (m).  Validation (MuJoCo) uses the polygon itself.  In MuJoCo a box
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

    @property
    def planar_hand(self) -> PlanarHand:
        return planar_hand(self.aperture, self.hand)

    # ------------------------------------------------------------------
    @cached_property
    def _cell_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per grid cell [nt * (ny - 1)]: the worst of its four corners (max x_ref, min b, all valid)."""
        nt = self.thetas.shape[0]
        k1 = (np.arange(nt) + 1) % nt if nt > 1 else np.zeros(1, dtype=np.int64)
        corners = lambda a: (a[:, :-1], a[:, 1:], a[k1, :-1], a[k1, 1:])  # noqa: E731
        x_ref = np.maximum.reduce(corners(self.x_ref)).ravel()
        b = np.minimum.reduce(corners(self.b)).ravel()
        valid = np.logical_and.reduce(corners(self.valid)).ravel()
        return x_ref, b, valid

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


# ----------------------------------------------------------------------
def _polygon_far_x(polygon: np.ndarray, y: float) -> float:
    """Largest x of the convex polygon on the horizontal line at ``y`` (-inf if none)."""
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    best = -np.inf
    for (x0, y0), (x1, y1) in zip(a, b, strict=True):
        lo, hi = min(y0, y1), max(y0, y1)
        if lo <= y <= hi:
            if abs(y1 - y0) < 1e-15:
                best = max(best, x0, x1)
            else:
                best = max(best, x0 + (y - y0) * (x1 - x0) / (y1 - y0))
    return best


def _simulate_line(pusher: Pusher, polygon: np.ndarray, x_ref: float, y: float, th: float, dmax: float) -> float:
    """``b`` of one line for one parameter set, NaN if the line does not capture."""
    traj = pusher.simulate(np.array([x_ref, y, th]), dmax, reject_rolling_out=True, settled_in=polygon)
    inside = points_in_convex_polygon(traj.poses[:, :2], polygon)
    if traj.stop not in (Stop.DISTANCE, Stop.STABLE) or not inside[-1]:
        return math.nan
    outside = np.flatnonzero(~inside)
    if outside.size == 0:
        return _polygon_far_x(polygon, y)
    return x_ref - float(traj.s[outside[-1] + 1])


def _line_worker(args: tuple) -> list[tuple[float, float, bool]]:
    hand, footprint, options, dmax, lines = args
    pushers = [Pusher(hand, footprint, o) for o in options]
    polygon = shrink_convex_polygon(hand.captured_polygon, CAPTURE_MARGIN)
    x_far = pushers[0].model.x_max + footprint.bounding_radius + 0.01
    out = []
    for y, th in lines:
        travel = pushers[0].first_contact(np.array([x_far, y, th]))
        if travel is None:
            out.append((math.nan, math.nan, False))
            continue
        x_ref = x_far - travel
        b = math.inf
        for pusher in pushers:
            bi = _simulate_line(pusher, polygon, x_ref, y, th, dmax)
            if math.isnan(bi):
                b = math.nan
                break
            b = min(b, bi)
        out.append((x_ref, b, not math.isnan(b)))
    return out


def apertures_for(obj: ObjectSpec, apertures, hand: BarrettHandGeometry | None = None) -> list[float]:
    """The apertures of ``apertures`` whose hand can hold ``obj``: wide enough for it and within the hand's range."""
    g = hand or BarrettHandGeometry()
    fp = obj.footprint()
    width = 2 * fp.bounding_radius if obj.shape == "cylinder" else min(obj.dim["x"], obj.dim["y"])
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


#: Integrators of :func:`compute_capture_region`: the compiled batch (default)
#: and the scalar reference of :mod:`pushgrasp_ros.mechanics.push`.
INTEGRATORS = ("compiled", "scalar")


def kernel_arrays(hand: PlanarHand, footprint, options: list[PushOptions]) -> dict:
    """Everything :func:`pushgrasp_ros.mechanics.kernel.region_lines` needs but the lines (plain arrays)."""
    p0, p1, r = hand.segments()
    cap = np.column_stack([p0, p1, r]).astype(float)
    if footprint.is_round:
        verts = np.zeros((1, 2))
        ux = uy = elen = np.zeros(1)
        radius_disk = float(footprint.radius)
    else:
        verts = footprint.vertex_array.copy()
        ed = np.roll(verts, -1, axis=0) - verts
        elen = np.hypot(ed[:, 0], ed[:, 1])
        ux, uy = ed[:, 0] / elen, ed[:, 1] / elen
        radius_disk = 0.0
    rb = float(footprint.bounding_radius)
    x_min = float(np.min(np.minimum(p0[:, 0], p1[:, 0]) - r))
    x_max = float(np.max(np.maximum(p0[:, 0], p1[:, 0]) + r))
    steps = {o.step for o in options}
    factors = {o.max_step_factor for o in options}
    if len(steps) != 1 or len(factors) != 1:
        raise ValueError("the parameter sets of one region must share the integration step")
    c_max = conservative_limit_ratio(footprint)
    return {
        "params": np.array([[o.mu_c, c_max if o.c is None else o.c] for o in options], dtype=float),
        "step": steps.pop(),
        "max_step_factor": factors.pop(),
        "cap": cap,
        "sides": hand.finger_sides.astype(np.int64),
        "verts": verts,
        "radius_disk": radius_disk,
        "ux": np.ascontiguousarray(ux),
        "uy": np.ascontiguousarray(uy),
        "elen": np.ascontiguousarray(elen),
        "poly": np.ascontiguousarray(shrink_convex_polygon(hand.captured_polygon, CAPTURE_MARGIN)),
        "y_span": float(np.max(np.abs(hand.captured_polygon[:, 1]))),
        "rb": rb,
        "x_min": x_min,
        "x_max": x_max,
    }


def holds_nothing(hand: PlanarHand, footprint) -> bool:
    """True if no object centre can end ``CAPTURE_MARGIN`` inside the hand polygon.

    The object cannot pass the palm, so its centre stays at least its inradius
    (the smallest distance from the centre to its boundary) in front of the
    palm surface.  A hand opened so wide that the shrunk polygon is shallower
    than that (less 5 mm for the simulation's contact tolerance) captures
    nothing: every line is rejected without simulating it, which is what the
    simulation gives there too (the bottle and the Pop-Tarts box at 0.30 m),
    only without pushing each line the whole ``D_max`` first.
    """
    poly = shrink_convex_polygon(hand.captured_polygon, CAPTURE_MARGIN)
    p0, p1, r = hand.segments()
    palm = hand.finger_sides == 0
    palm_front = float(np.max(np.maximum(p0[palm, 0], p1[palm, 0]) + r[palm]))
    if footprint.is_round:
        inradius = footprint.radius
    else:
        v = footprint.vertex_array
        e = np.roll(v, -1, axis=0) - v
        inradius = float(np.min(np.abs(e[:, 0] * v[:, 1] - e[:, 1] * v[:, 0]) / np.hypot(e[:, 0], e[:, 1])))
    return float(poly[:, 0].max()) < palm_front + inradius - 0.005


def _compiled_lines(
    hand: PlanarHand, footprint, options, dmax: float, ys: np.ndarray, ths: np.ndarray, workers: int, progress, empty: bool = False
) -> np.ndarray:
    """All lines through the compiled kernel, in chunks on ``workers`` threads (the kernel releases the GIL).

    ``empty``: the hand holds nothing (:func:`holds_nothing`): only the lines' ``x_ref``.
    """
    from pushgrasp_ros.mechanics import kernel

    k = kernel_arrays(hand, footprint, options)
    if empty:
        k["params"] = k["params"][:0]
    n = ys.shape[0]
    out = np.empty((n, 3))
    # Interleaved chunks: neighbouring lines cost alike, so every thread gets a fair share.
    chunk = max(1, min(256, n // (workers * 4) or 1))
    starts = list(range(0, n, chunk))

    def run(i0: int) -> int:
        i1 = min(n, i0 + chunk)
        res = np.empty((i1 - i0, 3))
        kernel.region_lines(
            np.ascontiguousarray(ys[i0:i1]), np.ascontiguousarray(ths[i0:i1]), float(dmax), k["params"], k["step"], k["max_step_factor"],
            k["cap"], k["sides"], k["verts"], k["radius_disk"], k["ux"], k["uy"], k["elen"], k["poly"], k["y_span"], k["rb"],
            k["x_min"], k["x_max"], res,
        )  # fmt: skip
        out[i0:i1] = res
        return i1 - i0

    if workers <= 1:
        for i0 in starts:
            done = run(i0)
            if progress:
                progress(done)
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="pushgrasp_region") as ex:
            for done in ex.map(run, starts):
                if progress:
                    progress(done)
    return out


def warm_up_kernel() -> float:
    """Compile (or load from numba's on-disk cache) the push kernel: seconds spent."""
    import time

    from pushgrasp_ros.objects import parse_object_spec

    t = time.perf_counter()
    hand = planar_hand(0.2)
    for spec in ("cylinder:radius=0.03,height=0.1", "box:x=0.05,y=0.06,z=0.1"):
        fp = parse_object_spec(spec).footprint()
        opts = ParameterBounds(mu_levels=2, c_fractions=(1.0,)).push_options(fp)
        _compiled_lines(hand, fp, opts, 0.3, np.array([0.0, 0.05]), np.array([0.0, 0.3]), 1, None)
    return time.perf_counter() - t


def compute_capture_region(
    obj: ObjectSpec,
    aperture: float,
    *,
    bounds: ParameterBounds | None = None,
    grid: GridOptions | None = None,
    hand: BarrettHandGeometry | None = None,
    workers: int | None = None,
    progress=None,
    integrator: str = "compiled",
) -> CaptureRegion:
    """Simulate the push lines of a capture region.

    ``workers``: threads (compiled) or processes (scalar); default: CPU
    count, at most 8.  ``progress``: an optional callable taking the number
    of lines just finished (e.g. a tqdm bar's ``update``).  ``integrator``:
    ``"compiled"`` (:mod:`pushgrasp_ros.mechanics.kernel`, every line and
    parameter set in one compiled batch) or ``"scalar"`` (the reference
    :class:`~pushgrasp_ros.mechanics.push.Pusher`, one line at a time).
    """
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    bounds = bounds or ParameterBounds()
    grid = grid or GridOptions()
    geometry = hand or BarrettHandGeometry()
    hand_planar = planar_hand(aperture, geometry)
    footprint = obj.footprint()
    options = bounds.push_options(footprint)
    ys, thetas, period = region_grid(hand_planar, obj, grid)
    ny = ys.shape[0]
    workers = workers or min(os.cpu_count() or 1, 8)
    if integrator == "compiled":
        T, Y = np.meshgrid(thetas, ys, indexing="ij")
        arr = _compiled_lines(hand_planar, footprint, options, grid.dmax, Y.ravel(), T.ravel(), workers, progress, holds_nothing(hand_planar, footprint))
        arr = arr.reshape(len(thetas), ny, 3)
    else:
        arr = _scalar_lines(hand_planar, footprint, options, grid.dmax, ys, thetas, workers, progress).reshape(len(thetas), ny, 3)
    return CaptureRegion(
        object=obj,
        aperture=float(aperture),
        bounds=bounds,
        c=conservative_limit_ratio(footprint),
        grid=grid,
        hand=geometry,
        ys=ys,
        thetas=thetas,
        period=float(period),
        x_ref=arr[..., 0],
        b=arr[..., 1],
        valid=arr[..., 2] > 0.5,
    )


def _scalar_lines(hand_planar, footprint, options, dmax, ys, thetas, workers, progress) -> np.ndarray:
    """The reference: every line through :class:`Pusher`, in processes."""
    lines = [(float(y), float(t)) for t in thetas for y in ys]
    chunk = max(1, min(64, len(lines) // (workers * 8) or 1))
    batches = [lines[i : i + chunk] for i in range(0, len(lines), chunk)]
    tasks = [(hand_planar, footprint, options, dmax, batch) for batch in batches]
    results: list[tuple[float, float, bool]] = []
    if workers == 1:
        for t in tasks:
            results.extend(_line_worker(t))
            if progress:
                progress(len(t[-1]))
    else:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            for t, res in zip(tasks, ex.map(_line_worker, tasks), strict=True):
                results.extend(res)
                if progress:
                    progress(len(t[-1]))
    return np.array(results, dtype=float)
