"""Computing capture regions: the compiled batch (:mod:`pushgrasp_ros.mechanics.kernel`, numba) and the
scalar reference (:mod:`pushgrasp_ros.mechanics.push`), one simulated push per line ``(y, theta)``
of the grid (:func:`~pushgrasp_ros.capture.region.region_grid`), the worst over the friction and
pressure cases of :class:`~pushgrasp_ros.capture.region.ParameterBounds`.  What a region answers
(:class:`~pushgrasp_ros.capture.region.CaptureRegion`) is in :mod:`pushgrasp_ros.capture.region`.
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion, GridOptions, ParameterBounds, region_grid
from pushgrasp_ros.hand.barrett import BarrettHandGeometry, PlanarHand, jaw_hold_angle, planar_hand, points_in_convex_polygon, shrink_convex_polygon
from pushgrasp_ros.mechanics.push import Pusher, PushOptions, Stop, conservative_limit_ratio
from pushgrasp_ros.objects import ObjectSpec, parse_object_spec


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
    """``b`` of one line for one parameter set, NaN if the line does not capture (nor, for a hinged
    jaw, hold: the jaw closing on where the push leaves it within the wedge angle friction holds)."""
    traj = pusher.simulate(np.array([x_ref, y, th]), dmax, reject_rolling_out=True, settled_in=polygon)
    inside = points_in_convex_polygon(traj.poses[:, :2], polygon)
    if traj.stop not in (Stop.DISTANCE, Stop.STABLE) or not inside[-1]:
        return math.nan
    hold = pusher.hand.hold
    if hold and jaw_hold_angle(traj.poses[-1], pusher.footprint, hold) > hold[3]:
        return math.nan
    outside = np.flatnonzero(~inside)
    if outside.size == 0:
        return _polygon_far_x(polygon, y)
    return x_ref - float(traj.s[outside[-1] + 1])


def _line_worker(args: tuple) -> list[tuple[float, float, bool]]:
    hand, footprint, options, dmax, lines = args
    pushers = [Pusher(hand, footprint, o) for o in options]
    polygon = shrink_convex_polygon(hand.captured_polygon, hand.capture_margin)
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
        "poly": np.ascontiguousarray(shrink_convex_polygon(hand.captured_polygon, hand.capture_margin)),
        "y_span": float(np.max(np.abs(hand.captured_polygon[:, 1]))),
        "rb": rb,
        "x_min": x_min,
        "x_max": x_max,
        "hold": np.array(hand.hold, dtype=float),
    }


def holds_nothing(hand: PlanarHand, footprint) -> bool:
    """True if no object centre can end the hand's ``capture_margin`` inside the hand polygon.

    The object cannot pass the palm, so its centre stays at least its inradius
    (the smallest distance from the centre to its boundary) in front of the
    palm surface.  A hand opened so wide that the shrunk polygon is shallower
    than that (less 5 mm for the simulation's contact tolerance) captures
    nothing: every line is rejected without simulating it, which is what the
    simulation gives there too (the bottle and the Pop-Tarts box at 0.30 m),
    only without pushing each line the whole ``D_max`` first.
    """
    poly = shrink_convex_polygon(hand.captured_polygon, hand.capture_margin)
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


#: A sparse probe's grid against the region's: this many times the lateral spacing, twice the
#: orientation spacing (about a tenth of the lines).
PROBE_DY, PROBE_DTHETA = 5, 2


def likely_empty(obj: ObjectSpec, aperture: float, *, bounds=None, grid=None, hand=None, workers: int | None = None, probe: bool = True) -> bool:
    """Whether the region at ``aperture`` probably captures nothing: the hand holds nothing by its
    geometry (:func:`holds_nothing`, certain), or (``probe``) a sparse probe of its lines
    (:data:`PROBE_DY`, :data:`PROBE_DTHETA`; not cached, about a tenth of the region's cost) captures
    none.  A guess for the order in which a request computes its regions, never a region: the region
    itself is computed in full."""
    grid = grid or GridOptions()
    geometry = hand or BarrettHandGeometry()
    if holds_nothing(planar_hand(aperture, geometry), obj.footprint()):
        return True
    if not probe:
        return False
    sparse = GridOptions(dmax=grid.dmax, dy=min(0.05, grid.dy * PROBE_DY), dtheta=min(math.radians(45), grid.dtheta * PROBE_DTHETA))
    return not compute_capture_region(obj, aperture, bounds=bounds, grid=sparse, hand=geometry, workers=workers).valid.any()


def _lower_this_thread(niceness: int) -> None:
    """Raise this thread's nice value by ``niceness`` (Linux: per thread; elsewhere nothing)."""
    if niceness > 0 and sys.platform.startswith("linux"):
        try:
            tid = threading.get_native_id()
            os.setpriority(os.PRIO_PROCESS, tid, min(19, os.getpriority(os.PRIO_PROCESS, tid) + niceness))
        except OSError:
            pass  # not allowed here: the lines are computed at the thread's priority


def _compiled_lines(
    hand: PlanarHand, footprint, options, dmax: float, ys: np.ndarray, ths: np.ndarray, workers: int, progress, empty: bool = False, niceness: int = 0
) -> np.ndarray:
    """All lines through the compiled kernel, in chunks on ``workers`` threads (the kernel releases the GIL).

    ``empty``: the hand holds nothing (:func:`holds_nothing`): only the lines' ``x_ref``.
    ``niceness`` > 0: the threads run at a nice value that much higher (threads of their own, so the
    caller's stays as it is): a region computed in the background takes the cores that a plan leaves.
    """
    from pushgrasp_ros.compiled import PUSH
    from pushgrasp_ros.compiled import kernel as compiled_kernel

    kernel = compiled_kernel(PUSH)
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
            k["x_min"], k["x_max"], k["hold"], res,
        )  # fmt: skip
        out[i0:i1] = res
        return i1 - i0

    if workers <= 1 and niceness <= 0:
        for i0 in starts:
            done = run(i0)
            if progress:
                progress(done)
    else:
        with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="pushgrasp_region", initializer=_lower_this_thread, initargs=(niceness,)) as ex:
            for done in ex.map(run, starts):
                if progress:
                    progress(done)
    return out


