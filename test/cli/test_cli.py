"""The console script as a user runs it: real subprocesses, JSON on stdout."""

import json
import os
import subprocess
import sys

import pytest

EXE = [sys.executable, "-m", "pushgrasp_ros.cli.main"]


def run(args, tmp_path, **kw):
    env = dict(os.environ, PUSHGRASP_CACHE_DIR=str(tmp_path / "cache"))
    return subprocess.run(EXE + args, capture_output=True, text=True, env=env, timeout=300, **kw)


def test_hand_json(tmp_path):
    p = run(["hand", "--aperture", "0.15", "--json"], tmp_path)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["aperture"] == 0.15
    assert {part["name"] for part in doc["parts"]} == {"palm", "left_proximal", "left_distal", "right_proximal", "right_distal"}
    for part in doc["parts"]:
        assert set(part) == {"name", "p0", "p1", "radius"} and len(part["p0"]) == 2
    assert len(doc["captured_polygon"]) >= 3


def test_push_distance_and_capture_region(tmp_path):
    poses = tmp_path / "poses.json"
    poses.write_text(json.dumps([[0.045, 0.0, 0.0], [0.5, 0.0, 1.0], [0.5, 0.4, 0.0]]))
    p = run(["push-distance", "--object", "cylinder:radius=0.034,height=0.177", "--aperture", "0.2", "--poses", str(poses)], tmp_path)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d[0] == 0.0 and 0.3 < d[1] < 0.5 and d[2] is None
    png, js = tmp_path / "r.png", tmp_path / "r.json"
    p = run(["capture-region", "--aperture", "0.2", "--png", str(png), "--json", str(js)], tmp_path)
    assert p.returncode == 0, p.stderr
    assert "loaded from cache" in p.stderr  # push-distance computed it
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    region = json.loads(js.read_text())
    assert region["dmax"] == 1.0 and region["slices"][0]["d"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["push-distance", "--object", "sphere:r=1", "--poses", "-"], "unknown object shape"),
        (["push-distance", "--object", "box:x=0.1,y=0.1", "--poses", "-"], "missing z"),
        (["capture-region", "--aperture", "0.9"], "outside the BarrettHand's range"),
        (["capture-region", "--aperture", "nan"], "must be finite"),
        (["push-distance", "--poses", "/nonexistent/poses.json"], "cannot read poses file"),
        (["bench", "table1", "--high-gap", "0.05", "0.01"], "--high-gap must be 0 <= LO <= HI"),
        (["bench", "table1", "--scenes-per-cell", "0"], "--scenes-per-cell must be in [1, "),
        (["bench", "execution", "--obstacles", "both"], "exact or uncertain"),
        (["bench", "execution", "--trials", "0"], "--trials must be in [1, "),
    ],
)
def test_bad_input_exits_2_with_a_named_problem(tmp_path, args, message):
    p = run(args, tmp_path, input="[]")
    assert p.returncode == 2
    assert message in p.stderr
    assert p.stdout == ""


@pytest.mark.parametrize(
    "content, message",
    [("{", "not valid JSON"), ('{"a": 1}', "JSON list"), ("[[0, 0]]", "three numbers"), ('[[0, "x", 0]]', "three numbers"), ("[[0, NaN, 0]]", "non-finite")],
)
def test_bad_poses_file(tmp_path, content, message):
    f = tmp_path / "p.json"
    f.write_text(content)
    p = run(["push-distance", "--poses", str(f)], tmp_path)
    assert p.returncode == 2 and message in p.stderr


def test_ik_and_check_commands(tmp_path):
    p = run(["ik", "--pose", "0.5", "0", "0.795", "0", "0.7071068", "0", "0.7071068", "--aperture", "0.2"], tmp_path)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["status"] == "reached" and len(doc["positions"]) == 7
    p = run(["ik", "--pose", "3", "0", "1", "0", "0", "0", "1", "--restarts", "2"], tmp_path)
    assert p.returncode == 1 and json.loads(p.stdout)["status"] == "not_reached"
    p = run(["check", "--scene", "config/scenes/default.yaml", "--joints", "0", "1.5", "0", "1.0", "0", "0.5", "0"], tmp_path)
    assert p.returncode == 1
    assert "table" in json.loads(p.stdout)["collisions"]["wam_link5"]
    p = run(["check", "--scene", "config/scenes/default.yaml", "--joints", "0", "0.3", "0", "2.6", "0", "0.5", "0"], tmp_path)
    assert p.returncode == 0 and json.loads(p.stdout)["in_collision"] is False
    p = run(["check", "--scene", "config/scenes/default.yaml", "--joints", "0", "0"], tmp_path)
    assert p.returncode == 2 and "needs 7 joint values" in p.stderr


