"""The push-grasp planner (paper Algorithm 1) and the Uncertainty-TSR baseline.

Both planners share everything but the hand poses they may use:

1. ``n`` pose samples per object (seeded ``rng``); the goal's capture
   regions for every aperture of the search (precomputed, cached).
2. Candidates: push direction ``v`` over [0, 2 pi), aperture ``a`` from the
   set, lateral offset ``o`` (hand moved sideways by ``o``).  For each, all
   goal and obstacle samples are put in the hand frame at once (numpy) and:

   - push-grasp: the hand backs up along ``-v`` from over the goal until it
     is clear of every sample (``FindInitialHandPose``); every goal sample
     must be in the capture region; push distance = the largest needed;
   - TSR: a static hand pose that grasps every goal sample where it is
     (minimum push distance 0 for all), placed mid-way in the feasible range.

   Cheap rejections come first and are vectorized over samples and
   candidates: capture lookup, planar overlap and planar sweep against the
   obstacle samples, arm reach.  Push-grasp candidates are then tried in
   order of push distance, static grasps first, so the push-grasp planner
   finds a plan whenever the static planner's candidate works.
3. Each surviving candidate is checked in full, stopping at the first that
   passes: IK of the start pose (collision-free against every sample),
   smooth path IK along the push, the swept hand against obstacle samples
   and the table (the goal may be touched), then the OMPL approach.
"""

from __future__ import annotations

import enum
import hashlib
import logging
import math
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion, GridOptions, ParameterBounds, apertures_for
from pushgrasp_ros.capture.store import RegionsNotReady, RegionStore
from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.hand import metres
from pushgrasp_ros.hand.barrett import PlanarHand
from pushgrasp_ros.objects import ObjectSpec
from pushgrasp_ros.planning.risk import CollisionRisk, start_overlap
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle, Stopped
from pushgrasp_ros.robot.ik import IKOptions, cartesian_path_ik, solve_ik
from pushgrasp_ros.robot.model import RobotModel, pose_from_se3, push_tool_pose
from pushgrasp_ros.robot.planning import (
    ApproachOptions,
    ApproachResult,
    ApproachStatus,
    JointTrajectory,
    TrajectoryOptions,
    build_trajectory,
    plan_approach,
)
from pushgrasp_ros.scene import Scene, SceneError, SceneObject

log = logging.getLogger(__name__)
#: Version of the IK seed library's contents (bump when its construction changes).
SEED_LIBRARY_VERSION = 1
#: Largest entry count of one array of the candidate search (a chunk of push directions).
CHUNK_ELEMENTS = 200_000


class Outcome(enum.Enum):
    SUCCESS = "success"
    NO_PLAN = "no_plan"
    INVALID_INPUT = "invalid_input"
    TIMEOUT = "timeout"


class _BudgetSpent(Exception):
    """The request's deadline passed during a stage that cannot stop half-way."""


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
        or a push start and any pose sample, goal or obstacle.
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
    collision_draws: fresh joint draws of the objects' poses for that estimate.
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
    #: Candidates rejected in the full checks, by reason (IK, sweep, closing, approach, collision estimate).
    rejects: dict[str, int] = field(default_factory=dict)
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    #: Wall time (s) by stage: regions, sampling, search, ik, approach, timing (they add up to planning_time).
    timing: dict[str, float] = field(default_factory=dict)
    #: The capture region of the chosen aperture (success only).
    region: CaptureRegion | None = None
    #: The scene as planned: catalog objects with their catalog dimensions.
    scene: Scene | None = None
    #: The goal object's id.
    goal: str | None = None

    @property
    def ok(self) -> bool:
        return self.outcome is Outcome.SUCCESS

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
            "capture_estimate": self.capture_estimate,
            "collision_estimate": self.collision_estimate,
            "start_overlap": self.start_overlap,
            "push": None,
            "joint_names": None,
            "trajectory": None,
        }
        if self.push is not None:
            p = self.push
            doc["push"] = {
                "direction": list(p.direction),
                "distance": p.distance,
                "aperture": p.aperture,
                "lateral_offset": p.lateral_offset,
                "hand_start": p.hand_start,
                "hand_end": p.hand_end,
                "lead_in": p.lead_in,
            }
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
        return doc


# ---------------------------------------------------------------------------
def clearance_points(hand: PlanarHand, spacing: float = 0.01) -> np.ndarray:
    """Discs covering the planar hand and the body behind its palm: [m, 3] (x, y, r).

    Discs every ``spacing`` along each capsule with radius
    ``hypot(r, spacing / 2)``: the smallest for which the chain of discs
    covers the whole capsule of radius ``r``.
    """
    pts = []
    segs = [(c.p0, c.p1, c.radius) for c in hand.capsules + hand.body]
    for p0, p1, r in segs:
        p0, p1 = np.asarray(p0), np.asarray(p1)
        n = max(2, int(math.ceil(np.linalg.norm(p1 - p0) / spacing)) + 1)
        for t in np.linspace(0, 1, n):
            q = p0 + t * (p1 - p0)
            pts.append((q[0], q[1], math.hypot(r, spacing / 2)))
    return np.array(pts)


