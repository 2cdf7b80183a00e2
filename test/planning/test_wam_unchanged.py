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

import numpy as np
import pytest

from pushgrasp_ros.config import DEFAULT_SCENE
from pushgrasp_ros.planning.planner import Outcome, Planner, PlannerKind
from pushgrasp_ros.scene import load_scene, parse_scene


def _h(*arrays) -> str:
    m = hashlib.sha256()
    for a in arrays:
        m.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return m.hexdigest()[:16]


def _push(res) -> str:
    p = res.push
    return _h([p.distance, p.aperture, p.lateral_offset, *p.hand_start, *p.direction])


@pytest.fixture(scope="module")
def planner(tmp_path_factory):
    # A cache of its own: the IK seed library (the IK's starting points) is built by this code, not
    # read from whatever an older version left in ~/.cache.
    return Planner(cache_dir=tmp_path_factory.mktemp("cache"))


def test_capture_region_unchanged(bottle_region):
    assert _h(bottle_region.x_ref, bottle_region.b, bottle_region.valid) == "a6ad66bfc9d0ed2f"


def test_default_scene_push_grasp_unchanged(planner):
    res = planner.plan(load_scene(DEFAULT_SCENE), kind=PlannerKind.PUSHGRASP, seed=0)
    assert res.outcome is Outcome.SUCCESS, res.message
    assert (_push(res), _h(res.trajectory.positions), res.capture_estimate, res.collision_estimate) == ("1c057102f040ff4d", "5f1bd11c2086104f", 0.969, 0.0)


def test_static_grasp_unchanged(planner):
    doc = {
        "objects": [
            {"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.55, 0.1, 0.0], "sigma": [0.005, 0.005, 0.03]},
            {"id": "can", "shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}, "pose": [0.62, -0.05, 0.0], "sigma": [0.005, 0.005, 0.0]},
        ],
        "goal": "bottle",
        "samples": 20,
    }
    res = planner.plan(parse_scene(doc), kind=PlannerKind.TSR, seed=3)
    assert res.outcome is Outcome.SUCCESS, res.message
    assert res.message == "static grasp at aperture 0.18 m after 1 full checks of 3 candidates"
    assert (_push(res), _h(res.trajectory.positions)) == ("65636f750b0372a3", "468c2328471071b8")
