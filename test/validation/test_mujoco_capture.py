import numpy as np
import pytest

from pushgrasp_ros.validation.mujoco_capture import MujocoPushScene, ValidationOptions, validate


def test_mujoco_scene_agrees_on_clear_cases(bottle_region):
    r = bottle_region
    scene = MujocoPushScene(r.object, r.planar_hand, "rim", r.mu_c, ValidationOptions())
    assert scene.captured(np.array([0.3, 0.0, 0.0]), 0.3)  # straight into the palm
    assert scene.captured(np.array([0.3, 0.07, 0.0]), 0.5)  # rolls in off the finger
    assert not scene.captured(np.array([0.3, 0.125, 0.0]), 0.5)  # rolls out
    final, upright = scene.push(np.array([0.3, 0.3, 0.0]), 0.2)  # never touched
    assert upright and np.allclose(final[:2], [0.1, 0.3], atol=1e-3)


def test_no_false_positives_small_run(bottle_region):
    doc = validate(bottle_region, ValidationOptions(trials=16, pressures=("rim", "centre"), mu_values=(0.1, 0.5), seed=3, workers=2))
    assert doc["false_positives"] == 0
    assert doc["trials_per_combination"] == 16
    assert all(c["predicted_captured"] == 8 for c in doc["combinations"])


def test_friction_above_the_bound_is_refused(bottle_region):
    with pytest.raises(ValueError, match="exceeds the friction bound"):
        validate(bottle_region, ValidationOptions(trials=4, mu_values=(0.9,)))


def test_empty_region_is_refused_with_the_reason(tmp_path):
    from pushgrasp_ros.capture.cache import get_capture_region
    from pushgrasp_ros.capture.region import GridOptions
    from pushgrasp_ros.objects import parse_object_spec

    region, _ = get_capture_region(parse_object_spec("bottle"), 0.30, grid=GridOptions(dy=0.01), cache_dir=tmp_path, workers=1)
    assert not region.valid.any()  # fully open: the hand polygon is shallower than the bottle's radius
    with pytest.raises(ValueError, match="capture region .* is empty"):
        validate(region, ValidationOptions(trials=4))


def test_execution_bench_runs_plans_in_mujoco(tmp_path):
    from pushgrasp_ros.bench.execution import run_execution_bench

    out = run_execution_bench(scenes_per_cell=1, trials=6, sigmas=("sigma2",), clutters=("none",), out=str(tmp_path))
    (row,) = out["rows"]
    assert row["status"] == "success" and row["trials"] == 6  # a lone bottle at 5 mm always gets a plan
    s = out["summary"]["sigma2"]
    # The plan's regions are conservative: every true pose drawn from the plan's own distribution is captured.
    assert s["plans"] == 1 and s["trials"] == 6 and s["captured"] == 6
    assert s["rate"] == 1.0 and s["worst_plan"] == 1.0 and out["met"] is True
    assert "| sigma2 | 1 | 6 | 6 | 1.000 |" in (tmp_path / "execution.md").read_text()
    assert (tmp_path / "execution_runs.csv").read_text().count("\n") == 2
    with pytest.raises(ValueError, match="unknown uncertainty level"):
        run_execution_bench(sigmas=("sigma9",))


@pytest.mark.parametrize("lead_in, captured", [(0.0, 0), (0.10, 4)])
def test_execution_starts_at_the_approachs_lead_in(lead_in, captured):
    """A goal that overlaps the hand at the push start is pushed from the lead-in, not counted lost."""
    from pushgrasp_ros.hand.barrett import BarrettHandGeometry
    from pushgrasp_ros.objects import parse_object_spec
    from pushgrasp_ros.planning.planner import Outcome, PlannerKind, PlanResult, PushGrasp
    from pushgrasp_ros.scene import parse_scene
    from pushgrasp_ros.validation.mujoco_capture import validate_plan

    scene = parse_scene({"objects": [{"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.52, 0.0, 0.0]}]})
    push = PushGrasp((1.0, 0.0), 0.05, 0.20, 0.0, [0.5, 0.0, 0.8, 0.0, 0.0, 0.0, 1.0], [0.55, 0.0, 0.8, 0.0, 0.0, 0.0, 1.0], lead_in=lead_in)
    plan = PlanResult(Outcome.SUCCESS, "", PlannerKind.PUSHGRASP, 0.0, push=push, capture_estimate=1.0)
    doc = validate_plan(plan, scene.object("bottle"), parse_object_spec("bottle"), BarrettHandGeometry(), 0.5, trials=4, workers=1)
    assert doc["captured"] == captured and doc["push"]["lead_in"] == lead_in
