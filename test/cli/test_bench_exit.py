"""A benchmark that misses a target exits 1, and a comparison library that is missing is MISSED, not silence."""

import pytest

import pushgrasp_ros.bench.robot as bench_robot
from pushgrasp_ros.cli.main import main


@pytest.fixture
def no_roboplan(monkeypatch):
    monkeypatch.setattr(bench_robot, "_roboplan_runs", lambda *a, **k: None)  # as where roboplan fails to import


def test_bench_robot_without_roboplan_prints_its_comparisons_missed_and_exits_1(no_roboplan, capsys):
    assert main(["bench", "robot", "--problems", "3"]) == 1
    text = capsys.readouterr().out
    assert "not installed (pip install roboplan): its comparisons are MISSED" in text
    missed = [line for line in text.splitlines() if line.strip().startswith("MISSED:")]
    assert len([line for line in missed if "(roboplan not installed)" in line]) == 3, text


def test_bench_robot_with_the_comparison_skipped_says_so(no_roboplan, capsys):
    """--no-roboplan asks for no comparison: nothing is missed for it, and the output says what was not checked."""
    out = bench_robot.run_robot_bench(problems=3, compare_roboplan=False)
    text = capsys.readouterr().out
    assert "not checked (--no-roboplan)" in text and "roboplan" not in text.split("targets:")[1].split("not checked")[0]
    assert out["met"] == all(line.strip().startswith("met:") for line in text.split("targets:")[1].splitlines()[1:] if line.strip().startswith(("met:", "MISSED:")))
