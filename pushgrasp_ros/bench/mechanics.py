"""``pushgrasp bench mechanics``: capture regions from a cold cache, and lookups.

Every figure is a median over ``repeats`` runs of the compiled integrator
(no cache: each region is computed), for all the apertures the planner would
use for the object:

- the juice bottle, all apertures: target <= 0.5 s;
- the Pop-Tarts box, all apertures: <= 5 s, and <= 1 s per aperture;
- boxes of aspect ratio <= 3 with footprint sides in [4, 20] cm (the corners
  of that range and seeded random ones): <= 1.5 s per aperture.

The scalar reference integrator runs once in the same process on the
bottle's apertures and on one aperture of the Pop-Tarts box, for the
speed-up.  The machine's load average is printed before and after.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from pushgrasp_ros.capture.compute import compute_capture_region, warm_up_kernel
from pushgrasp_ros.capture.region import apertures_for
from pushgrasp_ros.mechanics.push import Pusher
from pushgrasp_ros.mechanics.quasistatic import solve_contacts, solve_single_contact
from pushgrasp_ros.objects import parse_object_spec

TARGETS = {"bottle_total": 0.5, "box_total": 5.0, "box_per_aperture": 1.0, "any_box_per_aperture": 1.5}
CORNER_BOXES = ("box:x=0.04,y=0.04,z=0.1", "box:x=0.04,y=0.12,z=0.1", "box:x=0.2,y=0.2,z=0.2", "box:x=0.0667,y=0.2,z=0.2")


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def random_boxes(n: int, seed: int) -> list[str]:
    """``n`` boxes with sides in [0.04, 0.20] m and aspect ratio <= 3 (seeded)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        x, y = rng.uniform(0.04, 0.20, 2)
        if max(x, y) / min(x, y) <= 3.0:
            out.append(f"box:x={x:.4f},y={y:.4f},z={rng.uniform(0.08, 0.25):.3f}")
    return out


def _per_aperture(spec: str, apertures, repeats: int, workers: int) -> dict[float, float]:
    """Median time of the compiled integrator per aperture (s)."""
    obj = parse_object_spec(spec)
    return {a: _median_time(lambda a=a: compute_capture_region(obj, a, workers=workers), repeats) for a in apertures}


def _mark(ok: bool) -> str:
    return "met" if ok else "MISSED"


