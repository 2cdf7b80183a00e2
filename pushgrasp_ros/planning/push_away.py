"""Push away: push an obstacle into the open hand with its palm, as a push-grasp does, and leave it there.

The move for an object that blocks the goal but that no aperture carries (a
crackers box 16 cm across, a Pop-Tarts box at the narrower apertures): the
push-grasp's candidates and capture regions funnel it into the hand, the
fingers stay open, and the open hand rises clear of its top.  Where the push
leaves each of the object's samples (the quasi-static mechanics,
:func:`~pushgrasp_ros.planning.holding.pushed_poses`) is its pose distribution
afterwards; every sample must end on the table, away from the robot's base,
out of the negative region and clear of every other object's samples.  Its
capture estimate is the push's (fresh samples in the capture region).

Stages, per push length: :class:`Leave` (the mechanics alone; it also screens
the candidates before their start IK, ``Task.screen_stages``, so that those it
rejects do not use up the full checks), the push-grasp's path and swept hand,
the rise of the open hand (:class:`~pushgrasp_ros.planning.sweep.Rise`); then approach, timing and
the collision estimate: open, approach, push, retreat.  The rearrangement
tries it for an object only where no pick-and-place or sweep of it was found
(``RearrangeOptions.fallbacks``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.planning.actions import PoseDistribution
from pushgrasp_ros.planning.clearance import clear_of_others, nearest_other
from pushgrasp_ros.planning.context import PlanContext
from pushgrasp_ros.planning.holding import pushed_poses
from pushgrasp_ros.planning.negative import NegativeRegion
from pushgrasp_ros.planning.stages import Draft, Reject, Segment, Stage, TimeParameterisation


@dataclass(frozen=True)
class PushAwayOptions:
    """spacing: the least gap (m) between the object where it ends and every other object's samples;
    base_clearance: the least distance (m) of its end from the base axis; edge: how far (m) inside
    the table's edge its footprint's circle must end."""

    spacing: float = 0.005
    base_clearance: float = 0.35
    edge: float = 0.02


@dataclass(frozen=True)
class PushAwayTask:
    """What :class:`Leave` reads (``ctx.task.data``): the region to clear, its options."""

    negative: NegativeRegion | None
    options: PushAwayOptions = PushAwayOptions()


class PushAwayCandidates:
    """The push-grasp's candidates of the object (``inner``'s), those whose push carries it farthest
    from the negative region first, each pushed ``steps`` lengths ``step`` (m) apart past its own,
    within the region's D_max and ``longest`` (m): a push long enough to capture it may leave it
    in the goal's path, a longer one carries it out."""

    def __init__(self, inner, step: float = 0.04, steps: int = 6, longest: float = 0.35):
        self.inner, self.step, self.steps, self.longest = inner, step, steps, longest
        self.describes = f"{inner.describes}, the push long enough to carry it out of the way"

    def candidates(self, ctx: PlanContext):
        cands, counts = self.inner.candidates(ctx)
        neg = ctx.task.data.negative
        if neg is None or not cands:
            return cands, counts
        mean = np.asarray(ctx.goal.pose[:2], dtype=float)
        reach = np.array([min(c.distance + self.step * self.steps, self.longest) for c in cands])
        ends = mean + reach[:, None] * np.array([[np.cos(c.v), np.sin(c.v)] for c in cands])
        gaps = np.minimum(neg.planar_gap(ends, ctx.goal.solid.planar_radius), 0.05)
        order = sorted(range(len(cands)), key=lambda k: (-round(float(gaps[k]), 2), k))
        return [cands[k] for k in order], counts

    def pushes(self, ctx: PlanContext, cand, region) -> list[list[float]]:
        out = []
        for run in self.inner.pushes(ctx, cand, region):
            first = run[0]
            out.append([first + k * self.step for k in range(self.steps + 1) if first + k * self.step <= min(region.dmax, self.longest) + 1e-9] or [first])
        return out


class Leave(Stage):
    """Where the push leaves the object in the open hand: every sample clear of what the later actions need."""

    name, title = "mechanics", "object left where the push ends"
    OFF = "push away: a pushed sample ends off the table or near the robot's base"
    IN_REGION = "push away: a pushed sample ends inside a later action's swept volume"
    INTO = "push away: a pushed sample ends against another object's samples"
    reasons = (OFF, IN_REGION, INTO)
    longer_may_help = True

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        task: PushAwayTask = ctx.task.data
        opts = task.options
        ends = pushed_poses(ctx, draft, ctx.distinct[ctx.goal.id])
        r = ctx.goal.solid.planar_radius
        ok = ctx.scene.table.holds(ends[:, :2], r + opts.edge)
        ok &= np.linalg.norm(ends[:, :2] - ctx.robot.X_WB.translation[:2], axis=1) > opts.base_clearance
        if not np.all(ok):
            return self.reject(self.OFF)
        if task.negative is not None and np.any(task.negative.hits(ctx.goal.obstacle(), ends)):
            return self.reject(self.IN_REGION)
        clear = clear_of_others(ctx, ctx.goal, ends, opts.spacing)
        if not np.all(clear):
            return self.reject(self.INTO, nearest_other(ctx, ends[~clear][0]))
        draft.after = PoseDistribution.of(ends)
        draft.object_runs = ends[:, None]
        draft.goal_end = tuple(float(v) for v in draft.after.mean)
        return Segment(self.name)


class PushAwayTiming(TimeParameterisation):
    """The trajectory of open, approach, push, retreat: the lift of the open hand is its retreat."""

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        out = super().check(ctx, draft)
        draft.trajectory.stages = [("retreat" if n == "lift" else n, a, b) for n, a, b in draft.trajectory.stages]
        return out
