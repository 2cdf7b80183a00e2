"""`pushgrasp bench startup` runs end to end: real processes, figures printed (no timing asserted: shared machines)."""

import pytest

from pushgrasp_ros.bench.startup import run_startup_bench


def test_startup_bench_times_a_plan_and_a_node(capsys):
    out = run_startup_bench(runs=1)
    assert len(out["plan_s"]) == 1 and len(out["node_s"]) == 1
    assert all(t > 0 for t in out["plan_s"] + out["node_s"])
    text = capsys.readouterr().out
    assert "`pushgrasp plan` (default scene)" in text and "`pushgrasp serve`, start to first answer" in text
    # Each row's verdict is its own median against its own target, and the return value agrees with them.
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]] for line in text.splitlines() if line.startswith("| `pushgrasp")}
    verdicts = []
    assert len(out["node_plan_s"]) == 1 and out["node_plan_s"][0] > out["node_s"][0]  # the first plan comes after the first answer
    named = (
        ("`pushgrasp plan` (default scene), shell to JSON", out["plan_s"]),
        ("`pushgrasp serve`, start to first answer", out["node_s"]),
        ("`pushgrasp serve`, start to first plan (default scene)", out["node_plan_s"]),
    )
    for name, figures in named:
        median, runs, target, verdict = rows[name]
        assert float(median) == pytest.approx(figures[0], abs=0.006) and runs == f"{figures[0]:.2f}"
        assert verdict == ("met" if figures[0] <= float(target) else "MISSED"), (name, median, target, verdict)
        verdicts.append(verdict == "met")
    assert out["met"] is all(verdicts)
