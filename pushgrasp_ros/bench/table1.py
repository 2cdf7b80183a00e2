"""``pushgrasp bench table1``: the paper's Table I experiment on seeded scenes.

Scenes: the juice bottle is the goal, placed in the reachable band in front
of the robot; obstacles are HERB's objects from the notes.  No clutter: the
goal alone; medium: 1-2 obstacles at least 0.2 m from the goal and each other
(2-3 objects placed apart); high: 2-3 obstacles, each placed 1-5 cm (surface
to surface, bounding circles) from an object already placed, the goal or an
obstacle: a cluster (3-4 objects placed close to each other).  Each scene is
planned at the paper's four uncertainty levels with both planners, the same
samples and the same time budget.

Two readings of the experiment, both run by default (``--obstacles``):
``exact``, the goal alone has the level's uncertainty, and ``uncertain``,
every object has it.  The paper does not say which it used; its own
figures fit the first (see README, "Table I").  After each table the run
checks the issue's targets against the paper's Table I (:data:`PAPER`).
"""

from __future__ import annotations

import math
import statistics
import sys
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from pushgrasp_ros.bench.report import write_report
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.planning.planner import STAGES, Planner, PlannerKind
from pushgrasp_ros.scene import parse_scene
from pushgrasp_ros.shapes import shape_of

