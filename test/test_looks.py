"""Looks fused while nothing moved: the Kalman update of a still object, and when it forgets."""

import dataclasses
import math

import numpy as np
import pytest

from pushgrasp_ros.looks import GATE, LookFusion
from pushgrasp_ros.scene import parse_scene


def scene(pose=(0.6, 0.0, 0.0), sigma=(0.06, 0.06, 0.785), shape="box", dims=None, extra=()):
    dims = dims or ({"x": 0.04, "y": 0.06, "z": 0.11} if shape == "box" else {"radius": 0.034, "height": 0.177})
    objects = [{"id": "goal", "shape": shape, "dims": dims, "pose": list(pose), "sigma": list(sigma)}, *extra]
    return parse_scene({"table": {"height": 0.74, "size": [1.2, 0.8], "center": [0.6, 0.0]}, "objects": objects, "goal": "goal"})


def look(sc, oid, pose):
    return dataclasses.replace(sc, objects=tuple(dataclasses.replace(o, pose=tuple(pose)) if o.id == oid else o for o in sc.objects))


def test_two_equal_looks_halve_the_covariance_and_average_the_poses():
    f = LookFusion()
    base = scene()
    f.add(look(base, "goal", (0.60, 0.00, 0.10)))
    out = f.add(look(base, "goal", (0.64, 0.02, 0.30)))
    o = out.object("goal")
    np.testing.assert_allclose(o.covariance, base.object("goal").covariance / 2, atol=1e-12)
    np.testing.assert_allclose(o.pose, (0.62, 0.01, 0.20), atol=1e-12)
    assert f.looks == {"goal": 2}


def test_k_looks_divide_the_covariance_by_k_and_the_mean_is_their_average():
    rng = np.random.default_rng(3)
    f = LookFusion()
    base = scene(sigma=(0.02, 0.02, 0.1))
    poses = [np.array(base.object("goal").pose) + rng.normal(0, [0.02, 0.02, 0.1]) for _ in range(5)]
    for p in poses:
        out = f.add(look(base, "goal", p))
    np.testing.assert_allclose(out.object("goal").covariance, base.object("goal").covariance / 5, atol=1e-12)
    np.testing.assert_allclose(out.object("goal").pose, np.mean(poses, axis=0), atol=1e-9)


def test_a_reset_forgets_and_a_moved_object_starts_again():
    f = LookFusion()
    base = scene(sigma=(0.01, 0.01, 0.1))
    f.add(base)
    f.reset()
    assert f.add(base).object("goal").covariance[0, 0] == pytest.approx(1e-4)
    moved = look(base, "goal", (0.70, 0.0, 0.0))  # 10 cm off, 7 sigma of the difference: it moved
    v = 0.10**2 / (2 * 1e-4)
    assert v > GATE
    out = f.add(moved)
    assert out.object("goal").pose == pytest.approx((0.70, 0.0, 0.0))
    assert out.object("goal").covariance[0, 0] == pytest.approx(1e-4)
    assert f.looks == {"goal": 1}


def test_a_box_fuses_modulo_its_half_turn_and_a_cylinder_keeps_its_position_fused():
    f = LookFusion()
    base = scene(sigma=(0.01, 0.01, 0.3))
    f.add(look(base, "goal", (0.6, 0.0, 0.1)))
    out = f.add(look(base, "goal", (0.6, 0.0, 0.1 + math.pi - 0.2)))  # the same box as 0.1 - 0.2
    assert out.object("goal").pose[2] == pytest.approx(0.0, abs=1e-12)
    g = LookFusion()
    cyl = scene(shape="cylinder", sigma=(0.02, 0.02, 0.3))
    g.add(look(cyl, "goal", (0.60, 0.0, 0.0)))
    out = g.add(look(cyl, "goal", (0.62, 0.0, 2.0)))
    assert out.object("goal").pose[:2] == pytest.approx((0.61, 0.0))


def test_objects_that_leave_change_size_or_are_exact_are_not_fused():
    other = {"id": "can", "shape": "cylinder", "dims": {"radius": 0.03, "height": 0.1}, "pose": [0.5, 0.2, 0.0], "sigma": [0.0, 0.0, 0.0]}
    f = LookFusion()
    f.add(scene(extra=[other]))
    out = f.add(scene(extra=[other]))
    assert f.looks == {"goal": 2, "can": 1}  # an exact look replaces what was held
    assert not np.any(out.object("can").covariance)  # exact stays exact
    f.add(scene())  # the can left the look: forgotten
    assert f.looks == {"goal": 3}
    bigger = scene(dims={"x": 0.05, "y": 0.06, "z": 0.11})
    f.add(bigger)
    assert f.looks == {"goal": 1}
