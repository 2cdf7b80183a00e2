"""A rearrangement plan executed in 3-D in MuJoCo: every action's trajectory in turn, in one world.

Each action runs as planned on the position servos.  From an action's close
until its release (or its end) the fingers are driven towards fully closed
and stall on what they hold, as the BarrettHand's do.  A trial succeeds when:

- the goal is lifted (``lifted_above``) and held between the fingers at the end;
- no object tips (more than ``tipped`` from upright) or leaves the table;
- each moved object ends inside its predicted pose distribution: its 95 %
  ellipse grown by ``ellipse_margin``;
- every other object moves less than ``obstacle_moved``;
- the arm tracks its trajectory within ``tracking_bound``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from pushgrasp_ros.planning.actions import PoseDistribution
from pushgrasp_ros.scene import possible_truth
from pushgrasp_ros.validation.mujoco_arm import _in_hand, trajectory_from_json, wilson_interval
from pushgrasp_ros.validation.mujoco_world import SimOptions, World, build_world, servo, set_configuration

#: Largest tilt (rad) of an object's axis from the vertical before it counts as tipped.
TIPPED = math.radians(25.0)
#: How far (m) outside its predicted 95 % ellipse a moved object may end.
ELLIPSE_MARGIN = 0.02


def _pose(world: World, oid: str) -> tuple[np.ndarray, float, float]:
    """An object's planar pose (x, y, yaw), its tilt from upright (rad) and its height (m)."""
    d = world.data
    b = world.objects[oid]
    R = d.xmat[b].reshape(3, 3)
    tilt = math.acos(max(-1.0, min(1.0, R[2, 2])))
    return np.array([d.xpos[b][0], d.xpos[b][1], math.atan2(R[1, 0], R[0, 0])]), tilt, float(d.xpos[b][2])


def _run(world: World, robot, traj, opts: SimOptions) -> float:
    """Run one trajectory on the servos (fingers closing to stall from its close to its release); the worst arm tracking error."""
    import mujoco

    m, d = world.model, world.data
    times, P, V = traj.times, traj.positions, traj.velocities
    stage = {n: (a, b) for n, a, b in traj.stages}
    grip_from = stage.get("close", (np.inf, np.inf))
    grip_to = stage.get("release", (traj.duration + opts.settle_time, None))[0]
    n_arm = len(robot.arm_q_idx)
    slots = list(robot.hand.finger_slots)
    fingers = n_arm + np.array(slots)  # columns of the closing finger joints
    closed = robot.hand.closed_positions(P[0, n_arm:])[slots]
    release = stage.get("release")
    stalled = None  # the fingers where they stalled, when the release begins
    worst = 0.0
    steps = int((traj.duration + opts.settle_time) / opts.timestep)
    for i in range(steps):
        t = i * opts.timestep
        target = np.array([np.interp(t, times, P[:, j]) for j in range(P.shape[1])])
        speed = np.array([np.interp(t, times, V[:, j]) for j in range(n_arm)]) if t < times[-1] else np.zeros(n_arm)
        if grip_from[0] <= t < grip_to:
            frac = min(1.0, (t - grip_from[0]) / max(grip_from[1] - grip_from[0], 1e-6))
            target[fingers] = target[fingers] + frac * (closed - target[fingers])
        elif release is not None and release[0] <= t < release[1]:
            # The fingers open from where they stalled, at the planned pace, not from the planned contact.
            if stalled is None:
                stalled = d.qpos[world.hand_qpos][slots].copy()
            frac = (t - release[0]) / max(release[1] - release[0], 1e-6)
            goal = np.array([np.interp(release[1], times, P[:, j]) for j in fingers])
            target[fingers] = stalled + frac * (goal - stalled)
        servo(world, target[:n_arm], speed, target[n_arm:])
        mujoco.mj_step(m, d)
        worst = max(worst, float(np.max(np.abs(d.qpos[world.arm_qpos] - target[:n_arm]))))
    return worst


