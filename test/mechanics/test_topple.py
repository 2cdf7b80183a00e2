"""Toppling: which pushes tip an upright object over (pushgrasp_ros/mechanics/topple.py)."""

import numpy as np
import pytest

from pushgrasp_ros.mechanics.topple import (
    PusherPart,
    first_contact,
    first_contact_heights,
    first_contact_paired,
    hand_front,
    push_heights,
    tips,
    toppling_lines,
)


def rect(x0, x1, y0, y1):
    return np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], dtype=float)


#: A palm 1 cm above the table across y in [-4, 4] cm, and one finger 5 cm above it, 5 cm ahead of
#: the palm at y in [4, 6] cm: the Panda's layout, in round numbers.
PALM = PusherPart(rect(-0.05, 0.0, -0.04, 0.04), bottom=0.01, top=0.09)
FINGER = PusherPart(rect(-0.01, 0.05, 0.04, 0.06), bottom=0.05, top=0.07)
BOX = np.array([(-0.02, -0.03), (0.02, -0.03), (0.02, 0.03), (-0.02, 0.03)])  # 4 x 6 cm, half-width 2 cm


def test_a_push_tips_where_friction_times_height_passes_the_half_width():
    # mu_s h > a: the centre of pressure leaves the footprint.  0.6 * 0.046 = 0.0276 > 0.0195.
    assert tips(0.0195, 0.046, 0.6)
    assert not tips(0.0195, 0.046, 0.4)  # 0.0184
    assert not tips(0.0195, 0.046, 0.0)  # the paper's planar world: nothing tips
    assert not tips(0.0195, np.nan, 0.6)  # never met


def test_stacked_parts_push_at_the_lowest_and_parts_above_the_object_do_not_count():
    upper = PusherPart(FINGER.polygon, bottom=0.08, top=0.10)
    lower = PusherPart(FINGER.polygon, bottom=0.02, top=0.04)
    ys = np.array([0.05])
    assert hand_front([upper, lower], 0.2, ys)[1][0] == pytest.approx(0.02)
    assert hand_front([upper], 0.2, ys)[1][0] == pytest.approx(0.08)
    front, _ = hand_front([upper], 0.07, ys)  # the object is 7 cm tall: that finger passes over it
    assert front[0] == -np.inf
    assert push_heights([PALM, FINGER], 0.2) == pytest.approx((0.01, 0.05))
    assert push_heights([PALM, FINGER], 0.04) == pytest.approx((0.01, 0.01))


def test_a_round_finger_pushes_from_about_its_axis_a_flat_face_from_its_lower_edge():
    # A finger lying across the push (along y), radius 1 cm, axis 5.5 cm up: its front at each
    # lateral line is its side at the axis' height, not its lowest edge (4.5 cm).
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    y = np.linspace(0.04, 0.06, 21)
    surface = np.array([(0.05 + 0.01 * np.cos(a), v, 0.055 + 0.01 * np.sin(a)) for a in t for v in y])
    finger = PusherPart(rect(0.04, 0.06, 0.04, 0.06), bottom=0.045, top=0.065, surface=surface)
    h = hand_front([finger], 0.2, np.array([0.05]))[1][0]
    assert 0.0505 <= h <= 0.055
    flat = PusherPart(FINGER.polygon, bottom=0.05, top=0.07, surface=np.array([(0.05, 0.05, z) for z in np.linspace(0.05, 0.07, 11)]))
    assert hand_front([flat], 0.2, np.array([0.05]))[1][0] == pytest.approx(0.05)


def test_the_first_part_met_decides():
    front, height = hand_front([PALM, FINGER], 0.11, np.array([0.0, 0.05]))
    assert front.tolist() == [0.0, 0.05] and height.tolist() == [0.01, 0.05]
    # Objects' backs on those two lines, relative to a common x: over the palm alone; flat across
    # both (the finger, 5 cm ahead, meets it first); 6 cm further back over the finger's line.
    back = np.array([[0.2, np.inf], [0.2, 0.2], [0.2, 0.26]])
    assert first_contact_heights(front, height, back).tolist() == [0.01, 0.05, 0.01]
    assert np.isnan(first_contact_heights(front, height, np.full((1, 2), np.inf)))[0]


