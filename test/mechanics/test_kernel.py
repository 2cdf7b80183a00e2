"""The compiled push integrator against the scalar reference (`Pusher`), node for node."""

import math

import numpy as np
import pytest

from pushgrasp_ros.capture.compute import compute_capture_region
from pushgrasp_ros.capture.region import GridOptions
from pushgrasp_ros.objects import parse_object_spec

# The bottle on the default grid; the box on a coarser grid (the scalar reference needs
# about 12 ms per box line, the default grid has 4464 lines per aperture).
CASES = [
    ("bottle", 0.20, GridOptions()),
    ("bottle", 0.14, GridOptions()),
    ("box", 0.20, GridOptions(dy=0.006, dtheta=math.radians(15.0))),
    ("box", 0.26, GridOptions(dy=0.006, dtheta=math.radians(15.0))),
]


@pytest.mark.parametrize(("name", "aperture", "grid"), CASES, ids=[f"{c[0]}-{c[1]}" for c in CASES])
def test_compiled_region_equals_the_scalar_reference(name, aperture, grid):
    obj = parse_object_spec(name)
    ref = compute_capture_region(obj, aperture, grid=grid, workers=2, integrator="scalar")
    new = compute_capture_region(obj, aperture, grid=grid, workers=2, integrator="compiled")
    assert np.array_equal(new.ys, ref.ys) and np.array_equal(new.thetas, ref.thetas)
    assert np.array_equal(np.isnan(new.x_ref), np.isnan(ref.x_ref))
    np.testing.assert_allclose(new.x_ref, ref.x_ref, rtol=0, atol=1e-12, equal_nan=True)
    # Never less conservative: no node capturable that the reference rejects ...
    gained = new.valid & ~ref.valid
    assert not gained.any(), f"compiled kernel captures where the reference does not: {np.argwhere(gained).tolist()}"
    # ... and no shorter push (d = x - b: a larger b would mean a shorter push).
    both = new.valid & ref.valid
    assert np.all(new.b[both] <= ref.b[both] + 1e-9)
    # Same result up to round-off everywhere else.
    np.testing.assert_allclose(new.b[both], ref.b[both], rtol=0, atol=1e-9)
    assert (ref.valid & ~new.valid).sum() == 0
    assert ref.valid.sum() > 0


def test_compiled_region_is_deterministic_across_worker_counts():
    obj = parse_object_spec("box:x=0.06,y=0.11,z=0.1")
    grid = GridOptions(dy=0.005, dtheta=math.radians(15.0))
    one = compute_capture_region(obj, 0.22, grid=grid, workers=1)
    two = compute_capture_region(obj, 0.22, grid=grid, workers=2)
    assert np.array_equal(one.valid, two.valid)
    np.testing.assert_array_equal(one.b, two.b)


def test_unknown_integrator_is_refused():
    with pytest.raises(ValueError, match="integrator must be one of compiled, scalar"):
        compute_capture_region(parse_object_spec("bottle"), 0.2, integrator="fast")


@pytest.mark.parametrize("spec", ["cylinder:radius=0.034,height=0.177", "box:x=0.06,y=0.11,z=0.1"])
@pytest.mark.parametrize("side", [0, 1, -1], ids=["front", "left side", "right side"])
def test_compiled_push_paths_equal_the_scalar_reference(spec, side):
    """Pusher.simulate_many (the sweeps' and the holds' pushes) against Pusher.simulate, path for path:
    every pose along each path, its travel, contact flags and stop, at both ends of the sweep's friction."""
    from pushgrasp_ros.hand.barrett import planar_hand
    from pushgrasp_ros.mechanics.push import Pusher, PushOptions
    from pushgrasp_ros.planning.sweep import side_pusher

    hand = planar_hand(0.22)
    if side:
        hand = side_pusher(hand, side)
    fp = parse_object_spec(spec).footprint()
    rng = np.random.default_rng(11)
    poses = np.column_stack([rng.uniform(0.05, 0.25, 40), rng.uniform(-0.12, 0.12, 40), rng.uniform(-math.pi, math.pi, 40)])
    stops = set()
    for mu in (0.2, 0.9):
        pusher = Pusher(hand, fp, PushOptions(mu_c=mu))
        for stable in (True, False):
            for pose, run in zip(poses, pusher.simulate_many(poses, 0.15, stop_when_stable=stable), strict=True):
                ref = pusher.simulate(pose, 0.15, stop_when_stable=stable)
                assert run.stop is ref.stop
                np.testing.assert_allclose(run.poses, ref.poses, rtol=0, atol=1e-9)
                np.testing.assert_allclose(run.s, ref.s, rtol=0, atol=1e-12)
                assert np.array_equal(run.in_contact, ref.in_contact)
                stops.add(ref.stop.value)
    assert {"distance", "escaped"} <= stops  # pushes that carry the object and pushes that miss it


def test_few_pushes_take_the_kernel_when_asked_and_the_reference_when_told(monkeypatch):
    """simulate_many(compiled=True) pushes even one pose through the kernel (the sweeps push 24 at a
    time, again and again: the reference took half a rearrangement's time), compiled=False never."""
    from pushgrasp_ros import compiled
    from pushgrasp_ros.hand.barrett import planar_hand
    from pushgrasp_ros.mechanics.push import Pusher, PushOptions

    calls = []
    real = compiled.kernel

    class Spy:
        def __init__(self, module):
            self.module = module

        def push_paths(self, *args):
            calls.append(len(args[0]))
            return self.module.push_paths(*args)

    monkeypatch.setattr(compiled, "kernel", lambda name: Spy(real(name)))
    pusher = Pusher(planar_hand(0.22), parse_object_spec("box:x=0.05,y=0.09,z=0.1").footprint(), PushOptions(mu_c=0.5))
    pose = np.array([[0.16, 0.01, 0.3]])
    forced = pusher.simulate_many(pose, 0.1, compiled=True)[0]
    assert calls == [1]
    ref = pusher.simulate_many(pose, 0.1, compiled=False)[0]
    assert calls == [1]
    assert len(forced.s) == len(ref.s) and forced.stop is ref.stop
    np.testing.assert_allclose(forced.poses, ref.poses, rtol=0, atol=1e-9)
