"""The stages a candidate passes through, in order, each a check with its own timing entry.

=================  ============================================================
stage (timing key) what it checks, what it gives
=================  ============================================================
``ik``             start IK: arm joints at the push start, collision-free
                   against every sample (goal's too), that lead to a push path
``push_path``      the push as a smooth path IK (one branch), every waypoint
                   clear of the obstacle samples and the table
``push_sweep``     each hand link's volume swept along the push against every
                   obstacle sample and the table (the goal may be touched)
``close``          the fingers closing from the push aperture to their joint
                   limit (the goal left out: they stall on it) against the
                   table and every obstacle sample; gives the close target:
                   each finger's contact with the goal where the push leaves
                   it, plus a squeeze
``lift``           the closed hand straight up ``lift_height``: path IK, arm
                   and hand against the table and obstacle samples, the goal
                   attached to the hand against the obstacle samples
``approach``       OMPL RRTConnect from the start to the push start
``timing``         the time parameterisation of open, approach, push, close, lift
``risk``           the collision estimate: fresh draws of the obstacles' poses
=================  ============================================================

Each stage is called with the request's :class:`PlanContext` and the
candidate's :class:`Draft`; it checks the deadline itself, times itself under
its name, and returns a :class:`Reject` (its reason, and what it hit) or a
:class:`Segment` of the plan, which it also records on the draft.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.planning.candidates import Candidate
from pushgrasp_ros.planning.context import PlanContext, object_name
from pushgrasp_ros.planning.holding import finger_contacts, goal_after_push, lifted_goal_hit
from pushgrasp_ros.robot.ik import IKOptions, PathIKResult, cartesian_path_ik, solve_ik
from pushgrasp_ros.robot.model import push_tool_pose
from pushgrasp_ros.robot.motion import ApproachResult, ApproachStatus, plan_approach
from pushgrasp_ros.robot.trajectory import JointTrajectory, build_trajectory


@dataclass(frozen=True)
class Reject:
    """Why a stage rejected a candidate: the stage, its reason (one of the stage's ``reasons``) and
    what it hit (an object id, ``"table"``, or ``None`` where no one object is to blame).

    ``longer_may_help``: a longer push of the same candidate may pass (it carries the goal
    further from the clutter before the close and the lift).  ``screened``: a task's screening
    stage rejected it before any IK (see :class:`~pushgrasp_ros.planning.planner.Task`).
    """

    stage: str
    reason: str
    hit: str | None = None
    longer_may_help: bool = False
    screened: bool = False


@dataclass(frozen=True)
class Segment:
    """What a stage adds to the plan: its arm path [n, n_arm] with tool waypoints [n, 3], and the hand [k] it holds."""

    stage: str
    path: np.ndarray | None = None
    points: np.ndarray | None = None
    hand: np.ndarray | None = None


@dataclass
class Draft:
    """One candidate on its way through the stages; each stage fills in its part."""

    cand: Candidate
    aperture: float
    region: CaptureRegion
    hand_open: np.ndarray  # hand joints at the push aperture
    h0: np.ndarray  # hand origin at the push start (x, y, world)
    X0: pin.SE3  # tool pose at the push start
    start_q: np.ndarray | None = None
    start_push: PathIKResult | None = None  # the push path the start IK accepted (at cand.distance)
    distance: float = 0.0
    X1: pin.SE3 | None = None
    push: PathIKResult | None = None
    close_q: np.ndarray | None = None  # hand joints where the close ends
    goal_end: tuple[float, float, float] | None = None  # the goal's pose (x, y, yaw, world) after the push, nominal
    lift: PathIKResult | None = None
    approach: ApproachResult | None = None
    lead_in: float = 0.0
    trajectory: JointTrajectory | None = None
    collision_estimate: float | None = None
    #: What the task's own stages add: the stages after the lift (a place's carry, put-down,
    #: release and retreat), the object's pose distribution afterwards, where it is set down,
    #: and a sweep's capture estimate (from the mechanics: no capture region).
    after_segments: tuple = ()
    after: object = None  # pushgrasp_ros.planning.actions.PoseDistribution
    place: tuple[float, float, float] | None = None
    estimate: float | None = None
    held: np.ndarray | None = None  # a pick-and-place: the object's samples where the push leaves them in the hand
    #: A sweep that nudges the rearrangement's goal: its id -> its pose distribution afterwards.
    nudged: dict = field(default_factory=dict)
    #: A move: the moved object's predicted poses [r, p, 3] (x, y, yaw, world), per run of its
    #: mechanics its way and where it ends, which the collision estimate checks against the
    #: other objects' fresh draws (:meth:`~pushgrasp_ros.planning.risk.CollisionRisk.object_hits`).
    object_runs: np.ndarray | None = None

    @classmethod
    def of(cls, ctx: PlanContext, cand: Candidate) -> Draft:
        if cand.travel is None:
            a, region = ctx.regions[cand.a_idx]
        else:  # a sweep: the hand's side pushes, no capture region
            a, region = cls.aperture_of(ctx, cand), None
        h0 = cls.start_of(ctx, cand)
        return cls(cand, a, region, ctx.robot.hand_q(a), h0, push_tool_pose(h0[0], h0[1], cand.v, ctx.z_push))

    @staticmethod
    def start_of(ctx: PlanContext, cand: Candidate) -> np.ndarray:
        """Where (x, y, world) the candidate's tool starts its push: back from the goal's mean along its travel, offset to the side."""
        return np.asarray(ctx.goal.pose[:2], dtype=float) + cand.offset * _left(cand.travel_angle) - cand.backoff * _ahead(cand.travel_angle)

    @staticmethod
    def aperture_of(ctx: PlanContext, cand: Candidate) -> float:
        """A sweep candidate's aperture (m): its own, else the planner's ``a_idx``-th."""
        return ctx.options.apertures[cand.a_idx] if cand.aperture is None else cand.aperture

    @property
    def v_hat(self) -> np.ndarray:
        """The push direction (world, unit): the hand frame's x."""
        return _ahead(self.cand.v)

    @property
    def travel_hat(self) -> np.ndarray:
        """Where the hand moves (world, unit): ``v_hat`` for a push, sideways for a sweep."""
        return _ahead(self.cand.travel_angle)

    @property
    def left(self) -> np.ndarray:
        """The hand frame's y (world, unit): to the left of the push."""
        return _left(self.cand.v)

    def capture_estimate(self, ctx: PlanContext, distance: float) -> float:
        """The fraction of the goal's fresh samples that a push of ``distance`` (m) from this
        draft's start captures (its region's minimum push distances, computed once per draft)."""
        fd = self.__dict__.get("_fresh_fd")
        if fd is None:
            rel = ctx.fresh[:, :2] - self.h0
            p_HO = np.column_stack([rel @ self.v_hat, rel @ self.left, ctx.fresh[:, 2] - self.cand.v])  # [m, 3] in the hand frame
            fd = self.__dict__["_fresh_fd"] = self.region.min_push_distance(p_HO)
        return float(np.mean(np.isfinite(fd) & (fd <= distance + 1e-9)))

    def at(self, ctx: PlanContext, distance: float) -> None:
        """Aim the draft at a push of ``distance`` (m): what the push stages check next.  Where the
        goal ends (``goal_end``) is kept when the distance is the one it was found for (a pre-stage's)."""
        if distance != self.distance or self.X1 is None:
            self.goal_end = None
        self.distance = distance
        h1 = self.h0 + distance * self.travel_hat
        self.X1 = push_tool_pose(h1[0], h1[1], self.cand.v, ctx.z_push)
        self.push = self.close_q = self.lift = None


def _ahead(v: float) -> np.ndarray:
    return np.array([math.cos(v), math.sin(v)])


def _left(v: float) -> np.ndarray:
    return np.array([-math.sin(v), math.cos(v)])


class Stage:
    """A check of the plan: ``name`` (its timing key), the ``reasons`` it rejects for, and :meth:`check`."""

    name: str = ""
    title: str = ""
    reasons: tuple[str, ...] = ()
    #: A longer push of the candidate may pass where this stage rejects.
    longer_may_help = False

    def __call__(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        ctx.deadline.check(f"before the {self.title}")
        ctx.deadline.at_stage(self.name)
        with ctx.timed(self.name):
            return self.check(ctx, draft)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        raise NotImplementedError

    def reject(self, reason: str, hit: str | None = None) -> Reject:
        if reason not in self.reasons:
            raise ValueError(f"stage {self.name!r} has no reject reason {reason!r}")
        return Reject(self.name, reason, None if hit is None else object_name(hit), self.longer_may_help)


class PushPath(Stage):
    name, title = "push_path", "push path"
    NO_PATH = "push path: no smooth collision-free IK"
    LOW_CAPTURE = "capture estimate below min_capture_estimate at this push length"
    reasons = (NO_PATH, LOW_CAPTURE)

    def solve(self, ctx: PlanContext, draft: Draft, q_start: np.ndarray, X1: pin.SE3) -> PathIKResult:
        robot, scene, hq = ctx.robot, ctx.scenes.push, draft.hand_open
        with ctx.timed(self.name):
            return cartesian_path_ik(robot, draft.X0, X1, q_start, hand_q=hq, accept=lambda q: not scene.in_collision(robot.full_q(q, hq)))

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        low = ctx.options.min_capture_estimate
        if low > 0 and draft.region is not None and draft.capture_estimate(ctx, draft.distance) < low:
            return Reject(self.name, self.LOW_CAPTURE, None, longer_may_help=True)  # a longer push captures more
        # The start IK solved the candidate's own push already; any other length is solved here.
        path = draft.start_push if draft.distance == draft.cand.distance else self.solve(ctx, draft, draft.start_q, draft.X1)
        if not path.ok:
            return self.reject(self.NO_PATH)
        draft.push = path
        return Segment(self.name, path.path, path.waypoints, draft.hand_open)


class StartIK(Stage):
    """IK of the push start; it keeps restarting until a solution is collision-free and leads to
    a push path (solved by :class:`PushPath`, timed under its name)."""

    name, title = "ik", "start IK"
    NO_IK = "start pose: no collision-free IK"
    LOW_CAPTURE = "capture estimate below min_capture_estimate at every push length"
    reasons = (NO_IK, LOW_CAPTURE)

    def __init__(self, push_path: PushPath):
        self.push_path = push_path

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        robot, full, hq, cand = ctx.robot, ctx.scenes.full, draft.hand_open, draft.cand
        low = ctx.options.min_capture_estimate
        if low > 0 and draft.region is not None and draft.capture_estimate(ctx, draft.region.dmax) < low:
            return self.reject(self.LOW_CAPTURE)  # not even a push of D_max: no IK for it
        h1 = draft.h0 + cand.distance * draft.travel_hat
        X1 = push_tool_pose(h1[0], h1[1], cand.v, ctx.z_push)
        seen: dict = {}

        def accept(q) -> bool:
            if ctx.deadline.passed():
                return False  # the remaining restarts end at once
            if full.in_collision(robot.full_q(q, hq)):
                seen["collision"] = q
                return False
            seen["push"] = self.push_path.solve(ctx, draft, q, X1)
            return seen["push"].ok

        seeds = ctx.seeds.nearest(draft.h0[0], draft.h0[1], cand.v)
        ik = solve_ik(robot, draft.X0, ctx.start, hand_q=hq, rng=ctx.rng, accept=accept, options=IKOptions(restarts=ctx.options.ik_restarts), seeds=seeds)
        if not ik.reached:
            if "push" in seen:
                return self.push_path.reject(PushPath.NO_PATH)
            hit = full.first_hit(robot.full_q(seen["collision"], hq)) if "collision" in seen else None
            return self.reject(self.NO_IK, hit)
        draft.start_q, draft.start_push = ik.arm_q, seen["push"]
        return Segment(self.name, ik.arm_q[None], None, hq)


class PushSweep(Stage):
    name, title = "push_sweep", "push sweep check"
    HIT = "swept hand hits an obstacle sample or the table"
    reasons = (HIT,)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        if draft.distance > 0:
            scenes = ctx.scenes
            move = np.array([*(draft.distance * draft.travel_hat), 0.0])
            hits = scenes.push.push_sweep_hits(ctx.robot.full_q(draft.start_q, draft.hand_open), move, scenes.obstacle_samples)
            if hits:
                return self.reject(self.HIT, hits[0][1])
        return Segment(self.name)


class Close(Stage):
    """The fingers close until they stall: checked over their whole sweep, to the joint limit.

    The goal is left out of the check (the fingers stop on it; the sweep beyond
    is conservative).  The close ends at each finger's contact with the goal at
    its nominal pose after the push (the quasi-static push of the goal's mean,
    :class:`~pushgrasp_ros.mechanics.push.Pusher`), plus the hand's squeeze; a
    finger that meets nothing closes to its limit.
    """

    name, title = "close", "close check"
    HIT = "closing fingers hit an obstacle sample or the table"
    reasons = (HIT,)
    longer_may_help = True

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        robot, hand = ctx.robot, ctx.robot.hand
        q_end = draft.push.path[-1]
        closed = hand.closed_positions(draft.hand_open)
        hit = ctx.scenes.push.segment_first_hit(robot.full_q(q_end, draft.hand_open), robot.full_q(q_end, self.reach(ctx, draft, q_end, closed)))
        if hit is not None:
            return self.reject(self.HIT, hit)
        if draft.close_q is None:
            self.contacts(ctx, draft, q_end, closed)
        return Segment(self.name, q_end[None], None, draft.close_q)

    def reach(self, ctx: PlanContext, draft: Draft, q_end: np.ndarray, closed: np.ndarray) -> np.ndarray:
        """How far the fingers are checked: to their joint limit."""
        return closed

    def contacts(self, ctx: PlanContext, draft: Draft, q_end: np.ndarray, closed: np.ndarray) -> None:
        """Where the close ends: the goal's pose after the push and each finger's contact with it."""
        draft.goal_end = goal_after_push(ctx, draft)
        draft.close_q = finger_contacts(ctx, draft, q_end, closed)


class Lift(Stage):
    """The closed hand straight up ``lift_height``, the goal held: the arm and hand against the
    table and every obstacle sample, the goal (attached to the hand) against the obstacle samples."""

    name, title = "lift", "lift check"
    NO_PATH = "lift: no smooth IK"
    HIT = "lifting hand hits an obstacle sample or the table"
    GOAL_HIT = "lifted goal hits an obstacle sample"
    reasons = (NO_PATH, HIT, GOAL_HIT)
    longer_may_help = True

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        robot, scenes, height = ctx.robot, ctx.scenes, ctx.options.lift_height
        q_end, hand = draft.push.path[-1], draft.close_q
        X0 = robot.tool_pose(robot.full_q(q_end, hand))
        path, hit = straight_line(ctx, X0, X0.translation + np.array([0.0, 0.0, height]), q_end, hand)
        if not path.ok:
            return self.reject(self.NO_PATH)
        if hit is not None:
            return self.reject(self.HIT, hit)
        if (hit := lifted_goal_hit(ctx, draft.goal_end, path.waypoints[-1] - path.waypoints[0], scenes.obstacle_samples)) is not None:
            return self.reject(self.GOAL_HIT, hit)
        draft.lift = path
        return Segment(self.name, path.path, path.waypoints, hand)


def straight_line(ctx: PlanContext, X0: pin.SE3, to: np.ndarray, q_start: np.ndarray, hand: np.ndarray) -> tuple[PathIKResult, str | None]:
    """The tool's straight line from ``X0`` to the position ``to`` [3] (orientation kept), as a
    smooth path IK in 1 cm steps, and the first object (or ``"table"``) the arm and hand hit
    along it against the obstacle samples (``None``: clear, or no path)."""
    robot = ctx.robot
    X1 = X0.copy()
    X1.translation = np.asarray(to, dtype=float)
    path = cartesian_path_ik(robot, X0, X1, q_start, hand_q=hand, resolution=0.01)
    if not path.ok:
        return path, None
    Q = np.array([robot.full_q(q, hand) for q in path.path])
    for a, b in zip(Q[:-1], Q[1:], strict=True):
        if (hit := ctx.scenes.push.segment_first_hit(a, b)) is not None:
            return path, hit
    return path, None


def clear_rise(ctx: PlanContext, aperture: float) -> float:
    """How far (m) the open hand rises after letting its object go: ``lift_height``, or until the
    hand's lowest point (its pusher parts open at ``aperture``, the tool at push height: the
    BarrettHand's palm, 1 cm above the table) clears the object's top by 4 cm, so that the next
    action's approach starts clear of the object wherever it stands."""
    lowest = min((p.bottom for p in ctx.robot.pusher_parts(aperture)), default=ctx.robot.config.push_height)
    return max(ctx.options.lift_height, ctx.goal.solid.height - lowest + 0.04)


class Approach(Stage):
    """RRTConnect to the push start: the coarse scene to a retreat pose, then a checked straight line.

    Two retreats are tried: behind the push start (and 3 cm up), then straight
    above it, higher than every object.  The hand's footprint at the push start
    is clear of every sample and the objects are upright prisms, so the line
    straight up is almost always free, and the RRT then only has to reach a
    pose above the clutter.  Where both fail, the RRT plans against every
    sample, briefly (``fallback_time``): the next candidate may be easier.
    The lead-in is how far the approach's last straight line moves the hand
    along the push direction (the retreat behind: ``back``; above: 0).
    """

    name, title = "approach", "approach"
    reasons = tuple(f"approach: {s.value}" for s in ApproachStatus if s is not ApproachStatus.SUCCESS)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        appr, lead_in = self._plan(ctx, draft)
        if not appr.ok:
            return self.reject(f"approach: {appr.status.value}")
        draft.approach, draft.lead_in = appr, lead_in
        return Segment(self.name, appr.path, None, draft.hand_open)

    def _plan(self, ctx: PlanContext, draft: Draft) -> tuple[ApproachResult, float]:
        robot, opts, scenes, cand = ctx.robot, ctx.options, ctx.scenes, draft.cand
        full, coarse, hq, X0, q_pre = scenes.full, scenes.coarse, draft.hand_open, draft.X0, draft.start_q
        # OMPL is seeded before every approach, from the plan's seed: the same request plans the
        # same approach whatever ran before it in the process.
        seeded = replace(opts.approach, seed=opts.approach.seed + ctx.seed)
        c, s = draft.travel_hat
        # Back far enough that the fingertips (at most 0.17 m ahead of the palm) leave the goal's hull.
        back = max(0.05, scenes.goal_hull_radius + 0.18 - cand.backoff)
        top = robot.config.table.height + max((o.height for o in coarse.obstacles), default=0.0) + 0.10
        retreats = [
            X0.translation - back * np.array([c, s, 0.0]) + np.array([0.0, 0.0, 0.03]),
            np.array([X0.translation[0], X0.translation[1], max(top, X0.translation[2] + 0.05)]),
        ]
        for p, lead_in in zip(retreats, (back, 0.0), strict=True):
            X_r = push_tool_pose(p[0], p[1], cand.v, p[2])
            # The straight retreat, solved backwards from the push start so that it ends exactly there.
            line = cartesian_path_ik(robot, X0, X_r, q_pre, hand_q=hq, resolution=0.01)
            if not line.ok or coarse.in_collision(robot.full_q(line.path[-1], hq)):
                continue
            Q = np.array([robot.full_q(q, hq) for q in line.path])
            if np.any(full.in_collision_batch(Q)) or any(full.segment_in_collision(a, b) for a, b in zip(Q[:-1], Q[1:], strict=True)):
                continue
            appr = plan_approach(coarse, ctx.start, line.path[-1], hq, seeded, deadline=ctx.deadline)
            if appr.ok:
                return replace(appr, path=np.concatenate([appr.path, line.path[::-1][1:]])), lead_in
        if ctx.deadline.passed():
            return ApproachResult(ApproachStatus.NO_PATH, np.zeros((0, ctx.robot.n_arm)), 0.0, 0.0, "time budget spent"), 0.0
        fallback = replace(seeded, time_limit=min(opts.approach.time_limit, opts.fallback_time))
        return plan_approach(full, ctx.start, q_pre, hq, fallback, deadline=ctx.deadline), 0.0


class TimeParameterisation(Stage):
    """One trajectory of open, approach, push, close and lift within the joints' limits (toppra for the approach)."""

    name, title = "timing", "time parameterisation"

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        robot = ctx.robot
        draft.trajectory = build_trajectory(
            robot, robot.hand_q(None) if ctx.start_hand is None else ctx.start_hand, draft.approach.path, draft.push.path, draft.push.waypoints, draft.aperture, draft.close_q,
            draft.lift.path, draft.lift.waypoints, ctx.options.trajectory, after=draft.after_segments,
        )  # fmt: skip
        return Segment(self.name)


class CollisionEstimate(Stage):
    """The fraction of fresh joint draws of the obstacles' poses that the whole trajectory touches
    (risk-bounded checks: the upper end of its 95 % interval, :func:`upper_bound`); for a move,
    also the draws that the moved object touches on its way or where it ends."""

    name, title = "risk", "collision estimate"
    ABOVE = "collision estimate above max_collision_risk"
    reasons = (ABOVE,)

    def check(self, ctx: PlanContext, draft: Draft) -> Reject | Segment:
        Q = ctx.robot.full_q_batch(draft.trajectory.positions)
        if draft.object_runs is None:
            col = ctx.risk.estimate(Q, deadline=ctx.deadline)
        else:  # a move: the robot, or the object it moves on its way and where it ends, touching another object
            col = ctx.risk.estimate(Q, deadline=ctx.deadline, moved=(ctx.goal.solid, draft.object_runs, tuple(draft.nudged)))
        if ctx.options.checks == "risk":  # the upper end of its 95 % interval, not the mean
            col = upper_bound(col, ctx.risk.n)
        if col > ctx.options.max_collision_risk:
            return self.reject(self.ABOVE)
        draft.collision_estimate = col
        return Segment(self.name)


def upper_bound(rate: float, n: int, confidence: float = 0.95) -> float:
    """The upper end of the two-sided Clopper-Pearson interval of a rate seen in ``n`` draws."""
    if n <= 0:
        return float(rate)
    from scipy.stats import beta

    k = round(rate * n)
    return 1.0 if k >= n else float(beta.ppf(1 - (1 - confidence) / 2, k + 1, n - k))


def default_stages() -> tuple[StartIK, tuple[Stage, ...], tuple[Stage, ...]]:
    """The planner's stages: (start IK, the stages of each push length, the stages after them)."""
    push_path = PushPath()
    return StartIK(push_path), (push_path, PushSweep(), Close(), Lift()), (Approach(), TimeParameterisation(), CollisionEstimate())


def all_stages() -> list[Stage]:
    first, per_push, after = default_stages()
    return [first, *per_push, *after]
