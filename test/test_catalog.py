"""The object catalog: matching detections to entries, and the file's errors."""

import math

import pytest

from pushgrasp_ros.catalog import Catalog, CatalogEntry, load_catalog, snap_scene
from pushgrasp_ros.config import ConfigError
from pushgrasp_ros.objects import parse_object_spec
from pushgrasp_ros.scene import parse_scene

CATALOG = load_catalog()


def test_the_shipped_catalog_holds_herbs_objects_with_sources():
    names = {e.name for e in CATALOG.entries}
    assert {"juice_bottle", "fuze_bottle", "poptarts", "cracker_box", "juice_box"} <= names
    assert len(names) >= 10
    assert all(e.source for e in CATALOG.entries)
    assert CATALOG.by_name("poptarts").spec == parse_object_spec("box")


@pytest.mark.parametrize(
    ("oid", "spec", "entry", "yaw"),
    [
        ("obj1", "cylinder:radius=0.0355,height=0.179", "juice_bottle", 0.0),  # 1.5 mm and 2 mm off
        ("obj2", "box:x=0.097,y=0.093,z=0.141", "poptarts", math.pi / 2),  # x and y swapped: turned 90 deg
        ("sugar_box_3", "box:x=0.04,y=0.10,z=0.17", "sugar_box", 0.0),  # by id less its suffix, 11 mm off
        ("Pop_Tarts#2", "box:x=0.095,y=0.099,z=0.14", "poptarts", 0.0),  # an alias, any case
    ],
)
def test_match(oid, spec, entry, yaw):
    m = CATALOG.match(oid, parse_object_spec(spec))
    assert m is not None and m.entry.name == entry
    assert m.yaw_offset == pytest.approx(yaw)


@pytest.mark.parametrize(
    ("oid", "spec"),
    [
        ("obj", "cylinder:radius=0.0405,height=0.177"),  # 6.5 mm wider than the juice bottle: a near miss
        ("obj", "box:x=0.080,y=0.080,z=0.12"),  # no entry near
        ("juice_bottle", "box:x=0.068,y=0.068,z=0.177"),  # the right name, the wrong shape
        ("sugar_box", "box:x=0.10,y=0.15,z=0.17"),  # the right name, a different object
    ],
)
def test_no_match(oid, spec):
    assert CATALOG.match(oid, parse_object_spec(spec)) is None


def test_tolerance_is_a_parameter():
    spec = parse_object_spec("cylinder:radius=0.0405,height=0.177")
    assert CATALOG.with_tolerance(0.008).match("x", spec).entry.name == "juice_bottle"
    with pytest.raises(ValueError, match="tolerance"):
        CATALOG.with_tolerance(float("nan"))


def test_snap_scene_gives_the_entry_dimensions_and_turns_a_swapped_box():
    scene = parse_scene(
        {
            "table": {"height": 0.74, "size": [1.2, 0.8], "center": [0.6, 0.0]},
            "objects": [
                {"id": "a", "shape": "box", "dims": {"x": 0.0985, "y": 0.0921, "z": 0.1402}, "pose": [0.6, 0.0, 0.1], "sigma": [0.01, 0.01, 0.1]},
                {"id": "b", "shape": "box", "dims": {"x": 0.2, "y": 0.3, "z": 0.2}, "pose": [0.7, 0.3, 0.0]},
            ],
            "goal": "a",
        }
    )
    snapped, notes = snap_scene(scene, CATALOG)
    a, b = snapped.objects
    assert a.dims == {"x": 0.093, "y": 0.097, "z": 0.141}
    assert a.pose[2] == pytest.approx(0.1 + math.pi / 2)
    assert b.dims == scene.objects[1].dims  # not in the catalog: as detected
    assert len(notes) == 1 and "'poptarts'" in notes[0]


def test_a_goal_near_an_object_already_computed_reuses_it():
    scene = parse_scene(
        {
            "table": {"height": 0.74, "size": [1.2, 0.8], "center": [0.6, 0.0]},
            "objects": [{"id": "g", "shape": "box", "dims": {"x": 0.0712, "y": 0.0828, "z": 0.12}, "pose": [0.6, 0.0, 0.0]}],
            "goal": "g",
        }
    )
    seen = parse_object_spec("box:x=0.0705,y=0.0841,z=0.121")
    snapped, notes = snap_scene(scene, CATALOG, goal="g", known=[seen])
    assert snapped.objects[0].dims == seen.dim and "seen box:" in notes[0]
    far = parse_object_spec("box:x=0.060,y=0.0841,z=0.121")
    snapped, _ = snap_scene(scene, CATALOG, goal="g", known=[far])
    assert snapped.objects[0].dims == scene.objects[0].dims


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("objects: {a: {shape: cone, dims: {radius: 0.1}, source: x}}", "shape must be one of"),
        ("objects: {a: {shape: box, dims: {x: 0.1, y: 0.1}, source: x}}", "missing z"),
        ("objects: {a: {shape: box, dims: {x: 0.1, y: 0.1, z: -1}, source: x}}", "positive finite"),
        ("objects: {a: {shape: box, dims: {x: 0.1, y: 0.1, z: 0.1}}}", "missing 'source'"),
        ("objects: {a: {shape: box, dims: {x: 0.1, y: 0.1, z: 0.1}, source: x, colour: red}}", "unknown key"),
        ("things: {}", "unknown section"),
        ("objects: {a: {shape: box, dims: {x: .1, y: .1, z: .1}, source: x}, b: {shape: box, dims: {x: .2, y: .1, z: .1}, source: x, aliases: [A]}}", "used twice"),
    ],
)
def test_bad_catalog_files_name_the_problem(tmp_path, text, error):
    f = tmp_path / "objects.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=error) as exc:
        load_catalog(f)
    assert str(f) in str(exc.value)


def test_catalog_entry_names_are_unique():
    e = CatalogEntry("x", parse_object_spec("bottle"), ("y",), "s")
    with pytest.raises(ValueError, match="used twice"):
        Catalog([e, CatalogEntry("y", parse_object_spec("box"), (), "s")])
