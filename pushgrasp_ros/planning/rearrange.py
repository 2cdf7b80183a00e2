"""Rearrangement planning under uncertainty: move what blocks the goal, then push-grasp it.

After Dogar & Srinivasa, "A Planning Framework for Non-Prehensile
Manipulation under Clutter and Uncertainty" (Autonomous Robots 33, 2012).

1. The goal's own push-grasp is planned first; where it has a plan, that is
   the answer (one action, field for field the plain planner's).
2. Otherwise its rejects name the objects that blocked its candidates: in the
   planar clearance checks of the candidate search and in the push-sweep,
   close, lift and approach stages (:attr:`PlanResult.blockers`,
   :attr:`PlanResult.planar_blockers`).
3. For a blocker ``b``, the goal is planned as if ``b`` were gone (and, where
   that still fails, the next blocker too, up to the action limit).  That
   plan's trajectory and the goal's push are the *negative goal region*
   (:class:`~pushgrasp_ros.planning.negative.NegativeRegion`): what the
   goal's grasp needs free.
4. Each object of the removed set whose samples touch that region is moved
   out of it: a pick-and-place (:mod:`~pushgrasp_ros.planning.place`), a
   sweep (:mod:`~pushgrasp_ros.planning.sweep`) or a push away
   (:mod:`~pushgrasp_ros.planning.push_away`), each planned through every
   stage against the other objects' samples, from where the previous action
   left the arm.  Its result, the object's pose distribution afterwards,
   replaces the object in the scene the next action is planned in: later
   actions avoid it by their own checks, so no object is moved into a later
   action's path.  Where a move fails, the objects its rejects name may be
   moved first, out of what that move needs free and out of the goal's
   region (the 2012 paper's recursion: the end of a row before its middle),
   once the sequences estimated at more than ``WAY_PENALTY`` times its own
   have been tried.
5. Sequences are searched best first by their success estimate (the product
   of each action's capture estimate and its chance of touching nothing; an
   unfinished sequence's product bounds any of its completions), fewer
   actions first among equals, with at most ``max_actions`` moves before the
   goal's grasp.  A sequence whose moves another one already had (the same
   kinds and objects, each ending within 1 mm: two blockers' regions often
   lead to the same sweep) is expanded once.  Everything shares the
   request's deadline; the answer lists what it tried.
"""

from __future__ import annotations

import heapq
import itertools
import time
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from pushgrasp_ros.deadline import Deadline, DeadlinePassed, Progress
from pushgrasp_ros.planning.actions import ActionKind, sequence_estimate
from pushgrasp_ros.planning.negative import NegativeRegion, RegionUnion
from pushgrasp_ros.planning.options import Outcome, PlannerKind
from pushgrasp_ros.planning.place import (
    CloseToStall,
    Hold,
    HoldableCandidates,
    Place,
    PlaceTask,
    holdable_apertures,
    narrowest_ratio,
    sides,
    widest_ratio,
)
from pushgrasp_ros.planning.planner import STAGES, Planner, Task
from pushgrasp_ros.planning.push_away import Leave, PushAwayCandidates, PushAwayTask, PushAwayTiming
from pushgrasp_ros.planning.result import PlanResult
from pushgrasp_ros.planning.stages import Approach, CollisionEstimate, PushPath, PushSweep
from pushgrasp_ros.planning.sweep import Rise, SweepCandidates, SweepMechanics, SweepOptions, SweepTask, SweepTiming
from pushgrasp_ros.planning.tried import entry, names, ranked_blockers, summary
from pushgrasp_ros.scene import Scene, SceneError

#: Clearing the way for a failed move takes two moves where a direct move takes one: it is tried
#: once the sequences whose estimate is more than this times its node's have been (best first).
WAY_PENALTY = 0.5


