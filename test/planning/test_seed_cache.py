"""The IK seed library is built once per robot set-up and then loaded from the cache."""

from dataclasses import replace

import numpy as np

from pushgrasp_ros.planning import seeds as seeds_module
from pushgrasp_ros.planning.planner import Planner
from pushgrasp_ros.robot.config import load_robot_config
from pushgrasp_ros.robot.model import RobotModel


def test_seed_library_is_cached_and_rebuilt_when_damaged(tmp_path, monkeypatch):
    robot = RobotModel()
    built = Planner(robot, cache_dir=tmp_path).seed_library()
    (path,) = tmp_path.glob("ik-seeds-*.npz")
    assert len(built[0]) > 30 and built[1].shape == (len(built[0]), 7)  # 61 of the 160 grid poses are reachable

    # A second planner (a new process, in effect) loads it without solving any IK.
    def no_ik(*a, **k):
        raise AssertionError("the seed library was rebuilt")

    with monkeypatch.context() as m:
        m.setattr(seeds_module, "solve_ik", no_ik)
        loaded = Planner(robot, cache_dir=tmp_path).seed_library()
    np.testing.assert_array_equal(loaded[0], built[0])
    np.testing.assert_array_equal(loaded[1], built[1])

    # A damaged file is rebuilt and replaced.
    path.write_bytes(b"not an npz")
    again = Planner(robot, cache_dir=tmp_path).seed_library()
    np.testing.assert_array_equal(again[1], built[1])
    assert np.load(path)["joints"].shape == built[1].shape


def test_another_mounting_gets_its_own_seed_library(tmp_path):
    a = Planner(RobotModel(), cache_dir=tmp_path).seeds._meta()
    moved = RobotModel(replace(load_robot_config(), base=(-0.30, 0.0, 0.564, 0.0)))
    b = Planner(moved, cache_dir=tmp_path).seeds._meta()
    assert a != b and a["base"] != b["base"]
