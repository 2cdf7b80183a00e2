"""``pushgrasp bench execution --3d``: Table I plans executed in 3-D in MuJoCo, beside the planar check.

The Table I scenes at sigma2 and sigma3, no and medium clutter, planned by the
push-grasp planner and by the TSR baseline.  Each successful plan is executed
``trials`` times in 3-D (:func:`pushgrasp_ros.validation.mujoco_arm.simulate_plan`:
arm, hand, objects; approach, push, close, lift; true poses, masses and
frictions drawn afresh) and ``planar_trials`` times in the planar check
(:func:`pushgrasp_ros.validation.mujoco_capture.validate_plan`), and the
planner's own ``capture_estimate`` is printed beside both.  Target: push-grasp
plans at least 95 % executed success in 3-D at sigma2 and sigma3.

Any robot of ``config/robots/`` (``robot``: the world is built from its URDF,
:mod:`pushgrasp_ros.validation.mujoco_world`), any catalog goals (``goals``,
each on its own layouts) and several seeds, pooled.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pushgrasp_ros.bench.report import write_report
from pushgrasp_ros.bench.table1 import GOAL, goal_from_catalog, make_scene, with_sigma
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.planner import Planner, PlannerKind
from pushgrasp_ros.scene import parse_scene

TARGET_RATE = 0.95


def run_execution_3d_bench(
    scenes_per_cell: int = 4, trials: int = 10, planar_trials: int = 40, seed: int = 0, obstacles_uncertain: bool = True, out: str | None = None, planner: Planner | None = None,
    ray: str | None = None, cpus: int | None = None, seeds: tuple[int, ...] | None = None, robot: str | None = None, goals: tuple[str, ...] = (GOAL["id"],),
) -> dict:  # fmt: skip
    """``ray``: ``None`` here; ``"local"`` or a cluster's address: one Ray task per scene (:mod:`pushgrasp_ros.bench.scale`).

    ``seeds``: the layouts' seeds, pooled (default ``(seed,)``); ``robot``: a robot's name where
    no ``planner`` is given (default the WAM); ``goals``: catalog entries, each the goal of its own
    layouts (a ValueError names an unknown one)."""
    from pushgrasp_ros.drawing.plots import filmstrip
    from pushgrasp_ros.validation.mujoco_arm import wilson_interval

    sigmas, clutters = ("sigma2", "sigma3"), ("none", "medium")
    seeds = tuple(seeds) if seeds else (seed,)
    goal_objs = [GOAL if g == GOAL["id"] else goal_from_catalog(g) for g in goals]
    work = []
    for sd in seeds:
        for goal_obj in goal_objs:
            rng = np.random.default_rng(sd)
            layouts = {c: [make_scene(c, rng, goal=goal_obj) for _ in range(scenes_per_cell)] for c in ("none", "medium", "high")}
            work += [(sd, sigma, clutter, i, layouts[clutter][i]) for sigma in sigmas for clutter in clutters for i in range(scenes_per_cell)]
    args = (obstacles_uncertain, trials, planar_trials)
    if ray is None:
        planner = planner or (build_planner(robot=robot) if robot else build_planner())
        planner.seed_library()
        parts = [scene_rows(planner, layout, sigma, clutter, i, *args, sd) for sd, sigma, clutter, i, layout in tqdm(work, desc="execution 3-D", unit="scene", file=sys.stderr)]
    else:
        if planner is not None:
            raise ValueError("--ray: the workers build their planners (by robot name), pass no planner")
        from pushgrasp_ros.bench.scale import Task, planner_for, run_tasks

        tasks = [
            Task(f"execution 3-D seed {sd} {layout['goal']} {sigma} {clutter} scene {i}", f"{__name__}:scene_task", (robot, layout, sigma, clutter, i, *args, sd))
            for sd, sigma, clutter, i, layout in work
        ]
        parts = run_tasks(tasks, ray=ray, cpus=cpus, desc="execution 3-D on Ray")
        planner = planner_for(robot) if any(f is not None for _, f in parts) and out else None  # the filmstrip's robot
    rows = [r for part, _ in parts for r in part]
    failure = next((f for _, f in parts if f is not None), None) if out else None
    name = planner.robot.config.name if planner is not None else (robot or "wam_barrett")
    lines = [
        f"3-D execution (MuJoCo: arm, hand, objects; approach, push, close, lift) beside the planar check and the planner's estimate, "
        f"{'every object uncertain' if obstacles_uncertain else 'obstacle poses exact'}; robot {name}, goals {', '.join(goals)}, seeds {', '.join(map(str, seeds))} pooled",
        "",
        "| planner | level | clutter | plans | 3-D success | 95 % CI | planar capture | planner estimate | 3-D failures |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    met = True
    for name in ("PG", "TSR"):
        for sigma in sigmas:
            for clutter in clutters:
                sel = [r for r in rows if r["planner"] == name and r["sigma"] == sigma and r["clutter"] == clutter and r["trials_3d"]]
                n3, s3 = sum(r["trials_3d"] for r in sel), sum(r["success_3d"] for r in sel)
                npl, cpl = sum(r["trials_planar"] for r in sel), sum(r["captured_planar"] for r in sel)
                reasons: dict[str, int] = {}
                for r in sel:
                    for k, v in r["reasons"].items():
                        if k != "success":
                            reasons[k] = reasons.get(k, 0) + v
                if not sel:
                    lines.append(f"| {name} | {sigma} | {clutter} | 0 | - | - | - | - | - |")
                    continue
                lo, hi = wilson_interval(s3, n3)
                est = np.mean([r["capture_estimate"] for r in sel])
                why = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items())) or "none"
                gap = " (3-D below planar)" if s3 / n3 < cpl / npl else ""
                lines.append(f"| {name} | {sigma} | {clutter} | {len(sel)} | {s3 / n3:.3f}{gap} | {lo:.3f}-{hi:.3f} | {cpl / npl:.3f} | {est:.3f} | {why} |")
        if name == "PG":
            for sigma in sigmas:
                sel = [r for r in rows if r["planner"] == "PG" and r["sigma"] == sigma and r["trials_3d"]]
                n3, s3 = sum(r["trials_3d"] for r in sel), sum(r["success_3d"] for r in sel)
                met &= bool(n3) and s3 / n3 >= TARGET_RATE
    lines += ["", f"Target: push-grasp plans >= {TARGET_RATE:.0%} executed success in 3-D at sigma2 and sigma3: {'met' if met else 'MISSED'}"]
    table = "\n".join(lines)
    if failure is not None:
        doc, what, sim_seed, trial = failure
        scene = parse_scene(doc["scene_document"])
        png = Path(out) / "execution3d_failure.png"
        png.parent.mkdir(parents=True, exist_ok=True)
        table += f"\n\nA typical failure ({what}): " + filmstrip(planner.robot, scene, doc, scene.goal, png, seed=sim_seed, trial=trial)
    print(table)
    if out:
        write_report(out, "execution3d", table, [{k: v for k, v in r.items() if k != "reasons"} | {"reasons": ";".join(f"{k}={v}" for k, v in r["reasons"].items())} for r in rows])
    return {"rows": rows, "table": table, "met": met}


def scene_rows(planner: Planner, layout: dict, sigma: str, clutter: str, i: int, obstacles_uncertain: bool, trials: int, planar_trials: int, seed: int):
    """One scene planned by both planners, each plan executed in 3-D and in the planar check: (rows, the first
    failure's (plan document with its scene, what, the simulation's seed, the trial) or ``None``); the serial run's and a Ray task's work."""
    from pushgrasp_ros.validation.mujoco_arm import simulate_plan
    from pushgrasp_ros.validation.mujoco_capture import validate_plan

    doc_scene = with_sigma(layout, sigma, obstacles_uncertain)
    scene = parse_scene(doc_scene)
    rows, failure = [], None
    for kind in (PlannerKind.PUSHGRASP, PlannerKind.TSR):
        res = planner.plan(scene, kind=kind, seed=seed * 1000 + i)
        row = {"planner": "PG" if kind is PlannerKind.PUSHGRASP else "TSR", "seed": seed, "goal": scene.goal, "sigma": sigma, "clutter": clutter, "scene": i, "status": res.outcome.value,
               "capture_estimate": res.capture_estimate, "trials_3d": 0, "success_3d": 0, "trials_planar": 0, "captured_planar": 0, "reasons": {}}  # fmt: skip
        if res.ok:
            doc = res.to_json()
            sim = simulate_plan(planner.robot, scene, doc, scene.goal, trials, seed * 1000 + i)
            goal = scene.object(scene.goal)
            planar = validate_plan(res, goal, goal.spec, planner.robot.hand, planner.bounds.mu_max, planar_trials, seed=seed * 1000 + i)
            row.update(trials_3d=sim["trials"], success_3d=sim["successes"], reasons=sim["reasons"], trials_planar=planar["trials"], captured_planar=planar["captured"])
            if failure is None and sim["successes"] < sim["trials"]:  # its first failed trial, drawn again for the filmstrip
                trial = next(r["trial"] for r in sim["runs"] if not r["success"])
                failure = ({**doc, "scene_document": doc_scene}, f"{row['planner']} {sigma} {clutter} scene {i}, trial {trial}", seed * 1000 + i, trial)
        rows.append(row)
    return rows, failure


def scene_task(robot: str | None, layout: dict, sigma: str, clutter: str, i: int, obstacles_uncertain: bool, trials: int, planar_trials: int, seed: int):
    """A Ray task: :func:`scene_rows` with this worker's planner of ``robot``."""
    from pushgrasp_ros.bench.scale import planner_for

    planner = planner_for(robot)
    planner.seed_library()
    return scene_rows(planner, layout, sigma, clutter, i, obstacles_uncertain, trials, planar_trials, seed)