@dataclass(frozen=True)
class RearrangeOptions:
    """max_actions: moves before the goal's grasp; blockers: blockers tried per sequence;
    goal_full_checks / move_full_checks: candidates checked in full per plan of the goal
    inside the search / of a move (the plain planner's ``max_full_checks`` is for one plan
    alone); kinds: the moves tried, in order; fallbacks: those of ``kinds`` tried for an object
    only where the kinds before them found no move of it (a push away where nothing carries
    or sweeps it: each costs as much as the others together); move_checks: the moves'
    ``checks`` (``None``: the request's); sweep: the sweeps' options."""

    max_actions: int = 3
    blockers: int = 3
    goal_full_checks: int = 20
    move_full_checks: int = 12
    kinds: tuple[ActionKind, ...] = (ActionKind.PICK_AND_PLACE, ActionKind.SWEEP, ActionKind.PUSH_AWAY)
    fallbacks: tuple[ActionKind, ...] = (ActionKind.PUSH_AWAY,)
    move_checks: str | None = None
    way_blockers: int = 2
    sweep: SweepOptions = SweepOptions()

    def __post_init__(self) -> None:
        if not 0 <= self.max_actions <= 3:
            raise ValueError(f"max_actions must be in [0, 3], got {self.max_actions}")
        if self.way_blockers < 0:
            raise ValueError(f"way_blockers must be at least 0, got {self.way_blockers}")
        if not self.kinds or any(k is ActionKind.PUSH_GRASP for k in self.kinds):
            raise ValueError("kinds: the moves are pick_and_place, sweep and push_away")


@dataclass
class _Node:
    scene: Scene
    actions: list  # moves so far (Action)
    start: np.ndarray  # arm joints where the last move left the arm
    hand: np.ndarray | None = None  # hand joints where it left the hand
    goal: PlanResult | None = None  # the goal's plan in this scene, once tried
    #: The negative region this sequence is clearing and the objects still in it, in order.
    pending: _Pending | None = None
    #: A deferred step, not a sequence: clear the way for a move that failed from this node
    #: (the object, the move's kind, its negative region, the objects after it, its result).
    way: tuple | None = None


class _Pending(NamedTuple):
    """What a sequence clears next: the negative region, the objects in it (the first moves next),
    and where a move cleared the way for the first, that move's kind and candidate (tried first)."""

    negative: object
    blocking: tuple
    hint: tuple | None = None


def moved(scene: Scene, obj_id: str, after) -> Scene:
    """``scene`` with ``obj_id`` at the mean and covariance of its pose distribution ``after``, its
    later samples drawn from the poses ``after`` predicted (:attr:`~pushgrasp_ros.scene.SceneObject.particles`)."""
    objs = tuple(
        replace(o, pose=tuple(after.mean), covariance=np.array(after.covariance), particles=np.array(after.samples, dtype=float).reshape(-1, 3)) if o.id == obj_id else o
        for o in scene.objects
    )
    return replace(scene, objects=objs)


def without(scene: Scene, ids) -> Scene:
    return replace(scene, objects=tuple(o for o in scene.objects if o.id not in set(ids)))