def planar_clearance(points: np.ndarray, y: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For discs of ``radius`` at lateral ``y`` (hand frame) [n]: (x_front, x_back).

    A disc at x >= x_front is clear of the hand in front of it, at x <= x_back
    clear behind it; in between it overlaps.  -inf / +inf: laterally clear.
    """
    front = np.full(y.shape, -np.inf)
    back = np.full(y.shape, np.inf)
    reach = float(np.max(np.abs(points[:, 1]) + points[:, 2]))
    near = np.flatnonzero(np.abs(y) < reach + radius)
    if near.size == 0:
        return front, back
    dy = y[near, None] - points[None, :, 1]  # [k, m]
    rr = radius[near, None] + points[None, :, 2]
    h2 = rr**2 - dy**2
    hit = h2 > 0
    h = np.sqrt(np.where(hit, h2, 0.0))
    front[near] = np.where(hit, points[None, :, 0] + h, -np.inf).max(axis=1)
    back[near] = np.where(hit, points[None, :, 0] - h, np.inf).min(axis=1)
    return front, back


class ClearanceTable:
    """:func:`planar_clearance` tabulated over lateral position, per disc radius.

    The profile is evaluated every ``dy`` metres; a query takes the worse of
    its two neighbouring nodes and a further ``margin`` (conservative).
    ``cache``: a dict shared between tables of the same ``points`` (one hand
    aperture), so that a radius seen before is not tabulated again.
    """

    def __init__(self, points: np.ndarray, radii: np.ndarray, dy: float = 0.0005, margin: float = 0.001, cache: dict | None = None):
        self.points = points
        self.dy = dy
        self.margin = margin
        self.reach = float(np.max(np.abs(points[:, 1]) + points[:, 2]))
        cache = {} if cache is None else cache
        self.radii = np.unique(radii)
        rows = []
        for r in self.radii:
            key = (float(r), dy)
            if key not in cache:
                lim = self.reach + r + 2 * dy
                ys = np.arange(-lim, lim + dy, dy)
                f, b = planar_clearance(points, ys, np.full(ys.shape, r))
                cache[key] = (ys[0], f, b)
            rows.append(cache[key])
        # One row per radius, each with its own origin, padded to the longest (never read there);
        # entry i holds the worse of nodes i and i + 1 with the margin: the answer for y in between.
        width = max((len(f) - 1 for _, f, _ in rows), default=1)
        self._y0 = np.array([y0 for y0, _, _ in rows])
        self._n = np.array([len(f) for _, f, _ in rows], dtype=np.int64)
        self._front = np.full((len(rows), width), -np.inf)
        self._back = np.full((len(rows), width), np.inf)
        for i, (_, f, b) in enumerate(rows):
            self._front[i, : len(f) - 1] = np.maximum(f[:-1], f[1:]) + margin
            self._back[i, : len(b) - 1] = np.minimum(b[:-1], b[1:]) - margin

    def __call__(self, y: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_front, x_back) of discs at lateral ``y`` with ``radius`` (broadcast against ``y``,
        e.g. one radius per column); every radius must be one the table was built for."""
        y = np.asarray(y, dtype=float)
        radius = np.asarray(radius, dtype=float)
        k = np.searchsorted(self.radii, radius)
        if np.any(k >= len(self.radii)) or np.any(self.radii[np.minimum(k, len(self.radii) - 1)] != radius):
            raise ValueError("ClearanceTable queried with a radius it was not built for")
        # Per radius (broadcast, not gathered per element): its row's origin, last node and offset.
        # Truncation then clipping at 0 gives the same index as floor for every y.
        i = ((y - self._y0[k]) / self.dy).astype(np.int64)
        np.clip(i, 0, self._n[k] - 2, out=i)
        i += k * self._front.shape[1]
        return self._front.ravel()[i], self._back.ravel()[i]


#: Tabulated disc radii kept per aperture between plans (about 16 kB each).
CLEARANCE_CACHE_RADII = 64


@dataclass(frozen=True)
class _Candidate:
    v: float  # push direction angle (rad, world)
    a_idx: int
    offset: float
    backoff: float  # hand origin = goal mean + offset * perp - backoff * v_hat
    distance: float
    static: bool


def _offset_checks(ox0, front, back, front0, b, d, hand0, vh, shoulder, z_push, tool_to_wrist, reach):
    """Per row (one direction and lateral offset each): (overlap, sweep, reach ok) of a hand backed up by ``b`` pushing ``d``.

    ``ox0`` [r, nobs]: obstacle discs along the push with the hand at the goal's
    mean; ``front``/``back`` [r, nobs]: where each disc clears the hand at its
    start (clearance included); ``front0``: the same without the clearance, for
    the sweep; ``hand0`` [r, 2]: the hand origin at the start of the push;
    ``vh`` [r, 2]: the push direction; ``tool_to_wrist``, ``reach``: the robot's
    (:class:`RobotModel`: the wrist lies that far behind the tool, at most ``reach`` from the shoulder).
    """
    ox = ox0 + b[:, None]
    overlap = np.any((ox < front) & (ox > back), axis=1)
    sweep = (d > 0) & np.any((ox >= front0) & (ox - d[:, None] < front0), axis=1)
    ok = np.ones(len(b), dtype=bool)
    for p in (hand0, hand0 + d[:, None] * vh):
        wrist = np.column_stack([p[:, 0] - tool_to_wrist * vh[:, 0], p[:, 1] - tool_to_wrist * vh[:, 1], np.full(len(b), z_push)])
        ok &= ~(np.linalg.norm(wrist - shoulder, axis=1) > reach - 0.005)
    return overlap, sweep, ok


def _bounding_radius(o: SceneObject) -> float:
    d = o.dims
    return d["radius"] if o.shape == "cylinder" else 0.5 * math.hypot(d["x"], d["y"])


def covering_discs(o: SceneObject, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Discs that cover the object's footprint at each pose: centres [m, 2], radii [m].

    A cylinder is one disc; a box is a row of ``k = ceil(long / short)`` discs
    along its long side, each of radius ``hypot(short / 2, long / (2 k))``.
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    if o.shape == "cylinder":
        return poses[:, :2].copy(), np.full(len(poses), o.dims["radius"])
    hx, hy = o.dims["x"] / 2, o.dims["y"] / 2
    long_x = hx >= hy
    L, S = (hx, hy) if long_x else (hy, hx)
    k = max(1, int(math.ceil(L / S)))
    r = math.hypot(S, L / k)
    t = (np.arange(k) + 0.5) / k * 2 * L - L  # centres along the long axis, object frame
    local = np.stack([t, np.zeros(k)], 1) if long_x else np.stack([np.zeros(k), t], 1)  # [k, 2]
    c, s_ = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    wx = poses[:, None, 0] + c[:, None] * local[None, :, 0] - s_[:, None] * local[None, :, 1]
    wy = poses[:, None, 1] + s_[:, None] * local[None, :, 0] + c[:, None] * local[None, :, 1]
    return np.stack([wx.ravel(), wy.ravel()], 1), np.full(wx.size, r)


def object_spec(o: SceneObject) -> ObjectSpec:
    if o.shape == "cylinder":
        return ObjectSpec("cylinder", (("radius", o.dims["radius"]), ("height", o.dims["height"])))
    return ObjectSpec("box", (("x", o.dims["x"]), ("y", o.dims["y"]), ("z", o.dims["z"])))


#: Stages of :attr:`PlanResult.timing`.
STAGES = ("regions", "sampling", "search", "ik", "approach", "timing", "risk")


class Planner:
    """Plans push-grasps (or static TSR grasps) in scenes with one robot set-up."""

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
        self.progress_factory = progress_factory
        self.options = options or PlannerOptions()
        if self.options.apertures is None:
            self.options = replace(self.options, apertures=tuple(self.robot.config.hand.apertures))
        self.bounds = bounds or ParameterBounds()
        self.grid = grid or GridOptions()
        self.cache_dir = cache_dir
        self.catalog = catalog
        self.store = store or RegionStore(self.bounds, self.grid, self.robot.hand, cache_dir, progress_factory=progress_factory)
        self._seeds: tuple[np.ndarray, np.ndarray] | None = None
        self._clearance: dict[float, tuple[np.ndarray, dict]] = {}
        import toppra  # noqa: F401 - imported once here, not inside the first plan's time

    def _clearance_cache(self, aperture: float, region: CaptureRegion) -> tuple[np.ndarray, dict]:
        """The hand's clearance discs at ``aperture`` and the tabulated radii shared by every plan.

        At most ``CLEARANCE_CACHE_RADII`` radii are kept per aperture (a node that sees objects
        of ever new sizes starts that aperture's cache afresh).
        """
        key = round(float(aperture), 9)
        if key not in self._clearance:
            self._clearance[key] = (clearance_points(region.planar_hand), {})
        points, cache = self._clearance[key]
        if len(cache) > CLEARANCE_CACHE_RADII:
            cache.clear()
        return points, cache

    def apertures(self, obj: ObjectSpec) -> list[float]:
        """The search's apertures that can hold ``obj``."""
        return apertures_for(obj, self.options.apertures, self.robot.hand)

    def regions(self, obj: ObjectSpec, deadline: float | None = None) -> list[tuple[float, CaptureRegion]]:
        """Capture regions of ``obj`` for the apertures that can hold it (empty ones skipped).

        ``deadline`` (``time.perf_counter()`` clock): wait no longer, else
        :class:`RegionsNotReady`; ``None``: compute what is missing now.
        """
        aps = self.apertures(obj)
        got = self.store.regions(obj, aps, deadline)
        # A hand opened too wide holds nothing: skip it.
        return [(a, got[a]) for a in aps if got[a].valid.any()]

    def seed_library(self) -> tuple[np.ndarray, np.ndarray]:
        """Collision-free (table only) IK solutions on a grid of push poses: (poses [k, 3], joints [k, 7]).

        IK for a push start tries the nearest entries first, which avoids
        elbow-down solutions through the table.  The first call also loads the
        compiled IK kernel (compiling it once per install, about 7 s).  About 2-15 s to build (160
        seeded IK problems), so it is cached on disk beside the capture regions,
        keyed by everything it depends on (URDF, mounting, table, push height,
        home, hand aperture, grid, IK options); loaded in milliseconds.
        """
        if self._seeds is None:
            from pushgrasp_ros.capture.cache import atomic_savez, cache_key, default_cache_dir, load_matching
            from pushgrasp_ros.robot.ik import warm_up

            warm_up(self.robot)  # the compiled IK: loaded (or compiled, once) now, not inside a plan's budget
            meta = self._seed_library_meta()
            path = Path(self.cache_dir or default_cache_dir()) / f"ik-seeds-{cache_key(meta)}.npz"
            try:
                z = load_matching(path, meta)
                self._seeds = (z["poses"].reshape(-1, 3), z["joints"].reshape(-1, 7))
            except FileNotFoundError:
                pass
            except Exception as exc:  # noqa: BLE001 - an unreadable entry is rebuilt
                log.warning("rebuilding the IK seed library: %s unusable (%s)", path, exc)
            if self._seeds is None:
                self._seeds = self._build_seed_library()
                try:
                    atomic_savez(path, meta, poses=self._seeds[0], joints=self._seeds[1])
                except OSError as exc:
                    log.warning("IK seed library not cached: %s", exc)
        return self._seeds

    def _seed_grid(self):
        t = self.robot.config.table
        xs = np.linspace(t.center[0] - t.size[0] / 2 + 0.4, t.center[0] + 0.15, 4)
        return xs, np.linspace(-0.3, 0.3, 5), np.radians(np.arange(0, 360, 45))

    def _seed_library_meta(self) -> dict:
        robot = self.robot
        c = robot.config
        xs, ys, yaws = self._seed_grid()
        return {
            "version": SEED_LIBRARY_VERSION,
            "urdf_sha256": hashlib.sha256(Path(c.urdf).read_bytes()).hexdigest(),
            "base": [float(v) for v in c.base],
            "table": {"height": c.table.height, "size": list(c.table.size), "center": list(c.table.center), "thickness": c.table.thickness},
            "push_height": c.push_height,
            "home": [float(v) for v in c.home_joints],
            "hand_q": [float(v) for v in robot.hand_q(self.options.apertures[len(self.options.apertures) // 2])],
            "grid": [xs.tolist(), ys.tolist(), yaws.tolist()],
            "ik": {**asdict(IKOptions(restarts=15)), "rng": 12345},
        }

    def _build_seed_library(self) -> tuple[np.ndarray, np.ndarray]:
        robot = self.robot
        table_only = CollisionScene(robot)
        z = robot.config.table.height + robot.config.push_height
        rng = np.random.default_rng(12345)
        home = np.array(robot.config.home_joints)
        hq = robot.hand_q(self.options.apertures[len(self.options.apertures) // 2])
        accept = lambda q: not table_only.in_collision(robot.full_q(q, hq))  # noqa: E731
        poses, joints = [], []
        xs, ys, yaws = self._seed_grid()
        for x in xs:
            for y in ys:
                for yaw in yaws:
                    res = solve_ik(robot, push_tool_pose(x, y, yaw, z), home, hand_q=hq, rng=rng, accept=accept, options=IKOptions(restarts=15))
                    if res.reached:
                        poses.append((x, y, yaw))
                        joints.append(res.arm_q)
        return np.array(poses).reshape(-1, 3), np.array(joints).reshape(-1, 7)

    def _nearest_seeds(self, x: float, y: float, yaw: float, k: int = 4) -> list[np.ndarray]:
        poses, joints = self.seed_library()
        if len(poses) == 0:
            return []
        dyaw = np.abs((poses[:, 2] - yaw + np.pi) % (2 * np.pi) - np.pi)
        d = np.hypot(poses[:, 0] - x, poses[:, 1] - y) + 0.15 * dyaw
        return [joints[i] for i in np.argsort(d)[:k]]

    # ------------------------------------------------------------------
    def prepare(self, obj: ObjectSpec) -> float:
        """Load (or precompute) the goal's capture regions and the IK seed library: seconds spent.

        One-off work, not counted in planning time.
        """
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
        from pushgrasp_ros.catalog import snap_scene

        return snap_scene(scene, self.catalog, goal=goal, known=self.store.known_specs())

    def prepare_scene(self, scene: Scene, goal: str | None = None) -> float:
        """:meth:`prepare` for the goal of ``scene`` as it will be planned (catalog applied): seconds spent."""
        gid = goal or scene.goal
        if gid is None:
            return 0.0
        snapped, _ = self.snap(scene, gid)
        return self.prepare(object_spec(snapped.object(gid)))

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
    ) -> PlanResult:
        """Plan for ``goal`` (default: the scene's goal).  Never raises for bad input: INVALID_INPUT.

        The time budget covers the whole call, capture regions included, from
        ``started`` (``time.perf_counter()`` when the request arrived; default:
        now).  Regions that are not ready by then give TIMEOUT naming them;
        their computation goes on in the background.  ``cancel``: a
        ``threading.Event``; once set, the plan stops at its next check point
        with TIMEOUT (a node shutting down sets it).
        """
        opts = self.options
        t0 = time.perf_counter() if started is None else started
        deadline = Deadline(t0 + opts.time_budget, cancel)
        timing = dict.fromkeys(STAGES, 0.0)

        def finish(result: PlanResult) -> PlanResult:
            result.planning_time = time.perf_counter() - t0
            timing["search"] = max(0.0, result.planning_time - sum(v for k, v in timing.items() if k != "search"))
            result.timing = timing
            return result

        notes: list[str] = []
        try:
            goal_id = goal or scene.goal
            if goal_id is None:
                raise SceneError("no goal object: the scene has no 'goal' and none was given")
            scene.object(goal_id)
            scene, notes = self.snap(scene, goal_id)
            goal_obj = scene.object(goal_id)
            start = np.asarray(start_joints if start_joints is not None else (scene.start_joints or self.robot.config.home_joints), dtype=float)
            if start.shape != (7,) or not np.all(np.isfinite(start)):
                raise SceneError(f"start joints must be 7 finite values, got {start.tolist()}")
            if not self.robot.within_limits(start):
                raise SceneError("start joints are outside the joint limits")
            n = scene.samples or opts.samples
            poses = sum(n if np.any(o.covariance) else 1 for o in scene.objects)
            if poses > opts.max_sample_poses:
                raise SceneError(
                    f"{len(scene.objects)} objects with {n} samples each make {poses} sample poses, more than the limit of "
                    f"{opts.max_sample_poses} (max_sample_poses): ask for fewer samples"
                )
            t = time.perf_counter()
            try:
                regions = self.regions(object_spec(goal_obj), deadline)
            except ValueError as exc:
                raise SceneError(f"goal {goal_id!r}: {exc}") from None
            finally:
                timing["regions"] = time.perf_counter() - t
        except SceneError as exc:
            return finish(PlanResult(Outcome.INVALID_INPUT, str(exc), kind, 0.0))
        except RegionsNotReady as exc:
            text = deadline.why(opts.time_budget) if deadline.cancelled else str(exc)
            return finish(PlanResult(Outcome.TIMEOUT, "; ".join([text, *notes]), kind, 0.0))
        t = time.perf_counter()
        rng = np.random.default_rng(seed)
        n = scene.samples or opts.samples
        samples = {o.id: o.sample_poses(n, rng) for o in scene.objects}  # [n, 3] each
        fresh = goal_obj.sample_poses(opts.fresh_samples, np.random.default_rng(seed + 1_000_003))
        timing["sampling"] = time.perf_counter() - t
        result = self._search(scene, goal_obj, samples, fresh, start, kind, deadline, seed, regions, timing)
        if notes:
            result.message += "; " + "; ".join(notes)
        result.samples = samples
        result.scene = scene
        result.goal = goal_obj.id
        return finish(result)

    # ------------------------------------------------------------------
    def _candidates(
        self, goal_obj: SceneObject, objects, samples: dict[str, np.ndarray], kind: PlannerKind, regions, deadline: Deadline | None = None
    ) -> tuple[list[_Candidate], dict[str, int]]:
        """Candidates that pass every cheap, vectorized check, best first, and the reject counts by check.

        Raises :class:`_BudgetSpent` once ``deadline`` has passed (checked per chunk of push directions).
        """
        deadline = deadline or Deadline()
        opts = self.options
        robot = self.robot
        g = samples[goal_obj.id]  # [n, 3]
        mean = np.asarray(goal_obj.pose[:2], dtype=float)
        obstacles = [(o, samples[o.id]) for o in objects if o.id != goal_obj.id]
        discs = [covering_discs(o, s) for o, s in obstacles]
        obs_xy = np.concatenate([d[0] for d in discs]) if discs else np.zeros((0, 2))  # [m, 2]
        # Discs inflated by the clearance: a hand clear of them at its start keeps that distance
        # from every sample; the push's sweep is checked against the discs themselves.
        obs_r0 = np.concatenate([d[1] for d in discs]) if discs else np.zeros(0)  # [m]
        obs_r = obs_r0 + opts.clearance
        goal_xy, goal_r = covering_discs(goal_obj, g)
        goal_r = goal_r + opts.clearance
        X_WB = robot.X_WB
        shoulder = X_WB.act(self.robot.shoulder)
        arm = (self.robot.tool_to_wrist, self.robot.arm_reach)
        z_push = robot.config.table.height + robot.config.push_height
        out: list[_Candidate] = []
        rejects = {"capture": 0, "overlap": 0, "sweep": 0, "reach": 0}
        dirs = np.radians(np.arange(0.0, 360.0, opts.direction_step_deg))
        rel, orel, grel = g[:, :2] - mean, obs_xy - mean, goal_xy - mean  # [n, 2] relative to the goal's mean
        ng, nobs = len(g), len(obs_xy)
        for a_idx, (a, region) in enumerate(regions):
            points, cache = self._clearance_cache(a, region)
            clearance = ClearanceTable(points, np.concatenate([obs_r0, obs_r, goal_r]), cache=cache)
            offsets = np.arange(-a / 2, a / 2 + 1e-9, opts.offset_step)
            no = len(offsets)
            # Beyond this lateral distance from the goal's mean a disc clears the hand at every offset.
            lateral_reach = clearance.reach + obs_r + np.max(np.abs(offsets)) + 3 * clearance.dy
            # Directions in chunks, every offset and sample of a chunk at once; a chunk's arrays
            # stay below CHUNK_ELEMENTS entries each, so a scene of many samples costs time, not memory.
            chunk = max(1, CHUNK_ELEMENTS // (no * max(ng, nobs, len(goal_r), 1)))
            for j0 in range(0, len(dirs), chunk):
                if deadline.passed():
                    raise _BudgetSpent(f"{deadline.why(opts.time_budget)} in the candidate search (aperture {metres(a)} m of {len(regions)})")
                vs = dirs[j0 : j0 + chunk]
                nd = len(vs)
                VH = np.column_stack([np.cos(vs), np.sin(vs)])  # push directions [nd, 2]
                PH = np.column_stack([-np.sin(vs), np.cos(vs)])  # their left normals
                # Hand frame with its origin at the goal's mean (b = 0, o = 0): x along the push.
                gx0, gy0 = rel @ VH.T, rel @ PH.T  # [ng, nd]
                gx0, gy0 = gx0.T, gy0.T  # [nd, ng]
                gth = g[None, :, 2] - vs[:, None]
                ox0, oy0 = (orel @ VH.T).T, (orel @ PH.T).T  # [nd, nobs]
                # Discs laterally clear of the hand at every offset of the chunk cannot overlap or
                # be swept (their clearance is -inf/+inf): they are left out of this chunk.
                near = np.any(np.abs(oy0) < lateral_reach[None, :], axis=0)
                ox0, oy0, c_r, c_r0 = ox0[:, near], oy0[:, near], obs_r[near], obs_r0[near]
                shape = (nd, no, ng)
                x_ref, b_line, cap = region.line_bounds_at(
                    gy0[:, None, :] - offsets[None, :, None], np.broadcast_to(gth[:, None, :], shape), np.isfinite(gx0)[:, None, :]
                )
                cap_all = cap.all(axis=2)  # [nd, no]
                rejects["capture"] += int(np.sum(~cap_all))
                if not cap_all.any():
                    continue
                lo = np.max(x_ref - gx0[:, None, :], axis=2)  # smallest back-up clear of every goal sample
                # ... and at least `clearance` from each (the goal's inflated discs ahead of the hand).
                gdx0, gdy0 = (grel @ VH.T).T, (grel @ PH.T).T
                gfront, _ = clearance(gdy0[:, None, :] - offsets[None, :, None], goal_r)  # [nd, no, goal discs]
                lo = np.maximum(lo, np.max(gfront - gdx0[:, None, :], axis=2))
                hi = np.min(b_line - gx0[:, None, :], axis=2)  # largest back-up with every sample in the hand
                oy = oy0[:, None, :] - offsets[None, :, None]  # [nd, no, near discs]
                front, back = clearance(oy, c_r)
                front0 = clearance(oy, c_r0)[0]  # sweep: no clearance
                # Every (direction, offset) that captures, in that order: static and push candidates'
                # back-up b and push distance d, then the overlap, sweep and reach checks, as arrays.
                J, K = np.nonzero(cap_all)
                F, Bk, F0, OX0 = front[J, K], back[J, K], front0[J, K], ox0[J]  # [m, nobs]
                lo_r, hi_r, off, vh_r = lo[J, K], hi[J, K], offsets[K], VH[J]
                side = mean[None, :] + off[:, None] * PH[J]  # hand origin before the back-up
                static_ok = lo_r <= hi_r
                b_s = (lo_r + hi_r) / 2
                s_chk = _offset_checks(OX0, F, Bk, F0, b_s, np.zeros(len(J)), side - b_s[:, None] * vh_r, vh_r, shoulder, z_push, *arm)
                if kind is PlannerKind.PUSHGRASP:
                    ahead = np.isfinite(F) & (OX0 + lo_r[:, None] > Bk)
                    b_p = np.maximum(lo_r, np.max(np.where(ahead, F - OX0, -np.inf), axis=1, initial=-np.inf)) + opts.backoff_margin
                    d_p = np.maximum(0.0, np.max(gx0[J] + b_p[:, None] - b_line[J, K], axis=1))
                    p_chk = _offset_checks(OX0, F, Bk, F0, b_p, d_p, side - b_p[:, None] * vh_r, vh_r, shoulder, z_push, *arm)
                for i in range(len(J)):
                    cands = []
                    if static_ok[i]:
                        cands.append((b_s[i], 0.0, True, s_chk))
                    elif kind is PlannerKind.TSR:
                        rejects["capture"] += 1
                    if kind is PlannerKind.PUSHGRASP:
                        if d_p[i] <= region.dmax and not (static_ok[i] and d_p[i] == 0.0):
                            cands.append((b_p[i], d_p[i], bool(d_p[i] == 0.0), p_chk))
                        elif d_p[i] > region.dmax:
                            rejects["capture"] += 1
                    for b, d, static, (overlap, sweep, reach) in cands:
                        if overlap[i]:
                            rejects["overlap"] += 1
                        elif sweep[i]:
                            rejects["sweep"] += 1
                        elif reach[i]:
                            out.append(_Candidate(float(vs[J[i]]), a_idx, float(off[i]), float(b), float(d), static))
                        else:
                            rejects["reach"] += 1
        # Static grasps first, then by push distance; widest aperture and centred offset break ties.
        out.sort(key=lambda k: (not k.static, round(k.distance, 3), k.a_idx, abs(k.offset)))
        return out, rejects

    def _approach(self, full, coarse, start, q_pre, X0, cand, goal_hull_r, hq, rng, deadline: Deadline) -> tuple[ApproachResult, float]:
        """RRTConnect to the push start: coarse scene to a retreat pose, then a checked straight line.

        Returns the approach and its lead-in (m): how far its last straight line
        moves the hand along the push direction (the retreat behind: ``back``;
        above: 0).

        Two retreats are tried: behind the push start (and 3 cm up), then straight
        above it, higher than every object.  The hand's footprint at the push start
        is clear of every sample and the objects are upright prisms, so the line
        straight up is almost always free, and the RRT then only has to reach a
        pose above the clutter.
        """
        robot = self.robot
        opts = self.options

        def bounded(limit: float) -> ApproachOptions:
            # Never past the request's deadline (OMPL needs a positive time limit).
            return replace(opts.approach, time_limit=max(1e-3, min(limit, deadline.left())))

        c, s = math.cos(cand.v), math.sin(cand.v)
        # Back far enough that the fingertips (at most 0.17 m ahead of the palm) leave the goal's hull.
        back = max(0.05, goal_hull_r + 0.18 - cand.backoff)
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
            appr = plan_approach(coarse, start, line.path[-1], hq, bounded(opts.approach.time_limit), should_stop=deadline.passed)
            if appr.ok:
                return replace(appr, path=np.concatenate([appr.path, line.path[::-1][1:]])), lead_in
        # Fall back to planning against every sample, briefly: the next candidate may be easier.
        if deadline.passed():
            return ApproachResult(ApproachStatus.NO_PATH, np.zeros((0, 7)), 0.0, 0.0, "time budget spent"), 0.0
        return plan_approach(full, start, q_pre, hq, bounded(min(opts.approach.time_limit, opts.fallback_time)), should_stop=deadline.passed), 0.0

    def _collision_risk(self, scene: Scene, goal_obj: SceneObject, seed: int) -> CollisionRisk:
        """Fresh joint draws of the non-goal objects' poses, independent of the planning samples."""
        rng = np.random.default_rng(seed + 2_000_003)
        others = [o for o in scene.objects if o.id != goal_obj.id]
        return CollisionRisk(self.robot, scene.table, [(o.obstacle(), o.sample_poses(self.options.collision_draws, rng)) for o in others])

    def _search(self, scene: Scene, goal_obj: SceneObject, samples, fresh, start, kind: PlannerKind, deadline: Deadline, seed: int, regions, timing) -> PlanResult:
        opts = self.options
        robot = self.robot
        if not regions:
            return PlanResult(Outcome.NO_PLAN, f"goal {goal_obj.id!r} is too wide for every aperture in {opts.apertures}", kind, 0.0)
        # Every distinct sample: an object with an exact pose has n equal samples and enters once.
        distinct = {k: np.unique(v, axis=0) for k, v in samples.items()}
        try:
            cands, r = self._candidates(goal_obj, scene.objects, distinct, kind, regions, deadline)
        except _BudgetSpent as exc:
            return PlanResult(Outcome.TIMEOUT, str(exc), kind, 0.0)
        if not cands:
            what = "static hand pose grasps every goal sample" if kind is PlannerKind.TSR else "push-grasp captures every goal sample"
            why = (
                f"rejected: {r['capture']} (direction, aperture, offset) choices miss goal samples, "
                f"{r['overlap']} overlap obstacle samples, {r['sweep']} sweep into them, {r['reach']} are out of the arm's reach"
            )
            return PlanResult(Outcome.NO_PLAN, f"no {what} clear of the obstacle samples within reach ({why})", kind, 0.0)
        # Collision scenes: every distinct sample of every object (approach, start pose), and
        # obstacles only (push); each object's samples grouped inside its hull (below).
        def sample_obstacles(include_goal: bool) -> tuple[list[Obstacle], list[tuple[Obstacle, list[int]]]]:
            out, groups = [], []
            for o, hull in zip(scene.objects, hulls, strict=True):
                if o.id == goal_obj.id and not include_goal:
                    continue
                groups.append((hull, list(range(len(out), len(out) + len(distinct[o.id])))))
                for k, p in enumerate(distinct[o.id]):
                    out.append(Obstacle(f"{o.id}#{k}", o.shape, dict(o.dims), tuple(map(float, p))))
            return out, groups

        # The approach plans against one cylinder per object that holds all its samples
        # (few shapes: fast checks), to a retreat pose behind the push start; the last
        # straight stretch to the push start is checked against every sample.  The same
        # cylinders bound the sample scenes' groups: clear of one is clear of its samples.
        hulls = []
        for o in scene.objects:
            sp = samples[o.id]
            r = float(np.max(np.linalg.norm(sp[:, :2] - np.asarray(o.pose[:2]), axis=1))) + _bounding_radius(o) + 0.005
            hulls.append(Obstacle(f"{o.id}_hull", "cylinder", {"radius": r, "height": o.dims.get("height", o.dims.get("z"))}, tuple(map(float, o.pose))))
        margin = opts.arm_table_clearance
        coarse = CollisionScene(robot, scene.table, hulls, arm_table_clearance=margin)
        goal_hull_r = hulls[[o.id for o in scene.objects].index(goal_obj.id)].dims["radius"]
        try:
            every, groups = sample_obstacles(True)
            full = CollisionScene(robot, scene.table, every, should_stop=deadline.passed, groups=groups, arm_table_clearance=margin)
            others, groups = sample_obstacles(False)
            push_scene = CollisionScene(robot, scene.table, others, should_stop=deadline.passed, groups=groups, arm_table_clearance=margin)
        except Stopped:
            return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} building the collision scenes of {len(cands)} candidates", kind, 0.0, candidates=len(cands))
        if deadline.passed():
            return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} building the collision scenes of {len(cands)} candidates", kind, 0.0, candidates=len(cands))
        obstacle_samples = [(o.obstacle(), distinct[o.id]) for o in scene.objects if o.id != goal_obj.id]
        z_push = robot.config.table.height + robot.config.push_height
        mean = np.asarray(goal_obj.pose[:2], dtype=float)
        rng = np.random.default_rng(seed + 17)
        checked = 0
        reasons: dict[str, int] = {}
        risk = None  # built when the first candidate gets that far
        footprint = object_spec(goal_obj).footprint()

        def reject(why: str) -> None:
            reasons[why] = reasons.get(why, 0) + 1

        for cand in cands:
            if deadline.passed():
                return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} after {checked} full checks of {len(cands)} candidates", kind, 0.0, candidates=len(cands), full_checks=checked)
            if checked >= opts.max_full_checks:
                break
            checked += 1
            a, region = regions[cand.a_idx]
            c, s = math.cos(cand.v), math.sin(cand.v)
            vh, ph = np.array([c, s]), np.array([-s, c])
            h0 = mean + cand.offset * ph - cand.backoff * vh
            h1 = h0 + cand.distance * vh
            X0 = push_tool_pose(h0[0], h0[1], cand.v, z_push)
            X1 = push_tool_pose(h1[0], h1[1], cand.v, z_push)
            hq = robot.hand_q(a)
            accept_push = lambda q, hq=hq: not push_scene.in_collision(robot.full_q(q, hq))  # noqa: E731
            paths = {}

            def accept_start(q, hq=hq, X0=X0, X1=X1, paths=paths, accept_push=accept_push):
                # A start configuration must be collision-free against every sample and
                # lead to a smooth, collision-free push: IK keeps restarting until both hold.
                if deadline.passed():
                    return False  # the remaining restarts end at once
                if full.in_collision(robot.full_q(q, hq)):
                    paths["collision"] = paths.get("collision", 0) + 1
                    return False
                path = cartesian_path_ik(robot, X0, X1, q, hand_q=hq, accept=accept_push)
                paths["last"] = path
                return path.ok

            t_ik = time.perf_counter()
            seeds = self._nearest_seeds(h0[0], h0[1], cand.v)
            ik = solve_ik(robot, X0, start, hand_q=hq, rng=rng, accept=accept_start, options=IKOptions(restarts=opts.ik_restarts), seeds=seeds)
            timing["ik"] += time.perf_counter() - t_ik
            if not ik.reached:
                reject("push path: no smooth collision-free IK" if "last" in paths else "start pose: no collision-free IK")
                continue
            # Push, then close: the fingers sweep from the push aperture until they stop on the
            # goal (commanded 1 cm into it), every configuration on the way clear of the table and
            # every obstacle sample, the goal left out (it is what they close on).  Where the
            # closing fingers would hit something, the push-grasp planner pushes further, which
            # carries the goal away from the clutter (a longer push captures what a shorter does).
            width = 2 * _bounding_radius(goal_obj) if goal_obj.shape == "cylinder" else min(goal_obj.dims["x"], goal_obj.dims["y"])
            close = robot.hand_q(max(robot.hand.min_aperture, min(a, width - 0.01)))
            # With min_push, the push of at least that length is tried first; the candidate's own
            # (static or shorter) push is the fall-back, so no plan is lost to it.
            starts = [cand.distance]
            if kind is PlannerKind.PUSHGRASP and min(opts.min_push, region.dmax) > cand.distance:
                starts.insert(0, min(opts.min_push, region.dmax))
            found, why = None, ""  # why: the first check that failed (closing, when the push was extended for it)
            for first in starts:
                dists = [first]
                if kind is PlannerKind.PUSHGRASP:
                    dists += [first + k * opts.extend_step for k in range(1, opts.extend_steps + 1) if first + k * opts.extend_step <= region.dmax]
                for dist in dists:
                    h1 = h0 + dist * vh
                    X1 = push_tool_pose(h1[0], h1[1], cand.v, z_push)
                    path = paths["last"] if dist == cand.distance else cartesian_path_ik(robot, X0, X1, ik.arm_q, hand_q=hq, accept=accept_push)
                    if not path.ok:
                        why = why or "push path: no smooth collision-free IK"
                        break  # longer pushes go further out of reach
                    if dist > 0:
                        try:
                            hits = push_scene.push_sweep_hits(robot.full_q(ik.arm_q, hq), np.array([*(h1 - h0), 0.0]), obstacle_samples)
                        except Stopped:
                            return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} in the push sweep check of full check {checked} of {len(cands)} candidates", kind, 0.0, candidates=len(cands), full_checks=checked)
                        if hits:
                            why = why or "swept hand hits an obstacle sample or the table"
                            break  # a longer sweep covers this one
                    q_end = path.path[-1]
                    if push_scene.segment_in_collision(robot.full_q(q_end, hq), robot.full_q(q_end, close)):
                        why = "closing fingers hit an obstacle sample or the table"
                        continue
                    found = dist
                    break
                if found is not None:
                    break
            if found is None:
                reject(why)
                continue
            dist = found
            t_appr = time.perf_counter()
            appr, lead_in = self._approach(full, coarse, start, ik.arm_q, X0, cand, goal_hull_r, hq, rng, deadline)
            timing["approach"] += time.perf_counter() - t_appr
            if not appr.ok:
                reject(f"approach: {appr.status.value}")
                continue
            if deadline.passed():
                return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} before the time parameterisation of full check {checked} of {len(cands)} candidates", kind, 0.0, candidates=len(cands), full_checks=checked)
            t_traj = time.perf_counter()
            traj = build_trajectory(robot, robot.hand_q(None), appr.path, path.path, path.waypoints, a, close, opts.trajectory)
            timing["timing"] += time.perf_counter() - t_traj
            if deadline.passed():
                return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} before the collision estimate of full check {checked} of {len(cands)} candidates", kind, 0.0, candidates=len(cands), full_checks=checked)
            t_risk = time.perf_counter()
            if risk is None:
                risk = self._collision_risk(scene, goal_obj, seed)
            try:
                col = risk.estimate(np.array([robot.full_q(p[:7], p[7:]) for p in traj.positions]), should_stop=deadline.passed)
            except Stopped:
                return PlanResult(Outcome.TIMEOUT, f"{deadline.why(opts.time_budget)} in the collision estimate of full check {checked} of {len(cands)} candidates", kind, 0.0, candidates=len(cands), full_checks=checked)
            finally:
                timing["risk"] += time.perf_counter() - t_risk
            if col > opts.max_collision_risk:
                reject(f"collision estimate above max_collision_risk {opts.max_collision_risk:g}")
                continue
            # Capture estimate: fresh goal samples captured by this push (d_i <= d).
            rel = fresh[:, :2] - h0
            fposes = np.column_stack([rel @ vh, rel @ ph, fresh[:, 2] - cand.v])
            fd = region.min_push_distance(fposes)
            est = float(np.mean(np.isfinite(fd) & (fd <= dist + 1e-9)))
            overlap = start_overlap(region.planar_hand, footprint, fposes)
            push = PushGrasp(
                direction=(c, s),
                distance=dist,
                aperture=a,
                lateral_offset=cand.offset,
                hand_start=pose_from_se3(X0),
                hand_end=pose_from_se3(X1),
                lead_in=float(lead_in),
            )
            kind_txt = "static grasp" if dist == 0 else f"push of {dist:.3f} m"
            if dist > cand.distance:
                kind_txt += f" ({dist - cand.distance:.2f} m longer than needed, so the fingers close clear of the obstacles)"
            res = PlanResult(
                Outcome.SUCCESS, f"{kind_txt} at aperture {metres(a)} m after {checked} full checks of {len(cands)} candidates", kind, 0.0, push, traj, est,
                collision_estimate=col, start_overlap=overlap, candidates=len(cands), full_checks=checked, rejects=reasons,
            )  # fmt: skip
            res.region = region
            return res
        why = "; ".join(f"{k}: {v}" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]))
        return PlanResult(
            Outcome.NO_PLAN, f"{len(cands)} candidates passed the capture and clearance checks, {checked} checked in full, none feasible ({why})", kind, 0.0,
            candidates=len(cands), full_checks=checked, rejects=reasons,
        )  # fmt: skip
