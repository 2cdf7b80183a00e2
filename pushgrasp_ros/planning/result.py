"""A plan's result: the chosen push-grasp, its trajectory, estimates, rejects and timing, and its JSON."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.planning.actions import Action, push_json, sequence_estimate
from pushgrasp_ros.planning.options import Outcome, PlannerKind
from pushgrasp_ros.robot.trajectory import JointTrajectory
from pushgrasp_ros.scene import Scene


@dataclass(frozen=True)
class PushGrasp:
    """The chosen push-grasp: direction (unit, world), distance, aperture, offset, hand start."""

    direction: tuple[float, float]
    distance: float
    aperture: float
    lateral_offset: float
    hand_start: list[float]  # x y z qx qy qz qw, world, tool frame
    hand_end: list[float]
    #: How far (m) the approach's last straight line moves the hand along the push direction,
    #: just above push height, before the push starts (0: it comes down from above).
    lead_in: float = 0.0
    #: The hand joints where the close ends: each finger at its contact with the goal plus a squeeze.
    close_positions: list[float] = field(default_factory=list)
    #: The goal's nominal pose (x, y, yaw, world) after the push: where the fingers close on it.
    goal_end: list[float] = field(default_factory=list)
    #: How far (m) the closed hand rises with the goal (the trajectory's last stage).
    lift_height: float = 0.0


@dataclass
class PlanResult:
    outcome: Outcome
    message: str
    planner: PlannerKind
    planning_time: float
    push: PushGrasp | None = None
    trajectory: JointTrajectory | None = None
    capture_estimate: float | None = None
    #: Fraction of fresh joint draws of the non-goal objects' poses that the trajectory touches (or 1: the table).
    collision_estimate: float | None = None
    #: Fraction of fresh goal poses that overlap the hand at its start pose.
    start_overlap: float | None = None
    candidates: int = 0
    full_checks: int = 0
    #: Candidates rejected in the full checks, by reason (one of a stage's ``reasons``).
    rejects: dict[str, int] = field(default_factory=dict)
    #: Objects (ids, or "table") named by those rejects: what blocked the candidates, with counts.
    blockers: dict[str, int] = field(default_factory=dict)
    #: Obstacles whose samples rejected (direction, aperture, offset) choices in the planar
    #: clearance checks of the candidate search (overlap at the start, sweep along the push).
    planar_blockers: dict[str, int] = field(default_factory=dict)
    #: The plan as a sequence of actions, the goal's push-grasp last (one action: the fields
    #: above describe it, as they always did; more: they describe the last, the goal's).
    actions: list[Action] = field(default_factory=list)
    #: What a rearrangement search tried: one entry per sequence it planned or gave up on.
    tried: list[dict] = field(default_factory=list)
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    #: Wall time (s): regions, sampling, search, then one entry per stage (they add up to planning_time).
    timing: dict[str, float] = field(default_factory=dict)
    #: The capture region of the chosen aperture (success only).
    region: CaptureRegion | None = None
    #: The scene as planned: catalog objects with their catalog dimensions.
    scene: Scene | None = None
    #: The goal object's id.
    goal: str | None = None

    #: The candidate that passed every stage (success only; not in the JSON).
    draft: object = None

    @property
    def ok(self) -> bool:
        return self.outcome is Outcome.SUCCESS

    @property
    def success_estimate(self) -> float | None:
        """The whole sequence's success estimate (the product of its actions'), ``None`` without actions."""
        return sequence_estimate(self.actions) if self.actions else None

    def to_json(self) -> dict:
        doc = {
            "status": self.outcome.value,
            "goal": self.goal,
            "message": self.message,
            "planner": self.planner.value,
            "planning_time_s": self.planning_time,
            "timing_s": {k: round(v, 6) for k, v in self.timing.items()},
            "candidates": self.candidates,
            "full_checks": self.full_checks,
            "rejects": dict(self.rejects),
            "blockers": dict(self.blockers),
            "planar_blockers": dict(self.planar_blockers),
            "capture_estimate": self.capture_estimate,
            "collision_estimate": self.collision_estimate,
            "start_overlap": self.start_overlap,
            "push": None,
            "joint_names": None,
            "trajectory": None,
        }
        if self.push is not None:
            doc["push"] = push_json(self.push)
        if self.samples:
            # The planner's pose samples of every object (x, y, yaw, world): what it kept clear of.
            doc["samples"] = {k: np.round(np.asarray(v, dtype=float), 5).tolist() for k, v in self.samples.items()}
        if self.push is not None and self.region is not None and self.scene is not None:
            # What this push captures (the capture region of its aperture and distance) at the goal's
            # mean yaw relative to the push, in the world: goal samples inside it end in the hand.
            p = self.push
            v = np.array(p.direction, dtype=float)
            goal = next((o for o in self.scene.objects if o.id == (self.goal or self.scene.goal)), None)
            yaw = 0.0 if goal is None else float(goal.pose[2]) - math.atan2(v[1], v[0])
            hand_xy = self.region.outline(yaw, p.distance)
            ph = np.array([-v[1], v[0]])
            world = np.asarray(p.hand_start[:2]) + hand_xy[:, :1] * v + hand_xy[:, 1:2] * ph
            doc["capture_region"] = {"object_yaw_in_hand": yaw, "push_distance": p.distance, "outline_world": np.round(world, 5).tolist()}
        if self.trajectory is not None:
            tj = self.trajectory.to_json()
            doc["joint_names"] = tj["joint_names"]
            doc["trajectory"] = [{"t": pt["t"], "positions": pt["positions"]} for pt in tj["points"]]
            doc["stages"] = tj["stages"]
        doc["success_estimate"] = self.success_estimate
        doc["actions"] = [a.to_json() for a in self.actions]
        if self.tried:
            doc["tried"] = list(self.tried)
        return doc
