"""The WAM's results, bit for bit, as they were before robots became configuration (commit e003935).

Each hash is the SHA-256 (first 16 hex digits) of the float64 bytes of the named
numbers, recorded by running these same lines on the code of e003935, when the
WAM's joints, hand links, reach, wrist distance and shoulder height were
constants in the code.  Moving them into ``config/robots/wam_barrett.yaml``
(or computing them from the chain) must leave every bit of a region and a plan
as it was.  The Table I CSVs of ``bench table1 --seed 0`` were compared the
same way (480 rows, every field but the times: identical).
"""

import hashlib
import json
import subprocess
import sys

import numpy as np


def _h(*arrays) -> str:
    m = hashlib.sha256()
    for a in arrays:
        m.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return m.hexdigest()[:16]


#: One fresh process plans both scenes, in this order: OMPL seeds its generator once per process
#: (README, "The robot in one page"), so an approach is repeatable from a fresh process, not after
#: whatever other tests planned before in this one.
PLANS = """
import hashlib, json, sys
import numpy as np
from pushgrasp_ros.config import DEFAULT_SCENE
from pushgrasp_ros.planning.planner import Planner, PlannerKind
from pushgrasp_ros.scene import load_scene, parse_scene

def h(*arrays):
    m = hashlib.sha256()
    for a in arrays:
        m.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return m.hexdigest()[:16]

def push(res):
    p = res.push
    return h([p.distance, p.aperture, p.lateral_offset, *p.hand_start, *p.direction])

planner = Planner(cache_dir=sys.argv[1])
pg = planner.plan(load_scene(DEFAULT_SCENE), kind=PlannerKind.PUSHGRASP, seed=0)
tsr = planner.plan(parse_scene(json.loads(sys.argv[2])), kind=PlannerKind.TSR, seed=3)
print(json.dumps({
    "pg": [pg.outcome.value, push(pg), h(pg.trajectory.positions), pg.capture_estimate, pg.collision_estimate],
    "tsr": [tsr.outcome.value, tsr.message, push(tsr), h(tsr.trajectory.positions)],
}))
"""
STATIC_SCENE = {
    "objects": [
        {"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.55, 0.1, 0.0], "sigma": [0.005, 0.005, 0.03]},
        {"id": "can", "shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}, "pose": [0.62, -0.05, 0.0], "sigma": [0.005, 0.005, 0.0]},
    ],
    "goal": "bottle",
    "samples": 20,
}


def test_capture_region_unchanged(bottle_region):
    assert _h(bottle_region.x_ref, bottle_region.b, bottle_region.valid) == "a6ad66bfc9d0ed2f"


def test_push_grasp_and_static_grasp_unchanged(tmp_path):
    # A cache of its own: the IK seed library (the IK's starting points) is built by this code, not
    # read from whatever an older version left in ~/.cache.
    out = subprocess.run([sys.executable, "-c", PLANS, str(tmp_path), json.dumps(STATIC_SCENE)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["pg"] == ["success", "1c057102f040ff4d", "5f1bd11c2086104f", 0.969, 0.0]
    assert got["tsr"] == ["success", "static grasp at aperture 0.18 m after 1 full checks of 3 candidates", "65636f750b0372a3", "468c2328471071b8"]
