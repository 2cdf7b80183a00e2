"""Sweep: push an obstacle sideways with the side of the open hand, out of the negative region.

The hand keeps the push height and moves along its own y axis, its outer
finger first (``side`` +1: its left, -1: its right).  In the sweep's frame (x
along the motion) the planar hand's parts, turned by a quarter, are a pusher
like any other: :class:`~pushgrasp_ros.mechanics.push.Pusher` integrates the
quasi-static push of each of the object's samples, and where they end is the
object's pose distribution afterwards.  The sweep's capture estimate is the
fraction of those samples that end clear of the negative region and on the
table.

The stages are the planner's (start IK against every sample, the sweep's
path and swept hand against the other objects' samples, approach, timing,
collision estimate) with the mechanics in place of the close and a rise of
the open hand in place of the lift.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.hand.barrett import Capsule, PlanarHand, planar_hand
from pushgrasp_ros.mechanics.push import Pusher, PushOptions
from pushgrasp_ros.mechanics.topple import PusherPart, first_contact_paired, footprint_of, half_width, push_heights, tips
from pushgrasp_ros.planning.actions import PoseDistribution
from pushgrasp_ros.planning.candidates import Candidate
from pushgrasp_ros.planning.clearance import clear_of_others, clearance_points, covering_discs, nearest_other
from pushgrasp_ros.planning.context import PlanContext, first_distinct
from pushgrasp_ros.planning.negative import NegativeRegion
from pushgrasp_ros.planning.stages import Draft, Reject, Segment, Stage, TimeParameterisation, clear_rise, straight_line


@dataclass(frozen=True)
class SweepOptions:
    """directions: sweep directions tried (deg step over [0, 360)); pushes: how far (m) the hand
    pushes past its first contact; samples: object samples pushed through the mechanics,
    each at every finger-object friction of ``frictions`` and shifted sideways by 0 and
    +-``jitter`` (m);
    min_estimate: the smallest fraction of them that must end clear of the negative region;
    spacing: the least gap (m) between the swept object, on its way and at its end, and every
    other object's samples; base_clearance: the least distance (m) of its end from the base axis;
    narrowest: also sweep with the hand at its narrowest aperture (its ``min_aperture``);
    max_nudge: how far (m) the swept object may push the task's ``nudge`` object (the goal of a
    rearrangement, round) past ``spacing``: each of its samples that the swept object comes nearer
    than ``spacing`` is moved away along the line between them until it is ``spacing`` clear, and
    those samples are its distribution afterwards; a sample it would push farther rejects the sweep."""

    direction_step_deg: float = 22.5
    pushes: tuple[float, ...] = (0.08, 0.12, 0.16, 0.20)
    samples: int = 8
    jitter: float = 0.01
    frictions: tuple[float, ...] = (0.1, 0.8)
    min_estimate: float = 0.4
    spacing: float = 0.005
    base_clearance: float = 0.35
    narrowest: bool = True
    max_nudge: float = 0.03


@dataclass(frozen=True)
class SweepTask:
    """negative: the region to clear; nudge: an object (round) that the swept object may push
    by up to ``options.max_nudge``, its distribution propagated (:class:`SweepMechanics`)."""

    negative: NegativeRegion | None
    options: SweepOptions = SweepOptions()
    nudge: str | None = None


def side_pusher(hand: PlanarHand, side: int) -> PlanarHand:
    """The planar hand in the sweep's frame (x: the motion, the hand's ``side`` first): its parts turned by a quarter."""

    def turn(p):
        return (side * p[1], -side * p[0])

    caps = tuple(Capsule(f"side_{c.name}", turn(c.p0), turn(c.p1), c.radius) for c in hand.capsules + hand.body)
    # No capture polygon (nothing is grasped); a point at the origin keeps the pusher's roll-out test off.
    return PlanarHand(hand.aperture, caps, np.zeros((3, 2)), hand.geometry)


@functools.lru_cache(maxsize=64)
def side_parts(parts: tuple[PusherPart, ...], side: int) -> tuple[PusherPart, ...]:
    """The hand's 3-D pusher parts (:meth:`~pushgrasp_ros.robot.model.RobotModel.pusher_parts`) in the
    sweep's frame, turned as :func:`side_pusher` turns the planar hand: their heights are the same.
    Cached (the parts keep their profiles from one sweep to the next)."""
    R = np.array([[0.0, side], [-side, 0.0]])  # (x, y) -> (side y, -side x), a quarter turn
    out = []
    for p in parts:
        surface = None if p.surface is None else np.column_stack([p.surface[:, :2] @ R.T, p.surface[:, 2]])
        out.append(PusherPart(p.polygon @ R.T, p.bottom, p.top, surface))
    return tuple(out)


def _lead(pusher: PlanarHand) -> float:
    """How far (m) ahead of the tool origin the pusher reaches along the motion."""
    return max(max(c.p0[0], c.p1[0]) + c.radius for c in pusher.capsules)


def _contacts_y(pusher: PlanarHand) -> tuple[float, float]:
    """Where (sweep-frame y, m) the object's centre may meet the hand's side: at the part that
    leads (a Barrett finger's knuckle), and half-way from the palm's line to it, where it slides
    along the proximal link into the corner by the palm."""
    lead = max((p for c in pusher.capsules for p in (c.p0, c.p1)), key=lambda p: p[0])
    return float(lead[1]), float(lead[1]) / 2


def sweep_tips(ctx: PlanContext, aperture: float, side: int, starts: np.ndarray) -> np.ndarray:
    """Whether the hand's ``side`` at ``aperture``, where it first meets any of the object's samples
    ``starts`` [..., n, 3] (the sweep's frame, each shifted sideways by 0 and +-the jitter), pushes it
    high enough to tip it on a table of friction up to ``support_friction``
    (:mod:`~pushgrasp_ros.mechanics.topple`): [...], one answer per leading index (a sweep's samples)."""
    starts = np.asarray(starts, dtype=float)
    lead = starts.shape[:-2]
    mu = ctx.options.support_friction
    if mu <= 0.0:
        return np.zeros(lead, dtype=bool)
    footprint = footprint_of(ctx.goal.solid)
    parts = list(side_parts(tuple(ctx.robot.pusher_parts(aperture)), side))
    half, height = half_width(footprint), ctx.goal.spec.height
    if not tips(half, push_heights(parts, height)[1], mu):
        return np.zeros(lead, dtype=bool)  # nothing of the side it can meet pushes that high
    jitter = ctx.task.data.options.jitter
    ys = np.stack([starts[..., 1] + dy for dy in (-jitter, 0.0, jitter)], axis=-1)  # [..., n, 3]
    thetas = np.broadcast_to(starts[..., 2:3], ys.shape)
    h = first_contact_paired(parts, footprint, height, ys.ravel(), thetas.ravel()).reshape(*lead, -1)
    return np.any(tips(half, h, mu), axis=-1)


def side_of(cand: Candidate) -> int:
    """The side of the hand that leads a sweep candidate: +1 its left, -1 its right."""
    return 1 if math.isclose((cand.travel - cand.v) % (2 * math.pi), math.pi / 2, abs_tol=1e-6) else -1


def sweep_starts(samples: np.ndarray, h0: np.ndarray, u: float) -> np.ndarray:
    """The object's samples [n, 3] (world) in the sweep's frame: x along the motion ``u`` from the tool's start ``h0``."""
    uh, lh = np.array([math.cos(u), math.sin(u)]), np.array([-math.sin(u), math.cos(u)])
    rel = samples[:, :2] - h0
    return np.column_stack([rel @ uh, rel @ lh, samples[:, 2] - u])


class SweepCandidates:
    """Sweeps of the object: directions, the hand's side, push lengths; the object's samples on the side's middle."""

    describes = "sweep moves the object"

    def candidates(self, ctx: PlanContext) -> tuple[list[Candidate], dict]:
        opts: SweepOptions = ctx.task.data.options
        aps = ctx.options.apertures
        a_idx = len(aps) // 2
        # The hand at the middle of the planner's apertures and, where asked, at its narrowest (a
        # BarrettHand's fingers folded in front of the palm: 12 cm across, not 22 at 0.18 m), which
        # fits where neighbours stand 1-4 cm from the object.
        hands = [(None, planar_hand(aps[a_idx], ctx.robot.hand))]
        if opts.narrowest:
            narrow = float(ctx.robot.hand.min_aperture)
            hands.append((narrow, planar_hand(narrow, ctx.robot.hand)))
        obj = ctx.goal
        samples = ctx.distinct[obj.id]
        mean = np.asarray(obj.pose[:2], dtype=float)
        r = obj.solid.planar_radius
        out = []
        table = ctx.scene.table
        base = ctx.robot.X_WB.translation[:2]
        # The other objects' samples as discs, and the hand's discs: the start and the sweep kept clear of them.
        others = [covering_discs(o, ctx.distinct[o.id]) for o in ctx.scene.objects if o.id != obj.id]
        oxy = np.concatenate([d[0] for d in others]) if others else np.zeros((0, 2))
        orad = np.concatenate([d[1] for d in others]) if others else np.zeros(0)
        counts = {"capture": 0, "overlap": 0, "sweep": 0, "reach": 0, "blockers": {}}

        shoulder = ctx.robot.X_WB.act(ctx.robot.shoulder)

        def reachable(h: np.ndarray, v: float) -> bool:
            """The wrist behind the tool within the arm's reach, and the hand not turned back towards the base
            (the arm reaches over its own base for no push of ours: the IK fails there)."""
            x = np.array([math.cos(v), math.sin(v)])
            out = h - shoulder[:2]
            if x @ out < -0.3 * np.linalg.norm(out):
                return False
            wrist = np.array([h[0] - ctx.robot.tool_to_wrist * x[0], h[1] - ctx.robot.tool_to_wrist * x[1], ctx.z_push])
            return bool(np.linalg.norm(wrist - shoulder) <= ctx.robot.arm_reach - 0.005)

        def clear(hand_pts: np.ndarray, h: np.ndarray, v: float, extra: float, move: np.ndarray | None = None) -> bool:
            """Whether the hand's discs at yaw ``v``, the tool at ``h`` (and, with ``move`` [2], all along
            the straight motion from there by ``move``), keep ``extra`` (m) from every other object's disc."""
            if not len(oxy):
                return True
            c, s_ = math.cos(v), math.sin(v)
            a = h + hand_pts[:, :1] * np.array([c, s_]) + hand_pts[:, 1:2] * np.array([-s_, c])  # [p, 2] the discs' centres
            need = hand_pts[:, 2:3] + orad[None] + extra  # [p, m]
            if move is None:
                return bool(np.all(np.linalg.norm(a[:, None] - oxy[None], axis=2) > need))
            # Each disc's centre moves along a segment a -> a + move: the distance of each other disc to it.
            t = np.clip(((oxy[None] - a[:, None]) @ move) / float(move @ move), 0.0, 1.0)  # [p, m]
            closest = a[:, None] + t[..., None] * move
            return bool(np.all(np.linalg.norm(closest - oxy[None], axis=2) > need))

        for aperture, hand in hands:
            hand_pts = clearance_points(hand)
            for u_deg in np.arange(0.0, 360.0, opts.direction_step_deg):
                u = math.radians(u_deg)
                uh, lh = np.array([math.cos(u), math.sin(u)]), np.array([-math.sin(u), math.cos(u)])
                for side in (1, -1):
                    pusher = side_pusher(hand, side)
                    v = u - side * math.pi / 2  # the hand's yaw: its `side` faces u
                    ahead = (samples[:, :2] - mean) @ uh
                    backoff = _lead(pusher) + ctx.options.clearance + r + max(0.0, -float(ahead.min())) + 0.01
                    # The samples' middle where the side meets it: h0 = mean + offset * left(u) - backoff * u.
                    for push, offset in ((p_, -y) for y in _contacts_y(pusher) for p_ in opts.pushes):
                        gap = backoff - _lead(pusher) - r
                        d = gap + push
                        end = mean + push * uh
                        # Cheap checks: the object's nominal end on the table, away from the base.
                        if not table.holds(end, r + 0.03):
                            continue
                        if np.linalg.norm(end - base) < 0.35:
                            continue
                        h0 = mean + offset * lh - backoff * uh
                        if not reachable(h0, v) or not reachable(h0 + d * uh, v):
                            counts["reach"] += 1
                            continue
                        if not clear(hand_pts, h0, v, ctx.options.clearance):
                            counts["overlap"] += 1
                            continue
                        if d > 0.02 and not clear(hand_pts, h0 + 0.02 * uh, v, 0.0, (d - 0.02) * uh):
                            counts["sweep"] += 1
                            continue
                        out.append((push, Candidate(float(v), a_idx, float(offset), float(backoff), float(d), False, travel=float(u), aperture=aperture)))
        # The nominal ends with the most room first: farthest from the negative region and from the
        # others' samples (each counted up to `room`), then the shorter pushes.
        neg = ctx.task.data.negative
        ends = np.array([mean + p * np.array([math.cos(c.travel), math.sin(c.travel)]) for p, c in out]).reshape(-1, 2)
        room = 0.05 if neg is not None else 0.10
        gaps = np.full(len(ends), room)
        if neg is not None:
            gaps = np.minimum(gaps, neg.planar_gap(ends, r))
        if len(oxy) and len(ends):
            gaps = np.minimum(gaps, (np.linalg.norm(ends[:, None] - oxy[None], axis=2) - orad[None]).min(axis=1) - r)
        out = [o for _, o in sorted(zip(gaps, out, strict=True), key=lambda t: (-round(float(t[0]), 3), t[1][0]))]
        return self._tipping_last(ctx, [c for _, c in out]), counts

    @staticmethod
    def _tipping_last(ctx: PlanContext, cands: list[Candidate]) -> list[Candidate]:
        """``cands`` with those whose side tips the object (:func:`sweep_tips`, the mechanics' first
        check) after the others, each group in its order: a tall, thin box (a sugar box) tips under
        most sweeps, and those would fill the full checks before one that does not.  Judged at once
        for all the candidates of each aperture and side."""
        samples = first_distinct(ctx.samples[ctx.goal.id], ctx.task.data.options.samples)
        # Where the side meets a sample depends on the sweep's direction and offset, not on how far
        # it pushes: each (aperture, side, direction, offset) is judged once, each aperture and side at once.
        lines: dict[tuple, dict[tuple, Candidate]] = {}  # (aperture, side) -> (direction, offset) -> a candidate
        for c in cands:
            lines.setdefault((Draft.aperture_of(ctx, c), side_of(c)), {}).setdefault((c.travel, c.offset), c)
        verdict: dict[tuple, bool] = {}
        for (aperture, side), by_line in lines.items():
            starts = np.stack([sweep_starts(samples, Draft.start_of(ctx, c), u) for (u, _), c in by_line.items()])
            for line, t in zip(by_line, sweep_tips(ctx, aperture, side, starts), strict=True):
                verdict[aperture, side, *line] = bool(t)
        tipping = [verdict[Draft.aperture_of(ctx, c), side_of(c), c.travel, c.offset] for c in cands]
        return [c for c, t in zip(cands, tipping, strict=True) if not t] + [c for c, t in zip(cands, tipping, strict=True) if t]

    def pushes(self, ctx: PlanContext, cand: Candidate, region) -> list[list[float]]:
        return [[cand.distance]]


class SweepMechanics(Stage):
    """Where the sweep leaves the object: each sample pushed by the hand's side (quasi-static)."""

    name, title = "mechanics", "sweep mechanics"
    STAYS = "sweep: too few pushed samples end clear of the negative region, on the table"
    INTO = "sweep: the object is pushed into another object's samples"
    TIPS = "sweep: the hand's side meets the object high enough to tip it over"
    reasons = (STAYS, INTO, TIPS)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        task: SweepTask = ctx.task.data
        side = side_of(draft.cand)
        hand = side_pusher(planar_hand(draft.aperture, ctx.robot.hand), side)
        u = draft.cand.travel
        uh, lh = np.array([math.cos(u), math.sin(u)]), np.array([-math.sin(u), math.cos(u)])
        samples = first_distinct(ctx.samples[ctx.goal.id], task.options.samples)
        starts = sweep_starts(samples, draft.h0, u)
        if sweep_tips(ctx, draft.aperture, side, starts):  # (the candidates put those that tip last)
            return self.reject(self.TIPS)
        # Each sample at both ends of the finger friction's range (with little the object slides along
        # the hand's side, with much it sticks) and moved sideways by +-`jitter`: where the side meets
        # it at a knuckle, a small shift decides which way it slides (MuJoCo showed both).
        shifts = [np.array([0.0, dy, 0.0]) for dy in (-task.options.jitter, 0.0, task.options.jitter)]
        pushers = {mu: Pusher(hand, ctx.goal.spec.footprint(), PushOptions(mu_c=mu)) for mu in task.options.frictions}
        n = len(task.options.frictions) * len(starts) * len(shifts)
        # Every run at once (the compiled kernel), then judged a sample at a time, in the same order.
        shifted = np.concatenate([starts + dp for dp in shifts])  # [shift, sample]
        by_mu = {mu: pushers[mu].simulate_many(shifted, draft.distance, stop_when_stable=False, compiled=True) for mu in task.options.frictions}
        ends, good, ways, paths = [], 0, [], []
        for i in range(len(starts)):  # a sample at a time; stop once too few can end clear
            runs = [by_mu[mu][j * len(starts) + i] for mu in task.options.frictions for j in range(len(shifts))]
            world = np.array([self._world(draft, run.poses[-1], run.s[-1], uh, lh, u) for run in runs])
            ends.append(world)
            way = self._way(draft, runs, uh, lh, u)
            ways.append(way)
            paths.append(np.concatenate([way.reshape(len(runs), -1, 3), world[:, None]], axis=1))
            hit = self._pushed_into(ctx, task, way)
            if hit is not None:
                return self.reject(self.INTO, hit)
            good += int(self._clear(ctx, task, draft, world).sum())
            if good + n - sum(map(len, ends)) < task.options.min_estimate * n:
                return self.reject(self.STAYS)
        draft.nudged = {}
        if task.nudge is not None:
            nudged = nudge_samples(ctx, task, np.concatenate(ways))
            if isinstance(nudged, str):
                return self.reject(self.INTO, nudged)
            if nudged is not None:
                draft.nudged = {task.nudge: PoseDistribution.of(nudged)}
        world = np.concatenate(ends)
        draft.object_runs = np.concatenate(paths)  # each run's way and end, for the collision estimate
        est = good / n
        draft.after, draft.estimate = PoseDistribution.of(world), est
        draft.goal_end = tuple(float(v) for v in PoseDistribution.of(world).mean)
        return Segment(self.name)

    def _way(self, draft: Draft, runs: list, uh, lh, u: float) -> np.ndarray:
        """The swept object's poses [k, 3] (world) along each run: five a run after its start (where it stands now is not its way)."""
        way = []
        for run in runs:
            idx = np.linspace(0, len(run.s) - 1, 6).round().astype(int)[1:]
            way += [self._world(draft, run.poses[i], run.s[i], uh, lh, u) for i in idx]
        return np.array(way)

    def _pushed_into(self, ctx: PlanContext, task: SweepTask, way: np.ndarray) -> str | None:
        """The other object (not the task's ``nudge``) that the swept object comes within ``spacing`` of
        on its way or where it ends, in any run (it would push it: the same rule as the hand's); ``None``: none."""
        ok = clear_of_others(ctx, ctx.goal, way, task.options.spacing, skip=task.nudge)
        return None if ok.all() else nearest_other(ctx, way[~ok][0], skip=task.nudge)

    def _clear(self, ctx: PlanContext, task: SweepTask, draft: Draft, world: np.ndarray) -> np.ndarray:
        """Per run: the object ends on the table, away from the base and clear of the negative region."""
        r = ctx.goal.solid.planar_radius
        ok = ctx.scene.table.holds(world[:, :2], r + 0.02)
        ok &= np.linalg.norm(world[:, :2] - ctx.robot.X_WB.translation[:2], axis=1) > task.options.base_clearance
        if task.negative is not None and ok.any():
            ok[ok] &= ~task.negative.hits(ctx.goal.obstacle(), world[ok])
        return ok

    @staticmethod
    def _world(draft: Draft, pose: np.ndarray, s: float, uh: np.ndarray, lh: np.ndarray, u: float) -> np.ndarray:
        """A pose in the hand's frame, the hand ``s`` (m) into the sweep, in the world."""
        h = draft.h0 + s * uh
        return np.array([h[0] + pose[0] * uh[0] + pose[1] * lh[0], h[1] + pose[0] * uh[1] + pose[1] * lh[1], pose[2] + u])


def nudge_samples(ctx: PlanContext, task: SweepTask, way: np.ndarray) -> np.ndarray | str | None:
    """The task's ``nudge`` object's samples after the swept object's ``way`` [k, 3] (every run's poses):
    each one it comes nearer than ``spacing`` moved straight away from the nearest of its covering
    discs until ``spacing`` clear; ``None`` where it comes near none.  Where one would move more
    than ``max_nudge``, or end within ``spacing`` of a third object's samples: that object's name
    (the sweep pushes it too far, or pushes it into another)."""
    o = ctx.scene.object(task.nudge)
    # Its own samples, also under risk-bounded checks (which see it at its mean alone): they are its distribution.
    samples = np.unique(np.asarray(ctx.samples[o.id], dtype=float), axis=0)
    spacing, r = task.options.spacing, float(o.solid.planar_radius)
    xy, rad = covering_discs(ctx.goal, way)
    d = samples[:, None, :2] - xy[None]  # [n, k, 2] from each disc of the way to each sample's centre
    dist = np.linalg.norm(d, axis=2)
    depth = rad[None] + r + spacing - dist  # how far inside spacing each sample is of each disc
    j = np.argmax(depth, axis=1)
    push = depth[np.arange(len(samples)), j]
    if not np.any(push > 0.0):
        return None
    if float(push.max()) > task.options.max_nudge:
        return o.id
    away = d[np.arange(len(samples)), j] / np.maximum(dist[np.arange(len(samples)), j], 1e-9)[:, None]
    out = samples.copy()
    moved = push > 0.0
    out[moved, :2] += push[moved, None] * away[moved]
    ok = clear_of_others(ctx, o, out[moved], spacing, skip=ctx.goal.id)
    if not ok.all():
        return nearest_other(ctx, out[moved][~ok][0], skip=ctx.goal.id, of=o.id) or o.id
    return out


class Rise(Stage):
    """The open hand straight up after the sweep until its fingers clear the object's top
    (:func:`~pushgrasp_ros.planning.stages.clear_rise`), against the other objects' samples and the table."""

    name, title = "lift", "rise after the sweep"
    NO_PATH = "rise: no smooth IK"
    HIT = "rising hand hits an obstacle sample or the table"
    reasons = (NO_PATH, HIT)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        robot, hq = ctx.robot, draft.hand_open
        q_end = draft.push.path[-1]
        X0 = robot.tool_pose(robot.full_q(q_end, hq))
        path, hit = straight_line(ctx, X0, X0.translation + np.array([0.0, 0.0, clear_rise(ctx, draft.aperture)]), q_end, hq)
        if not path.ok:
            return self.reject(self.NO_PATH)
        if hit is not None:
            return self.reject(self.HIT, hit)
        draft.lift = path
        return Segment(self.name, path.path, path.waypoints, hq)


class SweepTiming(TimeParameterisation):
    """The trajectory of open, approach, sweep, retreat: the push's and the lift's, named as what they are here."""

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        out = super().check(ctx, draft)
        names = {"push": "sweep", "lift": "retreat"}
        draft.trajectory.stages = [(names.get(n, n), a, b) for n, a, b in draft.trajectory.stages]
        return out