def test_plan_command(tmp_path):
    png, js = tmp_path / "plan.png", tmp_path / "plan.json"
    p = run(["plan", "--png", str(png), "--json", str(js)], tmp_path)
    assert p.returncode == 0, p.stderr
    doc = json.loads(js.read_text())
    for key in ("status", "message", "planner", "planning_time_s", "push", "joint_names", "trajectory", "capture_estimate", "collision_estimate", "start_overlap", "rejects"):
        assert key in doc
    assert doc["status"] == "success" and doc["planner"] == "pushgrasp"
    assert set(doc["push"]) >= {"direction", "distance", "aperture", "lateral_offset", "hand_start"}
    assert len(doc["push"]["hand_start"]) == 7
    assert len(doc["trajectory"][0]["positions"]) == len(doc["joint_names"]) == 11
    assert png.read_bytes()[:4] == b"\x89PNG"
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - {id: b, shape: cylinder, dims: {radius: 0.03, height: 0.1}, pose: [0.5, .nan, 0]}\n")
    p = run(["plan", "--scene", str(bad)], tmp_path)
    assert p.returncode == 2 and "non-finite" in p.stderr
    p = run(["plan", "--goal", "nope"], tmp_path)
    assert p.returncode == 2 and "unknown object id 'nope'" in p.stderr


def test_cache_warm_computes_then_loads_the_catalog_regions(tmp_path):
    p = run(["cache", "warm", "--object", "juice_bottle", "--object", "tomato_soup_can"], tmp_path)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["objects"] == 2 and doc["regions"] == doc["computed"] == 12 and doc["loaded"] == 0
    assert len(list((tmp_path / "cache").glob("capture-cylinder-*.npz"))) == 12
    p = run(["cache", "warm", "--object", "juice_bottle"], tmp_path)
    doc = json.loads(p.stdout)
    assert doc["loaded"] == 6 and doc["computed"] == 0
    p = run(["cache", "warm", "--object", "juice_botle"], tmp_path)
    assert p.returncode == 2 and "not in the catalog: juice_botle" in p.stderr


def test_catalog_names_and_the_scalar_reference_on_the_command_line(tmp_path):
    js = tmp_path / "r.json"
    p = run(["capture-region", "--object", "tomato_soup_can", "--aperture", "0.2", "--integrator", "scalar", "--json", str(js), "--workers", "1"], tmp_path)
    assert p.returncode == 0, p.stderr
    assert json.loads(js.read_text())["object"]["dims"] == {"radius": 0.033, "height": 0.101}
    assert not (tmp_path / "cache").exists() or not list((tmp_path / "cache").glob("*.npz"))  # the reference is never cached
    p = run(["capture-region", "--object", "tomato_can"], tmp_path)
    assert p.returncode == 2 and "neither a spec" in p.stderr and "tomato_soup_can" in p.stderr


def test_compare_hands_says_which_hand_captures_an_object_nowhere(tmp_path):
    """The WAM's hand captures the juice bottle; the Z1's hinged jaw at none of its apertures: its row says so."""
    png = tmp_path / "hands.png"
    p = run(["compare-hands", "--object", "bottle", "--robots", "wam_barrett", "z1", "--png", str(png)], tmp_path)
    assert p.returncode == 0, p.stderr
    rows = {r["robot"]: r for r in json.loads(p.stdout)["hands"]}
    assert rows["wam_barrett"]["region_width_m"] > 0.2 and "note" not in rows["wam_barrett"]
    assert rows["z1"]["region_width_m"] == 0.0 and rows["z1"]["note"].startswith("no search aperture captures it")
    assert png.stat().st_size > 10_000
