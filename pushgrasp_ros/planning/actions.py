"""A plan is a sequence of actions: each moves one object, and says where that object ends.

=================  ==========================================================
kind               what the robot does (stages of its trajectory)
=================  ==========================================================
``push_grasp``     push the object into the open hand, close, lift (the goal's
                   grasp, paper Algorithm 1): open, approach, push, close, lift
``sweep``          push an obstacle sideways with the side of the open hand,
                   then rise clear: open, approach, sweep, retreat (the swept
                   object may nudge the goal by up to 3 cm: ``nudged``)
``pick_and_place`` push-grasp an obstacle, lift it, carry it to a free part of
                   the table, put it down, open, rise: open, approach, push,
                   close, lift, carry, place, release, retreat
``push_away``      push an obstacle into the open hand, as a push-grasp does,
                   and leave it there: the open hand rises clear of it (for
                   what no aperture carries): open, approach, push, retreat
=================  ==========================================================

Every action is planned through the planner's stages
(:mod:`pushgrasp_ros.planning.stages`) against every other object's pose
samples, from where the previous action left the arm.  Its result is the
moved object's pose distribution afterwards (:class:`PoseDistribution`):
samples from the pushing mechanics, and their covariance for the messages.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from pushgrasp_ros.robot.trajectory import JointTrajectory
from pushgrasp_ros.scene import PARTICLE_SPREAD


class ActionKind(enum.Enum):
    PUSH_GRASP = "push_grasp"
    SWEEP = "sweep"
    PICK_AND_PLACE = "pick_and_place"
    PUSH_AWAY = "push_away"


#: The smallest standard deviations of a moved object's pose (:data:`pushgrasp_ros.scene.PARTICLE_SPREAD`).
SIGMA_FLOOR = PARTICLE_SPREAD


@dataclass(frozen=True)
class PoseDistribution:
    """An object's planar pose distribution: samples [n, 3] (x, y, yaw, world), their mean and covariance."""

    samples: np.ndarray
    mean: tuple[float, float, float]
    covariance: np.ndarray  # [3, 3] over (x, y, yaw)

    @classmethod
    def of(cls, samples: np.ndarray, floor: tuple[float, float, float] = SIGMA_FLOOR) -> PoseDistribution:
        """The distribution of ``samples``: mean (circular in yaw), covariance (yaw unwrapped about the mean) with ``floor``."""
        s = np.asarray(samples, dtype=float).reshape(-1, 3)
        yaw = float(math.atan2(np.mean(np.sin(s[:, 2])), np.mean(np.cos(s[:, 2]))))
        d = s - np.array([np.mean(s[:, 0]), np.mean(s[:, 1]), yaw])
        d[:, 2] = (d[:, 2] + np.pi) % (2 * np.pi) - np.pi
        cov = d.T @ d / max(len(s) - 1, 1)
        cov = 0.5 * (cov + cov.T) + np.diag(np.square(floor))
        return cls(s, (float(np.mean(s[:, 0])), float(np.mean(s[:, 1])), yaw), cov)

    def contains(self, pose, margin: float = 0.02, p: float = 0.95) -> bool:
        """Whether ``pose`` (x, y, ...) lies in the ``p`` ellipse of the position, grown by ``margin`` (m)."""
        c = self.covariance[:2, :2]
        d = np.asarray(pose[:2], dtype=float) - np.asarray(self.mean[:2])
        w, V = np.linalg.eigh(c)
        k = math.sqrt(-2.0 * math.log(1.0 - p))  # chi-square, 2 dof
        z = V.T @ d  # along the ellipse's axes
        # Outside the grown ellipse iff beyond it by more than margin along the worst axis: test the
        # point against the ellipse with each semi-axis lengthened by margin (conservative inside).
        axes = k * np.sqrt(np.maximum(w, 0.0)) + margin
        return bool(np.sum((z / axes) ** 2) <= 1.0)

    def to_json(self) -> dict:
        return {
            "mean": list(self.mean),
            "covariance": np.round(self.covariance, 9).tolist(),
            "samples": np.round(self.samples, 5).tolist(),
        }


@dataclass
class Action:
    """One action of a plan (see the module's docstring)."""

    kind: ActionKind
    object_id: str
    trajectory: JointTrajectory
    capture_estimate: float
    collision_estimate: float
    #: Where the moved object ends (in the hand, for the goal's push-grasp: where it is held).
    after: PoseDistribution
    #: The hand's motion: the push-grasp (or, for a sweep, the sweep as a push of the hand's side).
    push: object = None  # pushgrasp_ros.planning.result.PushGrasp
    #: pick-and-place: where the object is set down (x, y, yaw, world), nominal.
    place: tuple[float, float, float] | None = None
    message: str = ""
    timing: dict[str, float] = field(default_factory=dict)
    #: Other objects the action moves on the way, each one's pose distribution afterwards (a sweep
    #: that nudges the goal: :class:`~pushgrasp_ros.planning.sweep.SweepMechanics`).
    nudged: dict[str, PoseDistribution] = field(default_factory=dict)

    @property
    def success_estimate(self) -> float:
        """The action's estimate of success: its capture estimate times the chance of touching nothing."""
        return float(self.capture_estimate) * (1.0 - float(self.collision_estimate))

    @property
    def stages(self) -> list[str]:
        return [n for n, _, _ in self.trajectory.stages]

    def to_json(self) -> dict:
        tj = self.trajectory.to_json()
        doc = {
            "kind": self.kind.value,
            "object": self.object_id,
            "message": self.message,
            "capture_estimate": self.capture_estimate,
            "collision_estimate": self.collision_estimate,
            "success_estimate": self.success_estimate,
            "stages": tj["stages"],
            "joint_names": tj["joint_names"],
            "trajectory": [{"t": pt["t"], "positions": pt["positions"]} for pt in tj["points"]],
            "after": self.after.to_json(),
            "place": None if self.place is None else list(self.place),
            "push": None if self.push is None else push_json(self.push),
            "timing_s": {k: round(v, 6) for k, v in self.timing.items()},
        }
        if self.nudged:
            doc["nudged"] = {k: v.to_json() for k, v in self.nudged.items()}
        return doc


def push_json(p) -> dict:
    """A :class:`~pushgrasp_ros.planning.result.PushGrasp` as the plan JSON's ``push``."""
    return {
        "direction": list(p.direction),
        "distance": p.distance,
        "aperture": p.aperture,
        "lateral_offset": p.lateral_offset,
        "hand_start": p.hand_start,
        "hand_end": p.hand_end,
        "lead_in": p.lead_in,
        "close_positions": list(p.close_positions),
        "goal_end": list(p.goal_end),
        "lift_height": p.lift_height,
    }


def sequence_estimate(actions: list[Action]) -> float:
    """The sequence's success estimate: the product of its actions' estimates."""
    return float(np.prod([a.success_estimate for a in actions])) if actions else 0.0
