"""A hinged jaw against a fixed one (the Unitree Z1's gripper, example-robot-data): its planar hand
from the meshes, the wedge's hold, and its capture regions against the scalar reference."""

import math

import numpy as np
import pytest

from pushgrasp_ros.capture.compute import compute_capture_region
from pushgrasp_ros.capture.region import GridOptions
from pushgrasp_ros.hand.barrett import jaw_hold_angle
from pushgrasp_ros.hand.parallel import supporting_polygon
from pushgrasp_ros.mechanics.kernel import hold_angle
from pushgrasp_ros.objects import parse_object_spec
from pushgrasp_ros.robot.config import load_robot_config
from pushgrasp_ros.robot.model import RobotModel


@pytest.fixture(scope="module")
def z1():
    return RobotModel(load_robot_config(robot="z1"))


def test_the_z1_jaw_opens_towards_its_lower_limit_steadily_to_its_open_limit(z1):
    h = z1.hand
    assert h._q_lo == 0.0 and h._q_hi == z1.config.hand.open_limit  # closed at 0, open towards -1.57
    qs = np.linspace(h._q_lo, h._q_hi, 12)
    aps = [h.aperture_from_joints([q]) for q in qs]
    assert np.all(np.diff(aps) > 0)
    assert aps[0] == pytest.approx(2 * h.finger_radius, abs=1e-3)  # closed: the tips' centre lines one finger apart
    for a in z1.config.hand.apertures:
        assert h.aperture_from_joints(h.joint_positions(a)) == pytest.approx(a, abs=1e-9)


def test_the_stator_is_the_palm_behind_its_cut_and_the_fixed_jaw_ahead(z1):
    ph = z1.hand.planar(z1.config.hand.apertures[0])
    names = [c.name for c in ph.capsules]
    assert any(n.startswith("palm") for n in names) and any(n.startswith("right") for n in names) and any(n.startswith("left") for n in names)
    p0, p1, r = ph.segments()
    palm = ph.finger_sides == 0
    assert np.max(np.maximum(p0[palm, 0], p1[palm, 0]) + r[palm]) == pytest.approx(0.0, abs=2e-3)  # the tool sits on the palm's front
    right = ph.finger_sides < 0
    assert np.max(np.maximum(p0[right, 0], p1[right, 0])) > 0.05  # the fixed jaw reaches 6-7 cm ahead of it
    assert len(ph.capsules) < 100  # each mesh section a few edges, not hundreds
    assert ph.captured_polygon[:, 0].min() >= -1e-9  # nothing behind the palm's front


def test_a_supporting_polygon_contains_the_section_and_keeps_its_long_edges():
    t = np.linspace(0, 2 * math.pi, 300, endpoint=False)
    ring = np.column_stack([0.03 * np.cos(t), 0.01 * np.sin(t)])  # a flat ellipse
    ring = np.concatenate([ring[ring[:, 1] < 0.0095], [[0.02, 0.0095], [-0.02, 0.0095]]])  # with one long flat edge
    from pushgrasp_ros.hand.parallel import convex_outline

    ring = convex_outline(ring)
    poly = supporting_polygon(ring)
    assert len(poly) <= 20
    # Every point of the section is inside (or on) the polygon.
    nxt = np.roll(poly, -1, axis=0)
    e = nxt - poly
    cross = e[:, None, 0] * (ring[None, :, 1] - poly[:, None, 1]) - e[:, None, 1] * (ring[None, :, 0] - poly[:, None, 0])
    assert np.all(cross >= -1e-12)
    assert np.isclose(poly[:, 1].max(), 0.0095, atol=1e-12)  # the flat edge stays where it is


def test_a_disk_on_the_fixed_jaw_is_met_at_twice_its_angular_radius():
    """A disk of radius r resting on the closed face at distance d from the hinge: the closing jaw
    meets it when the wedge is 2 atan(r / d) open (the jaw tangent to it from the hinge)."""
    disk = parse_object_spec("cylinder:radius=0.02,height=0.1").footprint()
    hold = (0.0, 0.0, 0.0, 0.6)
    for d in (0.03, 0.05, 0.08):
        assert jaw_hold_angle((d, 0.02, 0.0), disk, hold) == pytest.approx(2 * math.atan(0.02 / d), abs=1e-12)
    box = parse_object_spec("box:x=0.04,y=0.02,z=0.1").footprint()
    # A box flat on the face: its far top corner is what the jaw meets.
    assert jaw_hold_angle((0.05, 0.01, 0.0), box, hold) == pytest.approx(math.atan2(0.02, 0.03), abs=1e-12)


def test_the_compiled_hold_is_the_reference_hold():
    rng = np.random.default_rng(2)
    hold = np.array([-0.033, 0.0, -0.009, 0.58])
    for spec in ("box:x=0.039,y=0.058,z=0.1", "cylinder:radius=0.02,height=0.1"):
        fp = parse_object_spec(spec).footprint()
        verts = np.zeros((1, 2)) if fp.is_round else fp.vertex_array
        for _ in range(50):
            x, y, th = rng.uniform(0.0, 0.06), rng.uniform(-0.01, 0.05), rng.uniform(-math.pi, math.pi)
            assert hold_angle(x, y, th, verts, fp.radius if fp.is_round else 0.0, hold) == pytest.approx(jaw_hold_angle((x, y, th), fp, hold), abs=1e-12)


def test_the_jaws_compiled_region_equals_the_scalar_reference(z1):
    """Capture with the hold for a block the Z1 can hold: the compiled kernel node for node as the
    reference, never capturing where the reference does not."""
    obj = parse_object_spec("box:x=0.03,y=0.02,z=0.08")
    grid = GridOptions(dy=0.004, dtheta=math.radians(15.0))
    a = z1.config.hand.apertures[1]
    ref = compute_capture_region(obj, a, grid=grid, hand=z1.hand, workers=2, integrator="scalar")
    new = compute_capture_region(obj, a, grid=grid, hand=z1.hand, workers=2)
    assert not (new.valid & ~ref.valid).any()
    assert np.array_equal(new.valid, ref.valid)
    both = new.valid & ref.valid
    np.testing.assert_allclose(new.b[both], ref.b[both], rtol=0, atol=1e-9)
    # The hold removes captures: the same region without it captures more.

    free = compute_capture_region(obj, a, grid=grid, hand=_without_hold(z1.hand), workers=2)
    assert free.valid.sum() > new.valid.sum()
    assert not (new.valid & ~free.valid).any()


class _without_hold:
    """The hand with its hold check off (everything else as it is)."""

    def __init__(self, hand):
        self._hand = hand
        self.hold = ()

    def __getattr__(self, name):
        return getattr(self._hand, name)

    def planar(self, aperture):
        import dataclasses

        return dataclasses.replace(self._hand.planar(aperture), hold=())
