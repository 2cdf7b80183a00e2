import math

import numpy as np
import pytest

from pushgrasp_ros.hand.barrett import BarrettHandGeometry, planar_hand, points_in_convex_polygon


def test_published_apertures():
    g = BarrettHandGeometry()
    assert 0.30 <= g.aperture_from_q2(0.0) <= 0.33
    assert 0.16 <= g.aperture_from_q2(math.radians(45)) <= 0.18
    assert g.aperture_from_q2(math.radians(90)) < 0.035


@pytest.mark.parametrize("a", [0.05, 0.12, 0.2, 0.3])
def test_aperture_round_trip(a):
    g = BarrettHandGeometry()
    q2 = g.q2_from_aperture(a)
    assert g.aperture_from_q2(q2) == pytest.approx(a, abs=1e-9)
    joints = g.finger_joints(a)
    assert joints["distal"] == pytest.approx(q2 / 3.0)


def test_aperture_out_of_range_names_the_range():
    with pytest.raises(ValueError, match="outside the BarrettHand's range"):
        BarrettHandGeometry().q2_from_aperture(0.5)
    with pytest.raises(ValueError):
        BarrettHandGeometry().q2_from_aperture(float("nan"))


def test_planar_hand_is_mirror_symmetric_and_polygon_convex():
    h = planar_hand(0.2)
    names = [c.name for c in h.capsules]
    assert names == ["palm", "left_proximal", "left_distal", "right_proximal", "right_distal"]
    left = {c.name[5:]: c for c in h.capsules if c.name.startswith("left")}
    right = {c.name[6:]: c for c in h.capsules if c.name.startswith("right")}
    for k in left:
        assert left[k].p1[0] == pytest.approx(right[k].p1[0])
        assert left[k].p1[1] == pytest.approx(-right[k].p1[1])
    # Fingertip segment spans the aperture.
    tips = [c.p1 for c in h.capsules if c.name.endswith("distal")]
    assert abs(tips[0][1] - tips[1][1]) == pytest.approx(0.2)
    poly = h.captured_polygon
    e = np.roll(poly, -1, axis=0) - poly
    cross = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    assert np.all(cross >= -1e-12)
    assert points_in_convex_polygon(np.array([[0.04, 0.0]]), poly)[0]
    assert not points_in_convex_polygon(np.array([[0.2, 0.0]]), poly)[0]


def test_the_aperture_inversion_is_brents_method_to_the_last_bit():
    """The hands' root finder takes scipy's brentq steps exactly (it replaced it to keep scipy.optimize out of start-up)."""
    import numpy as np
    from scipy.optimize import brentq

    from pushgrasp_ros.hand import bracketed_root

    g = BarrettHandGeometry()
    for a in np.linspace(g.min_aperture, g.max_aperture, 101)[:-1]:
        f = lambda q, a=a: g.aperture_from_q2(q) - a  # noqa: E731
        assert g.q2_from_aperture(a) == brentq(f, 0.0, g.q2_max_aperture, xtol=1e-12)
    rng = np.random.default_rng(0)
    for _ in range(300):
        c = rng.normal(size=4)
        f = lambda x, c=c: c[0] * x**3 + c[1] * x + c[2] * np.sin(3 * x) + c[3]  # noqa: E731
        if np.sign(f(-3.0)) != np.sign(f(3.0)):
            assert bracketed_root(f, -3.0, 3.0, xtol=1e-13) == brentq(f, -3.0, 3.0, xtol=1e-13)
    with pytest.raises(ValueError, match="no sign change"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0)
