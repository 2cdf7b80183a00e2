"""``pushgrasp bench execution``: push-grasp plans of the Table I scenes executed in MuJoCo.

The issue's target: at sigma2-sigma3 at least 95 % of the executed pushes
capture the goal.  Each scene of :func:`pushgrasp_ros.bench.table1.make_scene`
is planned by the push-grasp planner; each plan is executed on ``trials``
true goal poses drawn independently of the planner's samples, with a random
pressure distribution and finger friction per trial
(:func:`pushgrasp_ros.validation.mujoco_capture.validate_plan`).
"""

from __future__ import annotations

import statistics
import sys

import numpy as np
from tqdm import tqdm

from pushgrasp_ros.bench.report import write_report
from pushgrasp_ros.bench.table1 import CLUTTER, SIGMAS, make_scene, with_sigma
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.planner import Planner, PlannerKind
from pushgrasp_ros.scene import parse_scene

#: Executed capture rate the issue asks for at sigma2-sigma3.
TARGET_RATE = 0.95


def run_execution_bench(
    scenes_per_cell: int = 4,
    trials: int = 40,
    seed: int = 0,
    sigmas: tuple[str, ...] = ("sigma2", "sigma3"),
    clutters: tuple[str, ...] = CLUTTER,
    obstacles_uncertain: bool = True,
    out: str | None = None,
    planner: Planner | None = None,
    ray: str | None = None,
    cpus: int | None = None,
) -> dict:
    """Plan every scene at every level, execute each plan ``trials`` times; print and return the rates.

    ``ray``: ``None`` here; ``"local"`` or a cluster's address: one Ray task per scene
    (:mod:`pushgrasp_ros.bench.scale`), ``cpus`` workers for a local Ray.

    Returns ``{"rows": [one per plan], "summary": {sigma: {...}}, "table": markdown, "met": bool}``
    (``met``: every level at or above :data:`TARGET_RATE`).
    """
    for s in sigmas:
        if s not in SIGMAS:
            raise ValueError(f"unknown uncertainty level {s!r}; one of {sorted(SIGMAS)}")
    for c in clutters:
        if c not in CLUTTER:
            raise ValueError(f"unknown clutter level {c!r}; one of {list(CLUTTER)}")
    if scenes_per_cell < 1 or trials < 1:
        raise ValueError("scenes_per_cell and trials must be >= 1")
    rng = np.random.default_rng(seed)
    layouts = {c: [make_scene(c, rng) for _ in range(scenes_per_cell)] for c in CLUTTER}
    work = [(sigma, clutter, i, layout) for sigma in sigmas for clutter in clutters for i, layout in enumerate(layouts[clutter])]
    if ray is None:
        planner = planner or build_planner()
        planner.seed_library()
        rows = [scene_row(planner, layout, sigma, clutter, i, obstacles_uncertain, trials, seed) for sigma, clutter, i, layout in tqdm(work, desc="execution", unit="plan", file=sys.stderr)]
    else:
        if planner is not None:
            raise ValueError("--ray: the workers build their planners (the WAM's), pass no planner")
        from pushgrasp_ros.bench.scale import Task, run_tasks

        tasks = [Task(f"execution seed {seed} {sigma} {clutter} scene {i}", f"{__name__}:scene_task", (layout, sigma, clutter, i, obstacles_uncertain, trials, seed)) for sigma, clutter, i, layout in work]
        rows = run_tasks(tasks, ray=ray, cpus=cpus, desc="execution on Ray")
    summary = {}
    for sigma in sigmas:
        sel = [r for r in rows if r["sigma"] == sigma and r["trials"]]
        n_trials = sum(r["trials"] for r in sel)
        captured = sum(r["captured"] for r in sel)
        summary[sigma] = {
            "plans": len(sel),
            "trials": n_trials,
            "captured": captured,
            "rate": captured / n_trials if n_trials else None,
            "mean_estimate": statistics.mean(r["capture_estimate"] for r in sel) if sel else None,
            "worst_plan": min((r["captured"] / r["trials"] for r in sel), default=None),
        }
    met = all(s["rate"] is not None and s["rate"] >= TARGET_RATE for s in summary.values())
    table = format_summary(summary, obstacles_uncertain, met)
    print(table)
    if out:
        write_report(out, "execution", table, rows)
    return {"rows": rows, "summary": summary, "table": table, "met": met}


def scene_row(planner: Planner, layout: dict, sigma: str, clutter: str, i: int, obstacles_uncertain: bool, trials: int, seed: int) -> dict:
    """One scene's plan and its executions (the serial run's and a Ray task's work)."""
    from pushgrasp_ros.validation.mujoco_capture import validate_plan  # MuJoCo: imported only here

    scene = parse_scene(with_sigma(layout, sigma, obstacles_uncertain))
    res = planner.plan(scene, kind=PlannerKind.PUSHGRASP, seed=seed * 1000 + i)
    row = {"sigma": sigma, "clutter": clutter, "scene": i, "status": res.outcome.value, "trials": 0, "captured": 0, "capture_estimate": res.capture_estimate, "collision_estimate": res.collision_estimate, "push_distance": None, "lead_in": None, "aperture": None}
    if res.ok:
        goal = scene.object(scene.goal)
        doc = validate_plan(res, goal, goal.spec, planner.robot.hand, planner.bounds.mu_max, trials, seed=seed * 1000 + i)
        row.update(trials=doc["trials"], captured=doc["captured"], push_distance=round(res.push.distance, 4), lead_in=round(res.push.lead_in, 4), aperture=res.push.aperture)
    return row


def scene_task(layout: dict, sigma: str, clutter: str, i: int, obstacles_uncertain: bool, trials: int, seed: int) -> dict:
    """A Ray task: :func:`scene_row` with this worker's planner."""
    from pushgrasp_ros.bench.scale import planner_for

    planner = planner_for(None)
    planner.seed_library()
    return scene_row(planner, layout, sigma, clutter, i, obstacles_uncertain, trials, seed)


def format_summary(summary: dict, obstacles_uncertain: bool, met: bool) -> str:
    lines = [
        "Push-grasp plans executed in MuJoCo (" + ("every object uncertain" if obstacles_uncertain else "obstacle poses exact") + ")",
        "",
        "| level | plans | executed pushes | captured | rate | mean planner estimate | worst plan |",
        "|---|---|---|---|---|---|---|",
    ]
    for sigma, s in summary.items():
        if not s["plans"]:
            lines.append(f"| {sigma} | 0 | 0 | 0 | - | - | - |")
            continue
        lines.append(f"| {sigma} | {s['plans']} | {s['trials']} | {s['captured']} | {s['rate']:.3f} | {s['mean_estimate']:.3f} | {s['worst_plan']:.3f} |")
    lines += ["", f"Target: executed capture rate >= {TARGET_RATE:.0%} at every level: {'met' if met else 'MISSED'}"]
    return "\n".join(lines)
