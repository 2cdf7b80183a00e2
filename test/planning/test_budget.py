"""The time budget covers the whole request, capture regions included; the catalog saves their computation."""

import math
import time
from dataclasses import replace

import numpy as np
import pytest

from pushgrasp_ros.capture.store import RegionStore
from pushgrasp_ros.catalog import load_catalog
from pushgrasp_ros.planning.planner import STAGES, Outcome, Planner, PlannerOptions
from pushgrasp_ros.scene import parse_scene


@pytest.fixture(scope="module")
def planner():
    p = Planner(options=replace(PlannerOptions(), time_budget=5.0), catalog=load_catalog())
    p.seed_library()  # robot-only warm-up, as the node does at start
    return p


def fresh_store(planner, tmp_path):
    planner.store = RegionStore(planner.bounds, planner.grid, planner.robot.hand, cache_dir=tmp_path)
    return planner.store


@pytest.fixture
def computed(monkeypatch):
    """The regions computed (not loaded from the cache) from now on: [(object, aperture)]."""
    import pushgrasp_ros.capture.store as store_mod

    out, real = [], store_mod.get_capture_region

    def spy(obj, aperture, **kw):
        region, loaded = real(obj, aperture, **kw)
        if not loaded:
            out.append((obj, aperture))
        return region, loaded

    monkeypatch.setattr(store_mod, "get_capture_region", spy)
    return out


def box_scene(x, y, z=0.12, sigma=(0.01, 0.01, 0.05)):
    return parse_scene(
        {
            "objects": [{"id": "goal", "shape": "box", "dims": {"x": x, "y": y, "z": z}, "pose": [0.6, 0.0, 0.2], "sigma": list(sigma)}],
            "goal": "goal",
            "samples": 20,
        }
    )


def test_a_never_seen_box_is_planned_within_its_budget_its_regions_computed_in_it(planner, tmp_path):
    """A lone box on a cold cache: the request computes the box's regions and plans it, all inside its budget.

    The budget is one no loaded 2-core machine spends on this box's regions (about 5 s idle at the widest
    aperture), so anything but SUCCESS is a fault; the speed itself is `pushgrasp bench`'s to judge."""
    store = fresh_store(planner, tmp_path)
    s = box_scene(0.0713, 0.0862)
    budget = 60.0
    planner.options = replace(planner.options, time_budget=budget)
    try:
        res = planner.plan(replace(s), seed=0)
    finally:
        planner.options = replace(planner.options, time_budget=5.0)
    assert res.outcome is Outcome.SUCCESS, res.message
    assert res.planning_time <= budget
    assert set(res.timing) == set(STAGES)
    assert sum(res.timing.values()) == pytest.approx(res.planning_time, abs=1e-6)
    assert res.timing["regions"] > 0.05  # computed in this request, not found
    assert store.known_specs() == [s.object("goal").spec]
    assert any(tmp_path.glob("capture-box-*.npz")), "the regions it computed are cached"
    assert res.push is not None and res.trajectory is not None
    # It planned as soon as a region held a plan; the rest are computed behind it and cached.
    assert "computed for this request (the others are being computed in the background and cached)" in res.message
    n = len(planner.apertures(s.object("goal").spec))
    assert store.wait_idle(timeout=120) and len(list(tmp_path.glob("capture-box-*.npz"))) == n


def test_a_cold_request_plans_on_its_first_regions_and_a_warm_one_on_all(planner, tmp_path, computed):
    """The progressive plan is for regions that must be computed: once they are all at hand the search uses
    every aperture (the plain planner's answer), and a cold plan that found nothing goes on to the last one."""
    store = fresh_store(planner, tmp_path)
    s = box_scene(0.0702, 0.0933)
    planner.options = replace(planner.options, time_budget=60.0)
    try:
        cold = planner.plan(replace(s), seed=0)
        assert store.wait_idle(timeout=120)
        assert computed, "the cold request computed its regions"
        computed.clear()
        warm = planner.plan(replace(s), seed=0)
        assert not computed, "a warm request computes nothing"
        # A goal boxed in by a wall of boxes in front: no plan at any aperture, every step tried.
        walled = fresh_store(planner, tmp_path / "walled")
        blocked = parse_scene(
            {"objects": [{"id": "goal", "shape": "box", "dims": {"x": 0.0702, "y": 0.0933, "z": 0.12}, "pose": [0.6, 0.0, 0.2], "sigma": [0.01, 0.01, 0.05]}]
             + [{"id": f"w{i}", "shape": "box", "dims": {"x": 0.05, "y": 0.12, "z": 0.3}, "pose": [0.6 + 0.13 * math.cos(a), 0.13 * math.sin(a), a]}
                for i, a in enumerate(np.linspace(0.0, 2 * math.pi, 9)[:-1])], "goal": "goal", "samples": 20}
        )  # fmt: skip
        res = planner.plan(blocked, seed=0)
    finally:
        planner.options = replace(planner.options, time_budget=5.0)
    assert cold.outcome is Outcome.SUCCESS and "computed for this request" in cold.message
    assert warm.outcome is Outcome.SUCCESS and "computed for this request" not in warm.message
    assert res.outcome is Outcome.NO_PLAN, res.message
    assert walled.wait_idle(timeout=120) and len(list((tmp_path / "walled").glob("capture-box-*.npz"))) == len(planner.apertures(blocked.object("goal").spec))


