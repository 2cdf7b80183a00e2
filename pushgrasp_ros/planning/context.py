"""One plan request's context: built once, read by every candidate generator and stage.

A :class:`PlanContext` holds what a request plans with: the robot, the
options with the request's overrides applied, the scene as planned (catalog
dimensions), the goal, the start joints, the pose samples, the goal's capture
regions, the deadline, the random generator and the timing of each stage.
Nothing a planner shares between requests is written here: two requests on
two threads each have their own context.

The collision scenes (:class:`SampleScenes`) are built on first use, after
the candidate search has found something to check.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.planning.clearance import bounding_radius
from pushgrasp_ros.planning.options import PlannerKind, PlannerOptions
from pushgrasp_ros.planning.risk import CollisionRisk
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.scene import Scene, SceneObject

#: Entries of :attr:`PlanResult.timing` that are not stages: waiting for regions, drawing samples,
#: and the rest of the search (candidates, capture look-ups, request checks).
PREPARATION = ("regions", "sampling", "search")


def object_name(sample_name: str) -> str:
    """The object id of a sample obstacle's name (``"poptarts#12"`` -> ``"poptarts"``)."""
    return sample_name.split("#", 1)[0]



def first_distinct(samples: np.ndarray, n: int) -> np.ndarray:
    """The first ``n`` distinct rows of ``samples`` in the order they were drawn: an unbiased subset of
    independent draws (``np.unique`` sorts its rows by x, and its first ``n`` are the distribution's
    tail nearest x = -inf: a second sweep of a swept box had been predicted from those alone,
    and a held goal's distribution from its least-x samples)."""
    _, first = np.unique(samples, axis=0, return_index=True)
    return samples[np.sort(first)[:n]]


class SampleScenes:
    """The collision scenes of one request, every distinct pose sample an obstacle.

    - ``full``: every object's samples (the goal's too): start poses and the approach's last line;
    - ``push``: the obstacles' samples, the goal left out (it is what the hand pushes and holds);
    - ``coarse``: one cylinder per object holding all its samples (the approach's RRT: few
      shapes, fast checks); the same cylinders group the sample scenes, so that a robot clear
      of one is clear of its samples without testing them.
    """

    def __init__(self, ctx: PlanContext):
        scene, goal = ctx.scene, ctx.goal
        hulls = []
        for o in scene.objects:
            sp = ctx.samples[o.id]
            r = float(np.max(np.linalg.norm(sp[:, :2] - np.asarray(o.pose[:2]), axis=1))) + bounding_radius(o) + 0.005
            hulls.append(Obstacle(f"{o.id}_hull", "cylinder", {"radius": r, "height": o.solid.height}, tuple(map(float, o.pose))))
        margin = ctx.options.arm_table_clearance
        self.hulls = hulls
        self.goal_hull_radius = hulls[[o.id for o in scene.objects].index(goal.id)].dims["radius"]
        self.coarse = CollisionScene(ctx.robot, scene.table, hulls, arm_table_clearance=margin)
        #: Per object of the scene: an obstacle per distinct sample (made once, for both grouped scenes).
        self._per_object = [[Obstacle(f"{o.id}#{k}", o.shape, dict(o.dims), tuple(map(float, p))) for k, p in enumerate(ctx.distinct[o.id])] for o in scene.objects]
        every, groups = self._sample_obstacles(ctx, include_goal=True)
        # The table's scene and each object's (hull, samples) scenes once, for both grouped scenes.
        table_only, parts = CollisionScene.group_scenes(ctx.robot, scene.table, [(hull, [every[i] for i in idx]) for hull, idx in groups], arm_table_clearance=margin, deadline=ctx.deadline)
        self.full = CollisionScene(ctx.robot, scene.table, every, deadline=ctx.deadline, groups=groups, arm_table_clearance=margin, shared=(table_only, parts), front=self.coarse)
        others, groups = self._sample_obstacles(ctx, include_goal=False)
        kept = [k for k, o in enumerate(scene.objects) if o.id != goal.id]
        self.push = CollisionScene(ctx.robot, scene.table, others, deadline=ctx.deadline, groups=groups, arm_table_clearance=margin, shared=(table_only, [parts[k] for k in kept]))
        #: Per obstacle (the goal left out): its shape and its distinct samples [n, 3].
        self.obstacle_samples = [(o.obstacle(), ctx.distinct[o.id]) for o in scene.objects if o.id != goal.id]

    def release(self) -> None:
        """Free the scenes a piece at a time (:meth:`CollisionScene.release`)."""
        for sc in (self.full, self.push, self.coarse):
            sc.release()

    def _sample_obstacles(self, ctx: PlanContext, include_goal: bool) -> tuple[list[Obstacle], list[tuple[Obstacle, list[int]]]]:
        out, groups = [], []
        for o, hull, samples in zip(ctx.scene.objects, self.hulls, self._per_object, strict=True):
            if o.id == ctx.goal.id and not include_goal:
                continue
            groups.append((hull, list(range(len(out), len(out) + len(samples)))))
            out.extend(samples)
        return out, groups


