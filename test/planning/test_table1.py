"""The Table I benchmark: its scene generator keeps the paper's clutter definitions, and a tiny run works end to end."""

import math
from dataclasses import replace

import numpy as np
import pytest

from pushgrasp_ros.bench.table1 import CLUTTER, GOAL, PAPER, SIGMAS, _radius, check_targets, make_scene, run_table1, with_sigma
from pushgrasp_ros.planning.planner import STAGES, Planner, PlannerOptions
from pushgrasp_ros.scene import parse_scene


def gaps(objs):
    """Surface-to-surface distances of the bounding circles, all pairs."""
    out = {}
    for i, a in enumerate(objs):
        for b in objs[i + 1 :]:
            d = math.hypot(a["pose"][0] - b["pose"][0], a["pose"][1] - b["pose"][1])
            out[(a["id"], b["id"])] = d - _radius(a) - _radius(b)
    return out


@pytest.mark.parametrize("seed", range(5))
def test_scenes_keep_the_clutter_definitions(seed):
    rng = np.random.default_rng(seed)
    for clutter in CLUTTER:
        for _ in range(4):
            layout = make_scene(clutter, rng)
            objs = layout["objects"]
            assert objs[0]["id"] == GOAL["id"] == layout["goal"]
            n = len(objs)
            g = gaps(objs)
            assert all(v >= 0.01 - 1e-9 for v in g.values()), g  # never overlapping
            if clutter == "none":
                assert n == 1
            elif clutter == "medium":  # 2-3 objects placed apart
                assert n in (2, 3)
                assert all(math.hypot(a["pose"][0] - b["pose"][0], a["pose"][1] - b["pose"][1]) >= 0.2 for i, a in enumerate(objs) for b in objs[i + 1 :])
            else:  # 3-4 objects, each obstacle within 5 cm of an object placed before it
                assert n in (3, 4)
                for k in range(1, n):
                    assert min(g.get((objs[j]["id"], objs[k]["id"]), 1.0) for j in range(k)) <= 0.05 + 1e-9


def test_uncertainty_levels_reach_the_obstacles_unless_told_not_to():
    layout = make_scene("high", np.random.default_rng(3))
    for name, (st, sr, n) in SIGMAS.items():
        doc = with_sigma(layout, name)
        assert doc["samples"] == n and all(o["sigma"] == [st, st, sr] for o in doc["objects"])
        exact = with_sigma(layout, name, obstacles=False)
        assert exact["objects"][0]["sigma"] == [st, st, sr]
        assert all(o["sigma"] == [0.0, 0.0, 0.0] for o in exact["objects"][1:])
        parse_scene(exact)  # a valid scene


def test_one_scene_per_cell_runs_and_writes_the_table(tmp_path):
    planner = Planner(options=replace(PlannerOptions(), apertures=(0.26, 0.22, 0.18), time_budget=5.0))
    out = run_table1(scenes_per_cell=1, seed=0, out=str(tmp_path), planner=planner, obstacles="uncertain")
    rows = out["rows"]
    assert len(rows) == len(CLUTTER) * len(SIGMAS) * 2
    assert all(r["obstacles_uncertain"] for r in rows) and list(out["targets"]) == ["uncertain"]
    assert {r["status"] for r in rows} <= {"success", "no_plan", "timeout"}
    none1 = {r["planner"]: r["status"] for r in rows if r["clutter"] == "none" and r["sigma"] == "sigma1"}
    assert none1 == {"TSR": "success", "PG": "success"}  # a lone bottle without uncertainty
    tsr3 = [r for r in rows if r["planner"] == "TSR" and r["sigma"] in ("sigma3", "sigma4")]
    assert all(r["status"] == "no_plan" for r in tsr3)  # no static pose grasps every sample at 2 cm / 10 deg
    md = (tmp_path / "table1.md").read_text()
    assert md.count("| sigma") == len(SIGMAS) * (1 + len(CLUTTER)) and "none clutter PG" in md and "Targets" in md
    # The stage breakdown: one row per cell, a column per stage of PlanResult.timing.
    assert "Where push-grasp planning time goes" in md and "| " + " | ".join(STAGES) + " | total |" in md
    assert all(f"t_{k}" in rows[0] for k in ("search", "ik", "approach", "risk"))
    assert (tmp_path / "table1_runs.csv").read_text().count("\n") == len(rows) + 1
    # `bench table1` exits 1 on any MISSED target: its verdict is every target's.
    assert out["met"] is all(t.ok for t in out["targets"]["uncertain"])


def paper_rows(n=10, time_s=0.01):
    """Rows that reproduce the paper's Table I counts (scaled to n scenes per cell)."""
    rows = []
    for (sigma, clutter), counts in PAPER.items():
        for planner, k in zip(("TSR", "PG"), counts, strict=True):
            wins = round(k * n / 10)
            rows += [{"sigma": sigma, "clutter": clutter, "planner": planner, "status": "success" if i < wins else "no_plan", "time_s": time_s} for i in range(n)]
    return rows


def test_the_papers_own_table_meets_every_target():
    assert all(t.ok for t in check_targets(paper_rows(), 10))
    assert all(t.ok for t in check_targets(paper_rows(20), 20))


def flip(rows, sigma, clutter, planner, status):
    for r in rows:
        if (r["sigma"], r["clutter"], r["planner"]) == (sigma, clutter, planner) and r["status"] != status:
            r["status"] = status
            return rows
    raise AssertionError("nothing to flip")


