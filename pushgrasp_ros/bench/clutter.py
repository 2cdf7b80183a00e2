"""``pushgrasp bench clutter``: push-grasp alone, risk-bounded, and rearrangement, in scenes that clutter blocks.

Tiers (seeded scenes):

- ``high``: Table I's high clutter (:func:`pushgrasp_ros.bench.table1.make_scene`) at
  sigma1-sigma4, both readings (obstacles exact, every object uncertain);
- ``dense``: 3-6 of HERB's objects 1-4 cm (surface to surface) from the goal, on the
  half of its surroundings that faces the robot, so that they block its pushes from
  the robot's side; every object at sigma2;
- ``shelf``: the goal in a back row behind a front row of 3-4 objects 1-4 cm apart;
  every object at sigma2;
- ``front``: one of HERB's objects 1-5 cm in front of the goal (between it and the
  robot), turned at random, and up to two more beside the goal; every object at sigma2.

Each scene is planned three ways: the push-grasp planner alone, the same with
risk-bounded checks (``checks=risk``), and rearrangement (at most 3 moves, then the
goal's push-grasp).  Each rearrangement plan is then executed ``trials`` times in
MuJoCo, every action in turn, on true poses drawn from the scene's covariances
(:func:`pushgrasp_ros.validation.mujoco_sequence.simulate_sequence`).
"""

from __future__ import annotations

import functools
import math
import statistics
import sys
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from pushgrasp_ros.bench.report import write_report
from pushgrasp_ros.bench.table1 import GOAL, OBSTACLES, SIGMAS, _radius, make_scene, with_sigma
from pushgrasp_ros.scene import parse_scene

MODES = ("pushgrasp", "risk", "rearrange")
TIERS = ("high", "dense", "shelf", "front")
#: Targets: (tier cell, mode) -> the least fraction of scenes planned.
TARGETS = {("high sigma3 exact", "rearrange"): 0.8, ("high sigma3 uncertain", "rearrange"): 0.6, ("dense", "rearrange"): 0.7}
EXECUTED, TIME_MEDIAN = 0.9, 2.0
BUDGET = {"pushgrasp": 5.0, "risk": 5.0, "rearrange": 20.0}


def _place_around(rng: np.random.Generator, centre: tuple[float, float], r0: float, n: int, angles: tuple[float, float], gap=(0.01, 0.04)) -> list[dict] | None:
    """``n`` obstacles around a disc of radius ``r0`` at ``centre``, ``gap`` from it, at angles within ``angles`` (rad), not overlapping."""
    out: list[dict] = []
    for k in range(n):
        for _ in range(200):
            spec = OBSTACLES[int(rng.integers(len(OBSTACLES)))]
            a = rng.uniform(*angles)
            d = r0 + _radius(spec) + rng.uniform(*gap)
            x, y = centre[0] + d * math.cos(a), centre[1] + d * math.sin(a)
            if all(math.hypot(x - o["pose"][0], y - o["pose"][1]) >= _radius(spec) + _radius(o) + 0.01 for o in out) and abs(y) < 0.36 and 0.1 < x < 1.1:
                out.append({"id": f"{spec['name']}{k}", "shape": spec["shape"], "dims": dict(spec["dims"]), "pose": [float(x), float(y), float(rng.uniform(-math.pi, math.pi))]})
                break
        else:
            return None
    return out


def dense_scene(rng: np.random.Generator) -> dict:
    """The goal with 3-6 obstacles 1-4 cm away on the side facing the robot (angles 90-270 deg, the robot at -x)."""
    while True:
        g = (float(rng.uniform(0.62, 0.76)), float(rng.uniform(-0.15, 0.15)))
        obs = _place_around(rng, g, _radius(GOAL), int(rng.integers(3, 7)), (math.pi / 2, 3 * math.pi / 2))
        if obs is not None:
            return {"objects": [dict(GOAL, pose=[g[0], g[1], 0.0]), *obs], "goal": GOAL["id"]}


def shelf_scene(rng: np.random.Generator) -> dict:
    """A front row of 3-4 objects, 1-4 cm apart, and the goal behind its middle (the back row)."""
    while True:
        n = int(rng.integers(3, 5))
        x_front, y0 = float(rng.uniform(0.55, 0.65)), float(rng.uniform(-0.1, 0.1))
        specs = [OBSTACLES[int(rng.integers(len(OBSTACLES)))] for _ in range(n)]
        widths = [2 * _radius(s) for s in specs]
        gaps = [float(rng.uniform(0.01, 0.04)) for _ in range(n - 1)]
        y = y0 - (sum(widths) + sum(gaps)) / 2
        row = []
        for k, (s, w) in enumerate(zip(specs, widths, strict=True)):
            row.append({"id": f"{s['name']}{k}", "shape": s["shape"], "dims": dict(s["dims"]), "pose": [x_front, float(y + w / 2), float(rng.uniform(-math.pi, math.pi))]})
            y += w + (gaps[k] if k < n - 1 else 0.0)
        back = x_front + max(_radius(s) for s in specs) + _radius(GOAL) + float(rng.uniform(0.01, 0.04))
        if abs(row[0]["pose"][1]) < 0.36 and abs(row[-1]["pose"][1]) < 0.36:
            return {"objects": [dict(GOAL, pose=[back, y0, 0.0]), *row], "goal": GOAL["id"]}


