"""Benchmarks on Ray: a local Ray with 2 CPUs gives the serial run's rows; failed tasks are retried once, then named."""

import os
from pathlib import Path

import pytest

from pushgrasp_ros.bench.scale import Task, TasksFailed, run_tasks
from pushgrasp_ros.bench.table1 import run_table1

ray = pytest.importorskip("ray")


@pytest.fixture(scope="module")
def local_ray():
    # The workers import this module's helpers by name: its folder on their path.
    path = os.pathsep.join(p for p in (str(Path(__file__).parent), os.environ.get("PYTHONPATH")) if p)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": {"PYTHONPATH": path}})
    yield
    ray.shutdown()


def flaky(marker: str, value: int) -> int:
    """Fails the first time it runs (the marker file does not exist yet), then returns ``value``."""
    p = Path(marker)
    if not p.exists():
        p.write_text("failed once")
        raise RuntimeError("first attempt fails")
    return value


def broken(scene: int) -> None:
    raise ValueError(f"scene {scene} cannot be planned")


def _without_times(rows):
    return [{k: v for k, v in r.items() if k != "time_s" and not k.startswith("t_")} for r in rows]


def test_table1_on_ray_gives_the_serial_rows(local_ray, tmp_path):
    serial = run_table1(scenes_per_cell=1, seed=3, obstacles="both")
    on_ray = run_table1(scenes_per_cell=1, seed=3, obstacles="both", ray="local", out=str(tmp_path))
    assert len(on_ray["rows"]) == len(serial["rows"]) == 2 * 3 * 4 * 2
    assert _without_times(on_ray["rows"]) == _without_times(serial["rows"])
    assert on_ray["met"] == serial["met"]
    assert (tmp_path / "table1_runs.csv").read_text().count("\n") == len(serial["rows"]) + 1
    with pytest.raises(ValueError, match="by robot name"):
        run_table1(scenes_per_cell=1, ray="local", on_result=lambda s, r: None)


@pytest.mark.parametrize("where", [None, "local"])
def test_a_failed_task_is_retried_once_then_named_never_dropped(local_ray, tmp_path, where):
    tasks = [
        Task("scene 0 seed 1", f"{__name__}:flaky", (str(tmp_path / f"m0-{where}"), 10)),
        Task("scene 1 seed 1", f"{__name__}:broken", (1,)),
        Task("scene 2 seed 1", f"{__name__}:flaky", (str(tmp_path / f"m2-{where}"), 12)),
    ]
    with pytest.raises(TasksFailed) as info:
        run_tasks(tasks, ray=where)
    assert info.value.failures == [("scene 1 seed 1", "ValueError: scene 1 cannot be planned")]
    assert info.value.results == [10, None, 12]  # the flaky ones succeeded on their retry
    assert "scene 1 seed 1: ValueError: scene 1 cannot be planned" in str(info.value)


def test_the_execution_bench_on_ray_gives_the_serial_rows(local_ray):
    from pushgrasp_ros.bench.execution import run_execution_bench

    kw = dict(scenes_per_cell=2, trials=4, sigmas=("sigma2",), clutters=("none", "medium"))
    serial, on_ray = run_execution_bench(**kw), run_execution_bench(**kw, ray="local")
    assert on_ray["rows"] == serial["rows"] and len(serial["rows"]) == 4
    assert on_ray["summary"] == serial["summary"] and on_ray["met"] == serial["met"]


def test_cache_warm_on_ray_caches_every_region_here(local_ray, tmp_path):
    import json

    from pushgrasp_ros.cli.main import main

    args = ["cache", "warm", "--object", "juice_bottle", "--cache-dir", str(tmp_path / "cache")]
    assert main([*args, "--ray", "--json", str(tmp_path / "ray.json")]) == 0
    doc = json.loads((tmp_path / "ray.json").read_text())
    assert doc["regions"] == doc["computed"] == len(list((tmp_path / "cache").glob("capture-*.npz"))) > 0
    assert main([*args, "--json", str(tmp_path / "here.json")]) == 0  # the serial warm-up finds them all
    here = json.loads((tmp_path / "here.json").read_text())
    assert here["loaded"] == doc["regions"] and [d["capturable_lines"] for d in here["details"]] == [d["capturable_lines"] for d in doc["details"]]
