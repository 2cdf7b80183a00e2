import numpy as np
import pytest

from pushgrasp_ros.hand.barrett import points_in_convex_polygon
from pushgrasp_ros.mechanics.push import Pusher


def test_bottle_region_symmetric(bottle_region):
    r = bottle_region
    np.testing.assert_array_equal(r.valid, r.valid[:, ::-1])
    both = r.valid & r.valid[:, ::-1]
    np.testing.assert_allclose(r.b[both], r.b[:, ::-1][both], atol=1e-9)
    ys = np.linspace(-0.15, 0.15, 61)
    for x in (0.05, 0.2, 0.6):
        p = np.stack([np.full_like(ys, x), ys, np.zeros_like(ys)], 1)
        q = p * [1, -1, 1]
        np.testing.assert_array_equal(np.isnan(r.min_push_distance(p)), np.isnan(r.min_push_distance(q)))


def test_box_region_symmetric(coarse_box_region):
    r = coarse_box_region
    nt = r.thetas.size
    mirror = (-np.arange(nt)) % nt
    mirrored = r.valid[mirror][:, ::-1]
    # Knife-edge lines (object exactly on a fingertip) may differ by rounding.
    assert (r.valid != mirrored).mean() < 0.01
    both = r.valid & mirrored
    np.testing.assert_allclose(r.b[both], r.b[mirror][:, ::-1][both], atol=1e-6)


def test_a_mirrored_region_is_the_simulated_one(bottle_region, coarse_box_region):
    """Hand and object mirror symmetric: the lines with y >= 0 simulated, the others their mirror images,
    give the region that simulating every line gives (the box: up to its knife-edge lines, above)."""
    import math

    from pushgrasp_ros.capture.compute import compute_capture_region
    from pushgrasp_ros.capture.region import GridOptions
    from pushgrasp_ros.objects import parse_object_spec

    box = compute_capture_region(parse_object_spec("box"), 0.20, grid=GridOptions(dy=0.008, dtheta=math.radians(15.0)), workers=2)
    bottle = compute_capture_region(parse_object_spec("bottle"), 0.20, workers=1)
    for full, half in ((bottle_region, bottle), (coarse_box_region, box)):
        simulated = full.ys >= 0.0
        np.testing.assert_array_equal(half.valid[:, simulated], full.valid[:, simulated])
        np.testing.assert_array_equal(half.b[:, simulated], full.b[:, simulated])
        np.testing.assert_allclose(half.x_ref, full.x_ref, rtol=0, atol=1e-12)  # round-off in the first contact
        assert (half.valid != full.valid).mean() < 0.01 and half.valid.sum() > 0
        both = half.valid & full.valid
        np.testing.assert_allclose(half.b[both], full.b[both], atol=1e-6)
    np.testing.assert_array_equal(bottle.valid, bottle_region.valid)


def test_mirroring_is_only_for_hands_and_objects_that_are_symmetric():
    from dataclasses import replace

    from pushgrasp_ros.capture.compute import mirror_symmetric
    from pushgrasp_ros.hand.barrett import planar_hand
    from pushgrasp_ros.objects import parse_object_spec

    hand = planar_hand(0.2)
    box, bottle = parse_object_spec("box").footprint(), parse_object_spec("bottle").footprint()
    assert mirror_symmetric(hand, box) and mirror_symmetric(hand, bottle)
    assert not mirror_symmetric(replace(hand, hold=(0.05, 0.02, 0.01, 0.3)), box)  # a hinged jaw holds on one side
    assert not mirror_symmetric(replace(hand, capsules=hand.capsules[:-1]), box)  # one finger's distal link gone


def test_min_push_distance_cases(bottle_region):
    r = bottle_region
    d = r.min_push_distance(np.array([[0.045, 0.0, 0.0], [2.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.5, 0.3, 0.0], [0.0, 0.0, 0.0], [np.nan, 0, 0]]))
    assert d[0] == 0.0  # already in the hand
    assert np.isnan(d[1])  # too far for D_max
    assert 0.3 < d[2] < 0.5  # a push brings it in
    assert np.isnan(d[3])  # beside the hand
    assert np.isnan(d[4])  # overlapping the palm
    assert np.isnan(d[5])


def test_min_push_distance_monotone_along_push(bottle_region, coarse_box_region):
    rng = np.random.default_rng(3)
    for r in (bottle_region, coarse_box_region):
        for _ in range(40):
            y, th = rng.uniform(-0.12, 0.12), rng.uniform(-np.pi, np.pi)
            xs = np.linspace(1.2, -0.05, 200)
            d = r.min_push_distance(np.stack([xs, np.full_like(xs, y), np.full_like(xs, th)], 1))
            finite = np.isfinite(d)
            # Closer along the push: never a longer push.
            assert np.all(np.diff(d[finite]) <= 1e-12)
            # Once capturable, stays capturable until the object would touch the hand.
            idx = np.flatnonzero(finite)
            if idx.size:
                assert np.all(finite[idx[0] : idx[-1] + 1])


