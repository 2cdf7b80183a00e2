"""A seeded plan is the same from a fresh process (OMPL seeds once per process)."""

import json
import subprocess
import sys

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


def test_seeded_plan_repeats_across_processes():
    outs = [json.loads(subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True, timeout=120).stdout) for _ in range(2)]
    assert outs[0]["ok"] and outs[0] == outs[1]