def test_a_store_swapped_in_serves_every_region_the_plan_reads(tmp_path):
    """Regions, and the regions less their toppling lines, come from the store the planner has now,
    never from the one it was built with."""
    p = Planner(options=replace(PlannerOptions(), time_budget=60.0), catalog=load_catalog())
    first = p.store
    p.store = RegionStore(p.bounds, p.grid, p.robot.hand, cache_dir=tmp_path)
    s = box_scene(0.0688, 0.0815)
    res = p.plan(s, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message
    spec = s.object("goal").spec
    assert spec in p.store.known_specs() and spec not in first.known_specs()
    # Its later apertures go on in the background: done before the next test counts what is computed.
    assert p.store.wait_idle(timeout=120)


def test_a_budget_too_small_for_the_regions_answers_timeout_naming_them(planner, tmp_path, computed):
    store = fresh_store(planner, tmp_path)
    s = box_scene(0.0641, 0.0777)
    planner.options = replace(planner.options, time_budget=0.05)
    try:
        t = time.perf_counter()
        res = planner.plan(s, seed=0)
        wall = time.perf_counter() - t
    finally:
        planner.options = replace(planner.options, time_budget=5.0)
    assert res.outcome is Outcome.TIMEOUT
    assert "capture regions of box:x=0.0641,y=0.0777,z=0.12 not ready" in res.message
    assert "apertures missing" in res.message
    assert res.planning_time <= 0.05 + 0.5 and wall <= 0.05 + 0.5
    # The computation goes on in the background; the next request finds the regions ready.
    assert store.wait_idle(timeout=120)
    assert not any(tmp_path.glob("*.tmp")), "no half-written cache file is left"
    assert len(list(tmp_path.glob("capture-box-*.npz"))) == len(planner.apertures(s.object("goal").spec))
    computed.clear()
    res = planner.plan(s, seed=0)
    assert "not ready" not in res.message and not computed, f"the next request loads what the background computed: {computed} {res.message}"


def test_a_jittered_catalog_object_uses_the_catalog_regions(planner, tmp_path, computed):
    store = fresh_store(planner, tmp_path)
    poptarts = load_catalog().by_name("poptarts").spec
    planner.prepare(poptarts)  # what the node's catalog warm-up does at start
    computed.clear()
    s = box_scene(0.0945, 0.0958, 0.1425)  # the Pop-Tarts box, 1.5 mm off
    res = planner.plan(s, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message  # a lone box at 1 cm: always planned
    assert not computed, "the catalog entry's regions are used, none computed"
    assert "matched catalog entry 'poptarts'" in res.message
    assert store.known_specs() == [poptarts]
    # A second detection, 1 mm off the other way: nothing new is computed.
    before = set(tmp_path.glob("*.npz"))
    planner.plan(box_scene(0.0925, 0.0965, 0.1405), seed=0)
    assert set(tmp_path.glob("*.npz")) == before


def crowd(samples: int):
    """The largest detection set the limits allow: 64 objects, the goal in front, 63 boxes at the far side."""
    rng = np.random.default_rng(0)
    objs = [{"id": "goal", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.6, 0.0, 0.0], "sigma": [0.02, 0.02, 0.2]}]
    for i in range(63):
        x, y = rng.uniform(0.95, 1.15), rng.uniform(-0.38, 0.38)
        objs.append({"id": f"o{i}", "shape": "box", "dims": {"x": 0.05, "y": 0.06, "z": 0.1}, "pose": [float(x), float(y), 0.0], "sigma": [0.02, 0.02, 0.2]})
    return parse_scene({"objects": objs, "goal": "goal", "samples": samples})


def test_the_largest_allowed_request_is_answered_within_its_budget(planner):
    s = crowd(15)  # 64 x 15 = 960 sample poses, under max_sample_poses = 1000
    planner.prepare_scene(s)
    res = planner.plan(s, seed=0)
    # The goal stands alone in front of the crowd: a plan exists, so the answer is that plan or, on a
    # machine too loaded to find it in time, TIMEOUT naming the budget, never NO_PLAN; and it comes in time.
    assert res.planning_time <= planner.options.time_budget + 0.5
    if res.outcome is Outcome.TIMEOUT:
        assert "time budget 5 s spent" in res.message, res.message
    else:
        assert res.outcome is Outcome.SUCCESS, res.message
        assert res.collision_estimate is not None and res.push is not None
    res = planner.plan(crowd(500), seed=0)
    assert res.outcome is Outcome.INVALID_INPUT
    assert "32000 sample poses, more than the limit of 1000 (max_sample_poses)" in res.message


def test_a_cold_request_leaves_the_apertures_that_probably_hold_nothing_for_last(planner, tmp_path, computed):
    """A 5 x 12 cm box captures nothing at the widest aperture, though the hand's geometry alone does not say
    so (its region took 0.9 s to find that out): a sparse probe of its lines sees it, and the request
    computes and plans on the next aperture first.  The full region, computed behind it, is indeed empty."""
    from pushgrasp_ros.capture.compute import holds_nothing, likely_empty
    from pushgrasp_ros.hand.barrett import planar_hand

    store = fresh_store(planner, tmp_path)
    s = box_scene(0.0497, 0.1199)
    spec = s.object("goal").spec
    aps = planner.apertures(spec)
    assert not holds_nothing(planar_hand(aps[0], planner.robot.hand), spec.footprint())
    assert likely_empty(spec, aps[0], bounds=planner.bounds, grid=planner.grid, hand=planner.robot.hand)
    planner.options = replace(planner.options, time_budget=60.0)
    try:
        res = planner.plan(s, seed=0)
    finally:
        planner.options = replace(planner.options, time_budget=5.0)
    assert res.outcome is Outcome.SUCCESS, res.message
    assert computed[0] == (spec, aps[1]), computed  # the second aperture first: the first went last
    assert f"the first 1 of {len(aps)} apertures" in res.message
    assert store.wait_idle(timeout=120)
    assert not store.regions(spec, [aps[0]], None)[aps[0]].valid.any()
    assert (spec, aps[0]) in computed  # computed in full, behind the others
