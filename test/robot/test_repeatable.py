"""A seeded approach is the same from a fresh process and within one, whatever ran before it.

OMPL's planners, samplers and simplifiers draw their streams' seeds from one
process-wide generator; :func:`seed_ompl` re-seeds it before every plan.
"""

import json
import subprocess
import sys

import numpy as np

from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.robot.motion import ApproachOptions, plan_approach

SCRIPT = """
import json, numpy as np
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.robot.motion import ApproachOptions, plan_approach
r = RobotModel()
s = CollisionScene(r, obstacles=[Obstacle("wall", "box", {"x": 0.05, "y": 0.6, "z": 0.5}, (0.45, 0.0, 0.0))])
goal = np.array([0.9, 1.1, 0.0, 1.6, 0.0, -1.0, 0.0])
res = plan_approach(s, np.array(r.config.home_joints), goal, 0.2, ApproachOptions(seed=7))
print(json.dumps({"ok": res.ok, "path": res.path.round(9).tolist()}))
"""
GOAL = np.array([0.9, 1.1, 0.0, 1.6, 0.0, -1.0, 0.0])


def test_seeded_plan_repeats_across_processes():
    outs = [json.loads(subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True, timeout=120).stdout) for _ in range(2)]
    assert outs[0]["ok"] and outs[0] == outs[1]
    # ... and in this process, after other plans drew from OMPL's streams, it is the fresh process's path.
    r = RobotModel()
    s = CollisionScene(r, obstacles=[Obstacle("wall", "box", {"x": 0.05, "y": 0.6, "z": 0.5}, (0.45, 0.0, 0.0))])
    home = np.array(r.config.home_joints)
    for seed in (1, 2):
        assert plan_approach(s, home, GOAL, 0.2, ApproachOptions(seed=seed)).ok
    again = plan_approach(s, home, GOAL, 0.2, ApproachOptions(seed=7))
    assert again.ok and again.path.round(9).tolist() == outs[0]["path"]


def test_two_seeds_plan_two_paths():
    r = RobotModel()
    s = CollisionScene(r, obstacles=[Obstacle("wall", "box", {"x": 0.05, "y": 0.6, "z": 0.5}, (0.45, 0.0, 0.0))])
    home = np.array(r.config.home_joints)
    a, b = (plan_approach(s, home, GOAL, 0.2, ApproachOptions(seed=k)) for k in (7, 8))
    assert a.ok and b.ok and (a.path.shape != b.path.shape or not np.allclose(a.path, b.path))
