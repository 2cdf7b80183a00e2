import math

import numpy as np
import pytest

from pushgrasp_ros.capture.cache import get_capture_region, region_key
from pushgrasp_ros.capture.region import GridOptions, ParameterBounds
from pushgrasp_ros.hand.barrett import BarrettHandGeometry
from pushgrasp_ros.objects import parse_object_spec

GRID = GridOptions(dy=0.01)
BOTTLE = parse_object_spec("bottle")


def test_second_call_loads_the_same_region(tmp_path):
    r1, cached1 = get_capture_region(BOTTLE, 0.2, grid=GRID, cache_dir=tmp_path, workers=1)
    r2, cached2 = get_capture_region(BOTTLE, 0.2, grid=GRID, cache_dir=tmp_path, workers=1)
    assert (cached1, cached2) == (False, True)
    files = list(tmp_path.glob("capture-cylinder-a200.0-*.npz"))
    assert len(files) == 1
    np.testing.assert_array_equal(r1.valid, r2.valid)
    np.testing.assert_array_equal(r1.b, r2.b)
    assert r2.mu_c == r1.mu_c and r2.c == r1.c


def test_key_depends_on_everything():
    g = BarrettHandGeometry()
    base = region_key(BOTTLE, 0.2, ParameterBounds(), GRID, g)[0]
    assert region_key(BOTTLE, 0.21, ParameterBounds(), GRID, g)[0] != base
    assert region_key(BOTTLE, 0.2, ParameterBounds(mu_max=0.6), GRID, g)[0] != base
    assert region_key(BOTTLE, 0.2, ParameterBounds(), GridOptions(dy=0.005), g)[0] != base
    assert region_key(BOTTLE, 0.2, ParameterBounds(), GridOptions(dy=0.01, dmax=0.5), g)[0] != base
    assert region_key(BOTTLE, 0.2, ParameterBounds(), GRID, BarrettHandGeometry(finger_radius=0.011))[0] != base
    assert region_key(parse_object_spec("cylinder:radius=0.035,height=0.177"), 0.2, ParameterBounds(), GRID, g)[0] != base


def test_corrupt_cache_file_is_recomputed(tmp_path):
    get_capture_region(BOTTLE, 0.2, grid=GRID, cache_dir=tmp_path, workers=1)
    (path,) = tmp_path.glob("*.npz")
    path.write_bytes(path.read_bytes()[:100])  # truncated
    region, cached = get_capture_region(BOTTLE, 0.2, grid=GRID, cache_dir=tmp_path, workers=1)
    assert not cached and region.valid.any()
    _, cached = get_capture_region(BOTTLE, 0.2, grid=GRID, cache_dir=tmp_path, workers=1)
    assert cached
    assert not list(tmp_path.glob("*.tmp"))


def test_bad_aperture_is_an_error_before_any_work(tmp_path):
    with pytest.raises(ValueError, match="aperture"):
        get_capture_region(BOTTLE, 0.5, grid=GRID, cache_dir=tmp_path)
    assert not list(tmp_path.iterdir())


def test_bounds_validate():
    with pytest.raises(ValueError, match="c_fractions"):
        ParameterBounds(c_fractions=(0.0,))
    with pytest.raises(ValueError, match="mu_max"):
        ParameterBounds(mu_max=math.nan)
    assert ParameterBounds(mu_max=0.6, mu_levels=3).mu_values == (0.0, 0.3, 0.6)


def test_the_cache_keeps_its_most_recently_used_files_up_to_its_bound(tmp_path):
    import os

    from pushgrasp_ros.capture.cache import prune_cache

    files = []
    for k in range(6):
        f = tmp_path / f"capture-box-a200.0-{k:016x}.npz"
        f.write_bytes(b"x")
        os.utime(f, (1000.0 + k, 1000.0 + k))  # written in order: 0 the least recently used
        files.append(f)
    (tmp_path / "ik-seeds.npz").write_bytes(b"not a region")
    os.utime(files[0], (2000.0, 2000.0))  # 0 read again: now the most recently used
    assert prune_cache(tmp_path, keep=3) == 3
    assert sorted(f.name for f in tmp_path.glob("capture-*.npz")) == sorted(f.name for f in (files[0], files[4], files[5]))
    assert (tmp_path / "ik-seeds.npz").exists()  # only region files are pruned
    # The file just written is never the one to go, however old its clock says it is.
    os.utime(files[4], (1.0, 1.0))
    assert prune_cache(tmp_path, keep=1, spare=files[4]) == 2 and [f.name for f in tmp_path.glob("capture-*.npz")] == [files[4].name]