def _depth(spec: dict, yaw: float) -> float:
    """How far (m) an object's footprint reaches along x from its centre, turned by ``yaw``."""
    d = spec["dims"]
    if spec["shape"] == "cylinder":
        return float(d["radius"])
    return 0.5 * (abs(d["x"] * math.cos(yaw)) + abs(d["y"] * math.sin(yaw)))


def front_scene(rng: np.random.Generator) -> dict:
    """One object 1-5 cm (face to the goal's circle, along x) in front of the goal, towards the robot (at -x),
    up to 2 cm to either side of its line and turned at random; 0-2 more beside the goal, 3-10 cm from it."""
    g = (float(rng.uniform(0.62, 0.78)), float(rng.uniform(-0.15, 0.15)))
    spec = OBSTACLES[int(rng.integers(len(OBSTACLES)))]
    yaw = float(rng.uniform(-math.pi, math.pi))
    x = g[0] - _radius(GOAL) - _depth(spec, yaw) - float(rng.uniform(0.01, 0.05))
    objs = [{"id": f"{spec['name']}0", "shape": spec["shape"], "dims": dict(spec["dims"]), "pose": [x, g[1] + float(rng.uniform(-0.02, 0.02)), yaw]}]
    for k in range(1, 1 + int(rng.integers(0, 3))):
        s = OBSTACLES[int(rng.integers(len(OBSTACLES)))]
        a = float(rng.choice([-1.0, 1.0]) * rng.uniform(math.pi / 3, 2 * math.pi / 3))
        d = _radius(GOAL) + _radius(s) + float(rng.uniform(0.03, 0.10))
        p = (g[0] + d * math.cos(a), g[1] + d * math.sin(a))
        if all(math.hypot(p[0] - o["pose"][0], p[1] - o["pose"][1]) >= _radius(s) + _radius(o) + 0.01 for o in objs) and abs(p[1]) < 0.36:
            objs.append({"id": f"{s['name']}{k}", "shape": s["shape"], "dims": dict(s["dims"]), "pose": [p[0], p[1], float(rng.uniform(-math.pi, math.pi))]})
    return {"objects": [dict(GOAL, pose=[g[0], g[1], 0.0]), *objs], "goal": GOAL["id"]}


def scenes(tiers, per_cell: int, seed: int) -> list[tuple[str, dict]]:
    """(cell, scene document) for every scene of the tiers, seeded."""
    rng = np.random.default_rng([seed, 7_654_321])
    out = []
    if "high" in tiers:
        layouts = [make_scene("high", rng) for _ in range(per_cell)]
        for sigma in SIGMAS:
            for reading, uncertain in (("exact", False), ("uncertain", True)):
                out += [(f"high {sigma} {reading}", with_sigma(lay, sigma, obstacles=uncertain)) for lay in layouts]
    if "dense" in tiers:
        out += [("dense", with_sigma(dense_scene(rng), "sigma2")) for _ in range(per_cell)]
    if "shelf" in tiers:
        out += [("shelf", with_sigma(shelf_scene(rng), "sigma2")) for _ in range(per_cell)]
    if "front" in tiers:  # drawn last: the other tiers' scenes are those drawn before it was added
        out += [("front", with_sigma(front_scene(rng), "sigma2")) for _ in range(per_cell)]
    return out


@dataclass(frozen=True)
class Target:
    what: str
    value: float
    bound: float
    at_least: bool = True

    @property
    def met(self) -> bool:
        return self.value >= self.bound if self.at_least else self.value <= self.bound


def run_clutter(planner, tiers=TIERS, scenes_per_cell: int = 10, seeds=(0,), trials: int = 20, out=None, ray: str | None = None, cpus: int | None = None) -> dict:
    """Plan every scene three ways, execute the rearrangement plans in 3-D, print the table and the targets.

    ``planner``: the serial run's (``None`` with ``ray``); ``ray``: ``None`` here, ``"local"`` or a
    cluster's address: one Ray task per scene (:mod:`pushgrasp_ros.bench.scale`)."""
    work = [(seed, cell, doc) for seed in seeds for cell, doc in scenes(tiers, scenes_per_cell, seed)]
    if ray is None:
        from pushgrasp_ros.planning.rearrange import Rearranger

        rearranger = Rearranger(planner)
        rows = [r for k, (seed, cell, doc) in enumerate(tqdm(work, desc="clutter scenes", unit="scene", file=sys.stderr)) for r in scene_rows(planner, rearranger, seed, cell, doc, k, trials)]
    else:
        if planner is not None:
            raise ValueError("--ray: the workers build their planners (the WAM's), pass no planner")
        from pushgrasp_ros.bench.scale import Task, run_tasks

        tasks = [Task(f"clutter seed {seed} {cell} scene {k}", f"{__name__}:scene_task", (seed, cell, doc, k, trials)) for k, (seed, cell, doc) in enumerate(work)]
        rows = [r for part in run_tasks(tasks, ray=ray, cpus=cpus, desc="clutter on Ray") for r in part]
    table = format_table(rows)
    print(table)
    targets = check_targets(rows, trials)
    for t in targets:
        cmp = ">=" if t.at_least else "<="
        print(f"{'met   ' if t.met else 'MISSED'} {t.what}: {t.value:.3f} (target {cmp} {t.bound})")
    if out is not None and rows:
        write_report(out, "clutter", table, rows)
    return {"rows": rows, "targets": targets, "met": all(t.met for t in targets)}