def test_targets_name_the_cells_that_miss_them():
    t = check_targets(flip(paper_rows(), "sigma3", "high", "PG", "no_plan"), 10)
    assert not t[0].ok and t[0].misses == ("sigma3/high: PG 2/10 < paper 3/10",)
    assert t[1].ok and t[2].ok and t[3].ok and t[4].ok
    # 20 scenes: 5/20 is short of the paper's 3/10, 6/20 is not
    rows = flip(paper_rows(20), "sigma3", "high", "PG", "no_plan")
    assert check_targets(rows, 20)[0].misses == ("sigma3/high: PG 5/20 < paper 3/10",)
    # TSR beating PG in a cell; the sigma4 row tied
    rows = paper_rows()
    for _ in range(4):  # TSR 5 -> 9 against PG's 8
        flip(rows, "sigma1", "high", "TSR", "success")
    assert check_targets(rows, 10)[1].misses == ("sigma1/high: PG 8 < TSR 9",)
    rows = paper_rows()
    for _ in range(5):
        flip(rows, "sigma4", "none", "TSR", "success")
    t = check_targets(rows, 10)
    assert t[2].misses == ("sigma4: PG 5 <= TSR 5 over the row",) and t[1].ok


def test_times_over_the_targets_are_named():
    rows = paper_rows()
    slow = [r for r in rows if (r["sigma"], r["clutter"], r["planner"]) == ("sigma2", "medium", "PG")]
    slow[0]["time_s"] = 5.2  # one worst scene over 5 s: the median is still fine
    t = check_targets(rows, 10)[3]
    assert not t.ok and t.misses == ("sigma2/medium PG: median 0.01 s, worst 5.20 s",)
    speed = check_targets(rows, 10)[4]
    assert not speed.ok and speed.misses == ("worst 5.20 s",)
    for r in rows:
        if (r["sigma"], r["clutter"], r["planner"]) == ("sigma3", "high", "PG"):
            r["time_s"] = 0.05  # a slow cell, and the overall median still fast
    assert check_targets(rows, 10)[4].misses == ("sigma3/high median 50 ms", "worst 5.20 s")


def test_high_clutter_gap_range_is_kept():
    rng = np.random.default_rng(7)
    for _ in range(10):
        objs = make_scene("high", rng, high_gap=(0.0, 0.01))["objects"]
        g = gaps(objs)
        assert all(v >= -1e-9 for v in g.values()), g
        for k in range(1, len(objs)):  # each obstacle within 1 cm of an object placed before it
            assert min(g.get((objs[j]["id"], objs[k]["id"]), 1.0) for j in range(k)) <= 0.01 + 1e-9
    with pytest.raises(ValueError, match="high_gap"):
        make_scene("high", rng, high_gap=(0.02, 0.01))


@pytest.mark.parametrize("seed", range(3))
def test_the_clutter_benchs_front_tier_puts_one_object_just_in_front_of_the_goal(seed):
    """``bench clutter``'s front tier: one of HERB's objects between the goal and the robot (at -x), its
    footprint 1-5 cm from the goal's circle along x and its centre within 2 cm of the goal's line, up to
    two more beside the goal, nothing overlapping, every object at sigma2; drawn after the other tiers,
    whose scenes stay those drawn before it existed."""
    from pushgrasp_ros.bench import clutter
    from pushgrasp_ros.shapes import shape_of

    docs = clutter.scenes(clutter.TIERS, 5, seed)
    assert docs[: len(docs) - 5] == clutter.scenes(("high", "dense", "shelf"), 5, seed)
    st, sr, n = SIGMAS["sigma2"]
    for cell, doc in docs[-5:]:
        assert cell == "front" and doc["goal"] == GOAL["id"] and doc["samples"] == n
        goal, front, *side = doc["objects"]
        assert goal["id"] == GOAL["id"] and len(side) <= 2
        assert all(o["sigma"] == [st, st, sr] for o in doc["objects"])
        parse_scene(doc)  # a valid scene
        fp = shape_of(front["shape"], front["dims"]).outline(tuple(front["pose"]))
        gap = goal["pose"][0] - _radius(goal) - float(np.max(fp[:, 0]))
        assert 0.01 - 1e-9 <= gap <= 0.05 + 1e-9 and abs(front["pose"][1] - goal["pose"][1]) <= 0.02 + 1e-9
        for o in side:
            assert 0.03 - 1e-9 <= math.hypot(o["pose"][0] - goal["pose"][0], o["pose"][1] - goal["pose"][1]) - _radius(goal) - _radius(o) <= 0.10 + 1e-9
        # Bounding circles 1 cm apart but the goal's and the front one's (a box's corners' circle may reach past the goal's).
        assert all(v >= 0.01 - 1e-9 for (a, b), v in gaps(doc["objects"]).items() if (a, b) != (GOAL["id"], front["id"]))


def test_the_clis_clutter_tiers_are_the_benchs():
    """``--tiers`` lists the tiers by name (importing the bench would load the planner into ``--help``): the same ones."""
    from pushgrasp_ros.bench import clutter
    from pushgrasp_ros.cli.main import build_parser

    args = build_parser().parse_args(["bench", "clutter"])
    assert tuple(args.tiers) == clutter.TIERS
