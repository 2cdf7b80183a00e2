"""The push-grasp planner (paper Algorithm 1) and the Uncertainty-TSR baseline.

Both planners share everything but their candidate generator
(:mod:`pushgrasp_ros.planning.candidates`): the samples, the capture regions
and the same stages (:mod:`pushgrasp_ros.planning.stages`).  A request is
planned with its own :class:`~pushgrasp_ros.planning.context.PlanContext`:

1. ``n`` pose samples per object (seeded), the goal's capture regions for
   every aperture of the search (precomputed, cached);
2. candidates from the generator, best first (cheap, vectorized checks);
3. each candidate through the stages, stopping at the first that passes
   them all: start IK, push path, push sweep, close, lift (for each push
   length the generator allows), approach, time parameterisation, collision
   estimate.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, replace

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion, GridOptions, ParameterBounds, apertures_for
from pushgrasp_ros.capture.store import AHEAD, RegionsNotReady, RegionStore
from pushgrasp_ros.catalog import snap_scene
from pushgrasp_ros.deadline import Deadline, DeadlinePassed, Progress
from pushgrasp_ros.hand import metres
from pushgrasp_ros.objects import ObjectSpec
from pushgrasp_ros.planning.actions import Action, ActionKind, PoseDistribution
from pushgrasp_ros.planning.candidates import Candidate, PushGraspCandidates, StaticCandidates
from pushgrasp_ros.planning.clearance import ClearanceCache
from pushgrasp_ros.planning.context import PREPARATION, PlanContext, first_distinct
from pushgrasp_ros.planning.holding import pushed_poses
from pushgrasp_ros.planning.options import Outcome, PlannerKind, PlannerOptions
from pushgrasp_ros.planning.result import PlanResult, PushGrasp
from pushgrasp_ros.planning.risk import start_overlap
from pushgrasp_ros.planning.seeds import SeedLibrary
from pushgrasp_ros.planning.stages import Draft, Reject, all_stages, default_stages
from pushgrasp_ros.planning.upright import UprightRegions
from pushgrasp_ros.robot.model import RobotModel, pose_from_se3
from pushgrasp_ros.scene import Scene, SceneError, possible_samples

#: Candidates a plan may screen out (:attr:`Task.screen_stages`) per full check it may make.
SCREENED_PER_FULL_CHECK = 4
#: The keys of :attr:`PlanResult.timing`: the preparation, then one per stage (they add up to planning_time).
#: ``mechanics`` and ``place`` are the stages of a rearrangement's moves (a sweep's pushed samples, a pick-and-place's place).
STAGES = PREPARATION + tuple(s.name for s in all_stages()) + ("mechanics", "place")

#: Distinct goal samples pushed through the mechanics for the pose distribution a push-grasp leaves.
HELD_SAMPLES = 12


@dataclass(frozen=True)
class Task:
    """What one plan does with its object: by default the planner's push-grasp (or TSR grasp).

    ``generator``: candidates and push lengths (``None``: the planner's for the kind);
    ``push_stages``: the stages of each push length (``None``: path, sweep, close, lift);
    ``final_stages``: the stages after the push stages (``None``: approach, timing, risk);
    ``needs_regions``: whether the object's capture regions are needed (a sweep's are not);
    ``action``: the kind of :class:`Action` the plan becomes; ``data``: what the task's own
    stages read (``ctx.task.data``: the place's free table, a sweep's negative region);
    ``pre_stages``: stages run once, at the candidate's own push length, before its start IK:
    checks that need no path of the arm (a sweep's mechanics), so that what they reject costs
    no IK; ``screen_stages``: push stages that need no path of the arm either (a push away's
    leave), also run at each push length before the start IK: a candidate that no length passes
    is rejected there.  What either rejects is *screened*: it does not count against
    ``max_full_checks`` (a thin box's first sweeps all tip it, a push away's first leave it in
    the goal's way, and they filled the full checks before a candidate that passes), up to
    ``SCREENED_PER_FULL_CHECK`` times that many screened candidates a plan.  (A pick-and-place's
    hold is not screened: the holds found past the first full checks were Pop-Tarts boxes at
    0.22 m, which fell from the hand in 3-D in 14 of 20 trials where sweeps had succeeded in 20.)
    """

    generator: object = None
    push_stages: tuple | None = None
    final_stages: tuple | None = None
    needs_regions: bool = True
    action: ActionKind = ActionKind.PUSH_GRASP
    data: object = None
    pre_stages: tuple = ()
    screen_stages: tuple = ()


class Planner:
    """Plans push-grasps (or static TSR grasps) in scenes with one robot set-up.

    Build one with :func:`pushgrasp_ros.planning.factory.build_planner` (the
    config files, the catalog and the region cache, as every command and the
    node do).  A planner may serve requests on several threads at once: each
    request has its own context, and what they share (regions, IK seeds,
    clearance tables) are caches.
    """

    def __init__(
        self,
        robot: RobotModel | None = None,
        options: PlannerOptions | None = None,
        *,
        bounds: ParameterBounds | None = None,
        grid: GridOptions | None = None,
        cache_dir=None,
        progress_factory=None,
        catalog=None,
        store: RegionStore | None = None,
    ):
        """``progress_factory(total)``: a progress bar for capture regions computed in the caller's thread.

        ``catalog``: a :class:`pushgrasp_ros.catalog.Catalog`; scene objects that
        match an entry plan with its dimensions.  ``store``: where regions come
        from (default: a new :class:`RegionStore` on ``cache_dir``).
        """
        self.robot = robot or RobotModel()
        self.options = options or PlannerOptions()
        if self.options.apertures is None:
            self.options = replace(self.options, apertures=tuple(self.robot.config.hand.apertures))
        self.bounds = bounds or ParameterBounds()
        self.grid = grid or GridOptions()
        self.catalog = catalog
        self.store = store or RegionStore(self.bounds, self.grid, self.robot.hand, cache_dir, progress_factory=progress_factory)
        aps = self.options.apertures
        self.seeds = SeedLibrary(self.robot, aps[len(aps) // 2], cache_dir)
        clearance = ClearanceCache()
        self.generators = {PlannerKind.PUSHGRASP: PushGraspCandidates(clearance), PlannerKind.TSR: StaticCandidates(clearance)}
        self.start_ik, self.push_stages, self.final_stages = default_stages()
        #: Per thread, its latest plan's context, kept until that thread's next plan starts: freeing
        #: its collision scenes takes tens of milliseconds, which a cancelled plan's answer should not
        #: wait for.  Per thread, because another thread's plan may still be using its own.
        self._retained = threading.local()
        self.upright = UprightRegions(self.robot, self.store)

    # -- what a request needs ready ------------------------------------------------
    @property
    def store(self) -> RegionStore:
        """Where the capture regions come from."""
        return self._store

    @store.setter
    def store(self, store: RegionStore) -> None:
        # The upright regions (less their toppling lines) read the same store: a store swapped in
        # later (another cache directory) must not leave them computing in the old one.
        self._store = store
        if "upright" in self.__dict__:
            self.upright.store = store

    def apertures(self, obj: ObjectSpec) -> list[float]:
        """The search's apertures that can hold ``obj``."""
        return apertures_for(obj, self.options.apertures, self.robot.hand)

    def regions(self, obj: ObjectSpec, deadline: Deadline | None = None, apertures=None, support_friction: float | None = None) -> list[tuple[float, CaptureRegion]]:
        """Capture regions of ``obj`` for the apertures that can hold it (empty ones skipped), less the
        lines along which the push tips it over on a table of friction up to ``support_friction``
        (default the options'; :mod:`pushgrasp_ros.mechanics.topple`).

        ``deadline``: wait no longer, else :class:`RegionsNotReady`; ``None``: compute what is missing now.
        ``apertures``: only these of them (a progressive plan's first ones).
        """
        aps = self.apertures(obj) if apertures is None else list(apertures)
        got = self.store.regions(obj, aps, deadline)
        mu = self.options.support_friction if support_friction is None else float(support_friction)
        # A hand opened too wide holds nothing, nor one whose every capture tips the object: skip it.
        upright = [(a, self.upright.of(a, got[a], mu)) for a in aps]
        return [(a, r) for a, r in upright if r.valid.any()]

    def seed_library(self) -> tuple[np.ndarray, np.ndarray]:
        """The IK seed library (:class:`SeedLibrary`), loaded or built now."""
        return self.seeds.load()

    def prepare(self, obj: ObjectSpec) -> float:
        """Load (or precompute) the goal's capture regions and the IK seed library: seconds spent (not planning time)."""
        t = time.perf_counter()
        self.regions(obj)
        self.seed_library()
        return time.perf_counter() - t

    def snap(self, scene: Scene, goal: str | None = None) -> tuple[Scene, list[str]]:
        """The scene with catalog objects given their catalog dimensions, and a note per match.

        A goal that matches no catalog entry but lies within the catalog's
        tolerance of an object whose regions this planner already has (an
        earlier detection of the same object, its size a millimetre off) takes
        that object's dimensions, so that a jittering detection does not mean
        new regions for every frame.
        """
        return snap_scene(scene, self.catalog, goal=goal, known=self.store.known_specs())

    def prepare_scene(self, scene: Scene, goal: str | None = None) -> float:
        """:meth:`prepare` for the goal of ``scene`` as it will be planned (catalog applied): seconds spent."""
        gid = goal or scene.goal
        if gid is None:
            return 0.0
        snapped, _ = self.snap(scene, gid)
        return self.prepare(snapped.object(gid).spec)

    # -- Algorithm 1 -----------------------------------------------------------------
    def plan(
        self,
        scene: Scene,
        goal: str | None = None,
        *,
        kind: PlannerKind = PlannerKind.PUSHGRASP,
        seed: int = 0,
        start_joints=None,
        started: float | None = None,
        cancel=None,
        overrides: dict | None = None,
        deadline: Deadline | None = None,
        task: Task | None = None,
        start_hand=None,
        progress: Progress | None = None,
    ) -> PlanResult:
        """Plan for ``goal`` (default: the scene's goal).  Never raises for bad input: INVALID_INPUT.

        ``overrides``: :class:`PlannerOptions` fields for this request alone
        (the node's per-request budget and safety parameters).  The time
        budget covers the whole call, capture regions included, from
        ``started`` (``time.perf_counter()`` when the request arrived; default:
        now).  ``cancel``: a ``threading.Event``; once set, the plan stops at
        its next check point with TIMEOUT (a node shutting down sets it).
        ``deadline``: a deadline shared with other plans (a rearrangement's
        sequence), in place of the budget's own.  ``task``: what the plan does
        with its object (default: grasp it).  ``start_hand``: the hand joints
        the trajectory starts from (default: the robot's rest state).
        ``progress``: where the stages report what they do, and the plan's
        success estimate once found (without ``deadline``: a shared deadline
        carries its own).
        """
        t0 = time.perf_counter() if started is None else started
        timing = dict.fromkeys(STAGES, 0.0)
        try:
            options = replace(self.options, **(overrides or {}))
        except (TypeError, ValueError) as exc:
            return _finish(PlanResult(Outcome.INVALID_INPUT, f"planner options: {exc}", kind, 0.0), t0, timing)
        # The hand's own floor: a request raises it, never lowers it.  Push-grasps only: a TSR grasp is
        # judged by the static grasp's window, which a push's capture region does not describe.
        floor = self.robot.config.grasp.min_capture_estimate if kind is PlannerKind.PUSHGRASP else 0.0
        if options.min_capture_estimate < floor:
            options = replace(options, min_capture_estimate=floor)
        task = task or Task()
        own = deadline is None
        deadline = deadline or Deadline.after(options.time_budget, cancel, start=t0, progress=progress)
        if deadline.passed():  # cancelled, or a shared deadline spent: nothing to start
            return _finish(PlanResult(Outcome.TIMEOUT, f"{deadline.why()} before planning {goal or scene.goal!r}", kind, 0.0), t0, timing)
        spec, steps = self._progressive(scene, goal, deadline) if own and task.needs_regions else (None, [None])
        for k, apertures in enumerate(steps):
            if apertures is not None and k < len(steps) - 1 and self._holds_nothing(spec, apertures[-1], deadline, timing):
                continue  # this step's new region is empty: the step before's answer again
            result = self._plan_with(scene, goal, kind, seed, start_joints, options, deadline, timing, task, start_hand, apertures)
            if result.ok or result.outcome is not Outcome.NO_PLAN or k == len(steps) - 1:
                break
        if apertures is not None and result.ok:
            result.message += (
                f"; planned on the regions of the first {len(apertures)} of {len(steps)} apertures, computed for this request "
                "(the others are being computed in the background and cached)"
            )
        if own and result.ok and deadline.progress is not None:  # a whole plan, not a step of a sequence
            deadline.progress.best = max(deadline.progress.best, float(result.success_estimate or 0.0))
        return _finish(result, t0, timing)

    def _progressive(self, scene: Scene, goal: str | None, deadline: Deadline) -> tuple[ObjectSpec | None, list]:
        """The goal's spec and the aperture sets to plan on in turn: ``[None]`` (all at once) unless some of its regions must be
        computed; then the search starts as soon as the first one is ready and stops at the first plan found, each
        step adding one aperture in the search's order, the widest ones that hold nothing moved last (its regions
        queued at once, computed one after another)."""
        try:
            gid = goal or scene.goal
            spec = self.snap(scene, gid)[0].object(gid).spec
            aps = self.apertures(spec)
        except (SceneError, KeyError, ValueError, TypeError):
            return None, [None]  # the context names the problem
        if len(aps) < 2 or all(self.store.at_hand(spec, a) for a in aps):
            return None, [None]
        # The widest apertures that hold nothing go last: those the hand's geometry rules out, and the
        # widest of all where a sparse probe of its lines (a tenth of its cost) captures nothing (a 5 x 12 cm
        # box's region at 0.30 m took 0.9 s to capture nothing).  The last step plans on every aperture,
        # so nothing is left out of the answer.
        lead = 0
        while lead < len(aps) - 1 and not deadline.passed() and not self.store.at_hand(spec, aps[lead]) and self.store.likely_empty(spec, aps[lead], probe=lead == 0):
            lead += 1
        order = [*aps[lead:], *aps[:lead]]
        # The first aperture's region now; the others behind it at a lower OS priority, so that the
        # search on the first ones keeps its core (each raised to the front when a step waits for it).
        self.store.submit(spec, order[:1])
        self.store.submit(spec, order[1:], AHEAD)
        return spec, [order[: k + 1] for k in range(len(order))]

    def _holds_nothing(self, spec: ObjectSpec, aperture: float, deadline: Deadline, timing: dict) -> bool:
        """Whether the region at ``aperture`` (waited for until ``deadline``) captures no pose at all.
        A region that is not ready in time is left to the plan to report."""
        t = time.perf_counter()
        try:
            return not self.store.regions(spec, [aperture], deadline)[float(aperture)].valid.any()
        except (RegionsNotReady, ValueError):
            return False
        finally:
            timing["regions"] += time.perf_counter() - t

    def _plan_with(self, scene, goal, kind, seed, start_joints, options, deadline, timing, task, start_hand, apertures) -> PlanResult:
        """One plan on the goal's regions at ``apertures`` (``None``: all), its context built first."""
        try:
            ctx = self.context(scene, goal, kind, seed, start_joints, options, deadline, timing, needs_regions=task.needs_regions, apertures=apertures)
        except SceneError as exc:
            return PlanResult(Outcome.INVALID_INPUT, str(exc), kind, 0.0)
        except RegionsNotReady as exc:
            return PlanResult(Outcome.TIMEOUT, deadline.why() if deadline.cancelled else str(exc), kind, 0.0)
        except DeadlinePassed as exc:  # while drawing the samples
            return PlanResult(Outcome.TIMEOUT, str(exc), kind, 0.0)
        spent, self._retained.ctx = getattr(self._retained, "ctx", None), ctx  # this thread's previous context: freed here, a piece at a time
        if spent is not None:
            spent.release()
        ctx.task = task
        if start_hand is not None:
            ctx.start_hand = np.asarray(start_hand, dtype=float)
        generator = task.generator or self.generators[kind]
        stages = (
            self.start_ik,
            self.push_stages if task.push_stages is None else task.push_stages,
            self.final_stages if task.final_stages is None else task.final_stages,
        )
        progress = {"candidates": 0, "checked": 0}
        try:
            result = self._search(ctx, generator, progress, stages)
        except DeadlinePassed as exc:
            where = f" (full check {progress['checked']} of {progress['candidates']} candidates)" if progress["candidates"] else ""
            result = PlanResult(Outcome.TIMEOUT, f"{exc}{where}", kind, 0.0, candidates=progress["candidates"], full_checks=progress["checked"])
        if ctx.notes:
            result.message += "; " + "; ".join(ctx.notes)
        result.samples, result.scene, result.goal = ctx.samples, ctx.scene, ctx.goal.id
        return result

    def context(
        self, scene, goal, kind, seed, start_joints, options: PlannerOptions, deadline: Deadline, timing: dict, needs_regions: bool = True, apertures=None
    ) -> PlanContext:  # fmt: skip
        """The request's context: the goal checked, the scene snapped to the catalog, the regions and the samples.

        Raises :class:`SceneError` for bad input and :class:`RegionsNotReady` when the goal's regions miss the deadline.
        """
        goal_id = goal or scene.goal
        if goal_id is None:
            raise SceneError("no goal object: the scene has no 'goal' and none was given")
        scene.object(goal_id)
        scene, notes = self.snap(scene, goal_id)
        goal_obj = scene.object(goal_id)
        start = np.asarray(start_joints if start_joints is not None else (scene.start_joints or self.robot.config.home_joints), dtype=float)
        if start.shape != (len(self.robot.arm_q_idx),) or not np.all(np.isfinite(start)):
            raise SceneError(f"start joints must be {len(self.robot.arm_q_idx)} finite values, got {start.tolist()}")
        if not self.robot.within_limits(start):
            raise SceneError("start joints are outside the joint limits")
        n = scene.samples or options.samples
        poses = sum(n if np.any(o.covariance) else 1 for o in scene.objects)
        if poses > options.max_sample_poses:
            raise SceneError(
                f"{len(scene.objects)} objects with {n} samples each make {poses} sample poses, more than the limit of "
                f"{options.max_sample_poses} (max_sample_poses): ask for fewer samples"
            )
        t = time.perf_counter()
        try:
            deadline.at_stage("regions")
            if apertures is None and options.apertures != self.options.apertures:  # this request's own
                apertures = apertures_for(goal_obj.spec, options.apertures, self.robot.hand)
            regions = self.regions(goal_obj.spec, deadline, apertures, options.support_friction) if needs_regions else []
            tipped = self.upright.note(goal_obj.spec, regions, options.support_friction) if regions else None
            if tipped:
                notes = [*notes, f"goal {goal_id!r}: {tipped}"]
        except ValueError as exc:
            raise SceneError(f"goal {goal_id!r}: {exc}") from None
        except RegionsNotReady as exc:
            raise RegionsNotReady(exc.missing, exc.ready, "; ".join([str(exc), *notes])) from None
        finally:
            timing["regions"] += time.perf_counter() - t
        t = time.perf_counter()
        rng = np.random.default_rng(seed)
        redraw = np.random.default_rng([seed, 31_337])
        samples = {o.id: possible_samples(scene, o.id, n, rng, redraw, deadline=deadline) for o in scene.objects}  # [n, 3] each
        fresh = possible_samples(scene, goal_id, options.fresh_samples, np.random.default_rng(seed + 1_000_003), redraw, deadline=deadline)
        timing["sampling"] += time.perf_counter() - t
        return PlanContext(self.robot, options, kind, scene, goal_obj, start, seed, deadline, samples, fresh, regions, timing, self.seeds, notes)

    def _search(self, ctx: PlanContext, generator, progress: dict, stages: tuple) -> PlanResult:
        """Algorithm 1: the generator's candidates, best first, each through the stages until one passes."""
        opts, kind = ctx.options, ctx.kind
        if not ctx.regions and ctx.task.needs_regions:
            spec = ctx.goal.spec
            aps = [a for a in self.apertures(spec) if self.store.at_hand(spec, a)]  # loads, never a computation here
            capturing = [r for r in self.store.regions(spec, aps, None).values() if r.valid.any()] if aps else []
            if capturing:  # upright, pushes would capture it: every one tips it
                why = self.upright.tipping(spec, capturing, opts.support_friction)
                return PlanResult(Outcome.NO_PLAN, f"goal {ctx.goal.id!r} tips over under every push that captures it: {why}", kind, 0.0)
            why = "too wide for every aperture" + (", or no push leaves it where the hinged jaw holds it" if getattr(ctx.robot.hand, "hold", ()) else "")
            return PlanResult(Outcome.NO_PLAN, f"goal {ctx.goal.id!r} is {why} in {opts.apertures}", kind, 0.0)
        ctx.deadline.at_stage("search")
        cands, counts = generator.candidates(ctx)
        if not cands:
            why = (
                f"rejected: {counts['capture']} (direction, aperture, offset) choices miss goal samples, "
                f"{counts['overlap']} overlap obstacle samples, {counts['sweep']} sweep into them, {counts['reach']} are out of the arm's reach or push the goal off the table"
            )
            return PlanResult(
                Outcome.NO_PLAN, f"no {generator.describes} clear of the obstacle samples within reach ({why})", kind, 0.0, planar_blockers=counts.get("blockers", {})
            )
        progress["candidates"] = len(cands)
        rejects: dict[str, int] = {}
        blockers: dict[str, int] = {}
        screened = 0
        for cand in cands:
            if progress["checked"] >= opts.max_full_checks or screened >= SCREENED_PER_FULL_CHECK * opts.max_full_checks:
                break
            ctx.deadline.check("before the next full check")
            ctx.deadline.at_stage("search")
            if ctx.deadline.progress is not None:  # the feedback's count: every candidate taken up, as it starts
                ctx.deadline.progress.checked += 1
            out = self._through_stages(ctx, generator, cand, stages)
            if isinstance(out, Reject) and out.screened:
                screened += 1
            else:
                progress["checked"] += 1
            if isinstance(out, Draft):
                res = self._success(ctx, out, len(cands), progress["checked"], rejects, blockers)
                res.planar_blockers = counts.get("blockers", {})
                return res
            rejects[out.reason] = rejects.get(out.reason, 0) + 1
            if out.hit is not None:
                blockers[out.hit] = blockers.get(out.hit, 0) + 1
        why = "; ".join(f"{k}: {v}" for k, v in sorted(rejects.items(), key=lambda kv: -kv[1]))
        screens = f", {screened} screened out before their IK" if screened else ""
        return PlanResult(
            Outcome.NO_PLAN, f"{len(cands)} candidates passed the capture and clearance checks, {progress['checked']} checked in full{screens}, none feasible ({why})", kind, 0.0,
            candidates=len(cands), full_checks=progress["checked"], rejects=rejects, blockers=blockers, planar_blockers=counts.get("blockers", {}),
        )  # fmt: skip

    def _through_stages(self, ctx: PlanContext, generator, cand: Candidate, stages: tuple) -> Draft | Reject:
        """One candidate through every stage: the draft that passed them all, or the reject that counts.

        The push stages run for each push length the generator allows, in runs: a
        failed path or sweep ends a run (a longer push fails too), a failed close or
        lift tries the next length.  The reject that counts is the last close or
        lift reject, else the first.
        """
        start_ik, push_stages, final_stages = stages
        draft = Draft.of(ctx, cand)
        if ctx.task.pre_stages:
            draft.at(ctx, cand.distance)
            out = next((r for r in (stage(ctx, draft) for stage in ctx.task.pre_stages) if isinstance(r, Reject)), None)
            if out is not None:
                return replace(out, screened=True)
        if ctx.task.screen_stages:
            out = self._lengths(ctx, generator, cand, draft, ctx.task.screen_stages)
            if out is not None:
                return replace(out, screened=True)
        out = start_ik(ctx, draft)
        if isinstance(out, Reject):
            return out
        why = self._lengths(ctx, generator, cand, draft, push_stages)
        if why is not None:
            return why
        for stage in final_stages:
            out = stage(ctx, draft)
            if isinstance(out, Reject):
                return out
        return draft

    @staticmethod
    def _lengths(ctx: PlanContext, generator, cand: Candidate, draft: Draft, stages: tuple) -> Reject | None:
        """The candidate's push lengths through ``stages``, in runs, until one passes them all
        (``None``; ``draft`` is left at that length): a reject that a longer push may pass tries
        the next length, any other ends the run.  The reject that counts is the last of the
        first kind, else the first."""
        why: Reject | None = None
        for run in generator.pushes(ctx, cand, draft.region):
            for dist in run:
                draft.at(ctx, dist)
                out = next((r for r in (stage(ctx, draft) for stage in stages) if isinstance(r, Reject)), None)
                if out is None:
                    return None
                why = out if out.longer_may_help else (why or out)
                if not out.longer_may_help:
                    break
        return why

    def _success(self, ctx: PlanContext, draft: Draft, n_cands: int, checked: int, rejects: dict, blockers: dict) -> PlanResult:
        cand, region, dist = draft.cand, draft.region, draft.distance
        if region is not None:
            # Capture estimate: fresh goal samples captured by this push (d_i <= d).
            est = draft.capture_estimate(ctx, dist)
            rel = ctx.fresh[:, :2] - draft.h0
            p_HO = np.column_stack([rel @ draft.v_hat, rel @ draft.left, ctx.fresh[:, 2] - cand.v])  # [m, 3] in the hand frame
            overlap = start_overlap(region.planar_hand, ctx.goal.spec.footprint(), p_HO)
        else:  # a sweep: its own stage estimated it from the mechanics
            est, overlap = float(draft.estimate), None
        travel = draft.travel_hat
        push = PushGrasp(
            direction=(float(travel[0]), float(travel[1])),
            distance=dist,
            aperture=draft.aperture,
            lateral_offset=cand.offset,
            hand_start=pose_from_se3(draft.X0),
            hand_end=pose_from_se3(draft.X1),
            lead_in=float(draft.lead_in),
            close_positions=[] if draft.close_q is None else [float(v) for v in draft.close_q],
            goal_end=[] if draft.goal_end is None else list(draft.goal_end),
            lift_height=ctx.options.lift_height,
        )
        what = "static grasp" if dist == 0 else f"push of {dist:.3f} m"
        if ctx.task.action is ActionKind.SWEEP:
            what = f"sweep of {dist:.3f} m with the hand's side"
        elif ctx.task.action is ActionKind.PUSH_AWAY:
            what = f"push away of {dist:.3f} m, the hand left open"
        elif dist > cand.distance:
            what += f" ({dist - cand.distance:.2f} m longer than needed, so the fingers close and lift clear of the obstacles)"
        res = PlanResult(
            Outcome.SUCCESS, f"{what} at aperture {metres(draft.aperture)} m after {checked} full checks of {n_cands} candidates", ctx.kind, 0.0,
            push, draft.trajectory, est, collision_estimate=draft.collision_estimate, start_overlap=overlap,
            candidates=n_cands, full_checks=checked, rejects=rejects, blockers=blockers,
        )  # fmt: skip
        res.region, res.draft = region, draft
        after = draft.after
        if after is None:  # held in the hand: where the push leaves each of (a subset of) the samples
            held = first_distinct(ctx.samples[ctx.goal.id], HELD_SAMPLES)
            after = PoseDistribution.of(pushed_poses(ctx, draft, held, until=ctx.deadline))
        res.actions = [
            Action(
                ctx.task.action, ctx.goal.id, draft.trajectory, est, float(draft.collision_estimate), after, push,
                place=draft.place, message=res.message, nudged=dict(draft.nudged),
            )  # fmt: skip
        ]
        return res


def _finish(result: PlanResult, t0: float, timing: dict) -> PlanResult:
    """The result with its planning time, and the timing with ``search`` as what the stages leave."""
    result.planning_time = time.perf_counter() - t0
    timing["search"] = max(0.0, result.planning_time - sum(v for k, v in timing.items() if k != "search"))
    result.timing = timing
    return result


__all__ = ["STAGES", "Outcome", "PlanResult", "Planner", "PlannerKind", "PlannerOptions", "PushGrasp"]