def execute_sequence(world: World, robot, plan: dict, goal: str, options: SimOptions | None = None) -> dict:
    """Execute every action of ``plan`` (its JSON) in turn in ``world`` and judge the trial (see the module)."""
    import mujoco

    opts = options or SimOptions()
    t_wall = time.perf_counter()
    actions = plan.get("actions") or []
    if not actions:
        raise ValueError("the plan has no actions (a successful `pushgrasp plan --json` has them)")
    trajs = [trajectory_from_json(a, robot) for a in actions]
    n_arm = len(robot.arm_q_idx)
    q0 = trajs[0].positions[0]
    set_configuration(world, robot.full_q(q0[:n_arm], q0[n_arm:]), robot)
    for _ in range(int(opts.settle_time / opts.timestep)):
        servo(world, q0[:n_arm], np.zeros(n_arm), q0[n_arm:])
        mujoco.mj_step(world.model, world.data)
    rest = {k: _pose(world, k) for k in world.objects}
    worst = 0.0
    for traj in trajs:
        worst = max(worst, _run(world, robot, traj, opts))
    end = {k: _pose(world, k) for k in world.objects}
    moved_ids = {a["object"]: a for a in actions[:-1]}
    tipped = [k for k in world.objects if k != goal and end[k][1] > TIPPED]
    fallen = [k for k in world.objects if k != goal and end[k][2] < rest[k][2] - 0.03]
    outside = []
    for k, a in moved_ids.items():
        dist = PoseDistribution(np.zeros((0, 3)), tuple(a["after"]["mean"]), np.array(a["after"]["covariance"]))
        if not dist.contains(end[k][0], ELLIPSE_MARGIN):
            outside.append(k)
    others = {k: float(np.linalg.norm(end[k][0][:2] - rest[k][0][:2])) for k in world.objects if k != goal and k not in moved_ids}
    shifted = [k for k, v in others.items() if v > opts.obstacle_moved]
    rise = end[goal][2] - rest[goal][2]
    held = _in_hand(world, goal, float(actions[-1]["push"]["aperture"]))
    if worst > opts.tracking_bound:
        reason = "tracking error"
    elif tipped or fallen:
        reason = "object tipped or left the table"
    elif outside:
        reason = "moved object outside its predicted distribution"
    elif shifted:
        reason = "obstacle moved"
    elif rise < opts.lifted_above or not held:
        reason = "goal not lifted"
    else:
        reason = "success"
    return {
        "success": reason == "success",
        "reason": reason,
        "goal_rise": rise,
        "max_tracking_error": worst,
        "tipped": tipped + fallen,
        "outside_prediction": outside,
        "moved_ends": {k: [float(v) for v in end[k][0]] for k in moved_ids},
        "others_moved": max(others.values(), default=0.0),
        "wall_time": time.perf_counter() - t_wall,
    }


def simulate_sequence(robot, scene, plan: dict, goal: str, trials: int, seed: int, options: SimOptions | None = None) -> dict:
    """``trials`` executions of the plan's actions on true poses drawn from the scene's covariances (seeded),
    no two objects interpenetrating (:func:`~pushgrasp_ros.scene.possible_truth`)."""
    opts = options or SimOptions()
    rng = np.random.default_rng([seed, 2_718_281])
    runs = []
    for k in range(trials):
        poses = possible_truth(scene, rng)
        world = build_world(robot, scene, poses, rng, opts)
        runs.append({"trial": k, **execute_sequence(world, robot, plan, goal, opts)})
    ok = sum(r["success"] for r in runs)
    reasons: dict[str, int] = {}
    for r in runs:
        reasons[r["reason"]] = reasons.get(r["reason"], 0) + 1
    lo, hi = wilson_interval(ok, trials)
    return {"goal": goal, "actions": len(plan.get("actions") or []), "trials": trials, "successes": ok, "success_rate": ok / trials if trials else 0.0, "ci95": [lo, hi], "reasons": reasons, "runs": runs}
