"""The WAM's plans, field by field, as recorded: a change of behaviour shows as the fields it changed.

``data/wam_plans.json`` holds two plans made from a fresh process: the default
scene's push-grasp (seed 0) and a static grasp (TSR, seed 3); OMPL is seeded
before every approach from the plan's seed, so each would be the same after
other plans in the process.  Each field is
compared with a tolerance of 1e-9 on numbers and exactly elsewhere, and a
failure lists every field that differs.

Recorded values change only for a reason a commit names.  Last: the approach
timed by our own TOPP-RA (``robot/topp.py``) in place of toppra's: the same
spline, grid and method; each approach 2.5-3.2 us shorter, no field differs by
more than 3.2e-6, the same number of trajectory points (492 and 397), and the
pushes, estimates, candidate counts, rejects and messages as before.  Before
that: the approach's path shortened by the farthest-reach shortcut in place of OMPL's rope
shortcutting: each plan's approach stage alone differs (the push-grasp's 41 ms
shorter, 492 trajectory points where it had 494; the static grasp's 2 ms
longer); pushes, estimates, candidate counts, rejects and messages are as
before.  Before that: OMPL seeded
before every approach, from the plan's seed: the static grasp's approach (the
second plan of the process, which had run on from the first plan's stream,
seed 0) is now seed 3's own, 397 trajectory points where it had 390; the
push-grasp is unchanged.  Before that: the close to stall and the lift in
every plan (the planner as stages).  The trajectory up
to the close is bit for bit the one recorded before (commit 68f449a: 300 and
227 points, largest difference 0.0); the close now ends at each finger's
contact with the goal plus a squeeze instead of at 1.33 rad, and a lift stage
follows.  The pushes, estimates, candidate counts and messages are as before.
Regenerate with ``python test/planning/test_wam_unchanged.py --record``.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

RECORDED = Path(__file__).parent / "data" / "wam_plans.json"
TOLERANCE = 1e-9

PLANS = """
import json, sys
from pushgrasp_ros.config import DEFAULT_SCENE
from pushgrasp_ros.planning.planner import Planner, PlannerKind
from pushgrasp_ros.scene import load_scene, parse_scene

FIELDS = ("status", "message", "push", "capture_estimate", "collision_estimate", "start_overlap", "candidates", "full_checks", "rejects", "joint_names", "stages", "trajectory")
planner = Planner(cache_dir=sys.argv[1])
# Every region first, as `pushgrasp plan` does (a request on a cold cache plans progressively instead).
default, static = load_scene(DEFAULT_SCENE), parse_scene(json.loads(sys.argv[2]))
planner.prepare_scene(default)
planner.prepare_scene(static)
pg = planner.plan(default, kind=PlannerKind.PUSHGRASP, seed=0)
tsr = planner.plan(static, kind=PlannerKind.TSR, seed=3)
print(json.dumps({name: {k: v for k, v in r.to_json().items() if k in FIELDS} for name, r in (("pg", pg), ("tsr", tsr))}))
"""
STATIC_SCENE = {
    "objects": [
        {"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.55, 0.1, 0.0], "sigma": [0.005, 0.005, 0.03]},
        {"id": "can", "shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}, "pose": [0.62, -0.05, 0.0], "sigma": [0.005, 0.005, 0.0]},
    ],
    "goal": "bottle",
    "samples": 20,
}


def differences(want, got, path: str = "") -> list[str]:
    """Every field where ``got`` differs from ``want``: numbers beyond TOLERANCE, anything else not equal."""
    if isinstance(want, dict) and isinstance(got, dict):
        out = [f"{path}.{k}: missing" for k in want if k not in got] + [f"{path}.{k}: unexpected" for k in got if k not in want]
        for k in want:
            if k in got:
                out += differences(want[k], got[k], f"{path}.{k}")
        return out
    if isinstance(want, list) and isinstance(got, list):
        if len(want) != len(got):
            return [f"{path}: {len(got)} items, recorded {len(want)}"]
        return [d for i, (a, b) in enumerate(zip(want, got, strict=True)) for d in differences(a, b, f"{path}[{i}]")]
    numbers = (int, float)
    if isinstance(want, numbers) and isinstance(got, numbers) and not isinstance(want, bool) and not isinstance(got, bool):
        if math.isclose(want, got, rel_tol=0.0, abs_tol=TOLERANCE):
            return []
        return [f"{path}: {got!r}, recorded {want!r} (differs by {abs(got - want):.3g})"]
    return [] if want == got else [f"{path}: {got!r}, recorded {want!r}"]


def plan_in_fresh_process(cache_dir) -> dict:
    out = subprocess.run([sys.executable, "-c", PLANS, str(cache_dir), json.dumps(STATIC_SCENE)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_capture_region_unchanged(bottle_region):
    import hashlib

    import numpy as np

    m = hashlib.sha256()
    for a in (bottle_region.x_ref, bottle_region.b, bottle_region.valid):
        m.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    assert m.hexdigest()[:16] == "a6ad66bfc9d0ed2f"  # the region of every commit since the compiled kernel


def test_the_comparison_names_what_differs():
    want = {"push": {"distance": 0.1, "direction": [1.0, 0.0]}, "status": "success"}
    assert differences(want, {"push": {"distance": 0.1 + 1e-12, "direction": [1.0, 0.0]}, "status": "success"}) == []
    got = {"push": {"distance": 0.1 + 1e-6, "direction": [1.0]}, "status": "no_plan"}
    assert differences(want, got) == [
        ".push.distance: 0.100001, recorded 0.1 (differs by 1e-06)",
        ".push.direction: 1 items, recorded 2",
        ".status: 'no_plan', recorded 'success'",
    ]


def test_push_grasp_and_static_grasp_unchanged(tmp_path):
    # A cache of its own: the IK seed library (the IK's starting points) is built by this code, not
    # read from whatever an older version left in ~/.cache.
    got = plan_in_fresh_process(tmp_path)
    diff = differences(json.loads(RECORDED.read_text()), got)
    assert not diff, f"{len(diff)} fields differ from {RECORDED.name}:\n" + "\n".join(diff[:40])


if __name__ == "__main__" and sys.argv[1:] == ["--record"]:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        RECORDED.write_text(json.dumps(plan_in_fresh_process(d), indent=1) + "\n")
    print(f"wrote {RECORDED}")