def test_toppling_lines_of_a_box_and_a_cylinder():
    ys = np.array([0.0, 0.03, 0.06, 0.12])
    thetas = np.array([0.0, np.pi / 2])
    lines = toppling_lines([PALM, FINGER], BOX, 0.11, ys, thetas, 0.6)
    # Centred, it meets the palm (1 cm: 0.006 < 0.02).  At 3 and 6 cm it overlaps the finger's lane
    # and meets the finger first (0.03 > 0.02), at either yaw.  At 12 cm it meets nothing.
    assert lines.tolist() == [[False, True, True, False], [False, True, True, False]]
    # At 1.5 cm: at yaw 0 its 3 cm half-length across the push reaches the finger's lane (4 cm);
    # turned 90 deg, its 2 cm half-width does not.
    assert toppling_lines([PALM, FINGER], BOX, 0.11, np.array([0.015]), thetas, 0.6).tolist() == [[True], [False]]
    # A cylinder of radius 3.4 cm: 0.6 * 0.05 = 0.03 < 0.034, nothing tips it.
    assert not toppling_lines([PALM, FINGER], 0.034, 0.18, ys, np.zeros(1), 0.6).any()
    # A lower table friction: nothing tips the box either (0.3 * 0.05 = 0.015 < 0.02).
    assert not toppling_lines([PALM, FINGER], BOX, 0.11, ys, thetas, 0.3).any()
    # A box shorter than the finger's lowest edge passes under it: only the palm meets it.
    assert not toppling_lines([PALM, FINGER], BOX, 0.045, ys, thetas, 0.6).any()


def test_the_first_contact_of_paired_lines_is_the_grids_diagonal():
    """Each (lateral position, yaw) pair alone: the same heights as the grid of every position at every yaw, on its diagonal."""
    ys = np.array([0.0, 0.015, 0.03, 0.06, 0.12])
    thetas = np.array([0.0, np.pi / 2, 0.4, -1.0, 2.0])
    for footprint in (BOX, 0.034):
        grid = first_contact([PALM, FINGER], footprint, 0.11, ys, thetas)
        np.testing.assert_array_equal(first_contact_paired([PALM, FINGER], footprint, 0.11, ys, thetas), np.diag(grid))
    # The box centred meets the palm (1 cm up), at 1.5 cm unturned the finger (5 cm), at 12 cm nothing.
    h = first_contact_paired([PALM, FINGER], BOX, 0.11, ys[[0, 1, 4]], thetas[[0, 0, 0]])
    assert h[:2].tolist() == [0.01, 0.05] and np.isnan(h[2])


def _dense_profile(part, below):
    """A part's profile as defined: every (lane, surface point) pair tested (the reference for the
    per-lane reductions of :meth:`PusherPart._compute_profile`)."""
    from pushgrasp_ros.mechanics.topple import BIN, FRONT, x_range_at

    y = part.polygon[:, 1]
    y0 = float(np.floor(y.min() / BIN) * BIN)
    grid = y0 + BIN * np.arange(int(np.ceil((y.max() - y0) / BIN)) + 1)
    fx = x_range_at(part.polygon, grid)[1]
    sx, sy, sz = part.surface[part.surface[:, 2] < below].T
    lane = np.abs(sy[None, :] - grid[:, None]) <= BIN
    if not len(sx):  # nothing of it below the object's top has surface points: its section's front, its bottom
        return y0, fx, np.full(grid.shape, max(part.bottom, 0.0))
    if part.top > below:
        fx = np.where(lane.any(axis=1), np.max(np.where(lane, sx[None, :], -np.inf), axis=1), fx)
    near = lane & (sx[None, :] >= fx[:, None] - FRONT)
    fh = np.where(near.any(axis=1), np.min(np.where(near, sz[None, :], np.inf), axis=1), part.bottom)
    return y0, fx, np.maximum(fh, 0.0)


def test_a_parts_profile_is_the_dense_definitions_on_the_robots_hands():
    """Every hand part of the three robots, at every search aperture and several object heights:
    the profile equals the all-pairs definition exactly (points on lane edges included)."""
    from pushgrasp_ros.robot.config import load_robot_config, robot_config_path
    from pushgrasp_ros.robot.model import RobotModel

    checked = 0
    for name in ("wam_barrett", "panda", "z1"):
        robot = RobotModel(load_robot_config(robot_config_path(name)))
        for aperture in robot.config.hand.apertures[::2]:
            for part in robot.pusher_parts(aperture):
                for below in (0.06, 0.1, 0.2, np.inf):
                    got, want = part._compute_profile(below), _dense_profile(part, below)
                    assert got[0] == want[0]
                    np.testing.assert_array_equal(got[1], want[1])
                    np.testing.assert_array_equal(got[2], want[2])
                    checked += 1
    assert checked > 150