def _same_points(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    """Whether two point sets [n, 2] hold the same points (each within ``tol`` of one of the other's)."""
    a, b = np.asarray(a, dtype=float).reshape(-1, 2), np.asarray(b, dtype=float).reshape(-1, 2)
    d = np.linalg.norm(a[:, None] - b[None], axis=2)
    return bool(len(a) == len(b) and np.all(d.min(axis=1) <= tol) and np.all(d.min(axis=0) <= tol))


def mirror_symmetric(hand: PlanarHand, footprint) -> bool:
    """Whether the push along every line ``(y, theta)`` is the mirror image of the push along ``(-y, -theta)``.

    Mirroring the hand's frame about its x axis (the pushing direction) maps the object at
    ``(y, theta)`` onto the object at ``(-y, -theta)`` where its footprint is symmetric about its own
    x axis (a disc; a rectangle about its centre), and maps the hand onto itself where its capsules
    and captured polygon are symmetric (a BarrettHand's fingers at +-y; a parallel gripper's jaws).
    The friction and pressure cases are the same on both sides, so the quasi-static push, its
    ``x_ref``, ``b`` and capture are the same.  A hinged jaw's hold is one-sided: never."""
    if hand.hold:
        return False
    flip = np.array([1.0, -1.0])
    for c in hand.capsules + hand.body:
        m0, m1 = np.asarray(c.p0) * flip, np.asarray(c.p1) * flip
        if not any(
            abs(o.radius - c.radius) <= 1e-12 and (_same_points(np.array([m0, m1]), np.array([o.p0, o.p1])))
            for o in hand.capsules + hand.body
        ):  # fmt: skip
            return False
    if not _same_points(hand.captured_polygon * flip, hand.captured_polygon):
        return False
    if footprint.is_round:
        return True
    return _same_points(footprint.vertex_array * flip, footprint.vertex_array)


def _mirrored_lines(ys: np.ndarray, thetas: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """For the grid ``thetas`` x ``ys``: the lines to simulate (``y >= 0``, as a mask [nt, ny]) and, per
    line, the flat index of its mirror image ``(-y, -theta mod period)`` in the grid [nt, ny]."""
    ny, nt = len(ys), len(thetas)
    if not np.allclose(ys, -ys[::-1], atol=1e-12):
        raise ValueError("the grid's ys are not symmetric about 0")
    k_mirror = (nt - np.arange(nt)) % nt if period > 0.0 else np.zeros(nt, dtype=int)
    if period > 0.0 and not np.allclose((-thetas) % period, thetas[k_mirror] % period, atol=1e-9):
        raise ValueError("the grid's thetas are not symmetric about 0")
    i_mirror = ny - 1 - np.arange(ny)
    simulate = np.broadcast_to(ys >= 0.0, (nt, ny))
    source = k_mirror[:, None] * ny + i_mirror[None, :]
    return simulate, source


def warm_up_kernel() -> float:
    """Load the push kernel (its ahead-of-time module, :mod:`pushgrasp_ros.compiled`, else numba's JIT:
    compiled once, then read from numba's on-disk cache), its regions' lines and its
    single pushes (:meth:`Pusher.simulate_many`, the planner's sweeps and holds): seconds spent."""
    t = time.perf_counter()
    hand = planar_hand(0.2)
    for spec in ("cylinder:radius=0.03,height=0.1", "box:x=0.05,y=0.06,z=0.1"):
        fp = parse_object_spec(spec).footprint()
        opts = ParameterBounds(mu_levels=2, c_fractions=(1.0,)).push_options(fp)
        _compiled_lines(hand, fp, opts, 0.3, np.array([0.0, 0.05]), np.array([0.0, 0.3]), 1, None)
        Pusher(hand, fp, opts[0]).simulate_many(np.array([[0.15, 0.0, 0.0]]), 0.05, compiled=True)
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
    mirror: bool = True,
    niceness: int = 0,
) -> CaptureRegion:
    """Simulate the push lines of a capture region.

    ``workers``: threads (compiled) or processes (scalar); default: CPU
    count, at most 8.  ``progress``: an optional callable taking the number
    of lines just finished (e.g. a tqdm bar's ``update``).  ``integrator``:
    ``"compiled"`` (:mod:`pushgrasp_ros.mechanics.kernel`, every line and
    parameter set in one compiled batch) or ``"scalar"`` (the reference
    :class:`~pushgrasp_ros.mechanics.push.Pusher`, one line at a time).
    ``mirror`` (compiled): where hand and object are mirror symmetric
    (:func:`mirror_symmetric`), simulate the lines with ``y >= 0`` only and
    take each other line from its mirror image: half the work, the same region.
    ``niceness`` (compiled): see :func:`_compiled_lines` (a region computed in the background).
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
        empty = holds_nothing(hand_planar, footprint)
        if mirror and mirror_symmetric(hand_planar, footprint):
            simulate, source = _mirrored_lines(ys, thetas, period)
            flat = np.full((T.size, 3), np.nan)
            idx = np.flatnonzero(simulate.ravel())
            flat[idx] = _compiled_lines(hand_planar, footprint, options, grid.dmax, Y.ravel()[idx], T.ravel()[idx], workers, progress, empty, niceness)
            rest = np.flatnonzero(~simulate.ravel())
            flat[rest] = flat[source.ravel()[rest]]
            if progress and len(rest):
                progress(len(rest))
            arr = flat.reshape(len(thetas), ny, 3)
        else:
            arr = _compiled_lines(hand_planar, footprint, options, grid.dmax, Y.ravel(), T.ravel(), workers, progress, empty, niceness)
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
