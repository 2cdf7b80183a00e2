"""`pushgrasp bench startup` runs end to end: real processes, figures printed (no timing asserted: shared machines)."""

from pushgrasp_ros.bench.startup import run_startup_bench


def test_startup_bench_times_a_plan_and_a_node(capsys):
    out = run_startup_bench(runs=1)
    assert len(out["plan_s"]) == 1 and len(out["node_s"]) == 1
    assert all(t > 0 for t in out["plan_s"] + out["node_s"])
    text = capsys.readouterr().out
    assert "`pushgrasp plan` (default scene)" in text and "`pushgrasp serve`, start to first answer" in text
    assert ("met" in text) or ("MISSED" in text)
