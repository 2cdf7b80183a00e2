"""The Unitree Z1 (6 arm joints, a hinged jaw) through the same planner: a plan, and a goal its jaw cannot hold."""

import numpy as np
import pytest

from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.options import Outcome
from pushgrasp_ros.scene import parse_scene


@pytest.fixture(scope="module")
def z1():
    return build_planner(robot="z1")


def _scene(shape: str, dims: dict, x: float = 0.52) -> object:
    return parse_scene({"objects": [{"id": "g", "shape": shape, "dims": dims, "pose": [x, 0.0, 0.0], "sigma": [0.003, 0.003, 0.0]}], "goal": "g"})


def test_the_z1_push_grasps_a_small_can_through_every_stage(z1):
    scene = _scene("cylinder", {"radius": 0.02, "height": 0.1})
    res = z1.plan(scene, seed=0, overrides={"apertures": (0.06,), "time_budget": 60.0})
    assert res.outcome is Outcome.SUCCESS, res.message
    traj = res.trajectory
    assert traj.positions.shape[1] == 7 and list(traj.joint_names[:6]) == [f"joint{k}" for k in range(1, 7)]
    assert [s[0] for s in traj.stages] == ["open", "approach", "push", "close", "lift"]
    # The jaw opens towards its lower limit; the close turns it back towards 0 until it stalls on the can.
    hand = traj.positions[:, 6]
    t_push_end = next(b for n, a, b in traj.stages if n == "push")
    opened = hand[np.searchsorted(traj.times, t_push_end) - 1]
    assert opened == pytest.approx(z1.robot.hand.joint_value(0.06), abs=1e-6) and opened < -0.3
    assert opened < hand[-1] < 0.0
    robot = z1.robot
    assert np.all(traj.positions[:, :6] >= robot.limits.lower - 1e-6) and np.all(traj.positions[:, :6] <= robot.limits.upper + 1e-6)


def test_a_goal_the_jaw_cannot_hold_is_no_plan_saying_so(z1):
    res = z1.plan(_scene("box", {"x": 0.039, "y": 0.058, "z": 0.113}), seed=0, overrides={"apertures": (0.06,), "time_budget": 60.0})  # its region computed in the request, however loaded the machine
    assert res.outcome is Outcome.NO_PLAN, res.message
    assert "hinged jaw holds it" in res.message
