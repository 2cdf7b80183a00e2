"""``pushgrasp bench closed-loop``: plan, execute in MuJoCo, look again and re-plan when a grasp fails.

Table I's scenes (:func:`pushgrasp_ros.bench.table1.make_scene`, every object
uncertain) at sigma3 and sigma4, without clutter and in medium clutter.  Per
scene one MuJoCo world is built on true poses drawn from the covariances (no
two objects interpenetrating) and kept for every attempt: the next attempt
starts from what the last one left.  Each attempt perceives the world as a
detector would (every object's current true pose plus fresh noise drawn from
its covariance, reported with that covariance), plans a push-grasp, and
executes it (:func:`pushgrasp_ros.validation.mujoco_arm.execute`: the goal
lifted and held, nothing else moved, the robot touching neither table nor
obstacle).  A NO_PLAN attempt counts as an attempt.  A goal that tipped or
left the table ends the scene as a failure.

Reported: success in one attempt against success within ``attempts``, per
cell; the target is the issue's (sigma4 without clutter: at least 9 of 10
within 3 attempts).
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
from tqdm import tqdm

from pushgrasp_ros.bench.report import write_report
from pushgrasp_ros.bench.table1 import make_scene, with_sigma
from pushgrasp_ros.looks import LookFusion
from pushgrasp_ros.scene import Scene, parse_scene, possible_truth

CELLS = (("sigma3", "none"), ("sigma3", "medium"), ("sigma4", "none"), ("sigma4", "medium"))
#: (sigma, clutter) -> the least fraction of scenes that succeed within the attempts.
TARGETS = {("sigma4", "none"): 0.9}
#: An object tilted more than this (rad) from upright has tipped: the scene is not Table I's any more.
TIPPED = math.radians(25.0)


def perceive(world, scene: Scene, rng: np.random.Generator) -> tuple[Scene | None, str]:
    """The world as a detector reports it: each object's current pose plus noise from its covariance.
    ``None`` and the reason when the goal tipped or left the table; a tipped or fallen obstacle is left out."""
    from pushgrasp_ros.validation.mujoco_sequence import _pose

    objs = []
    table_top = scene.table.height
    for o in scene.objects:
        pose, tilt, z = _pose(world, o.id)
        lost = tilt > TIPPED or z < table_top
        if lost:
            if o.id == scene.goal:
                return None, "the goal tipped or left the table"
            continue
        noise = rng.multivariate_normal(np.zeros(3), o.covariance) if np.any(o.covariance) else np.zeros(3)
        objs.append(dataclasses.replace(o, pose=tuple(float(v) for v in pose + noise)))
    return dataclasses.replace(scene, objects=tuple(objs)), ""


def closed_loop(planner, scene: Scene, rng: np.random.Generator, attempts: int = 3, seed: int = 0, fuse: bool = True) -> dict:
    """One scene: attempts until the goal is lifted (see the module); what each attempt did.
    ``fuse``: the looks since the last execution are fused (:class:`~pushgrasp_ros.looks.LookFusion`)."""
    from pushgrasp_ros.validation.mujoco_arm import build_world, execute, planned_trajectory

    robot = planner.robot
    world = build_world(robot, scene, possible_truth(scene, rng), rng)
    log: list[str] = []
    looks = LookFusion()
    for k in range(attempts):
        seen, why = perceive(world, scene, rng)
        if seen is None:
            log.append(why)
            break
        if fuse:
            seen = looks.add(seen)
        res = planner.plan(seen, seed=seed * 100 + k)
        if not res.ok:
            log.append(res.outcome.value)
            continue
        traj, aperture = planned_trajectory(robot, res.to_json())
        looks.reset()  # the robot acts on the world
        e = execute(world, robot, traj, scene.goal, aperture)
        log.append(e.reason)
        if e.success:
            return {"success_at": k + 1, "log": log}
    return {"success_at": None, "log": log}


def run_closed_loop(planner, scenes_per_cell: int = 10, seeds=(0, 1, 2), attempts: int = 3, cells=CELLS, out=None, fuse: bool = True) -> dict:
    """Every cell's scenes through :func:`closed_loop`; prints the table and the targets (met or MISSED)."""
    work = []
    for seed in seeds:
        rng = np.random.default_rng([seed, 5_551_212])
        layouts = {c: [make_scene(c, rng) for _ in range(scenes_per_cell)] for c in {c for _, c in cells}}
        for sigma, clutter in cells:
            work += [(seed, sigma, clutter, i, lay) for i, lay in enumerate(layouts[clutter])]
    rows = []
    for seed, sigma, clutter, i, lay in tqdm(work, desc="closed loop", unit="scene", file=sys.stderr):
        scene = parse_scene(with_sigma(lay, sigma, obstacles=True))
        for o in scene.objects:  # every object's regions beforehand, as the node warms its catalog
            planner.prepare_scene(scene, o.id)
        out_ = closed_loop(planner, scene, np.random.default_rng([seed, i, 77]), attempts, seed=seed * 1000 + i, fuse=fuse)
        rows.append({"seed": seed, "sigma": sigma, "clutter": clutter, "scene": i, "success_at": out_["success_at"] or 0, "attempts": " | ".join(out_["log"])})
    lines = [f"| cell | scenes | success in 1 attempt | success within {attempts} |", "|---|---|---|---|"]
    targets = []
    for sigma, clutter in cells:
        rs = [r for r in rows if r["sigma"] == sigma and r["clutter"] == clutter]
        one = sum(r["success_at"] == 1 for r in rs)
        within = sum(r["success_at"] >= 1 for r in rs)
        lines.append(f"| {sigma} {clutter} | {len(rs)} | {one}/{len(rs)} | {within}/{len(rs)} |")
        if (sigma, clutter) in TARGETS and rs:
            targets.append((f"{sigma} {clutter}: success within {attempts} attempts", within / len(rs), TARGETS[(sigma, clutter)]))
    table = "\n".join(lines)
    print(table)
    for what, value, bound in targets:
        print(f"{'met   ' if value >= bound else 'MISSED'} {what}: {value:.3f} (target >= {bound})")
    if out is not None and rows:
        write_report(out, "closed_loop", table, rows)
    return {"rows": rows, "met": all(v >= b for _, v, b in targets)}