def test_a_background_region_is_the_same_region_computed_by_nicer_threads():
    """Regions nobody waits for yet are computed at a lower OS priority (``niceness``): the same lines,
    by threads of their own whose nice value is raised; the calling thread's stays as it is."""
    import os
    import sys
    import threading

    from pushgrasp_ros.capture import compute
    from pushgrasp_ros.capture.compute import compute_capture_region
    from pushgrasp_ros.objects import parse_object_spec

    seen = []
    real = compute._lower_this_thread

    def spy(niceness):
        before = os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) if sys.platform.startswith("linux") else 0
        real(niceness)
        after = os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) if sys.platform.startswith("linux") else 0
        seen.append((threading.get_native_id(), before, after))

    compute._lower_this_thread = spy
    try:
        me = os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) if sys.platform.startswith("linux") else 0
        nice = compute_capture_region(parse_object_spec("bottle"), 0.20, workers=1, niceness=5)
        plain = compute_capture_region(parse_object_spec("bottle"), 0.20, workers=1)
    finally:
        compute._lower_this_thread = real
    assert np.array_equal(nice.valid, plain.valid) and np.array_equal(nice.b, plain.b, equal_nan=True)
    assert seen and all(tid != threading.get_native_id() for tid, _, _ in seen)
    if sys.platform.startswith("linux"):
        assert all(after == min(19, before + 5) for _, before, after in seen)
        assert os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) == me


def test_a_requests_region_does_not_wait_behind_a_background_one_already_begun(tmp_path, monkeypatch):
    """A region nobody waits for (the catalog's warm-up, a progressive request's later apertures) that a
    worker has begun does not hold up a request's own: a second worker takes it.  The background one is
    held until the request has its region; a job raised to the request's priority while it runs is
    computed once."""
    import threading

    from pushgrasp_ros.capture import store as store_mod
    from pushgrasp_ros.capture.store import AHEAD, WARM, RegionStore
    from pushgrasp_ros.deadline import Deadline

    box = parse_object_spec("box:x=0.06,y=0.08,z=0.12")
    release, started, calls = threading.Event(), threading.Event(), []
    real = store_mod.get_capture_region

    def fake(obj, aperture, **kw):
        calls.append((obj, aperture))
        if obj == box:  # the background job: held until the test lets it go
            started.set()
            assert release.wait(30.0)
        return real(obj, aperture, **kw)

    monkeypatch.setattr(store_mod, "get_capture_region", fake)
    store = RegionStore(grid=GRID, cache_dir=tmp_path, workers=1)
    try:
        store.submit(box, [0.2], WARM)
        assert started.wait(30.0)
        got = store.regions(BOTTLE, [0.2], Deadline.after(30.0))  # RegionsNotReady after 30 s before
        assert got[0.2].valid.any() and not release.is_set()
        store.submit(box, [0.2], AHEAD)  # raised while it runs: queued again, and taken by neither worker
        release.set()
        assert store.regions(box, [0.2], Deadline.after(30.0))[0.2] is not None
        assert store.wait_idle(30.0)
    finally:
        release.set()
        store.close()
    assert calls.count((box, 0.2)) == 1 and calls.count((BOTTLE, 0.2)) == 1


def test_background_regions_wait_while_a_requests_region_is_computed(tmp_path):
    """While a request's region is computed, no background region starts beside it (its threads would
    take a tenth of the cores even niced); a request's next region may, and the background resumes after."""
    from pushgrasp_ros.capture.store import AHEAD, REQUEST, RegionStore

    store = RegionStore(grid=GRID, cache_dir=tmp_path, workers=1)
    store._queue = [(AHEAD, 0, (BOTTLE, 0.2))]
    assert store._takes_top(urgent=False) and not store._takes_top(urgent=True)
    store._requests_running = 1
    assert not store._takes_top(urgent=False) and not store._takes_top(urgent=True)
    store._queue = [(REQUEST, 1, (BOTTLE, 0.22)), (AHEAD, 0, (BOTTLE, 0.2))]
    assert store._takes_top(urgent=False) and store._takes_top(urgent=True)
    store._queue = []
    assert not store._takes_top(urgent=False)
