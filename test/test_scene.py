import pytest

from pushgrasp_ros.scene import SceneError, load_scene, parse_scene

BASE = {"objects": [{"id": "b", "shape": "cylinder", "dims": {"radius": 0.03, "height": 0.1}, "pose": [0.5, 0.0, 0.0]}]}


def with_obj(**kw):
    o = dict(BASE["objects"][0], **kw)
    return {"objects": [o]}


def test_default_scene_loads():
    s = load_scene("config/scenes/default.yaml")
    assert s.goal == "bottle" and s.samples == 50 and len(s.objects) == 3
    assert s.object("bottle").covariance[0, 0] == pytest.approx(0.02**2)


@pytest.mark.parametrize(
    "doc, message",
    [
        ({"objects": [], "extra": 1}, "unknown key"),
        ({}, "missing objects"),
        (with_obj(pose=[0.5, float("nan"), 0.0]), "non-finite"),
        (with_obj(dims={"radius": -0.03, "height": 0.1}), "must be positive"),
        (with_obj(dims={"radius": 0.03}), "missing height"),
        (with_obj(covariance=[[1, 0, 0], [0, -1, 0], [0, 0, 1]]), "not positive semi-definite"),
        (with_obj(covariance=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "not symmetric"),
        (with_obj(sigma=[0.1, 0.1]), "3 values"),
        (with_obj(shape="sphere"), "cylinder or box"),
        ({**BASE, "goal": "nope"}, "goal 'nope' is not an object id"),
        ({**BASE, "samples": 0}, "positive integer"),
        ({"objects": BASE["objects"] * 2}, "duplicate object id"),
    ],
)
def test_bad_scenes_name_the_problem(doc, message):
    with pytest.raises(SceneError, match=message):
        parse_scene(doc)


def test_unknown_object_id_is_clear():
    s = parse_scene(BASE)
    with pytest.raises(SceneError, match="unknown object id 'x'"):
        s.object("x")
