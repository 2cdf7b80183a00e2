"""Approach planning: OMPL RRTConnect from the start to the pre-push configuration.

:func:`plan_approach` plans a collision-free joint path from a start
configuration to the pre-push configuration with OMPL's RRTConnect, bounded
by time, by a request's :class:`~pushgrasp_ros.deadline.Deadline` and by
planner iterations, seeded per plan for repeatable runs, and shortened with OMPL's
path simplifier.  The validity checker is the Coal collision check of
:class:`CollisionScene`; OMPL's discrete motion validator checks edges at
``resolution`` (a fraction of the joint space's extent, 0.002 of about 12.4
rad, i.e. about 0.025 rad between checks).
"""

from __future__ import annotations

import enum
import time
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.robot.collision import CollisionScene


def seed_ompl(seed: int) -> int:
    """Seed OMPL's process-wide random streams for the next plan; returns ``seed``.

    OMPL's planners, samplers and path simplifiers each draw their own stream's
    seed from one process-wide seed generator when they are made.  Re-seeding
    that generator before every plan makes each plan's streams depend on its
    seed alone, not on how many plans ran before it in the process: a seeded
    plan repeats within a process (a node's second request, a bench's scene
    in any order) as from a fresh one.  OMPL logs an error for a seed set
    after its first random number (and ignores 0), so the log is silenced
    around the call and the seed shifted by one.
    """
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) % (2**32 - 1) + 1)
    ou.setLogLevel(ou.LOG_WARN)
    return int(seed)


#: ``ApproachOptions.shortcut``'s choices.
SHORTCUTS = ("farthest", "rope")
#: ``ApproachOptions.planner``'s choices: OMPL's RRTConnect, or VAMP's for the arms it models
#: (:mod:`pushgrasp_ros.robot.vamp_approach`; its path checked in our scene, OMPL where it fails).
PLANNERS = ("ompl", "vamp")


class ApproachStatus(enum.Enum):
    SUCCESS = "success"
    START_INVALID = "start_invalid"
    GOAL_INVALID = "goal_invalid"
    NO_PATH = "no_path"


@dataclass(frozen=True)
class ApproachOptions:
    """RRTConnect options.

    time_limit: planning time bound (s); max_iterations: planner iteration
    bound; range: RRTConnect's extension step (rad, 0 = OMPL's default, a fifth of the
    space's extent: about 2.5 rad for the WAM; 0.5 rad halves the solve time of
    ``bench robot``'s problems, at the same success and shorter paths);
    resolution: edge checking resolution (fraction of the space extent);
    simplify: shorten the path; shortcut: how (``"farthest"``: from each kept state, straight
    to the farthest later state that a valid motion reaches, :func:`farthest_shortcuts`;
    ``"rope"``: OMPL PathSimplifier's ropeShortcutPath, 4 % shorter paths on ``bench robot``'s
    problems in about twice the time); seed: OMPL's seed, set before every plan (see
    :func:`seed_ompl`); planner: ``"ompl"``, or ``"vamp"``: VAMP's RRTConnect first, for an arm
    VAMP models, its path used only where our Coal scene passes it, OMPL's otherwise.
    """

    time_limit: float = 1.0
    max_iterations: int = 20000
    range: float = 0.5
    resolution: float = 0.002
    simplify: bool = True
    shortcut: str = "farthest"
    seed: int = 0
    planner: str = "ompl"

    def __post_init__(self) -> None:
        if not (self.time_limit > 0 and self.max_iterations > 0 and 0 < self.resolution <= 0.05):
            raise ValueError("ApproachOptions: time_limit and max_iterations must be > 0, resolution in (0, 0.05]")
        if self.shortcut not in SHORTCUTS:
            raise ValueError(f"ApproachOptions: shortcut must be one of {SHORTCUTS}, got {self.shortcut!r}")
        if self.planner not in PLANNERS:
            raise ValueError(f"ApproachOptions: planner must be one of {PLANNERS}, got {self.planner!r}")


def edge_step(robot, options: ApproachOptions) -> float:
    """The joint-space spacing (rad, Euclidean) at which OMPL's motion validator checks an edge:
    ``resolution`` of the arm's joint space's extent; VAMP's paths are checked at it too."""
    return options.resolution * float(np.linalg.norm(robot.limits.upper - robot.limits.lower))


@dataclass(frozen=True)
class ApproachResult:
    status: ApproachStatus
    path: np.ndarray  # [n, n_arm] arm waypoints, start to goal (empty if none)
    solve_time: float  # s
    simplify_time: float  # s
    message: str
    planner: str = "ompl"  # which planner's path this is

    @property
    def ok(self) -> bool:
        return self.status is ApproachStatus.SUCCESS


def farthest_shortcuts(si, states: list) -> list:
    """The path through ``states`` (valid motions from each to the next) with every detour cut:
    from the start, straight to the farthest later state that a valid motion reaches, and on from
    there, to the goal.  Each motion is checked by OMPL's motion validator in one native call (its
    states at the checking resolution, the middle first, so a blocked shortcut is found in a few
    checks).  ``bench robot``: half the time of ropeShortcutPath, paths 4 % longer (median 2.67
    against 2.55 rad)."""
    keep, i = [states[0]], 0
    while i < len(states) - 1:
        j = len(states) - 1
        while j > i + 1 and not si.checkMotion(states[i], states[j]):
            j -= 1
        keep.append(states[j])
        i = j
    return keep