def test_lookup_agrees_with_direct_simulation(bottle_region):
    """Poses the lookup calls capturable are captured by simulating the push."""
    r = bottle_region
    pusher = Pusher(r.planar_hand, r.object.footprint())
    rng = np.random.default_rng(7)
    poses = np.stack([rng.uniform(0.0, 0.6, 400), rng.uniform(-0.15, 0.15, 400), np.zeros(400)], 1)
    d = r.min_push_distance(poses)
    checked = 0
    for p, dd in zip(poses, d, strict=True):
        if np.isnan(dd):
            continue
        traj = pusher.simulate(p, dd)
        assert points_in_convex_polygon(traj.poses[-1:, :2], r.planar_hand.captured_polygon)[0], (p, dd)
        checked += 1
    assert checked > 50


def test_lookup_is_vectorized_over_any_shape(bottle_region):
    d = bottle_region.min_push_distance(np.zeros((0, 3)))
    assert d.shape == (0,)
    with pytest.raises(ValueError):
        bottle_region.min_push_distance(np.zeros((4, 2)))


def _corner_lookup(region, poses):
    """The lookup written out: the worst of the four grid corners around each pose."""
    out = []
    nt, ny = region.thetas.shape[0], region.ys.shape[0]
    for x, y, th in poses:
        fy = (y - region.ys[0]) / region.grid.dy
        if not (np.isfinite(x) and np.isfinite(fy) and np.isfinite(th)) or not (0 <= np.floor(fy) and np.floor(fy) + 1 < ny):
            out.append((None, None, False))
            continue
        j = int(np.floor(fy))
        k = int(np.floor(np.mod(th, region.period) / (region.period / nt))) % nt if nt > 1 else 0
        cells = [(kk, jj) for kk in (k, (k + 1) % nt if nt > 1 else 0) for jj in (j, j + 1)]
        out.append((max(region.x_ref[c] for c in cells), min(region.b[c] for c in cells), all(region.valid[c] for c in cells)))
    return out


def test_line_bounds_is_the_worst_of_the_cell_corners(bottle_region, coarse_box_region):
    rng = np.random.default_rng(7)
    for region in (bottle_region, coarse_box_region):
        poses = np.column_stack([rng.uniform(-0.1, 0.3, 400), rng.uniform(-0.25, 0.25, 400), rng.uniform(-7, 7, 400)])
        poses[:5] = [[0.0, np.nan, 0.0], [np.inf, 0.0, 0.0], [0.0, 0.0, np.nan], [0.0, 10.0, 0.0], [0.0, -10.0, 0.0]]
        x_ref, b, ok = region.line_bounds(poses)
        for i, (rx, rb, rok) in enumerate(_corner_lookup(region, poses)):
            assert ok[i] == rok, i
            if rok:
                assert x_ref[i] == rx and b[i] == rb
        # Any shape, the same numbers.
        x2, b2, ok2 = region.line_bounds_at(poses[:, 1].reshape(20, 20), poses[:, 2].reshape(20, 20))
        np.testing.assert_array_equal(ok2.ravel() & np.isfinite(poses[:, 0]), ok)
        np.testing.assert_array_equal(np.where(ok, x2.ravel(), 0), np.where(ok, x_ref, 0))


@pytest.mark.parametrize("which", ["bottle_region", "coarse_box_region"])
def test_the_capture_test_of_a_row_is_every_line_bound_of_it(which, request, monkeypatch):
    """``captures_at`` (the compiled capture test, stopping at a row's first miss) answers as
    ``line_bounds_at``'s third array does, all of a row: lateral positions in and out of the grid,
    yaws in every slice and below zero, non-finite values; compiled and JIT kernels alike."""
    from pushgrasp_ros import compiled

    region = request.getfixturevalue(which)
    rng = np.random.default_rng(11)
    lo, hi = float(region.ys[0]), float(region.ys[-1])
    # Each row a cluster (a goal's samples), rows all over the grid and past its ends.
    y = rng.uniform(lo - 0.02, hi + 0.02, (60, 1)) + rng.normal(0.0, 0.004, (60, 9))
    th = rng.uniform(-7.0, 7.0, (60, 1)) + rng.normal(0.0, 0.05, (60, 9))
    finite = rng.random((60, 9)) > 0.01
    y[3, 2], th[5, 1], y[7, 0] = np.nan, np.inf, -np.inf
    y = y.T.copy().T  # a transposed product's layout, as the search passes it
    offsets = np.linspace(-0.04, 0.04, 7)
    want = region.line_bounds_at(y[:, None, :] - offsets[None, :, None], np.broadcast_to(th[:, None, :], (60, 7, 9)), finite[:, None, :])[2].all(axis=2)
    assert want.any() and not want.all()
    for force_jit in (False, True):
        monkeypatch.setattr(compiled, "force_jit", force_jit)
        np.testing.assert_array_equal(region.captures_at(y, th, finite, offsets), want)
