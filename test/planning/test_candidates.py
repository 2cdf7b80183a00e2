"""The candidate search's list: best first, in the order the planner has always read it."""

import numpy as np
import pytest

from pushgrasp_ros.planning.candidates import Candidate, CandidateList, millimetres


def _python_order(cols) -> list[Candidate]:
    cands = [Candidate(float(v), int(a), float(o), float(b), float(d), bool(s)) for v, a, o, b, d, s in zip(*cols, strict=True)]
    return sorted(cands, key=lambda k: (not k.static, round(k.distance, 3), k.a_idx, abs(k.offset)))


def test_candidates_come_in_pythons_sorted_order_with_ties_kept_as_found():
    rng = np.random.default_rng(4)
    n = 3000
    # Few distinct keys, so that most candidates tie with others on every key but their order found.
    d = rng.choice([0.0, 0.0125, 0.0135, 0.1, 0.1005, 0.2495, 0.05], n) + rng.choice([0.0, 1e-12, 3e-4], n)
    cols = (rng.uniform(0, 6.28, n), rng.integers(0, 4, n), rng.choice([-0.05, 0.0, 0.05], n), rng.uniform(0, 0.3, n), d, rng.random(n) < 0.2)
    got = CandidateList(*cols)
    assert list(got) == _python_order(cols)
    assert len(got) == n and got[0] == list(got)[0] and got[-1] == list(got)[-1] and got[:5] == list(got)[:5]
    with pytest.raises(IndexError):
        got[n]


def test_millimetres_rounds_as_pythons_round_where_numpy_would_not():
    d = np.array([0.0125, 0.0135, 0.0005, 0.0015, 0.2495, 0.1, 0.0124999, 0.3])
    assert millimetres(d).tolist() == [round(round(float(x), 3) * 1000) for x in d]
    # numpy's rint alone rounds 12.5 to the even 12, where round(0.0125, 3) is 0.013 (0.0125 is stored a hair above).
    assert np.rint(0.0125 * 1000) == 12 and millimetres(np.array([0.0125]))[0] == 13


def test_an_empty_search_is_an_empty_list():
    empty = CandidateList(*(np.zeros(0) for _ in range(6)))
    assert len(empty) == 0 and not empty and list(empty) == [] and empty[:12] == []


def test_a_clearance_tables_flat_form_is_what_a_call_reads():
    """The compiled search reads the tables flat (``rows_of``, ``flat``); the same entries as a call,
    and a radius the table was not built for is refused by name."""
    from pushgrasp_ros.hand.barrett import planar_hand
    from pushgrasp_ros.planning.clearance import ClearanceTable, clearance_points

    table = ClearanceTable(clearance_points(planar_hand(0.2)), np.array([0.02, 0.05]))
    y = np.linspace(-0.4, 0.4, 101)
    radius = np.where(np.arange(101) % 2 == 0, 0.02, 0.05)
    front, back = table(y, radius)
    f, b, y0, n, width, dy = table.flat
    k = table.rows_of(radius)
    i = k * width + np.clip(((y - y0[k]) / dy).astype(np.int64), 0, n[k] - 2)
    np.testing.assert_array_equal(f[i], front)
    np.testing.assert_array_equal(b[i], back)
    assert np.isfinite(front).any() and np.isinf(front).any()
    with pytest.raises(ValueError, match="not built for"):
        table(y[:3], np.full(3, 0.03))