def plan_approach(
    scene: CollisionScene,
    start: np.ndarray,
    goal: np.ndarray,
    hand_q: np.ndarray | float | None,
    options: ApproachOptions | None = None,
    deadline: Deadline | None = None,
) -> ApproachResult:
    """RRTConnect from arm configuration ``start`` to ``goal`` (7 each).

    ``deadline``: the request's; the search's time limit is the smaller of
    ``options.time_limit`` and what the deadline leaves (at least 1 ms: OMPL
    needs a positive limit), and OMPL's termination condition (every planner
    iteration) also ends it once the deadline is cancelled (a node shutting
    down).

    ``hand_q`` is the hand state held during the approach (an aperture or
    the 4 hand angles).  Start and goal are checked first so that an invalid
    one is reported as such, not as "no path".
    """
    opts = options or ApproachOptions()
    robot = scene.robot
    hq = robot.full_q(np.zeros(robot.n_arm), hand_q)[robot.hand_q_idx]
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    for name, q, status in (("start", start, ApproachStatus.START_INVALID), ("goal", goal, ApproachStatus.GOAL_INVALID)):
        if not robot.within_limits(q):
            return ApproachResult(status, np.zeros((0, robot.n_arm)), 0.0, 0.0, f"{name} configuration is outside the joint limits")
        full = robot.full_q(q, hq)
        if scene.in_collision(full):  # the pair list (slower) only to name the collision
            hits = scene.collisions(full) or [("robot", "an obstacle")]
            return ApproachResult(status, np.zeros((0, robot.n_arm)), 0.0, 0.0, f"{name} configuration in collision: " + ", ".join(f"{a}-{b}" for a, b in hits))

    tried = ""
    if opts.planner == "vamp":
        from pushgrasp_ros.robot import vamp_approach

        pts, msg, t_solve, t_simp = vamp_approach.plan(scene, start, goal, hq, step=edge_step(robot, opts), max_iterations=opts.max_iterations, seed=opts.seed, simplify=opts.simplify)
        if pts is not None:
            return ApproachResult(ApproachStatus.SUCCESS, pts, t_solve, t_simp, msg, planner="vamp")
        tried = f"{msg}; "
    seed_ompl(opts.seed)
    space = ob.RealVectorStateSpace(robot.n_arm)
    bounds = ob.RealVectorBounds(robot.n_arm)
    for i in range(robot.n_arm):
        bounds.setLow(i, float(robot.limits.lower[i]))
        bounds.setHigh(i, float(robot.limits.upper[i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    q_full = robot.full_q(np.zeros(robot.n_arm), hq)
    idx = robot.arm_q_idx

    def valid(state) -> bool:
        q_full[idx] = state[0 : robot.n_arm]
        return not scene.in_collision(q_full)

    ss.setStateValidityChecker(valid)
    ss.getSpaceInformation().setStateValidityCheckingResolution(opts.resolution)
    planner = og.RRTConnect(ss.getSpaceInformation())
    if opts.range > 0:
        planner.setRange(opts.range)
    ss.setPlanner(planner)
    s0, s1 = space.allocState(), space.allocState()
    for i in range(robot.n_arm):
        s0[i] = float(start[i])
        s1[i] = float(goal[i])
    ss.setStartAndGoalStates(s0, s1)
    ss.setup()
    calls = [0]
    limit = opts.time_limit if deadline is None else max(1e-3, min(opts.time_limit, deadline.left()))
    ends = time.perf_counter() + limit

    def stop() -> bool:
        calls[0] += 1
        return calls[0] > opts.max_iterations or time.perf_counter() > ends or (deadline is not None and deadline.passed())

    t0 = time.perf_counter()
    solved = ss.solve(ob.PlannerTerminationCondition(stop))
    t_solve = time.perf_counter() - t0
    if not solved or not ss.haveExactSolutionPath():
        return ApproachResult(ApproachStatus.NO_PATH, np.zeros((0, robot.n_arm)), t_solve, 0.0, f"{tried}RRTConnect found no path within {limit:.3g} s / {opts.max_iterations} iterations")
    t1 = time.perf_counter()
    path = ss.getSolutionPath()
    states = [path.getState(k) for k in range(path.getStateCount())]
    if opts.simplify and opts.shortcut == "farthest":
        states = farthest_shortcuts(ss.getSpaceInformation(), states)
    elif opts.simplify:
        # Rope shortcutting alone: with RRTConnect's 0.5 rad steps, paths as short as vertex
        # reduction then rope shortcutting gave (median 2.51-2.61 rad against 2.55-2.59 on
        # `bench robot`'s problems), in about 60 % of the time.
        og.PathSimplifier(ss.getSpaceInformation()).ropeShortcutPath(path)
        states = [path.getState(k) for k in range(path.getStateCount())]
    pts = np.array([[s[i] for i in range(robot.n_arm)] for s in states])
    t_simp = time.perf_counter() - t1
    return ApproachResult(ApproachStatus.SUCCESS, pts, t_solve, t_simp, f"{tried}{len(pts)} waypoints")