@dataclass
class PlanContext:
    """Everything one request plans with (see the module's docstring)."""

    robot: RobotModel
    options: PlannerOptions
    kind: PlannerKind
    scene: Scene
    goal: SceneObject
    start: np.ndarray  # [7] arm joints the approach starts from
    seed: int
    deadline: Deadline
    #: Per object: its pose samples [n, 3] (x, y, yaw, world), the planner's obstacles.
    samples: dict[str, np.ndarray]
    #: Fresh goal samples [m, 3] for the capture estimate, independent of ``samples``.
    fresh: np.ndarray
    #: The goal's capture regions: (aperture, region) for each aperture that can hold it.
    regions: list[tuple[float, CaptureRegion]]
    timing: dict[str, float]
    seeds: object  # :class:`~pushgrasp_ros.planning.seeds.SeedLibrary`
    #: Notes on the scene as planned (catalog matches), appended to the result's message.
    notes: list[str] = field(default_factory=list)
    #: The hand joints the trajectory starts from (``None``: the robot's rest state); a
    #: rearrangement's later action starts where the previous one left the hand.
    start_hand: np.ndarray | None = None

    def __post_init__(self) -> None:
        #: The IK restarts' generator, seeded per request.
        self.rng = np.random.default_rng(self.seed + 17)
        #: Every distinct sample: an object with an exact pose has n equal samples and enters once.
        #: Risk-bounded checks see each obstacle at its mean pose alone (its samples may be touched).
        self.distinct = {k: np.unique(v, axis=0) for k, v in self.samples.items()}
        if self.options.checks == "risk":
            for o in self.scene.objects:
                if o.id != self.goal.id:
                    self.distinct[o.id] = np.asarray(o.pose, dtype=float)[None]
        self.z_push = self.robot.config.table.height + self.robot.config.push_height

    @cached_property
    def scenes(self) -> SampleScenes:
        """The request's collision scenes, built on first use (raises DeadlinePassed while building)."""
        return SampleScenes(self)

    @cached_property
    def risk(self) -> CollisionRisk:
        """Fresh joint draws of the non-goal objects' poses, independent of the planning samples."""
        rng = np.random.default_rng(self.seed + 2_000_003)
        others = [o for o in self.scene.objects if o.id != self.goal.id]
        # The plain Gaussian draws: conditioning thousands of draws of every obstacle on the known ones
        # (as the planning samples are) took up to a second in crowded scenes, past the deadline.
        return CollisionRisk(self.robot, self.scene.table, [(o.obstacle(), o.sample_poses(self.options.collision_draws, rng)) for o in others])

    def release(self) -> None:
        """Free the collision scenes (a piece at a time); the context is spent after."""
        scenes = self.__dict__.pop("scenes", None)
        if scenes is not None:
            scenes.release()
        risk = self.__dict__.pop("risk", None)
        if risk is not None:
            for sc in (risk.scene, risk.table_scene, risk.bounds):
                if sc is not None:
                    sc.release()

    @contextmanager
    def timed(self, key: str):
        """Add the wall time of the ``with`` block to ``timing[key]``.

        Nested blocks count once: an inner block's time (the push paths that the start IK
        solves) goes to the inner key alone, so the entries add up to the request's time.
        """
        stack = self.__dict__.setdefault("_timing_stack", [])
        now = time.perf_counter()
        if stack:  # pause the enclosing block
            outer, since = stack[-1]
            self.timing[outer] += now - since
        stack.append((key, now))
        try:
            yield
        finally:
            now = time.perf_counter()
            key, since = stack.pop()
            self.timing[key] += now - since
            if stack:  # resume the enclosing block
                stack[-1] = (stack[-1][0], now)
