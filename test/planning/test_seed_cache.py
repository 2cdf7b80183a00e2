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


def test_a_change_to_the_ik_source_gives_the_seed_library_a_new_key(tmp_path, monkeypatch):
    """The key holds the IK's own source: a library that another IK built is never loaded."""
    import importlib.util
    import shutil

    from pushgrasp_ros.capture.cache import cache_key

    robot = RobotModel()
    lib = seeds_module.SeedLibrary(robot, 0.18, cache_dir=tmp_path)
    before = lib._meta()
    assert before["ik_source_sha256"] == seeds_module.ik_source_sha256()
    # The same kernel with one changed line, found where the real one would be.
    src = tmp_path / "edited_kernel.py"
    shutil.copy(importlib.util.find_spec("pushgrasp_ros.robot.ik_kernel").origin, src)
    src.write_text(src.read_text().replace("max_step", "max_step_", 1))
    real = importlib.util.find_spec

    def find_spec(name, *a, **k):
        spec = real(name, *a, **k)
        if name == "pushgrasp_ros.robot.ik_kernel":
            spec = importlib.util.spec_from_file_location(name, src)
        return spec

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)
    after = lib._meta()
    assert after["ik_source_sha256"] != before["ik_source_sha256"]
    assert {k for k in before if before[k] != after[k]} == {"ik_source_sha256"}
    assert cache_key(after) != cache_key(before)
