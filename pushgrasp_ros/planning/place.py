"""Pick-and-place of an obstacle: its push-grasp and lift, then the place stage (carry, put down, release, retreat).

The hand keeps its orientation from the close to the release, so the held
object only translates: it is set down where the push left it in the hand,
moved by the carry's translation.  Its pose distribution afterwards is that
of the goal samples pushed into the hand by the quasi-static mechanics,
moved the same way (:func:`~pushgrasp_ros.planning.holding.pushed_poses`).

A spot is free when the placed samples stand on the table (a margin inside
its edge), clear of the robot's base, of every other object's samples, and
of the negative region (every later action's swept volume,
:class:`~pushgrasp_ros.planning.negative.NegativeRegion`), and the wrist can
reach it.  Spots are tried nearest first (the shortest carry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.mechanics.topple import footprint_of
from pushgrasp_ros.planning.actions import PoseDistribution
from pushgrasp_ros.planning.clearance import clear_of_others, covering_discs, nearest_other
from pushgrasp_ros.planning.context import PlanContext
from pushgrasp_ros.planning.holding import lifted_goal_hit, pushed_poses
from pushgrasp_ros.planning.negative import NegativeRegion
from pushgrasp_ros.planning.stages import Close, Draft, Reject, Segment, Stage, clear_rise, straight_line
from pushgrasp_ros.robot.trajectory import Segment as TrajSegment


@dataclass(frozen=True)
class PlaceOptions:
    """grid: spacing (m) of the spots tried; edge: margin (m) inside the table's edge;
    base_clearance: distance (m) from the robot's base axis; spacing: gap (m) to every
    other object's samples; max_spots: spots checked in full; drop: height (m) above
    the table where the object is let go; palm_gap: how far (m) from the palm a held
    sample's nearest face may end (MuJoCo: a Pop-Tarts box whose face ended 1.8 cm out at
    0.22 was flung out by the closing fingers, every trial), and max_width_ratio the widest a box may be across the hand, as
    a fraction of the aperture (:class:`Hold`; MuJoCo: a crackers box 0.162 m across at
    0.22 was squeezed out; held within ``palm_gap`` of the palm, a Pop-Tarts box 0.097-0.112 m
    across at 0.22 in 17 trials of 20, a juice box 0.047-0.061 m across at 0.12 in 20 of 20),
    max_width_ratio_round the widest a cylinder may be (held within ``palm_gap``, a fuze bottle
    0.072 m across at 0.12 and at 0.14 in 40 and 50 trials of as many, at two places: the fingers close on it along its normals,
    where they turn a box by its corners), min_width_ratio the narrowest, a box by its narrower
    side (a juice box 0.039-0.058 m across at 0.26 slipped out in the carry), and
    min_held_ratio_box the narrowest a box may be across the hand as it is held (MuJoCo, bench
    clutter: two plans that held a juice box by its 3.9 cm side at 0.12, 0.325, failed all 40 trials,
    the box fallen in 6 of the 8 traced; alone, by its 5.8 cm side, 0.47-0.51, it was carried in 20
    of 20; a fuze bottle at 0.33 in 10 of 10);
    max_depth how far (m) from the palm the held object may reach (the BarrettHand's fingers,
    proximal and distal links, 0.125: a crackers box held end-on reached 0.17 and tipped);
    stall_margin: how far (rad) past its contact each finger is checked (:class:`CloseToStall`);
    held_spacing: the least gap (m) between the object where the push leaves it in the hand (and
    where the close centres it) and every other object's samples (MuJoCo, bench clutter: a Pop-Tarts
    box pushed 10 cm towards the bottle 2.5 cm behind it jammed against it in the hand, and both
    were thrown off the table in 10 trials of 10)."""

    grid: float = 0.03
    edge: float = 0.03
    base_clearance: float = 0.35
    spacing: float = 0.02
    max_spots: int = 6
    drop: float = 0.03
    palm_gap: float = 0.01
    max_width_ratio: float = 0.5
    max_width_ratio_round: float = 0.6
    min_width_ratio: float = 0.28
    min_held_ratio_box: float = 0.35
    max_depth: float = 0.125
    stall_margin: float = 0.3
    held_spacing: float = 0.005


@dataclass(frozen=True)
class PlaceTask:
    """What the place stage reads (``ctx.task.data``): the region to keep clear, its options."""

    negative: NegativeRegion | None
    options: PlaceOptions = PlaceOptions()


def free_spots(ctx: PlanContext, held: np.ndarray, negative: NegativeRegion | None, opts: PlaceOptions) -> np.ndarray:
    """Translations [k, 2] of the held samples [n, 3] that set the object down on a free spot, nearest first."""
    table, robot, obj = ctx.scene.table, ctx.robot, ctx.goal
    (cx, cy), (sx, sy) = table.center, table.size
    r_obj = obj.solid.planar_radius
    mean = held[:, :2].mean(axis=0)
    xs = np.arange(cx - sx / 2 + opts.edge + r_obj, cx + sx / 2 - opts.edge - r_obj + 1e-9, opts.grid)
    ys = np.arange(cy - sy / 2 + opts.edge + r_obj, cy + sy / 2 - opts.edge - r_obj + 1e-9, opts.grid)
    spots = np.array([(x, y) for x in xs for y in ys]).reshape(-1, 2)
    delta = spots - mean
    placed = held[None, :, :2] + delta[:, None, :]  # [k, n, 2]
    ok = np.all(table.holds(placed, opts.edge + r_obj), axis=1)
    base = robot.X_WB.translation[:2]
    ok &= np.linalg.norm(placed - base, axis=2).min(axis=1) > opts.base_clearance
    from scipy.spatial import cKDTree  # here: a plain plan does not load scipy.spatial

    need = r_obj + opts.spacing  # every placed sample this far from every disc of every other object
    for o in ctx.scene.objects:
        if o.id == obj.id or not ok.any():
            continue
        xy, r = covering_discs(o, ctx.distinct[o.id])
        if len(xy) == 0:
            continue
        idx = np.nonzero(ok)[0]
        pts = placed[idx].reshape(-1, 2)
        # The nearest disc centre (a k-d tree) settles most points: farther than the largest disc
        # reaches, clear; only the others are measured against every disc.
        near, _ = cKDTree(xy).query(pts)
        clear = near - r.max() > need
        unsure = np.nonzero(~clear)[0]
        if len(unsure):
            clear[unsure] = (np.linalg.norm(pts[unsure, None] - xy[None], axis=2) - r[None]).min(axis=1) > need
        ok[idx] = clear.reshape(len(idx), -1).all(axis=1)
    if negative is not None:
        ok &= np.all(negative.planar_clear(placed.reshape(-1, 2), r_obj).reshape(len(spots), -1), axis=1)
    delta = delta[ok]
    return delta[np.argsort(np.linalg.norm(delta, axis=1), kind="stable")]


def holdable_apertures(solid, apertures, opts: PlaceOptions) -> list[float]:
    """The apertures at which ``solid`` can be carried by its size alone, whichever way it is held.

    Held against the palm a box lies with one side across the hand and the other along it (a
    cylinder's diameter both ways): an aperture carries it where, for one of the two, the side
    across is within the width ratios (:func:`widest_ratio`, :func:`narrowest_ratio`) and the side
    along reaches no farther than ``max_depth`` from the palm; and its narrower side is at least
    ``min_width_ratio`` of the aperture (a box held corner-first is turned until a pair of faces
    lies against the fingers, :class:`Hold`).  A pick-and-place searches only these: a juice box
    holds at 0.12 m of the BarrettHand's six apertures (its 5.8 cm side across), a crackers box at
    none (16.2 cm across is too wide; held end-on it reaches past the fingers)."""
    s1, s2 = sides(solid)
    lo, hi = narrowest_ratio(solid, opts), widest_ratio(solid, opts)

    def fits(a: float, across: float, along: float) -> bool:
        return lo * a <= across <= hi * a and along + opts.palm_gap <= opts.max_depth

    return [float(a) for a in apertures if s1 >= opts.min_width_ratio * a and (fits(a, s1, s2) or fits(a, s2, s1))]


def _extents(solid) -> tuple[float, float]:
    """A box's footprint sides (m) along its own x and y; a cylinder's diameter twice."""
    fp = footprint_of(solid)
    if np.ndim(fp) == 0:
        return 2.0 * float(fp), 2.0 * float(fp)
    sx, sy = (float(v) for v in np.ptp(np.asarray(fp, dtype=float), axis=0))
    return sx, sy


def sides(solid) -> tuple[float, float]:
    """A box's footprint sides (m), shorter first; a cylinder's diameter twice."""
    a, b = _extents(solid)
    return min(a, b), max(a, b)


def aligned_widths(solid, held: np.ndarray, left: np.ndarray) -> list[float]:
    """A box's width across the hand (along ``left``) once the closing fingers have turned it
    until the pair of faces nearest them lies against them, per held pose [n, 3]: the side (of
    its own frame's two) whose axis is nearer ``left``."""
    sx, sy = _extents(solid)
    ang = np.arctan2(left[1], left[0])
    rel = np.atleast_2d(held)[:, 2] - ang
    return [sx if abs(math.cos(r)) >= abs(math.sin(r)) else sy for r in rel]


def narrowest_ratio(solid, opts: PlaceOptions) -> float:
    """The narrowest ``solid`` may be across the hand as it is held, as a fraction of the aperture:
    a box's ``min_held_ratio_box``, a cylinder's ``min_width_ratio``."""
    return opts.min_width_ratio if solid.footprint_vertices() is None else opts.min_held_ratio_box


def widest_ratio(solid, opts: PlaceOptions) -> float:
    """The widest ``solid`` may be across the hand, as a fraction of the aperture: a cylinder's
    (``max_width_ratio_round``) or a box's (``max_width_ratio``)."""
    return opts.max_width_ratio_round if solid.footprint_vertices() is None else opts.max_width_ratio


def palm_gaps(solid, held: np.ndarray, palm: np.ndarray, v_hat: np.ndarray) -> np.ndarray:
    """How far (m) ahead of the palm's line (through ``palm``, normal ``v_hat``) each held pose [n, 3]
    of ``solid`` begins: its outline's nearest point, a box's face or corner, not the circle round
    its corners (which let a box's face end 4 cm out for 2)."""
    return np.array([float(np.min((solid.outline(p) - palm) @ v_hat)) for p in np.atleast_2d(held)])


class HoldableCandidates:
    """A pick-and-place's candidates: ``inner``'s at the apertures that can carry the object by its
    width (:func:`holdable_apertures`); the others would each spend a full check to fail the hold."""

    def __init__(self, inner):
        self.inner = inner
        self.describes = f"{inner.describes} at an aperture that can carry it"

    def candidates(self, ctx: PlanContext):
        aps = holdable_apertures(ctx.goal.solid, [a for a, _ in ctx.regions], ctx.task.data.options)
        if not aps:
            return [], {"capture": 0, "overlap": 0, "sweep": 0, "reach": 0}
        cands, counts = self.inner.candidates(ctx)
        return [c for c in cands if ctx.regions[c.a_idx][0] in aps], counts

    def pushes(self, ctx: PlanContext, cand, region):
        return self.inner.pushes(ctx, cand, region)


class CloseToStall(Close):
    """The close of an obstacle that is picked up: each finger checked until it stalls on the
    object (its contact at the object's nominal pose after the push, plus ``stall_margin`` rad
    for the object's spread), not to its limit.  In clutter 1-4 cm apart the sweep to the limit
    hits the neighbours, and the fingers of a real hand stop on what they close on."""

    def reach(self, ctx: PlanContext, draft: Draft, q_end: np.ndarray, closed: np.ndarray) -> np.ndarray:
        self.contacts(ctx, draft, q_end, closed)
        margin = ctx.task.data.options.stall_margin
        reach = np.array(draft.close_q, dtype=float)
        for slot in ctx.robot.hand.finger_slots:
            lo, hi = sorted((float(draft.hand_open[slot]), float(closed[slot])))
            step = math.copysign(margin, float(closed[slot]) - float(draft.hand_open[slot]))
            reach[slot] = min(max(reach[slot] + step, lo), hi)
        return reach


class Hold(Stage):
    """The object deep enough in the hand, and neither too wide nor too narrow across it for the
    aperture, to be carried: every sample, pushed into the hand by the mechanics, ends against
    the palm (within ``PlaceOptions.palm_gap``).  A grasp near the fingertips lifts a goal but
    squeezes out an object that is carried and set down: in MuJoCo the fingers closing 7.5 cm
    out flung a bottle upwards.  A longer push may bring it in."""

    name, title = "close", "hold check"
    SHALLOW = "hold: the pushed samples end too far from the palm to carry"
    WIDE = "hold: the object is too wide across the hand to carry"
    NARROW = "hold: the object is too narrow for the aperture to carry"
    DEEP = "hold: the object reaches past the fingers"
    INTO = "hold: the pushed object ends against another object's samples"
    reasons = (SHALLOW, WIDE, NARROW, DEEP, INTO)
    longer_may_help = True

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        held = pushed_poses(ctx, draft, ctx.distinct[ctx.goal.id])
        opts = ctx.task.data.options
        # Its width across the hand wherever it is held: a wide box (crackers, 16 cm across at an
        # aperture of 0.22 m) is squeezed out by the closing fingertips in MuJoCo.
        widths = [float(np.ptp(ctx.goal.solid.outline(p) @ draft.left)) for p in held]
        if max(widths) > widest_ratio(ctx.goal.solid, opts) * draft.aperture:
            return self.reject(self.WIDE)
        # The closing fingers turn a box held corner-first until a pair of its faces lies against
        # them (MuJoCo: a juice box held diagonally at 0.22 m turned and fell out in the carry, 8 of
        # 8): the narrowest it may end across the hand is its narrower side.
        # ... and the closing fingers turn a box until the pair of faces nearest them lies against them
        # (MuJoCo, bench clutter: a juice box held 7 degrees from its 3.9 cm side across, 4.6 cm wide as
        # pushed, was turned to 3.9 and fell out): its width across as it ends is that side's.
        aligned = aligned_widths(ctx.goal.solid, held, draft.left) if ctx.goal.solid.footprint_vertices() is not None else widths
        if sides(ctx.goal.solid)[0] < opts.min_width_ratio * draft.aperture or min(aligned) < narrowest_ratio(ctx.goal.solid, opts) * draft.aperture:
            return self.reject(self.NARROW)
        h1 = draft.h0 + draft.distance * draft.v_hat
        if float(np.max(palm_gaps(ctx.goal.solid, held, h1, draft.v_hat))) > opts.palm_gap:
            return self.reject(self.SHALLOW)
        # Held end-on, a long box reaches past the fingers (MuJoCo: a crackers box held by its 6.2 cm
        # end at 0.14 m, 16.2 cm along the hand, turned out of it and tipped, 20 trials of 20).
        reach = [float(np.max((ctx.goal.solid.outline(p) - h1) @ draft.v_hat)) for p in held]
        if max(reach) > opts.max_depth:
            return self.reject(self.DEEP)
        # The close then moves it sideways towards the hand's centre line (MuJoCo: up to 5 cm, the
        # lone finger pushing it against the pair): it is held anywhere between, so both count.
        left = draft.left
        side = (held[:, :2] - h1) @ left
        centred = held.copy()
        centred[:, :2] -= side[:, None] * left[None]
        both = np.concatenate([held, centred])
        clear = clear_of_others(ctx, ctx.goal, both, opts.held_spacing)
        if not np.all(clear):
            return self.reject(self.INTO, nearest_other(ctx, both[~clear][0]))
        draft.held = both
        return Segment(self.name)


class Place(Stage):
    """Carry the held object to a free spot at a height clear of every object, set it down, open, rise."""

    name, title = "place", "place"
    NO_SPOT = "place: no free spot on the table clear of the later actions"
    NO_PATH = "place: no smooth IK for the carry, put-down or retreat"
    HIT = "place: the arm or the held object hits an obstacle sample or the table"
    IN_REGION = "place: the placed samples are inside a later action's swept volume"
    reasons = (NO_SPOT, NO_PATH, HIT, IN_REGION)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        task: PlaceTask = ctx.task.data
        opts = task.options
        held = draft.held
        spots = free_spots(ctx, held, task.negative, opts)
        if len(spots) == 0:
            return self.reject(self.NO_SPOT)
        why = self.reject(self.NO_SPOT)
        for delta in spots[: opts.max_spots]:
            ctx.deadline.check("in the place stage")
            placed = held + np.array([delta[0], delta[1], 0.0])
            if task.negative is not None and np.any(task.negative.hits(ctx.goal.obstacle(), placed)):
                why = self.reject(self.IN_REGION)
                continue
            out = self._spot(ctx, draft, delta)
            if isinstance(out, Reject):
                why = out
                continue
            draft.after_segments = out
            draft.after = PoseDistribution.of(placed)
            draft.object_runs = placed[:, None]
            g = draft.goal_end
            draft.place = (float(g[0] + delta[0]), float(g[1] + delta[1]), float(g[2]))
            return Segment(self.name)
        return why

    def _spot(self, ctx: PlanContext, draft: Draft, delta: np.ndarray) -> Reject | tuple:
        """The carry (up to a height clear of every other object, across), the put-down, the release
        and the retreat to the spot ``delta`` [2] away, each checked; or the first reject."""
        robot, scenes = ctx.robot, ctx.scenes
        hand, open_q = draft.close_q, draft.hand_open
        q, X = draft.lift.path[-1], robot.tool_pose(robot.full_q(draft.lift.path[-1], hand))
        p = X.translation.copy()
        tallest = max((o.solid.height for o in ctx.scene.objects if o.id != ctx.goal.id), default=0.0)
        carry_z = max(p[2], ctx.z_push + tallest + 0.03)
        ahead = np.array([delta[0], delta[1], 0.0])
        lines = [("carry", np.array([p[0], p[1], carry_z])), ("carry", np.array([p[0], p[1], carry_z]) + ahead)]
        lines.append(("place", np.array([p[0] + delta[0], p[1] + delta[1], ctx.z_push + ctx.task.data.options.drop])))
        if carry_z <= p[2] + 1e-6:
            lines.pop(0)
        # The object's nominal pose while held (the lift's top): where the push left it, and moved to the hand's centre line.
        g = np.array(draft.goal_end, dtype=float)
        h1 = draft.h0 + draft.distance * draft.v_hat
        centred = g.copy()
        centred[:2] -= ((g[:2] - h1) @ draft.left) * draft.left
        nominal = (g, centred)
        segs: list[TrajSegment] = []
        for name, target in lines:
            path, hit = straight_line(ctx, X, target, q, hand)
            if not path.ok:
                return self.reject(self.NO_PATH)
            if hit is not None:
                return self.reject(self.HIT, hit)
            # The held object only translates with the hand: its swept hull from this line's start.
            at = X.translation - p
            rise = X.translation[2] - ctx.z_push
            for held in nominal:
                pose = (held[0] + at[0], held[1] + at[1], held[2])
                if (hit := lifted_goal_hit(ctx, pose, path.waypoints[-1] - path.waypoints[0], scenes.obstacle_samples, rise=rise)) is not None:
                    return self.reject(self.HIT, hit)
            if segs and segs[-1].name == name:  # one carry stage: up, then across
                last = segs.pop()
                path_q, pts = np.concatenate([last.path, path.path[1:]]), np.concatenate([last.points, path.waypoints[1:]])
            else:
                path_q, pts = path.path, path.waypoints
            segs.append(TrajSegment(name, path_q, pts, hand))
            q, X = path.path[-1], robot.tool_pose(robot.full_q(path.path[-1], hand))
        # Release: the fingers open to the push aperture from wherever they stalled on the object
        # (checked and timed from their limit); then the open hand rises until they clear its top.
        closed = robot.hand.closed_positions(open_q)
        if (hit := scenes.push.segment_first_hit(robot.full_q(q, closed), robot.full_q(q, open_q))) is not None:
            return self.reject(self.HIT, hit)
        segs.append(TrajSegment("release", q[None], None, closed, open_q))
        path, hit = straight_line(ctx, X, X.translation + np.array([0.0, 0.0, clear_rise(ctx, draft.aperture)]), q, open_q)
        if not path.ok:
            return self.reject(self.NO_PATH)
        if hit is not None:
            return self.reject(self.HIT, hit)
        segs.append(TrajSegment("retreat", path.path, path.waypoints, open_q))
        return tuple(segs)