class Rearranger:
    """Plans action sequences with a :class:`Planner`'s stages (see the module's docstring)."""

    def __init__(self, planner: Planner, options: RearrangeOptions | None = None):
        self.planner = planner
        self.options = options or RearrangeOptions()
        p = planner
        self._stages = {
            # The hold's checks (the object's width and depth in the hand) before the push's path, swept
            # hand and close; the push away's leave and the sweep's mechanics before any IK, screening the
            # candidates (not counted as full checks); a pick-and-place only at the apertures that can carry its object.
            ActionKind.PICK_AND_PLACE: dict(
                generator=HoldableCandidates(p.generators[PlannerKind.PUSHGRASP]), push_stages=(Hold(), *p.push_stages[:2], CloseToStall(), *p.push_stages[3:]),
                final_stages=(Place(), *p.final_stages), action=ActionKind.PICK_AND_PLACE,
            ),  # fmt: skip
            ActionKind.SWEEP: dict(
                generator=SweepCandidates(), pre_stages=(SweepMechanics(),), push_stages=(PushPath(), PushSweep(), Rise()),
                final_stages=(Approach(), SweepTiming(), CollisionEstimate()), needs_regions=False, action=ActionKind.SWEEP,
            ),  # fmt: skip
            ActionKind.PUSH_AWAY: dict(
                generator=PushAwayCandidates(p.generators[PlannerKind.PUSHGRASP]), screen_stages=(Leave(),), push_stages=(Leave(), *p.push_stages[:2], Rise()),
                final_stages=(Approach(), PushAwayTiming(), CollisionEstimate()), action=ActionKind.PUSH_AWAY,
            ),  # fmt: skip
        }

    def plan(
        self, scene: Scene, goal: str | None = None, *, seed: int = 0, start_joints=None, started: float | None = None, cancel=None, overrides: dict | None = None,
        progress: Progress | None = None,
    ) -> PlanResult:  # fmt: skip
        """A sequence of at most ``max_actions`` moves and the goal's push-grasp; never raises for bad input.

        ``progress``: where every plan of the search reports its stage and checks, and the best whole
        sequence's success estimate once one is found."""
        t0 = time.perf_counter() if started is None else started
        planner = self.planner
        try:
            budget = replace(planner.options, **(overrides or {})).time_budget
        except (TypeError, ValueError) as exc:
            return _timed(PlanResult(Outcome.INVALID_INPUT, f"planner options: {exc}", PlannerKind.PUSHGRASP, 0.0), t0, [])
        deadline = Deadline.after(budget, cancel, start=t0, progress=progress)
        runs: list[PlanResult] = []
        first = planner.plan(scene, goal, seed=seed, start_joints=start_joints, started=t0, overrides=overrides, deadline=deadline)
        runs.append(first)
        if first.ok and progress is not None:
            progress.best = max(progress.best, float(first.success_estimate or 0.0))
        if first.ok or first.outcome in (Outcome.INVALID_INPUT, Outcome.TIMEOUT) or self.options.max_actions == 0:
            first.tried = [] if first.ok else [entry([], first)]
            return _timed(first, t0, runs)
        goal_id = first.goal or goal or scene.goal
        start = np.asarray(start_joints if start_joints is not None else (scene.start_joints or planner.robot.config.home_joints), dtype=float)
        tried: list[dict] = [entry([], first)]
        ov = dict(overrides or {})
        counter = itertools.count()
        root = _Node(scene, [], start, None, first)
        heap = [(-1.0, 0, next(counter), root)]
        best_fail = first
        seen: set = set()  # sequences already expanded (see _signature)
        try:
            while heap:
                key, n_moves, _, node = heapq.heappop(heap)
                deadline.check(f"in the rearrangement search ({len(tried)} sequences tried)")
                if (sig := _signature(node)) is not None:
                    if sig in seen:  # the same moves, found again from another negative region
                        continue
                    seen.add(sig)
                if node.way is not None:  # its turn to clear the way for a move that failed
                    for child in self._clear_way(replace(node, way=None), goal_id, *node.way, seed, ov, deadline, runs, tried):
                        heapq.heappush(heap, (-sequence_estimate(child.actions), len(child.actions), next(counter), child))
                    continue
                if node.goal is None:  # a new scene: the goal's grasp in it
                    node.goal = planner.plan(
                        node.scene, goal_id, seed=seed, start_joints=node.start, start_hand=node.hand, started=t0,
                        overrides={**ov, "max_full_checks": self.options.goal_full_checks}, deadline=deadline,
                    )  # fmt: skip
                    runs.append(node.goal)
                    tried.append(entry(names(node.actions), node.goal))
                    if node.goal.ok:
                        est = sequence_estimate([*node.actions, *node.goal.actions])
                        heapq.heappush(heap, (-est, n_moves, next(counter), _Node(node.scene, [*node.actions, *node.goal.actions], node.start, node.hand, node.goal)))
                        continue
                    best_fail = node.goal
                if node.goal.ok:  # a whole sequence, the best left
                    if progress is not None:
                        progress.best = max(progress.best, -key)
                    return _timed(self._answer(node, tried, first.scene), t0, runs)
                if n_moves >= self.options.max_actions:
                    continue
                for child in self._moves(node, goal_id, seed, ov, deadline, runs, tried):
                    if child.way is None:
                        heapq.heappush(heap, (-sequence_estimate(child.actions), len(child.actions), next(counter), child))
                    else:  # after the moves whose estimate is more than WAY_PENALTY times this node's
                        heapq.heappush(heap, (key * WAY_PENALTY, len(child.actions), next(counter), child))
            deadline.check(f"in the rearrangement search ({len(tried)} sequences tried)")  # a plan that timed out inside
        except DeadlinePassed as exc:
            res = PlanResult(Outcome.TIMEOUT, f"{exc}; tried {len(tried)} sequences: {summary(tried)}", PlannerKind.PUSHGRASP, 0.0)
            res.tried, res.goal, res.scene = tried, goal_id, scene
            return _timed(res, t0, runs)
        res = PlanResult(
            Outcome.NO_PLAN,
            f"no sequence of at most {self.options.max_actions} moves frees the goal: {best_fail.message}; tried {len(tried)} sequences: {summary(tried)}",
            PlannerKind.PUSHGRASP, 0.0, rejects=first.rejects, blockers=first.blockers, planar_blockers=first.planar_blockers,
        )  # fmt: skip
        res.tried, res.goal, res.scene = tried, goal_id, scene
        return _timed(res, t0, runs)

    # -- the search's steps ----------------------------------------------------------
    def _moves(self, node: _Node, goal_id: str, seed: int, ov: dict, deadline: Deadline, runs: list, tried: list) -> list[_Node]:
        """Children of ``node``: one move each, of an object that blocks the goal, out of the negative region."""
        left = self.options.max_actions - len(node.actions)
        out = []
        plans = [node.pending] if node.pending else self._regions(node, goal_id, seed, ov, deadline, runs, tried, left)
        for negative, blocking, hint in plans:
            obj, rest = blocking[0], tuple(blocking[1:])
            found = False
            for kind in self.options.kinds:
                if found and kind in self.options.fallbacks:
                    continue
                prefer = hint[1] if hint is not None and hint[0] is kind else None
                res = self._move(node, obj, kind, negative, seed, ov, deadline, prefer, goal_id)
                runs.append(res)
                tried.append(entry([*names(node.actions), f"{kind.value} {obj}"], res))
                if res.ok:
                    found = True
                    out.append(self._child(node, obj, res.actions[0], _Pending(negative, rest) if rest else None))
                elif res.outcome is Outcome.NO_PLAN and left >= 2 + len(rest) and self.options.way_blockers:
                    out.append(replace(node, way=(obj, kind, negative, rest, res)))  # deferred: see WAY_PENALTY
        return out

    def _clear_way(
        self, node: _Node, goal_id: str, obj: str, kind: ActionKind, negative, rest: tuple, failed: PlanResult, seed: int, ov: dict, deadline: Deadline, runs: list, tried: list,
    ) -> list[_Node]:  # fmt: skip
        """Children that first move what blocked the move of ``obj`` (the 2012 paper's recursion).

        Per blocker ``c`` that ``failed`` names (most often first; never the goal): the move of
        ``obj`` planned as if ``c`` were gone.  Where that succeeds, its trajectory and ``obj``'s
        push are the move's own negative region, and ``c`` is moved out of it and out of the
        goal's.  The child then moves ``obj`` next, in the scene with ``c`` at its new pose,
        the relaxed move's candidate first."""
        out = []
        done = names(node.actions)
        for c in [b for b in ranked_blockers(failed, obj, node.scene) if b != goal_id][: self.options.way_blockers]:
            relaxed = self._move(replace(node, scene=without(node.scene, [c])), obj, kind, negative, seed, ov, deadline, goal=goal_id)
            runs.append(relaxed)
            tried.append(entry([*done, f"{kind.value} {obj}"], relaxed, relaxed=[c]))
            if not relaxed.ok:
                continue
            region = RegionUnion(negative, NegativeRegion.of_plans(self.planner.robot, node.scene.table, [relaxed]))
            pending = _Pending(negative, (obj, *[o for o in rest if o != c]), (kind, relaxed.draft.cand))
            found = False
            for k2 in self.options.kinds:
                if found and k2 in self.options.fallbacks:
                    continue
                res = self._move(node, c, k2, region, seed, ov, deadline, goal=goal_id)
                runs.append(res)
                tried.append(entry([*done, f"{k2.value} {c}"], res, clears=f"{kind.value} {obj}"))
                if res.ok:
                    found = True
                    out.append(self._child(node, c, res.actions[0], pending))
        return out

    def _child(self, node: _Node, obj: str, a, pending) -> _Node:
        """The node after move ``a`` of ``obj``: the object at its new distribution (and each object it
        nudged at its own), the arm and hand where ``a`` left them."""
        n_arm = len(self.planner.robot.arm_q_idx)
        end = a.trajectory.positions[-1]
        scene = moved(node.scene, obj, a.after)
        for other, after in a.nudged.items():
            scene = moved(scene, other, after)
        return _Node(scene, [*node.actions, a], end[:n_arm], end[n_arm:], pending=pending)

    def _regions(self, node: _Node, goal_id: str, seed: int, ov: dict, deadline: Deadline, runs: list, tried: list, left: int) -> list[tuple]:
        """Negative regions for the goal in ``node``'s scene and the objects in each, at most ``left``.

        Per blocker (most named first): the goal planned without it and, where that fails, without
        the next blocker the relaxed plan names too; the removed objects whose samples the relaxed
        plan's region holds are the ones to move, in the order found.
        """
        planner, opts = self.planner, self.options
        out, seen = [], set()
        for b in ranked_blockers(node.goal, goal_id, node.scene)[: opts.blockers]:
            removed = [b]
            while True:
                key = tuple(sorted(removed))
                if key in seen:
                    relaxed = None
                    break
                seen.add(key)
                relaxed = planner.plan(
                    without(node.scene, removed), goal_id, seed=seed, start_joints=node.start, start_hand=node.hand, overrides={**ov, "max_full_checks": opts.goal_full_checks}, deadline=deadline
                )
                runs.append(relaxed)
                tried.append(entry(names(node.actions), relaxed, relaxed=list(removed)))
                deadline.check(f"in the rearrangement search (the goal without {', '.join(removed)})")
                if relaxed.ok or len(removed) >= left:
                    break
                more = [o for o in ranked_blockers(relaxed, goal_id, node.scene) if o not in removed]
                if not more:
                    break
                removed.append(more[0])
            if relaxed is None or not relaxed.ok:
                continue
            negative = NegativeRegion.of_plans(planner.robot, node.scene.table, [relaxed])
            blocking = [o for o in removed if np.any(negative.hits(node.scene.object(o).obstacle(), _samples(node.scene, o)))] or [b]
            out.append(_Pending(negative, tuple(blocking)))
        return out

    def _move(self, node: _Node, obj: str, kind: ActionKind, negative, seed: int, ov: dict, deadline: Deadline, prefer=None, goal: str | None = None) -> PlanResult:
        """The move of ``obj`` out of ``negative``; ``prefer``: a candidate tried first where the search finds it again;
        ``goal``: the rearrangement's goal, which a sweep may nudge where it is round (its distribution propagated)."""
        nudge = goal if goal is not None and goal != obj and node.scene.object(goal).solid.footprint_vertices() is None else None
        if kind is ActionKind.PICK_AND_PLACE:
            data = PlaceTask(negative)
        elif kind is ActionKind.PUSH_AWAY:
            data = PushAwayTask(negative)
        else:
            data = SweepTask(negative, self.options.sweep, nudge)
        if kind is ActionKind.PICK_AND_PLACE and (why := self._not_holdable(node.scene.object(obj), data.options)):
            return PlanResult(Outcome.NO_PLAN, why, PlannerKind.PUSHGRASP, 0.0)
        stages = dict(self._stages[kind])
        if prefer is not None:
            stages["generator"] = _Preferred(stages.get("generator") or self.planner.generators[PlannerKind.PUSHGRASP], prefer)
        task = Task(data=data, **stages)
        over = {**ov, "max_full_checks": self.options.move_full_checks}
        if self.options.move_checks is not None:
            over["checks"] = self.options.move_checks
        res = self.planner.plan(node.scene, obj, seed=seed, start_joints=node.start, start_hand=node.hand, overrides=over, deadline=deadline, task=task)
        deadline.check(f"in the rearrangement search (planning {kind.value} {obj})")  # a plan stopped inside: stop the search too
        return res

    def _not_holdable(self, o, opts) -> str | None:
        """Why no aperture of the planner's can carry ``o`` by its width, or ``None`` (then no regions are loaded for it)."""
        aps = self.planner.apertures(o.spec)
        if holdable_apertures(o.solid, aps, opts):
            return None
        s1, s2 = sides(o.solid)
        return (
            f"hold: {o.id!r} cannot be carried at any aperture of {aps}: held by one side across the hand ({s1:.3f} or {s2:.3f} m), "
            f"that side must be {narrowest_ratio(o.solid, opts)}-{widest_ratio(o.solid, opts)} of the aperture and the other reach at most "
            f"{opts.max_depth} m from the palm"
        )

    def _answer(self, node: _Node, tried: list, scene: Scene) -> PlanResult:
        """The sequence's result: the goal's plan with every action, and the scene as it was planned first
        (its objects where they stood before the first move; each action says where its object ends)."""
        res = node.goal
        res.scene = scene
        res.actions = list(node.actions)
        moves = res.actions[:-1]
        if moves:
            what = ", then ".join(f"{a.kind.value.replace('_', '-')} {a.object_id}" for a in moves)
            res.message = f"{what}, then the goal's {res.message} (sequence success estimate {sequence_estimate(res.actions):.3f}, {len(tried)} sequences tried)"
        res.tried = tried
        return res