def scene_rows(planner, rearranger, seed: int, cell: str, doc: dict, k: int, trials: int) -> list[dict]:
    """One scene planned the three ways, the rearrangement plan executed in 3-D (the serial run's and a Ray task's work)."""
    from pushgrasp_ros.validation.mujoco_sequence import simulate_sequence

    scene = parse_scene(doc)
    for o in scene.objects:  # every object's regions beforehand, as the node warms its catalog at start
        planner.prepare_scene(scene, o.id)
    rows = []
    for mode in MODES:
        over = {"time_budget": BUDGET[mode]}
        if mode == "rearrange":
            res = rearranger.plan(scene, seed=seed, overrides=over)
        else:
            res = planner.plan(scene, seed=seed, overrides={**over, "checks": "risk" if mode == "risk" else "samples"})
        row = {
            "seed": seed, "cell": cell, "scene": k, "mode": mode, "status": res.outcome.value, "actions": len(res.actions),
            "kinds": " ".join(a.kind.value for a in res.actions), "planning_time": round(res.planning_time, 4),
            "success_estimate": res.success_estimate, "trials": 0, "executed": 0, "reasons": "",
        }  # fmt: skip
        if mode == "rearrange" and res.ok and trials:
            sim = simulate_sequence(planner.robot, res.scene, res.to_json(), res.goal, trials, seed=seed * 1000 + k)
            row.update(trials=sim["trials"], executed=sim["successes"], reasons=" ".join(f"{r}:{n}" for r, n in sorted(sim["reasons"].items())))
        rows.append(row)
    return rows


@functools.cache
def _rearranger():
    """This worker's rearranger, over its planner (:func:`~pushgrasp_ros.bench.scale.planner_for`)."""
    from pushgrasp_ros.bench.scale import planner_for
    from pushgrasp_ros.planning.rearrange import Rearranger

    return Rearranger(planner_for(None))


def scene_task(seed: int, cell: str, doc: dict, k: int, trials: int) -> list[dict]:
    """A Ray task: :func:`scene_rows` with this worker's planner and rearranger."""
    rearranger = _rearranger()
    return scene_rows(rearranger.planner, rearranger, seed, cell, doc, k, trials)


def _cells(rows):
    return list(dict.fromkeys(r["cell"] for r in rows))


def format_table(rows: list[dict]) -> str:
    lines = ["| cell | scenes | " + " | ".join(f"{m} planned" for m in MODES) + " | rearrange actions/plan | rearrange median time (s) | executed in 3-D |", "|---|---|" + "---|" * (len(MODES) + 3)]
    for cell in _cells(rows):
        rs = [r for r in rows if r["cell"] == cell]
        n = len([r for r in rs if r["mode"] == MODES[0]])
        ok = {m: sum(r["status"] == "success" for r in rs if r["mode"] == m) for m in MODES}
        rr = [r for r in rs if r["mode"] == "rearrange"]
        acts = [r["actions"] for r in rr if r["status"] == "success"]
        tr, ex = sum(r["trials"] for r in rr), sum(r["executed"] for r in rr)
        cells = " | ".join(f"{ok[m]}/{n}" for m in MODES)
        lines.append(
            f"| {cell} | {n} | {cells} | {statistics.mean(acts) if acts else float('nan'):.2f} | {statistics.median(r['planning_time'] for r in rr):.2f} | "
            f"{f'{ex}/{tr}' if tr else '-'} |"
        )
    return "\n".join(lines)


def check_targets(rows: list[dict], trials: int) -> list[Target]:
    out = []
    for (cell, mode), bound in TARGETS.items():
        rs = [r for r in rows if r["cell"] == cell and r["mode"] == mode]
        if rs:
            out.append(Target(f"{cell}, {mode}: scenes planned", sum(r["status"] == "success" for r in rs) / len(rs), bound))
    rr = [r for r in rows if r["mode"] == "rearrange"]
    if trials and any(r["trials"] for r in rr):
        out.append(Target("rearrangement plans' 3-D trials succeeded", sum(r["executed"] for r in rr) / sum(r["trials"] for r in rr), EXECUTED))
    if rr:
        out.append(Target("rearrangement median planning time per scene (s)", statistics.median(r["planning_time"] for r in rr), TIME_MEDIAN, at_least=False))
    return out
