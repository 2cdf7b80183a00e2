"""``pushgrasp bench mechanics``: capture-region precomputation and lookup speed.

Prints medians over repeats: the time to compute one capture region of the
bottle without the cache (target: under 10 s on a 2-core machine) and the
lookup throughput for a batch of 10,000 poses (target: over 1,000,000/s).
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from pushgrasp_ros.capture.region import compute_capture_region
from pushgrasp_ros.hand.barrett import planar_hand
from pushgrasp_ros.mechanics.push import Pusher
from pushgrasp_ros.mechanics.quasistatic import solve_contacts, solve_single_contact
from pushgrasp_ros.objects import parse_object_spec


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def run_mechanics_bench(repeats: int = 3, aperture: float = 0.20) -> dict:
    obj = parse_object_spec("bottle")
    workers = os.cpu_count() or 1
    rows: dict[str, float] = {}

    t_region = _median_time(lambda: compute_capture_region(obj, aperture, workers=workers), repeats)
    region = compute_capture_region(obj, aperture, workers=workers)
    rows["bottle capture region, uncached (s)"] = t_region

    rng = np.random.default_rng(0)
    poses = np.stack([rng.uniform(-0.05, 1.1, 10_000), rng.uniform(-0.2, 0.2, 10_000), rng.uniform(-np.pi, np.pi, 10_000)], 1)
    t_lookup = _median_time(lambda: region.min_push_distance(poses), 50)
    rows["lookup, batch of 10,000 poses (ms)"] = t_lookup * 1e3
    rows["lookups per second"] = poses.shape[0] / t_lookup

    r = np.array([-0.03, 0.01])
    n = np.array([1.0, 0.0])
    v = np.array([1.0, 0.0])
    rows["single-contact solve, closed form (us)"] = _median_time(lambda: [solve_single_contact(r, n, 0.034, 0.5, v) for _ in range(1000)], 5) * 1e3
    rows["single-contact solve, LCP (us)"] = _median_time(lambda: [solve_contacts(r[None], n[None], 0.034, 0.5, v) for _ in range(200)], 5) * 1e6 / 200
    pusher = Pusher(planar_hand(aperture), obj.footprint())
    pose = np.array([0.3, 0.08, 0.0])
    traj = pusher.simulate(pose, 1.0)
    t_push = _median_time(lambda: pusher.simulate(pose, 1.0), 10)
    rows["one push simulation, bottle beside a fingertip (ms)"] = t_push * 1e3
    rows["integration steps in it"] = float(len(traj.s))

    width = max(len(k) for k in rows)
    print(f"pushgrasp bench mechanics  (cores: {workers}, repeats: {repeats}, aperture {aperture} m)")
    for k, val in rows.items():
        print(f"  {k:<{width}}  {val:14,.3f}")
    print(f"  {'targets':<{width}}  region < 10 s: {'yes' if t_region < 10 else 'NO'}; lookups > 1e6/s: {'yes' if rows['lookups per second'] > 1e6 else 'NO'}")
    return rows