def _signature(node: _Node) -> tuple | None:
    """What makes a sequence the same as another for the search: its moves (kind, object, where the
    object ends, 1 mm), with nothing pending; ``None`` for a deferred step or a sequence still
    clearing a region (its region decides what comes next)."""
    if node.way is not None or node.pending is not None or node.goal is not None and node.goal.ok:
        return None
    return tuple((a.kind, a.object_id, *np.round(np.asarray(a.after.mean, dtype=float), 3)) for a in node.actions)


def _samples(scene: Scene, obj: str) -> np.ndarray:
    """Pose samples of ``obj`` (seeded): its mean pose alone when it is exact."""
    o = scene.object(obj)
    return o.sample_poses(30, np.random.default_rng(0)) if np.any(o.covariance) else np.asarray(o.pose, dtype=float)[None]


class _Preferred:
    """A candidate generator whose candidates start with ``first``'s (the same direction, aperture,
    offset and travel, as the search finds it in this scene): the move that a relaxed plan found."""

    def __init__(self, inner, first):
        self.inner, self.first, self.describes = inner, first, inner.describes

    @staticmethod
    def _key(c) -> tuple:
        return (round(c.v, 6), c.a_idx, c.aperture, round(c.offset, 6), None if c.travel is None else round(c.travel, 6))

    def candidates(self, ctx):
        cands, counts = self.inner.candidates(ctx)
        k = self._key(self.first)
        return [c for c in cands if self._key(c) == k] + [c for c in cands if self._key(c) != k], counts

    def pushes(self, ctx, cand, region):
        return self.inner.pushes(ctx, cand, region)


def _timed(res: PlanResult, t0: float, runs: list[PlanResult]) -> PlanResult:
    """The result with the whole request's time, and every plan's timing added up by stage."""
    timing = dict.fromkeys(STAGES, 0.0)
    for r in runs:
        for k, v in r.timing.items():
            timing[k] = timing.get(k, 0.0) + v
    res.planning_time = time.perf_counter() - t0
    timing["search"] = max(0.0, timing.get("search", 0.0) + res.planning_time - sum(timing.values()))
    res.timing = timing
    return res


__all__ = ["RearrangeOptions", "Rearranger", "SceneError"]