def run_mechanics_bench(repeats: int = 5, boxes: int = 4, seed: int = 0, reference: bool = True, apertures=None) -> dict:
    """Print the figures; returns them with ``"met"``: whether every target is met."""
    from pushgrasp_ros.robot.config import HandConfig

    apertures = tuple(apertures or HandConfig().apertures)
    workers = os.cpu_count() or 1
    load0 = os.getloadavg()
    compile_s = warm_up_kernel()
    print(f"pushgrasp bench mechanics  (cores: {workers}, repeats: {repeats}, planner apertures {', '.join(f'{a:.2f}' for a in apertures)} m)")
    print(f"  load average before: {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    print(f"  push kernel loaded (ahead of time, or numba's JIT and its cache) in {compile_s:.2f} s (once per process, before any region)")
    rows: dict = {"kernel_compile_s": compile_s, "repeats": repeats, "cores": workers}
    met = True

    def report(name: str, spec: str) -> dict[float, float]:
        aps = apertures_for(parse_object_spec(spec), apertures)
        per = _per_aperture(spec, aps, repeats, workers)
        total = sum(per.values())
        detail = ", ".join(f"{a:.2f}: {t:.3f}" for a, t in per.items())
        print(f"  {name:<34} {total:7.3f} s for {len(aps)} apertures (sum of per-aperture medians; s: {detail})")
        rows[name] = {"spec": spec, "total_s": total, "per_aperture_s": per}
        return per

    bottle = report("juice bottle", "bottle")
    box = report("Pop-Tarts box", "box")
    ok_b = sum(bottle.values()) <= TARGETS["bottle_total"]
    ok_t = sum(box.values()) <= TARGETS["box_total"]
    ok_p = max(box.values()) <= TARGETS["box_per_aperture"]
    met &= ok_b and ok_t and ok_p
    worst = 0.0
    worst_name = ""
    for spec in (*CORNER_BOXES, *random_boxes(boxes, seed)):
        per = report(spec, spec)
        if per and max(per.values()) > worst:
            worst, worst_name = max(per.values()), spec
    ok_any = worst <= TARGETS["any_box_per_aperture"]
    met &= ok_any

    if reference:
        print("  scalar reference integrator (one run each, same process):")
        t = time.perf_counter()
        for a in bottle:
            compute_capture_region(parse_object_spec("bottle"), a, workers=workers, integrator="scalar")
        ref_bottle = time.perf_counter() - t
        a_box = 0.22 if 0.22 in box else next(iter(box))
        t = time.perf_counter()
        compute_capture_region(parse_object_spec("box"), a_box, workers=workers, integrator="scalar")
        ref_box = time.perf_counter() - t
        rows["scalar_bottle_total_s"] = ref_bottle
        rows["scalar_box_s"] = {a_box: ref_box}
        print(f"    juice bottle, all apertures: {ref_bottle:.2f} s -> speed-up {ref_bottle / sum(bottle.values()):.0f}x")
        print(f"    Pop-Tarts box at {a_box:.2f} m: {ref_box:.2f} s -> speed-up {ref_box / box[a_box]:.0f}x")

    rng = np.random.default_rng(0)
    region = compute_capture_region(parse_object_spec("bottle"), 0.20, workers=workers)
    poses = np.stack([rng.uniform(-0.05, 1.1, 10_000), rng.uniform(-0.2, 0.2, 10_000), rng.uniform(-np.pi, np.pi, 10_000)], 1)
    t_lookup = _median_time(lambda: region.min_push_distance(poses), 50)
    rows["lookups_per_s"] = poses.shape[0] / t_lookup
    r, n, v = np.array([-0.03, 0.01]), np.array([1.0, 0.0]), np.array([1.0, 0.0])
    single = _median_time(lambda: [solve_single_contact(r, n, 0.034, 0.5, v) for _ in range(1000)], 5) * 1e3
    lcp = _median_time(lambda: [solve_contacts(r[None], n[None], 0.034, 0.5, v) for _ in range(200)], 5) * 1e6 / 200
    from pushgrasp_ros.hand.barrett import planar_hand

    pusher = Pusher(planar_hand(0.20), parse_object_spec("bottle").footprint())
    pose = np.array([0.3, 0.08, 0.0])
    t_push = _median_time(lambda: pusher.simulate(pose, 1.0), 10) * 1e3
    print(f"  lookups: {rows['lookups_per_s']:,.0f} poses/s (batch of 10,000); single contact: closed form {single:.1f} us, LCP {lcp:.1f} us; one scalar bottle push {t_push:.1f} ms")
    load1 = os.getloadavg()
    print(f"  load average after: {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    print("  targets (medians, cold cache):")
    print(f"    juice bottle, all apertures <= {TARGETS['bottle_total']} s: {sum(bottle.values()):.3f} s  {_mark(ok_b)}")
    print(f"    Pop-Tarts box, all apertures <= {TARGETS['box_total']} s: {sum(box.values()):.3f} s  {_mark(ok_t)}")
    print(f"    Pop-Tarts box, per aperture <= {TARGETS['box_per_aperture']} s: worst {max(box.values()):.3f} s  {_mark(ok_p)}")
    print(f"    any box (aspect <= 3, sides 4-20 cm), per aperture <= {TARGETS['any_box_per_aperture']} s: worst {worst:.3f} s ({worst_name})  {_mark(ok_any)}")
    print(f"    lookups > 1e6/s: {_mark(rows['lookups_per_s'] > 1e6)}")
    met &= rows["lookups_per_s"] > 1e6
    rows["met"] = met
    rows["load_before"], rows["load_after"] = load0, load1
    return rows

