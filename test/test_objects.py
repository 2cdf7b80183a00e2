import math

import pytest

from pushgrasp_ros.objects import Footprint, parse_object_spec


def test_parse_defaults_and_specs():
    b = parse_object_spec("cylinder:radius=0.034,height=0.177")
    assert b.footprint().kind == "disk" and b.footprint().radius == 0.034
    box = parse_object_spec("box:x=0.093,y=0.097,z=0.141")
    assert box.footprint().bounding_radius == pytest.approx(math.hypot(0.093, 0.097) / 2)
    assert box.footprint().symmetry_period == pytest.approx(math.pi)
    assert parse_object_spec("box:x=0.1,y=0.1,z=0.1").footprint().symmetry_period == pytest.approx(math.pi / 2)
    assert parse_object_spec("bottle") == b


@pytest.mark.parametrize(
    "spec, message",
    [
        ("sphere:radius=0.1", "unknown object shape"),
        ("cylinder:radius=0.03", "missing height"),
        ("cylinder:radius=-0.03,height=0.1", "positive finite"),
        ("cylinder:radius=nan,height=0.1", "positive finite"),
        ("box:x=0.1,y=abc,z=0.1", "not a number"),
        ("box:x=0.1,y=0.1,z=0.1,w=2", "unknown w"),
        ("cylinder", "must look like"),
        ("box:x=0.1,x=0.2,y=0.1,z=0.1", "twice"),
    ],
)
def test_bad_specs_are_named(spec, message):
    with pytest.raises(ValueError, match=message):
        parse_object_spec(spec)


def test_non_convex_polygon_rejected():
    with pytest.raises(ValueError, match="convex"):
        Footprint("polygon", vertices=((0, 0), (1, 0), (0.2, 0.2), (0, 1)))


def test_capture_config_loads_and_rejects_unknown_keys(tmp_path):
    from pushgrasp_ros.config import ConfigError, load_capture_config

    bounds, grid = load_capture_config()
    assert bounds.mu_max == 0.5 and grid.dmax == 1.0 and grid.dtheta == pytest.approx(math.radians(7.5))
    bad = tmp_path / "c.yaml"
    bad.write_text("bounds: {mu_max: 0.5, mu_maximum: 2}\n")
    with pytest.raises(ConfigError, match="mu_maximum"):
        load_capture_config(bad)
    bad.write_text("grid: {dy: -1}\n")
    with pytest.raises(ConfigError, match="dy"):
        load_capture_config(bad)
    bad.write_text("grid: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_capture_config(bad)
