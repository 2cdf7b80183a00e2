"""Benchmark tasks run here one after another, or spread over Ray (``--ray [ADDRESS]``).

A benchmark cuts its work into :class:`Task` s (a Table I layout, an object's regions) whose
function is importable by name, and :func:`run_tasks` returns their results in the tasks'
order, whichever way they ran:

- ``ray=None``: here, in order, in this process (nothing imports Ray);
- ``ray="local"``: a Ray started on this machine with ``cpus`` workers (default: every core);
- ``ray="ADDRESS"``: the Ray cluster there (``ray start --head`` on one machine, ``ray start
  --address ...`` on the others; every machine needs this package installed, as its workers
  import the tasks' functions).

Each task runs in a Ray worker process that keeps its planner between tasks (:func:`planner_for`
builds one per robot per process).  OMPL is seeded before every approach from the plan's seed
(:func:`~pushgrasp_ros.robot.motion.seed_ompl`), so a task plans the serial run's approach paths
too (``test_scale.py`` compares a Ray Table I with the serial one row for row).

A task that raises is retried once; one that fails again is reported with its key (scene and
seed) in :class:`TasksFailed`, after every other task has finished: none is dropped.
"""

from __future__ import annotations

import importlib
import os
import sys
from dataclasses import dataclass, field

from tqdm import tqdm


@dataclass(frozen=True)
class Task:
    """``fn``: ``"module:function"``, called as ``fn(*args)``; ``key``: what it is, for progress and failures."""

    key: str
    fn: str
    args: tuple = field(default_factory=tuple)


class TasksFailed(RuntimeError):
    """Tasks that failed twice: ``failures`` is [(key, error text)]; ``results`` holds every task's
    result in order (``None`` where it failed)."""

    def __init__(self, failures: list[tuple[str, str]], results: list):
        self.failures, self.results = failures, results
        lines = "\n".join(f"  {key}: {err}" for key, err in failures)
        super().__init__(f"{len(failures)} task(s) failed twice (each retried once):\n{lines}")


def call(fn: str, args: tuple):
    """Run one task's function (in this process, or in a Ray worker)."""
    module, name = fn.split(":")
    return getattr(importlib.import_module(module), name)(*args)


_PLANNERS: dict = {}


def planner_for(robot: str | None):
    """This process's planner for ``robot`` (``None``: the WAM), built once and kept for later tasks."""
    if robot not in _PLANNERS:
        from pushgrasp_ros.planning.factory import build_planner

        _PLANNERS[robot] = build_planner(robot=robot) if robot else build_planner()
    return _PLANNERS[robot]


def run_tasks(tasks: list[Task], ray: str | None = None, cpus: int | None = None, desc: str = "tasks") -> list:
    """Every task's result, in the tasks' order; raises :class:`TasksFailed` naming those that failed twice."""
    bar = tqdm(total=len(tasks), desc=desc, unit="task", file=sys.stderr)
    with bar:
        return _here(tasks, bar) if ray is None else _on_ray(tasks, ray, cpus, bar)


def _here(tasks: list[Task], bar) -> list:
    results: list = []
    failures: list[tuple[str, str]] = []
    for task in tasks:
        out = None
        for attempt in (1, 2):  # one retry, as on Ray
            try:
                out = call(task.fn, task.args)
                break
            except Exception as exc:  # noqa: BLE001 - reported with its task, never dropped
                if attempt == 2:
                    failures.append((task.key, _cause(exc)))
        results.append(out)
        bar.update(1)
    if failures:
        raise TasksFailed(failures, results)
    return results


class RayUnavailable(RuntimeError):
    """Ray is not installed, or the cluster named cannot be reached."""


def ray_init(ray: str, cpus: int | None = None):
    """Connect to (``ADDRESS``) or start (``"local"``) Ray; returns the ray module."""
    try:
        import ray as ray_mod
    except ImportError as exc:
        raise RayUnavailable("--ray needs Ray installed (pip install ray)") from exc
    if not ray_mod.is_initialized():
        try:
            if ray == "local":  # its workers run this interpreter, with this package installed
                ray_mod.init(num_cpus=cpus or os.cpu_count(), include_dashboard=False, log_to_driver=False)
            else:
                ray_mod.init(address=ray, log_to_driver=False)
        except Exception as exc:  # noqa: BLE001 - Ray raises several kinds here; each is named
            where = "a local Ray" if ray == "local" else f"the Ray cluster at {ray}"
            raise RayUnavailable(f"--ray: could not start or reach {where}: {type(exc).__name__}: {exc}") from exc
    return ray_mod


def _on_ray(tasks: list[Task], ray: str, cpus: int | None, bar) -> list:
    ray_mod = ray_init(ray, cpus)
    remote = ray_mod.remote(num_cpus=1, max_retries=1, retry_exceptions=True)(call)
    refs = [remote.remote(t.fn, t.args) for t in tasks]
    index = {ref: k for k, ref in enumerate(refs)}
    results: list = [None] * len(tasks)
    failures: list[tuple[str, str]] = []
    pending = list(refs)
    while pending:
        done, pending = ray_mod.wait(pending, num_returns=1)
        for ref in done:
            k = index[ref]
            try:
                results[k] = ray_mod.get(ref)
            except Exception as exc:  # noqa: BLE001 - reported with its task, never dropped
                failures.append((tasks[k].key, _cause(exc)))
            bar.update(1)
    if failures:
        failures.sort(key=lambda f: [t.key for t in tasks].index(f[0]))
        raise TasksFailed(failures, results)
    return results


def _cause(exc: BaseException) -> str:
    """The task's own error where Ray wraps it (``RayTaskError``), else the error itself."""
    cause = getattr(exc, "cause", None)
    err = cause if isinstance(cause, BaseException) else exc
    return f"{type(err).__name__}: {str(err).strip().splitlines()[-1] if str(err).strip() else ''}"
