import numpy as np
import pytest

from pushgrasp_ros.hand.barrett import planar_hand, points_in_convex_polygon
from pushgrasp_ros.mechanics.push import Pusher, PushOptions, Stop
from pushgrasp_ros.objects import parse_object_spec


@pytest.fixture
def hand():
    return planar_hand(0.2)


def test_disk_pushed_by_palm_translates_without_turning(hand):
    pusher = Pusher(hand, parse_object_spec("bottle").footprint())
    traj = pusher.simulate(np.array([0.3, 0.0, 0.4]), 0.6, stop_when_stable=False)
    assert traj.stop is Stop.DISTANCE
    np.testing.assert_allclose(traj.poses[:, 1], 0.0, atol=1e-9)
    np.testing.assert_allclose(traj.poses[:, 2], 0.4, atol=1e-9)
    # It ends resting on the palm, at its radius from the palm face.
    assert traj.poses[-1, 0] == pytest.approx(0.034, abs=1e-4)
    assert traj.s[-1] == pytest.approx(0.6)


def test_free_object_does_not_move_in_the_world(hand):
    pusher = Pusher(hand, parse_object_spec("bottle").footprint())
    traj = pusher.simulate(np.array([0.3, 0.5, 0.0]), 0.4)
    assert traj.stop is Stop.ESCAPED
    np.testing.assert_allclose(traj.poses[-1], [-0.1, 0.5, 0.0], atol=1e-12)


def test_disk_beside_fingertip_rolls_into_the_hand(hand):
    # Inside the fingertip span but in line with the left distal link.
    pusher = Pusher(hand, parse_object_spec("bottle").footprint())
    traj = pusher.simulate(np.array([0.3, 0.08, 0.0]), 1.0)
    assert points_in_convex_polygon(traj.poses[-1:, :2], hand.captured_polygon)[0]
    assert traj.poses[-1, 1] < 0.08


def test_disk_outside_fingertip_rolls_out(hand):
    pusher = Pusher(hand, parse_object_spec("bottle").footprint())
    traj = pusher.simulate(np.array([0.3, 0.115, 0.0]), 1.0, reject_rolling_out=True)
    assert traj.stop is Stop.ROLLED_OUT
    traj = pusher.simulate(np.array([0.3, 0.115, 0.0]), 1.0)
    assert not points_in_convex_polygon(traj.poses[-1:, :2], hand.captured_polygon)[0]
    assert traj.poses[-1, 1] > 0.115


SMALL_BOX = "box:x=0.06,y=0.06,z=0.1"  # narrower than the palm


def test_box_flush_on_palm_translates(hand):
    pusher = Pusher(hand, parse_object_spec(SMALL_BOX).footprint())
    traj = pusher.simulate(np.array([0.25, 0.0, 0.0]), 0.5, stop_when_stable=False)
    np.testing.assert_allclose(traj.poses[:, 1:], 0.0, atol=1e-9)
    # Two contacts (the face's corners) on the palm face.
    assert len(pusher.model.contacts(traj.poses[-1], 1e-4)) == 2
    assert traj.poses[-1, 0] == pytest.approx(0.03, abs=2e-4)


def test_wide_box_wedges_on_the_proximal_links(hand):
    # The 0.097 m Pop-Tarts box is wider than the 0.089 m palm.
    pusher = Pusher(hand, parse_object_spec("box").footprint())
    traj = pusher.simulate(np.array([0.25, 0.0, 0.0]), 0.5)
    assert traj.stop is Stop.STABLE
    parts = {hand.capsules[i].name for i in pusher.model.contacts(traj.poses[-1], 1e-4).parts}
    assert parts == {"left_proximal", "right_proximal"}


def test_box_on_a_corner_turns_flat_against_the_palm(hand):
    pusher = Pusher(hand, parse_object_spec(SMALL_BOX).footprint())
    traj = pusher.simulate(np.array([0.25, 0.0, 0.3]), 1.0)
    assert traj.stop is Stop.STABLE
    # Flat face on the palm: yaw a multiple of 90 deg.
    yaw = np.mod(traj.poses[-1, 2], np.pi / 2)
    assert min(yaw, np.pi / 2 - yaw) < np.radians(1.0)


def test_lower_friction_rolls_in_sooner(hand):
    fp = parse_object_spec("bottle").footprint()
    pose = np.array([0.3, 0.085, 0.0])

    def entry(mu):
        traj = Pusher(hand, fp, PushOptions(mu_c=mu)).simulate(pose, 1.0)
        inside = points_in_convex_polygon(traj.poses[:, :2], hand.captured_polygon)
        return traj.s[np.argmax(inside)]

    assert entry(0.1) <= entry(0.5) <= entry(0.9)


def test_options_validate():
    with pytest.raises(ValueError, match="mu_c"):
        PushOptions(mu_c=-1)
    with pytest.raises(ValueError, match="step"):
        PushOptions(step=0.0)


@pytest.mark.parametrize("spec", ["box", "box:x=0.05,y=0.12,z=0.1", "bottle"])
def test_the_batched_gaps_are_each_poses_gap(spec):
    """``min_gaps`` (a plan's start overlap of 1000 fresh samples) is ``min_gap`` of each pose: the same
    sign everywhere, the same value to round-off; poses overlapping, touching and clear of the hand."""
    from pushgrasp_ros.hand.barrett import BarrettHandGeometry
    from pushgrasp_ros.mechanics.contacts import HandContactModel

    rng = np.random.default_rng(5)
    for a in (0.12, 0.30):
        hand = planar_hand(a, BarrettHandGeometry())
        model = HandContactModel(*hand.segments(), parse_object_spec(spec).footprint())
        poses = np.column_stack([rng.uniform(-0.05, 0.3, 400), rng.uniform(-0.2, 0.2, 400), rng.uniform(-np.pi, np.pi, 400)])
        one = np.array([model.min_gap(p) for p in poses])
        many = model.min_gaps(poses)
        assert 0.1 < np.mean(one < 0) < 0.9  # both kinds present
        np.testing.assert_allclose(many, one, rtol=0, atol=1e-12)
        assert np.array_equal(many < 0, one < 0)
