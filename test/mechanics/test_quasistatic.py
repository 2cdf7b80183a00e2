import numpy as np
import pytest

from pushgrasp_ros.mechanics.quasistatic import (
    lemke,
    limit_surface_ratio,
    solve_contacts,
    solve_single_contact,
    voting_rotation_sense,
)

PUSH = np.array([1.0, 0.0])


def test_lemke_known_solution():
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-5.0, -6.0])
    z = lemke(M, q)
    w = M @ z + q
    assert np.all(z >= -1e-12) and np.all(w >= -1e-9) and abs(z @ w) < 1e-9
    np.testing.assert_allclose(z, [4 / 3, 7 / 3])


def test_ring_pressure_ratio_equals_radius():
    t = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    ring = 0.05 * np.stack([np.cos(t), np.sin(t)], 1)
    assert limit_surface_ratio(ring) == pytest.approx(0.05)
    # Pressure concentrated nearer the centre rotates more easily: smaller c.
    assert limit_surface_ratio(0.5 * ring) == pytest.approx(0.025)


def test_push_through_centre_translates():
    sol = solve_contacts(np.array([[-0.034, 0.0]]), np.array([[1.0, 0.0]]), 0.034, 0.5, PUSH)
    np.testing.assert_allclose(sol.twist, [1.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("offset, sense", [(0.03, -1), (-0.03, 1)])
def test_voting_theorem_sign_off_centre_push(offset, sense):
    # A finger pushes a flat face at x = -0.05 off the centre line.
    r = np.array([-0.05, offset])
    n = np.array([1.0, 0.0])
    assert voting_rotation_sense(r, n, 0.5, PUSH) == sense
    sol = solve_single_contact(r, n, 0.06, 0.5, PUSH)
    assert np.sign(sol.twist[2]) == sense


def test_voting_theorem_cone_edges_outvote_push():
    # Both cone edges pass on the same side of the centre: they decide.
    r = np.array([-0.05, 0.04])
    n = np.array([np.cos(0.5), -np.sin(0.5)])
    edges = voting_rotation_sense(r, n, 0.1, PUSH)
    sol = solve_single_contact(r, n, 0.06, 0.1, PUSH)
    assert edges != 0 and np.sign(sol.twist[2]) == edges


def test_single_contact_closed_form_matches_lcp():
    rng = np.random.default_rng(1)
    for _ in range(300):
        a = rng.uniform(-1.2, 1.2)
        n = np.array([np.cos(a), np.sin(a)])
        r = -0.05 * n + rng.uniform(-0.04, 0.04) * np.array([-n[1], n[0]])
        c, mu, g = rng.uniform(0.02, 0.08), rng.uniform(0, 1.2), rng.uniform(-0.3, 0.5)
        lcp = solve_contacts(r[None], n[None], c, mu, PUSH, np.array([g]))
        closed = solve_single_contact(r, n, c, mu, PUSH, g)
        np.testing.assert_allclose(closed.twist, lcp.twist, atol=1e-8)


def test_two_contacts_flat_face_translates():
    r = np.array([[-0.05, 0.03], [-0.05, -0.03]])
    n = np.array([[1.0, 0.0], [1.0, 0.0]])
    sol = solve_contacts(r, n, 0.06, 0.5, PUSH)
    np.testing.assert_allclose(sol.twist, [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(sol.normal_force.sum(), 1.0)


def test_disk_wedged_between_two_fingers_moves_with_hand():
    # Two inward-facing finger contacts, like a V: the disk is carried along.
    n1 = np.array([np.cos(0.7), -np.sin(0.7)])
    n2 = np.array([np.cos(0.7), np.sin(0.7)])
    r = -0.034 * np.stack([n1, n2])
    sol = solve_contacts(r, np.stack([n1, n2]), 0.034, 0.5, PUSH)
    np.testing.assert_allclose(sol.twist, [1.0, 0.0, 0.0], atol=1e-9)
    assert not sol.sliding.any()