SIGMAS = {  # name: (translation std (m), rotation std (rad), samples)
    "sigma1": (0.0, 0.0, 1),
    "sigma2": (0.005, 0.034, 30),
    "sigma3": (0.02, 0.175, 50),
    "sigma4": (0.06, 0.785, 50),
}
CLUTTER = ("none", "medium", "high")
#: The paper's Table I: (sigma, clutter) -> (TSR successes, PG successes) of 10 scenes.
PAPER = {
    ("sigma1", "none"): (10, 10), ("sigma1", "medium"): (10, 10), ("sigma1", "high"): (5, 8),
    ("sigma2", "none"): (9, 10), ("sigma2", "medium"): (9, 10), ("sigma2", "high"): (0, 5),
    ("sigma3", "none"): (0, 10), ("sigma3", "medium"): (0, 10), ("sigma3", "high"): (0, 3),
    ("sigma4", "none"): (0, 5), ("sigma4", "medium"): (0, 0), ("sigma4", "high"): (0, 0),
}  # fmt: skip
#: Planning-time targets per cell (s): median and worst scene.
TIME_MEDIAN, TIME_MAX = 0.5, 5.0
#: The push-grasp planner's speed targets: median of all its plans, every cell's median, the worst plan (s).
PG_MEDIAN, PG_CELL_MEDIAN, PG_WORST = 0.020, 0.040, 0.3
#: Readings: obstacles exact (False), every object uncertain (True), and every object uncertain
#: with risk-bounded checks ("risk": ``PlannerOptions.checks = "risk"``).
READINGS = {"exact": (False,), "uncertain": (True,), "both": (False, True), "risk": ("risk",), "all": (False, True, "risk")}
GOAL = {"id": "juice_bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}}
OBSTACLES = [
    {"shape": "cylinder", "dims": {"radius": 0.036, "height": 0.216}, "name": "fuze"},
    {"shape": "box", "dims": {"x": 0.093, "y": 0.097, "z": 0.141}, "name": "poptarts"},
    {"shape": "box", "dims": {"x": 0.062, "y": 0.162, "z": 0.208}, "name": "crackers"},
    {"shape": "box", "dims": {"x": 0.039, "y": 0.058, "z": 0.113}, "name": "juicebox"},
]


def _radius(o: dict) -> float:
    return shape_of(o["shape"], o["dims"]).planar_radius


#: High clutter: surface-to-surface gap (bounding circles, m) of each obstacle to an object placed before it.
HIGH_GAP = (0.01, 0.05)


def goal_from_catalog(name: str) -> dict:
    """A catalog entry as the experiment's goal: ``{"id", "shape", "dims"}``; ValueError naming the entries."""
    from pushgrasp_ros.catalog import load_catalog

    entries = {e.name: e for e in load_catalog().entries}
    if name not in entries:
        raise ValueError(f"goal {name!r} is not in the catalog; entries: {', '.join(sorted(entries))}")
    spec = entries[name].spec
    return {"id": name, "shape": spec.shape, "dims": dict(spec.dims)}


def make_scene(clutter: str, rng: np.random.Generator, high_gap: tuple[float, float] = HIGH_GAP, goal: dict = GOAL) -> dict:
    """Object layout (means only) of one scene; ``high_gap``: (lo, hi) gap range of high clutter, ``lo`` also the least gap of any pair."""
    lo, hi = high_gap
    if not 0.0 <= lo <= hi:
        raise ValueError(f"high_gap must be 0 <= lo <= hi (m), got {high_gap}")
    for _ in range(1000):
        gx, gy = rng.uniform(0.5, 0.62), rng.uniform(-0.2, 0.2)
        objs = [dict(goal, pose=[float(gx), float(gy), 0.0])]
        n_obs = {"none": 0, "medium": int(rng.integers(1, 3)), "high": int(rng.integers(2, 4))}[clutter]
        ok = True
        for k in range(n_obs):
            spec = OBSTACLES[int(rng.integers(len(OBSTACLES)))]
            placed = False
            for _ in range(200):
                if clutter == "medium":
                    x, y = rng.uniform(0.35, 0.85), rng.uniform(-0.35, 0.35)
                    dmin = 0.2
                else:
                    # Grow a cluster: next to an object already placed (the goal or an obstacle).
                    near = objs[int(rng.integers(len(objs)))]
                    ang = rng.uniform(0, 2 * math.pi)
                    dist = rng.uniform(lo, hi) + _radius(spec) + _radius(near)
                    x, y = near["pose"][0] + dist * math.cos(ang), near["pose"][1] + dist * math.sin(ang)
                    dmin = 0.0
                gap = lo if clutter == "high" else 0.01
                clear = all(math.hypot(x - o["pose"][0], y - o["pose"][1]) >= max(dmin, _radius(spec) + _radius(o) + gap - 1e-9) for o in objs)
                if clear and abs(y) < 0.37 and 0.05 < x < 1.15:
                    objs.append({"id": f"{spec['name']}{k}", "shape": spec["shape"], "dims": dict(spec["dims"]), "pose": [float(x), float(y), float(rng.uniform(-math.pi, math.pi))]})
                    placed = True
                    break
            ok &= placed
        if ok:
            return {"objects": objs, "goal": goal["id"]}
    raise RuntimeError("could not place a scene")


def with_sigma(layout: dict, sigma: str, obstacles: bool = True) -> dict:
    """The layout at an uncertainty level: the goal, and the obstacles too unless ``obstacles`` is False."""
    st, sr, n = SIGMAS[sigma]
    doc = {"goal": layout["goal"], "samples": n, "objects": []}
    for o in layout["objects"]:
        known = not obstacles and o["id"] != layout["goal"]
        doc["objects"].append(dict(o, sigma=[0.0, 0.0, 0.0] if known else [st, st, sr]))
    return doc


def run_table1(
    scenes_per_cell: int = 10,
    seed: int = 0,
    out: str | None = None,
    planner: Planner | None = None,
    obstacles: str = "both",
    high_gap: tuple[float, float] = HIGH_GAP,
    on_result=None,
    goal: str = GOAL["id"],
    robot: str | None = None,
    ray: str | None = None,
    cpus: int | None = None,
) -> dict:
    """Run the experiment on seeded scenes; ``obstacles``: ``exact`` (the goal's pose alone uncertain), ``uncertain`` or ``both``.

    ``high_gap``: the high-clutter gap range (m), see :func:`make_scene`.
    ``on_result(scene, result)``: called with every plan (tests check its trajectory).
    ``goal``: a catalog entry to grasp (default the paper's juice bottle).
    ``robot``: the robot's name where no ``planner`` is given (default the WAM).
    ``ray``: ``None`` here, in this process; ``"local"`` or a cluster's address: one Ray task per
    layout and reading (:mod:`pushgrasp_ros.bench.scale`), ``cpus`` workers for a local Ray.

    Returns ``{"rows": [...], "table": markdown, "targets": {reading: [Target]}}``;
    both readings use the same layouts and the same goal samples.
    """
    if obstacles not in READINGS:
        raise ValueError(f"obstacles must be one of {sorted(READINGS)}, got {obstacles!r}")
    readings = READINGS[obstacles]
    goal_obj = GOAL if goal == GOAL["id"] else goal_from_catalog(goal)
    rng = np.random.default_rng(seed)
    layouts = {c: [make_scene(c, rng, high_gap, goal_obj) for _ in range(scenes_per_cell)] for c in CLUTTER}
    if ray is not None and (planner is not None or on_result is not None):
        raise ValueError("--ray: the workers build their planners by robot name (pass robot=, not planner=) and call no on_result")
    if planner is None:
        planner = build_planner(robot=robot) if robot else build_planner()
    first = parse_scene(with_sigma(layouts["none"][0], "sigma1"))
    planner.prepare(first.object(goal_obj["id"]).spec)  # regions and IK seeds: loaded or computed before timing
    planner.seed_library()
    work = [(u, c, i, layout) for u in readings for c in CLUTTER for i, layout in enumerate(layouts[c])]
    if ray is None:
        rows = []
        with tqdm(total=len(work) * len(SIGMAS) * 2, desc="table1", unit="plan", file=sys.stderr) as bar:
            for u, clutter, i, layout in work:
                rows += layout_rows(planner, layout, goal_obj, clutter, i, u, seed, on_result, bar)
    else:
        from pushgrasp_ros.bench.scale import Task, run_tasks

        tasks = [Task(f"table1 seed {seed} {_reading_name(u)} {clutter} scene {i}", "pushgrasp_ros.bench.table1:layout_task", (robot, layout, goal_obj, clutter, i, u, seed)) for u, clutter, i, layout in work]
        rows = [r for part in run_tasks(tasks, ray=ray, cpus=cpus, desc="table1 on Ray") for r in part]
    parts, targets = [], {}
    robot = planner.robot.config.name
    wam = planner.robot.config.hand.kind == "barrett" and goal == GOAL["id"]
    for u in readings:
        name = _reading_name(u)
        sel = [r for r in rows if r["obstacles_uncertain"] == u]
        title = {
            "risk": "every object has the level's uncertainty, risk-bounded checks (the collision estimate's 95 % upper end bounded)",
            "uncertain": "every object has the level's uncertainty",
            "exact": "obstacle poses exact, the goal's pose has the level's uncertainty",
        }[name]
        part = f"## Obstacles {name}: {title}\n\n" + format_table(sel, scenes_per_cell) + "\n\n" + format_stages(sel)
        if wam:
            targets[name] = check_targets(sel, scenes_per_cell)
            part += "\n\n" + format_targets(targets[name])
        parts.append(part)
    table = "\n\n".join(parts)
    if not wam:
        table = f"Robot: {robot}, goal: {goal} (the paper's targets are for the WAM, its BarrettHand and the juice bottle: not checked).\n\n" + table
    if tuple(high_gap) != HIGH_GAP:
        table += f"\n\nHigh clutter with gaps of {high_gap[0]:.3f}-{high_gap[1]:.3f} m (default {HIGH_GAP[0]}-{HIGH_GAP[1]})."
    print(table)
    if out:
        write_report(out, "table1", table, rows)
    met = all(t.ok for ts in targets.values() for t in ts)
    if targets:
        print(f"\nTable I targets: {'met' if met else 'MISSED'} ({sum(not t.ok for ts in targets.values() for t in ts)} of {sum(map(len, targets.values()))} missed)")
    return {"rows": rows, "table": table, "targets": targets, "met": met}


def _reading_name(u) -> str:
    return "risk" if u == "risk" else "uncertain" if u else "exact"


def layout_rows(planner: Planner, layout: dict, goal_obj: dict, clutter: str, i: int, reading, seed: int, on_result=None, bar=None) -> list[dict]:
    """One layout's rows: planned at every level with both planners (the serial run's and a Ray task's work)."""
    rows = []
    for sigma in SIGMAS:
        scene = parse_scene(with_sigma(layout, sigma, bool(reading)))
        checks = {"checks": "risk"} if reading == "risk" else None
        for kind in (PlannerKind.TSR, PlannerKind.PUSHGRASP):
            res = planner.plan(scene, kind=kind, seed=seed * 1000 + i, overrides=checks)
            if on_result is not None:
                on_result(scene, res)
            rows.append(
                {
                    "clutter": clutter,
                    "scene": i,
                    "sigma": sigma,
                    "obstacles_uncertain": reading,
                    "planner": "TSR" if kind is PlannerKind.TSR else "PG",
                    "status": res.outcome.value,
                    "time_s": round(res.planning_time, 4),
                    "push_distance": None if res.push is None else round(res.push.distance, 4),
                    "aperture": None if res.push is None else res.push.aperture,
                    "capture_estimate": res.capture_estimate,
                    "collision_estimate": res.collision_estimate,
                    "start_overlap": res.start_overlap,
                    **{f"t_{k}": round(res.timing.get(k, 0.0), 4) for k in STAGES},
                    "message": res.message,
                }
            )
            if bar is not None:
                bar.update(1)
    return rows


def layout_task(robot: str | None, layout: dict, goal_obj: dict, clutter: str, i: int, reading, seed: int) -> list[dict]:
    """A Ray task: :func:`layout_rows` with this worker's planner, its regions and IK seeds ready before timing."""
    from pushgrasp_ros.bench.scale import planner_for

    planner = planner_for(robot)
    planner.prepare(parse_scene(with_sigma(layout, "sigma1")).object(goal_obj["id"]).spec)
    planner.seed_library()
    return layout_rows(planner, layout, goal_obj, clutter, i, reading, seed)


def format_table(rows: list[dict], n: int) -> str:
    head = "| | " + " | ".join(f"{c} clutter TSR | {c} clutter PG" for c in CLUTTER) + " |"
    sep = "|---" * (1 + 2 * len(CLUTTER)) + "|"
    lines = ["Successes of " + str(n) + " (mean / median / max planning time, s)", "", head, sep]
    for sigma in SIGMAS:
        cells = []
        for clutter in CLUTTER:
            for planner in ("TSR", "PG"):
                sel = [r for r in rows if r["clutter"] == clutter and r["sigma"] == sigma and r["planner"] == planner]
                ok = sum(r["status"] == "success" for r in sel)
                t = [r["time_s"] for r in sel]
                cells.append(f"{ok} ({statistics.mean(t):.2f} / {statistics.median(t):.2f} / {max(t):.2f})" if t else "-")
        lines.append(f"| {sigma} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def format_stages(rows: list[dict]) -> str:
    """Median seconds by planning stage in each cell, push-grasp planner (see :attr:`PlanResult.timing`)."""
    head = "| PG, median s by stage | " + " | ".join(STAGES) + " | total |"
    lines = ["Where push-grasp planning time goes (medians over the cell's plans; search = candidates, capture look-ups, sweeps and the rest)", "", head, "|---" * (len(STAGES) + 2) + "|"]
    for sigma in SIGMAS:
        for clutter in CLUTTER:
            sel = _cell(rows, sigma, clutter, "PG")
            if sel:
                med = [statistics.median(r[f"t_{k}"] for r in sel) for k in STAGES]
                lines.append(f"| {sigma} {clutter} | " + " | ".join(f"{v:.3f}" for v in med) + f" | {statistics.median(r['time_s'] for r in sel):.3f} |")
    return "\n".join(lines)


@dataclass(frozen=True)
class Target:
    """One of the issue's targets, checked on one reading's rows."""

    name: str
    ok: bool
    misses: tuple[str, ...]  # the cells (or rows) that miss it, with the figures


def _cell(rows: list[dict], sigma: str, clutter: str, planner: str) -> list[dict]:
    return [r for r in rows if r["sigma"] == sigma and r["clutter"] == clutter and r["planner"] == planner]


def _wins(rows: list[dict]) -> int:
    return sum(r["status"] == "success" for r in rows)


def check_targets(rows: list[dict], n: int) -> list[Target]:
    """The issue's targets on one reading: successes against the paper (scaled to ``n`` scenes) and TSR, and times.

    "Strictly more than the baseline at sigma3 and sigma4" is checked per row
    (summed over the clutter levels): the paper's own Table I has PG = TSR = 0
    in two sigma4 cells.
    """
    vs_paper, vs_tsr, strict, times = [], [], [], []
    for sigma in SIGMAS:
        pg_row = tsr_row = 0
        for clutter in CLUTTER:
            pg, tsr = _cell(rows, sigma, clutter, "PG"), _cell(rows, sigma, clutter, "TSR")
            if not pg or not tsr:
                continue
            k_pg, k_tsr = _wins(pg), _wins(tsr)
            pg_row, tsr_row = pg_row + k_pg, tsr_row + k_tsr
            paper = PAPER[(sigma, clutter)][1]
            if k_pg * 10 < paper * n:  # fractions: k_pg / n < paper / 10
                vs_paper.append(f"{sigma}/{clutter}: PG {k_pg}/{n} < paper {paper}/10")
            if k_pg < k_tsr:
                vs_tsr.append(f"{sigma}/{clutter}: PG {k_pg} < TSR {k_tsr}")
            for label, cell in (("PG", pg), ("TSR", tsr)):
                t = [r["time_s"] for r in cell]
                if statistics.median(t) >= TIME_MEDIAN or max(t) >= TIME_MAX:
                    times.append(f"{sigma}/{clutter} {label}: median {statistics.median(t):.2f} s, worst {max(t):.2f} s")
        if sigma in ("sigma3", "sigma4") and not pg_row > tsr_row:
            strict.append(f"{sigma}: PG {pg_row} <= TSR {tsr_row} over the row")
    return [
        Target("PG successes >= the paper's, every cell", not vs_paper, tuple(vs_paper)),
        Target("PG successes >= TSR's, every cell", not vs_tsr, tuple(vs_tsr)),
        Target("PG > TSR at sigma3 and sigma4 (each row)", not strict, tuple(strict)),
        Target(f"median < {TIME_MEDIAN} s and worst < {TIME_MAX} s, every cell and planner", not times, tuple(times)),
        _pg_speed(rows),
    ]


def _pg_speed(rows: list[dict]) -> Target:
    """The push-grasp planner's speed: its median plan, its slowest cell's median and its worst plan."""
    pg = [r["time_s"] for r in rows if r["planner"] == "PG"]
    misses = []
    if pg and statistics.median(pg) > PG_MEDIAN:
        misses.append(f"median {1e3 * statistics.median(pg):.0f} ms")
    for sigma in SIGMAS:
        for clutter in CLUTTER:
            t = [r["time_s"] for r in _cell(rows, sigma, clutter, "PG")]
            if t and statistics.median(t) > PG_CELL_MEDIAN:
                misses.append(f"{sigma}/{clutter} median {1e3 * statistics.median(t):.0f} ms")
    if pg and max(pg) > PG_WORST:
        misses.append(f"worst {max(pg):.2f} s")
    name = f"PG speed: median <= {1e3 * PG_MEDIAN:.0f} ms, every cell's median <= {1e3 * PG_CELL_MEDIAN:.0f} ms, worst <= {PG_WORST} s"
    return Target(name, not misses, tuple(misses))


def format_targets(targets: list[Target]) -> str:
    lines = ["Targets (the paper's Table I scaled to the scenes per cell):"]
    for t in targets:
        lines.append(f"- {'met' if t.ok else 'MISSED'}: {t.name}" + ("" if t.ok else ": " + "; ".join(t.misses)))
    return "\n".join(lines)
