"""What a plan request asks for and what it can end in: options, planner kinds, outcomes."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

from pushgrasp_ros.robot.motion import ApproachOptions
from pushgrasp_ros.robot.trajectory import TrajectoryOptions


class Outcome(enum.Enum):
    SUCCESS = "success"
    NO_PLAN = "no_plan"
    INVALID_INPUT = "invalid_input"
    TIMEOUT = "timeout"


#: How the checks treat the obstacles' samples (:attr:`PlannerOptions.checks`).
CHECKS = ("samples", "risk")


class PlannerKind(enum.Enum):
    PUSHGRASP = "pushgrasp"
    TSR = "tsr"


@dataclass(frozen=True)
class PlannerOptions:
    """Search ranges and budgets.

    direction_step_deg: step of the push direction over [0, 360) (deg).
    apertures: hand apertures to try (m), widest first; ``None``: the robot's
        (``hand.apertures`` of its ``config/robots/*.yaml``).
    offset_step: lateral offset step (m); offsets span +-aperture/2.
    backoff_margin: extra back-up beyond the first clear pose (m).
    samples: pose samples per object when the scene does not say.
    fresh_samples: independent goal samples for the capture estimate.
    time_budget: planning time bound (s).
    max_full_checks: bound on candidates checked in full (IK, sweep, RRT).
    ik_restarts: random IK restarts for a push start pose.
    fallback_time: time bound (s) of the approach planned against every
        sample, used when the quick route through the per-object hulls fails.
    clearance: the smallest distance (m) between the hand at a static grasp
        or a push start and any obstacle's pose sample.  From the goal's
        samples the hand keeps its own ``grasp.palm_clearance`` (the robot
        file's, measured for that hand).
    extend_step, extend_steps: where the closing fingers would hit an obstacle
        sample, the push-grasp planner tries pushes longer by up to
        ``extend_steps`` steps of ``extend_step`` (m), within D_max.
    min_push: the push-grasp planner's preferred shortest push (m): a static
        grasp or a shorter push is first tried as a push of this length (a
        longer push captures what a shorter does), checked in full like any
        push, and kept as it was where that fails.  0 (the paper's planner):
        static grasps as they are.  In 3-D (`bench execution
        --3d`) a push centres the object against the palm before the fingers
        close, where a static grasp closes on it wherever it stands.
    arm_table_clearance: the distance (m) the arm's links (not the hand's)
        keep from the table top along the approach, the push and the close:
        the executed approach (a spline through the checked waypoints, tracked
        by servos) runs a few millimetres off the checked path, and a forearm
        checked 1 mm above the table touched it in 3-D execution.
    max_collision_risk: candidates whose collision estimate (see
        :mod:`pushgrasp_ros.planning.risk`) is above it are rejected.
    checks: ``"samples"`` (the paper's Algorithm 1): every obstacle sample is
        a wall for every check.  ``"risk"`` (risk-bounded): the checks see
        each obstacle at its mean pose alone, its samples may be touched, and
        a plan stands when the upper end of the 95 % (Clopper-Pearson)
        interval of its collision estimate over ``collision_draws`` fresh
        draws is at most ``max_collision_risk``; that upper end is the
        collision estimate reported.
    collision_draws: fresh joint draws of the objects' poses for that estimate.
    lift_height: how far (m) the closed hand rises straight up with the goal
        held, after the close: planned and checked in every plan (the goal
        attached to the hand as a collision body).
    support_friction: upper bound of the object-table friction coefficient.  A
        push that meets an object first with a part of the hand ``h`` above the
        table tips it over where ``support_friction * h`` exceeds its footprint's
        half-width (:mod:`pushgrasp_ros.mechanics.topple`); the capture regions'
        lines that do are left out.  0: nothing tips (the paper's planar world).
    min_capture_estimate: a plan stands only where its capture estimate (the
        fraction of ``fresh_samples`` goal samples its push captures) is at least
        this; a candidate below it tries its longer pushes, then the next
        candidate.  0 (the default): any push that captures every one of the
        planner's samples (the paper's Algorithm 1).
    max_sample_poses: bound on the distinct pose samples of all objects
        together.  Each is a collision object of the 3-D checks, and
        pinocchio's geometry model grows with their square (its pair map):
        1000 take about 0.7 s to build and 4 MB; 4000, 21 s.  A request
        beyond it is INVALID_INPUT.
    """

    direction_step_deg: float = 10.0
    apertures: tuple[float, ...] | None = None
    offset_step: float = 0.01
    backoff_margin: float = 0.01
    samples: int = 30
    fresh_samples: int = 1000
    time_budget: float = 5.0
    max_full_checks: int = 60
    ik_restarts: int = 8
    fallback_time: float = 0.3
    max_sample_poses: int = 1000
    clearance: float = 0.005
    extend_step: float = 0.03
    extend_steps: int = 4
    min_push: float = 0.05
    arm_table_clearance: float = 0.005
    max_collision_risk: float = 0.05
    collision_draws: int = 1000
    lift_height: float = 0.10
    support_friction: float = 0.6
    min_capture_estimate: float = 0.0
    checks: str = "samples"
    approach: ApproachOptions = field(default_factory=ApproachOptions)
    trajectory: TrajectoryOptions = field(default_factory=TrajectoryOptions)

    def __post_init__(self) -> None:
        if not 1.0 <= self.direction_step_deg <= 90.0:
            raise ValueError(f"direction_step_deg must be in [1, 90], got {self.direction_step_deg}")
        if self.apertures is not None and (not self.apertures or any(not (0 < a < 0.5) for a in self.apertures)):
            raise ValueError(f"apertures must be a non-empty list of widths in (0, 0.5) m, got {self.apertures}")
        if not 0.001 <= self.offset_step <= 0.1:
            raise ValueError(f"offset_step must be in [0.001, 0.1] m, got {self.offset_step}")
        if self.samples < 1 or self.fresh_samples < 1:
            raise ValueError("samples and fresh_samples must be >= 1")
        if not self.time_budget > 0:
            raise ValueError(f"time_budget must be positive, got {self.time_budget}")
        if not 1 <= self.max_sample_poses <= 20000:
            raise ValueError(f"max_sample_poses must be in [1, 20000], got {self.max_sample_poses}")
        if not 0.0 <= self.clearance <= 0.05:
            raise ValueError(f"clearance must be in [0, 0.05] m, got {self.clearance}")
        if not 0.0 <= self.max_collision_risk <= 1.0:
            raise ValueError(f"max_collision_risk must be in [0, 1], got {self.max_collision_risk}")
        if not 1 <= self.collision_draws <= 100_000:
            raise ValueError(f"collision_draws must be in [1, 100000], got {self.collision_draws}")
        if not (math.isfinite(self.arm_table_clearance) and 0.0 <= self.arm_table_clearance <= 0.05):
            raise ValueError(f"arm_table_clearance must be in [0, 0.05] m, got {self.arm_table_clearance}")
        if not (math.isfinite(self.min_push) and 0.0 <= self.min_push <= 0.5):
            raise ValueError(f"min_push must be in [0, 0.5] m, got {self.min_push}")
        if self.checks not in CHECKS:
            raise ValueError(f"checks must be one of {', '.join(CHECKS)}, got {self.checks!r}")
        if not (math.isfinite(self.min_capture_estimate) and 0.0 <= self.min_capture_estimate <= 1.0):
            raise ValueError(f"min_capture_estimate must be in [0, 1], got {self.min_capture_estimate}")
        if not (math.isfinite(self.support_friction) and 0.0 <= self.support_friction <= 2.0):
            raise ValueError(f"support_friction must be in [0, 2], got {self.support_friction}")
        if not (math.isfinite(self.lift_height) and 0.0 < self.lift_height <= 0.5):
            raise ValueError(f"lift_height must be in (0, 0.5] m, got {self.lift_height}")
