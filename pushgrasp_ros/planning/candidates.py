"""Candidate generators: the hand poses a planner may use, found by cheap, vectorized checks.

For each push direction ``v`` over [0, 2 pi), aperture ``a`` and lateral
offset ``o`` (hand moved sideways by ``o``), all goal and obstacle samples are
put in the hand frame at once (numpy) and:

- push-grasp (:class:`PushGraspCandidates`): the hand backs up along ``-v``
  from over the goal until it is clear of every sample
  (``FindInitialHandPose``); every goal sample must be in the capture region;
  push distance = the largest needed;
- static (:class:`StaticCandidates`, the Uncertainty-TSR baseline): a hand
  pose that grasps every goal sample where it is (minimum push distance 0 for
  all), placed mid-way in the feasible range.

Capture look-up, planar overlap and planar sweep against the obstacle samples
and arm reach are vectorized over samples and candidates.  Candidates come
sorted: static grasps first, then by push distance, so the push-grasp
planner finds a plan whenever the static planner's candidate works.  A
generator also says which push lengths its candidate may use
(:meth:`pushes`): the stages are the same for both.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.hand import metres
from pushgrasp_ros.planning.clearance import ClearanceCache, covering_discs
from pushgrasp_ros.planning.context import PlanContext
from pushgrasp_ros.planning.options import PlannerKind

#: Largest entry count of one array of the candidate search (a chunk of push directions).
CHUNK_ELEMENTS = 200_000


@dataclass(frozen=True)
class Candidate:
    """A (direction, aperture, offset) choice that passed the cheap checks, with its back-up and push."""

    v: float  # push direction angle (rad, world)
    a_idx: int
    offset: float
    backoff: float  # hand origin = goal mean + offset * perp - backoff * v_hat
    distance: float
    static: bool
    #: Where the hand moves (rad, world); ``None``: along ``v``, palm first (a push).  A sweep
    #: (:mod:`pushgrasp_ros.planning.sweep`) moves the hand sideways, its side first.
    travel: float | None = None
    #: A sweep's aperture (m) where it is not ``a_idx``'s of the planner's apertures (the hand at
    #: its narrowest: :class:`~pushgrasp_ros.planning.sweep.SweepOptions`).
    aperture: float | None = None

    @property
    def travel_angle(self) -> float:
        return self.v if self.travel is None else self.travel


class CandidateList(Sequence):
    """The candidates of a search, best first, held as arrays: a :class:`Candidate` is made only when read.

    A plan reads its first few (``max_full_checks``); a search of Table I's scenes finds hundreds.
    Ordered as ``sorted(cands, key=lambda k: (not k.static, round(k.distance, 3), k.a_idx,
    abs(k.offset)))`` orders them, ties in the order they were found.
    """

    def __init__(self, v, a_idx, offset, backoff, distance, static):
        v, a_idx, offset = np.asarray(v, dtype=float), np.asarray(a_idx, dtype=np.int64), np.asarray(offset, dtype=float)
        backoff, distance, static = np.asarray(backoff, dtype=float), np.asarray(distance, dtype=float), np.asarray(static, dtype=bool)
        order = np.lexsort((np.abs(offset), a_idx, millimetres(distance), ~static))  # stable: ties keep their order
        self._cols = (v[order], a_idx[order], offset[order], backoff[order], distance[order], static[order])

    def __len__(self) -> int:
        return len(self._cols[0])

    def _at(self, i: int) -> Candidate:
        v, a, o, b, d, s = (c[i] for c in self._cols)
        return Candidate(float(v), int(a), float(o), float(b), float(d), bool(s))

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self._at(k) for k in range(*i.indices(len(self)))]
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"candidate {i} of {n}")
        return self._at(i % n)

    def __iter__(self) -> Iterator[Candidate]:
        return (self._at(k) for k in range(len(self)))


def millimetres(d: np.ndarray) -> np.ndarray:
    """``round(x, 3) * 1000`` of each x as an integer, exactly as Python's ``round`` gives it: numpy's
    ``rint(x * 1000)`` wherever the product is not within rounding error of a half."""
    scaled = d * 1000.0
    out = np.rint(scaled)
    frac = scaled - np.floor(scaled)
    for k in np.flatnonzero(np.abs(frac - 0.5) < 1e-6):
        out[k] = round(round(float(d[k]), 3) * 1000.0)
    return out.astype(np.int64)


def reach_checks(b, d, hand0, vh, shoulder, z_push, tool_to_wrist, reach, held=None, table_box=None):
    """Per row (one direction and lateral offset each): whether a hand backed up by ``b`` pushing ``d`` keeps the wrist within reach.

    ``hand0`` [r, 2]: the hand origin at the start of the push; ``vh`` [r, 2]: the push direction;
    ``tool_to_wrist``, ``reach``: the robot's (:class:`RobotModel`: the wrist lies that far behind
    the tool, at most ``reach`` from the shoulder).  ``held`` [k, 2]: the corners of where the goal's
    centre ends (the captured polygon, hand frame) and ``table_box`` (x_lo, x_hi, y_lo, y_hi): the
    table top less the goal's radius; a row whose push leaves a corner off it is not ok either (the
    goal would go over the edge).  The obstacle discs' overlap and sweep are the compiled kernel's
    (:mod:`pushgrasp_ros.planning.search_kernel`).
    """
    end = hand0 + d[:, None] * vh
    # The wrist at the push's start and end: within reach of the shoulder (the norm's sum in its order).
    p = np.stack([hand0, end])  # [2, r, 2]
    dx = p[..., 0] - tool_to_wrist * vh[:, 0] - shoulder[0]
    dy = p[..., 1] - tool_to_wrist * vh[:, 1] - shoulder[1]
    dz = z_push - shoulder[2]
    ok = ~np.any(np.sqrt(dx * dx + dy * dy + dz * dz) > reach - 0.005, axis=0)
    if held is not None:
        ph = np.column_stack([-vh[:, 1], vh[:, 0]])
        x_lo, x_hi, y_lo, y_hi = table_box
        held = np.asarray(held, dtype=float)
        c = end[None] + held[:, 0, None, None] * vh[None] + held[:, 1, None, None] * ph[None]  # [corners, r, 2]
        ok &= np.all((c[..., 0] >= x_lo) & (c[..., 0] <= x_hi) & (c[..., 1] >= y_lo) & (c[..., 1] <= y_hi), axis=0)
    return ok


def _search_kernel():
    """The search's obstacle checks: compiled ahead of time where built (:mod:`pushgrasp_ros.compiled`), else numba's JIT."""
    from pushgrasp_ros.compiled import SEARCH, kernel

    return kernel(SEARCH)


def search_candidates(ctx: PlanContext, clearance_cache: ClearanceCache, pushes: bool) -> tuple[CandidateList, dict[str, int]]:
    """Candidates that pass every cheap, vectorized check, best first, and the reject counts by check.

    The counts also name the obstacles that the overlap and sweep checks rejected for:
    ``counts["blockers"]`` maps an object id to the candidates its samples rejected (the
    planar part of the negative goal region, :mod:`pushgrasp_ros.planning.rearrange`).

    ``pushes``: push-grasps as well as static grasps (the push-grasp planner),
    else static grasps alone (TSR).  Raises :class:`DeadlinePassed` once the
    request's deadline has passed (checked per chunk of push directions).
    """
    opts = ctx.options
    robot = ctx.robot
    goal_obj, samples, regions, deadline = ctx.goal, ctx.distinct, ctx.regions, ctx.deadline
    objects = ctx.scene.objects
    g = samples[goal_obj.id]  # [n, 3]
    mean = np.asarray(goal_obj.pose[:2], dtype=float)
    obstacles = [(o, samples[o.id]) for o in objects if o.id != goal_obj.id]
    discs = [covering_discs(o, s) for o, s in obstacles]
    obs_xy = np.concatenate([d[0] for d in discs]) if discs else np.zeros((0, 2))  # [m, 2]
    owner = np.concatenate([np.full(len(d[0]), k) for k, d in enumerate(discs)]) if discs else np.zeros(0, dtype=int)  # disc -> obstacle
    # Discs inflated by the clearance: a hand clear of them at its start keeps that distance
    # from every sample; the push's sweep is checked against the discs themselves.
    obs_r0 = np.concatenate([d[1] for d in discs]) if discs else np.zeros(0)  # [m]
    obs_r = obs_r0 + opts.clearance
    goal_xy, goal_r = covering_discs(goal_obj, g)
    margins = robot.config.grasp  # the hand's own: palm clearance, static centre depth, capture margin
    goal_r = goal_r + margins.palm_clearance
    # A static grasp's far bound: where a line holds its object on contact (b >= x_ref), b is the
    # capture polygon's far edge less the capture margin; a static grasp wants the centre depth.
    static_shift = margins.capture_margin - margins.centre_depth
    X_WB = robot.X_WB
    shoulder = X_WB.act(robot.shoulder)
    arm = (robot.tool_to_wrist, robot.arm_reach)
    z_push = robot.config.table.height + robot.config.push_height
    t = ctx.scene.table  # the scene's table top: the goal is pushed along it
    r_goal = float(goal_obj.solid.planar_radius)
    table_box = (t.center[0] - t.size[0] / 2 + r_goal, t.center[0] + t.size[0] / 2 - r_goal, t.center[1] - t.size[1] / 2 + r_goal, t.center[1] + t.size[1] / 2 - r_goal)
    found: list[tuple[np.ndarray, ...]] = []  # per chunk: (v, a_idx, offset, backoff, distance, static) of its candidates
    rejects = {"capture": 0, "overlap": 0, "sweep": 0, "reach": 0}
    blocked = np.zeros(len(obstacles), dtype=int)  # per obstacle: candidates its discs rejected
    dirs = np.radians(np.arange(0.0, 360.0, opts.direction_step_deg))
    rel, orel, grel = g[:, :2] - mean, obs_xy - mean, goal_xy - mean  # [n, 2] relative to the goal's mean
    ng, nobs = len(g), len(obs_xy)
    for a_idx, (a, region) in enumerate(regions):
        held = (region.planar_hand.captured_polygon, table_box)  # where the goal's centre ends: kept on the table
        clearance = clearance_cache.table(a, region.planar_hand, np.concatenate([obs_r0, obs_r, goal_r]))
        offsets = np.arange(-a / 2, a / 2 + 1e-9, opts.offset_step)
        no = len(offsets)
        # Beyond this lateral distance from the goal's mean a disc clears the hand at every offset.
        lateral_reach = clearance.reach + obs_r + np.max(np.abs(offsets)) + 3 * clearance.dy
        # Directions in chunks, every offset and sample of a chunk at once; a chunk's arrays
        # stay below CHUNK_ELEMENTS entries each, so a scene of many samples costs time, not memory.
        chunk = max(1, CHUNK_ELEMENTS // (no * max(ng, nobs, len(goal_r), 1)))
        for j0 in range(0, len(dirs), chunk):
            deadline.check(f"in the candidate search (aperture {metres(a)} m of {len(regions)})")
            vs = dirs[j0 : j0 + chunk]
            VH = np.column_stack([np.cos(vs), np.sin(vs)])  # push directions [nd, 2]
            PH = np.column_stack([-np.sin(vs), np.cos(vs)])  # their left normals
            # Hand frame with its origin at the goal's mean (b = 0, o = 0): x along the push.
            gx0, gy0 = rel @ VH.T, rel @ PH.T  # [ng, nd]
            gx0, gy0 = gx0.T, gy0.T  # [nd, ng]
            gth = g[None, :, 2] - vs[:, None]
            ox0, oy0 = (orel @ VH.T).T, (orel @ PH.T).T  # [nd, nobs]
            # Discs laterally clear of the hand at every offset of the chunk cannot overlap or
            # be swept (their clearance is -inf/+inf): they are left out of this chunk.
            near = np.any(np.abs(oy0) < lateral_reach[None, :], axis=0)
            ox0, oy0, c_r, c_r0, c_own = ox0[:, near], oy0[:, near], obs_r[near], obs_r0[near], owner[near]
            cap_all = region.captures_at(gy0, gth, np.isfinite(gx0), offsets)  # [nd, no]: every goal sample captured
            rejects["capture"] += int(np.sum(~cap_all))
            if not cap_all.any():
                continue
            # Every (direction, offset) that captures, in that order (rows): static and push candidates'
            # back-up b and push distance d, then the overlap, sweep and reach checks, as arrays.
            J, K = np.nonzero(cap_all)
            off, vh_r = offsets[K], VH[J]
            gx = gx0[J]  # [m, ng]
            xr, bl, _ = region.line_bounds_at(gy0[J] - off[:, None], gth[J], np.isfinite(gx))
            lo_r = np.max(xr - gx, axis=1)  # smallest back-up clear of every goal sample
            # ... and at least `clearance` from each (the goal's inflated discs ahead of the hand).
            gdx0, gdy0 = (grel @ VH.T).T, (grel @ PH.T).T
            gfront, _ = clearance(gdy0[J] - off[:, None], goal_r)  # [m, goal discs]
            lo_r = np.maximum(lo_r, np.max(gfront - gdx0[J], axis=1))
            hi_r = np.min(bl - gx, axis=1)  # largest back-up with every sample in the hand
            if static_shift != 0.0:
                hi_r = np.min(np.where(bl >= xr, bl + static_shift, -np.inf) - gx, axis=1)
            side = mean[None, :] + off[:, None] * PH[J]  # hand origin before the back-up
            static_ok = lo_r <= hi_r
            b_s = np.where(static_ok, (lo_r + hi_r) / 2, lo_r)  # no static grasp where not static_ok (and no inf - inf)
            # Per row, over the near discs (the compiled kernel): the push's back-up past the discs
            # ahead and its length; whether each kind's hand overlaps a disc at its start and the push
            # sweeps into one; and per obstacle, the valid candidates its discs reject.
            m = len(J)
            b_p, d_p = np.empty(m), np.empty(m)
            hit_s, hit_p, sweep_p = np.empty(m, dtype=bool), np.empty(m, dtype=bool), np.empty(m, dtype=bool)
            front_tab, back_tab, y0s, ns, width, dy = clearance.flat
            _search_kernel().obstacle_rows(
                J.astype(np.int64), off, np.ascontiguousarray(ox0), np.ascontiguousarray(oy0), clearance.rows_of(c_r), clearance.rows_of(c_r0), c_own.astype(np.int64),
                front_tab, back_tab, y0s, ns, width, dy, lo_r, b_s, static_ok, float(opts.backoff_margin),
                np.ascontiguousarray(gx0), np.ascontiguousarray(bl), float(region.dmax), len(obstacles), bool(pushes), b_p, d_p, hit_s, hit_p, sweep_p, blocked,
            )  # fmt: skip
            no_sweep = np.zeros(m, dtype=bool)
            s_chk = (hit_s, no_sweep, reach_checks(b_s, np.zeros(m), side - b_s[:, None] * vh_r, vh_r, shoulder, z_push, *arm, *held))
            # Per row and kind (static, then push): is it a candidate of that kind, its back-up,
            # push, checks; rows in order, static before push.
            kinds = [(static_ok, b_s, np.zeros(m), np.ones(m, dtype=bool), s_chk)]
            if pushes:
                p_chk = (hit_p, sweep_p, reach_checks(b_p, d_p, side - b_p[:, None] * vh_r, vh_r, shoulder, z_push, *arm, *held))
                rejects["capture"] += int(np.sum(d_p > region.dmax))
                p_valid = (d_p <= region.dmax) & ~(static_ok & (d_p == 0.0))
                kinds.append((p_valid, b_p, d_p, d_p == 0.0, p_chk))
            else:
                rejects["capture"] += int(np.sum(~static_ok))
            valid = np.column_stack([k[0] for k in kinds])  # [m, kinds]
            overlap = np.column_stack([k[4][0] for k in kinds]) & valid
            swept = np.column_stack([k[4][1] for k in kinds]) & valid & ~overlap
            reached = np.column_stack([k[4][2] for k in kinds]) & valid & ~overlap & ~swept
            rejects["overlap"] += int(overlap.sum())
            rejects["sweep"] += int(swept.sum())
            rejects["reach"] += int(np.sum(valid & ~overlap & ~swept & ~reached))
            i, kind = np.nonzero(reached)  # row by row, static before push
            if len(i):
                b, d, static = (np.column_stack([k[col] for k in kinds])[i, kind] for col in (1, 2, 3))
                found.append((vs[J[i]], np.full(len(i), a_idx), off[i], b, d, static))
    # Static grasps first, then by push distance; widest aperture and centred offset break ties.
    cols = [np.concatenate([f[c] for f in found]) if found else np.zeros(0) for c in range(6)]
    out = CandidateList(*cols)
    rejects["blockers"] = {o.id: int(n) for (o, _), n in zip(obstacles, blocked, strict=True) if n}
    return out, rejects


class StaticCandidates:
    """The Uncertainty-TSR baseline: static hand poses that grasp every goal sample where it is."""

    kind = PlannerKind.TSR
    describes = "static hand pose grasps every goal sample"

    def __init__(self, clearance_cache: ClearanceCache):
        self.clearance_cache = clearance_cache

    def candidates(self, ctx: PlanContext) -> tuple[Sequence[Candidate], dict[str, int]]:
        return search_candidates(ctx, self.clearance_cache, pushes=False)

    def pushes(self, ctx: PlanContext, cand: Candidate, region: CaptureRegion) -> list[list[float]]:
        """Push lengths (m) to try, in runs: a run ends at a failed path or sweep (a longer push fails
        too) and goes on after a failed close or lift.  A static grasp is its own run of one."""
        return [[cand.distance]]


class PushGraspCandidates(StaticCandidates):
    """The paper's planner: push-grasps (and static grasps), each push long enough to capture every goal sample.

    With ``min_push``, a push of at least that length is tried first (a longer
    push captures what a shorter does); the candidate's own push is the
    fall-back.  Each run extends its push by up to ``extend_steps`` steps of
    ``extend_step`` within D_max: where the closing fingers or the lift would
    hit an obstacle, a longer push carries the goal further from the clutter.
    """

    kind = PlannerKind.PUSHGRASP
    describes = "push-grasp captures every goal sample"

    def candidates(self, ctx: PlanContext) -> tuple[Sequence[Candidate], dict[str, int]]:
        return search_candidates(ctx, self.clearance_cache, pushes=True)

    def pushes(self, ctx: PlanContext, cand: Candidate, region: CaptureRegion) -> list[list[float]]:
        opts = ctx.options
        firsts = [cand.distance]
        if min(opts.min_push, region.dmax) > cand.distance:
            firsts.insert(0, min(opts.min_push, region.dmax))
        ext = [k * opts.extend_step for k in range(1, opts.extend_steps + 1)]
        return [[first] + [first + e for e in ext if first + e <= region.dmax] for first in firsts]
