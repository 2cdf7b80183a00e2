"""A plan's trajectory executed in 3-D in MuJoCo, as planned: approach, push, close to stall, lift.

The world (arm, hand, table, objects, servos) is :mod:`pushgrasp_ros.validation.mujoco_world`'s;
:func:`execute` runs one trajectory on it and judges it, :func:`simulate_plan` runs a plan's
trials on true poses drawn afresh, :func:`render_stages` films one.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.robot.trajectory import JointTrajectory
from pushgrasp_ros.scene import possible_truth
from pushgrasp_ros.validation.mujoco_world import SimOptions, World, build_world, contact_pairs, servo, set_configuration, tool_pose

__all__ = ["Execution", "NoRenderer", "SimOptions", "World", "build_world", "execute", "planned_trajectory", "render_stages", "set_configuration", "simulate_plan", "trajectory_from_json", "trial_worlds", "wilson_interval"]


def _in_hand(world: World, goal_id: str, aperture: float) -> bool:
    """Whether the goal's centre lies between the fingers: in front of the palm, within the aperture."""
    T = tool_pose(world)
    p = T[:3, :3].T @ (world.data.xpos[world.objects[goal_id]] - T[:3, 3])
    return bool(0.0 < p[2] < 0.2 and abs(p[1]) < max(aperture, 0.05) / 2 + 0.01 and abs(p[0]) < 0.08)


@dataclass(frozen=True)
class Execution:
    """One executed trial: success, why not, and what was measured."""

    success: bool
    reason: str  # "success", "not captured", "dropped on lift", "obstacle moved", "arm hit something", "tracking error"
    goal_rise: float  # m the goal rose above where it rested
    max_tracking_error: float  # rad, arm joints
    obstacle_moved: float  # m, the most any obstacle moved
    hits: list[str]  # robot shape - object (not the goal) or table pairs that touched, each when it first did
    sim_time: float  # s simulated
    wall_time: float  # s it took

    def to_json(self) -> dict:
        return {k: getattr(self, k) for k in ("success", "reason", "goal_rise", "max_tracking_error", "obstacle_moved", "hits", "sim_time", "wall_time")}


def execute(world: World, robot, trajectory, goal_id: str, aperture: float, options: SimOptions | None = None, on_frame=None, frame_times=()) -> Execution:
    """Run ``trajectory`` (a :class:`~pushgrasp_ros.robot.trajectory.JointTrajectory` with a ``lift``
    stage) on the position servos and judge it: the goal lifted ``lifted_above`` and between the
    fingers at the end; no obstacle moved more than ``obstacle_moved``; the robot touched neither
    the table nor an obstacle; the arm tracked within ``tracking_bound``.

    ``on_frame(t, world)`` is called when the simulated time passes each of ``frame_times``
    (seconds from the trajectory's start), e.g. to render a filmstrip."""
    import time

    import mujoco

    opts = options or SimOptions()
    m, d = world.model, world.data
    t_start = time.perf_counter()
    n = world.n_arm
    q0 = trajectory.positions[0]
    set_configuration(world, robot.full_q(q0[:n], q0[n:]), robot)
    # Let the objects settle on the table with the robot held still.
    for _ in range(int(opts.settle_time / opts.timestep)):
        servo(world, q0[:n], np.zeros(n), q0[n:])
        mujoco.mj_step(m, d)
    rest = {k: d.xpos[b].copy() for k, b in world.objects.items()}
    goal_body = world.objects[goal_id]
    others = {world.model.geom(f"obj_{k}").id: k for k in world.objects if k != goal_id}
    robot_geoms = set(world.robot_geoms.tolist())
    times, P, V = trajectory.times, trajectory.positions, trajectory.velocities
    close_end = next((b for n, a, b in trajectory.stages if n == "close"), trajectory.duration)
    steps = int((trajectory.duration + opts.settle_time) / opts.timestep)
    close_start = next((a for n, a, b in trajectory.stages if n == "close"), math.inf)  # no close: the fingers follow the trajectory
    # From the close stage on, the fingers close as the BarrettHand's do: towards fully closed
    # until they stall on the object (their servos' force limit), not to the planned angle.
    fingers = n + np.array(robot.hand.finger_slots)  # columns of the closing finger joints
    closed = robot.hand.closed_positions(q0[n:])[list(robot.hand.finger_slots)]
    worst_err, hits, captured, first_hits = 0.0, set(), None, []
    frames_at, next_frame = (sorted(frame_times) if on_frame is not None else []), 0
    for i in range(steps):
        t = i * opts.timestep
        target = np.array([np.interp(t, times, P[:, j]) for j in range(P.shape[1])])
        speed = np.array([np.interp(t, times, V[:, j]) for j in range(n)]) if t < times[-1] else np.zeros(n)
        if t >= close_start:
            frac = min(1.0, (t - close_start) / max(close_end - close_start, 1e-6))
            target[fingers] = target[fingers] + frac * (closed - target[fingers])
        servo(world, target[:n], speed, target[n:])
        mujoco.mj_step(m, d)
        worst_err = max(worst_err, float(np.max(np.abs(d.qpos[world.arm_qpos] - target[:n]))))
        for g1, g2 in contact_pairs(world):
            a, b = (g1, g2) if g1 in robot_geoms else (g2, g1)
            if a in robot_geoms and (b == world.table_geom or b in others):
                hit = f"{m.geom(a).name}-{'table' if b == world.table_geom else others[b]}"
                if hit not in hits:
                    first_hits.append((round(t, 3), hit, round(float(np.max(np.abs(d.qpos[world.arm_qpos] - target[:n]))), 4)))
                hits.add(hit)
        if captured is None and t >= close_end:
            captured = _in_hand(world, goal_id, aperture)
        while next_frame < len(frames_at) and frames_at[next_frame] < t + opts.timestep:
            on_frame(frames_at[next_frame], world)
            next_frame += 1
    moved = max((float(np.linalg.norm(d.xpos[world.objects[k]][:2] - rest[k][:2])) for k in world.objects if k != goal_id), default=0.0)
    rise = float(d.xpos[goal_body][2] - rest[goal_id][2])
    held = _in_hand(world, goal_id, aperture)
    if worst_err > opts.tracking_bound:
        reason = "tracking error"
    elif hits:
        reason = "arm hit something"
    elif moved > opts.obstacle_moved:
        reason = "obstacle moved"
    elif not captured:
        reason = "not captured"
    elif rise < opts.lifted_above or not held:
        reason = "dropped on lift"
    else:
        reason = "success"
    return Execution(reason == "success", reason, rise, worst_err, moved, [f"{h} at t = {t} s (tracking error {e} rad)" for t, h, e in first_hits], steps * opts.timestep, time.perf_counter() - t_start)


def trajectory_from_json(doc: dict, robot):
    """A :class:`~pushgrasp_ros.robot.trajectory.JointTrajectory` from a plan's JSON (``pushgrasp plan --json``)."""
    names = list(doc.get("joint_names") or [])
    points = doc.get("trajectory") or []
    if not points or sorted(names) != sorted(robot.joint_names):
        raise ValueError("the plan has no trajectory of the robot's joints (a successful `pushgrasp plan --json` has one)")
    order = [names.index(n) for n in robot.joint_names]
    t = np.array([p["t"] for p in points], dtype=float)
    q = np.array([p["positions"] for p in points], dtype=float)[:, order]
    if not (np.all(np.isfinite(q)) and np.all(np.diff(t) > 0)):
        raise ValueError("the plan's trajectory has non-finite positions or times that do not increase")
    v = np.gradient(q, t, axis=0) if len(t) > 1 else np.zeros_like(q)
    stages = [(s["name"], float(s["start"]), float(s["end"])) for s in doc.get("stages") or []]
    return JointTrajectory(tuple(robot.joint_names), t, q, v, stages)


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % confidence interval of a success rate (Wilson score)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def planned_trajectory(robot, plan: dict) -> tuple[JointTrajectory, float]:
    """The plan's trajectory as planned, its lift included, and its aperture; ValueError naming what is missing."""
    traj = trajectory_from_json(plan, robot)
    if not traj.stages or traj.stages[-1][0] != "lift":
        raise ValueError("the plan's trajectory has no lift stage (planned before the lift was part of every plan): plan it again")
    return traj, float(plan["push"]["aperture"])


def trial_worlds(robot, scene, seed: int, options: SimOptions):
    """(true poses, world) of trial 0, 1, ... of :func:`simulate_plan` with ``seed``: poses, masses and
    frictions drawn from ``seed`` alone (so one trial can be built again, as :func:`render_stages` does)."""
    rng = np.random.default_rng([seed, 3_141_592])
    while True:
        poses = possible_truth(scene, rng)
        yield poses, build_world(robot, scene, poses, rng, options)


def simulate_plan(robot, scene, plan: dict, goal: str, trials: int, seed: int, options: SimOptions | None = None, on_trial=None) -> dict:
    """Execute ``plan`` (its JSON) ``trials`` times on true poses drawn from the scene's covariances.

    The trajectory is executed as planned, close and lift included: nothing is
    planned here.  The fingers close as the BarrettHand's do, until they stall
    (:func:`execute`).  True poses, masses and
    frictions are drawn from ``seed`` alone, independently of the planner's
    samples.  ``on_trial(k, world, execution)`` is called after each trial.
    """
    opts = options or SimOptions()
    traj, aperture = planned_trajectory(robot, plan)
    runs, gains = [], {}
    for k, (poses, world) in zip(range(trials), trial_worlds(robot, scene, seed, opts), strict=False):  # the worlds never end
        e = execute(world, robot, traj, goal, aperture, opts)
        gains = world.settings()
        runs.append({"trial": k, **e.to_json(), "true_poses": {i: [float(v) for v in p] for i, p in poses.items()}, "frictions": world.frictions, "masses": world.masses})
        if on_trial is not None:
            on_trial(k, world, e)
    ok = sum(r["success"] for r in runs)
    reasons: dict[str, int] = {}
    for r in runs:
        reasons[r["reason"]] = reasons.get(r["reason"], 0) + 1
    lo, hi = wilson_interval(ok, trials)
    return {
        "goal": goal,
        "trials": trials,
        "successes": ok,
        "success_rate": ok / trials if trials else 0.0,
        "ci95": [lo, hi],
        "reasons": reasons,
        "lift": {"height": plan["push"].get("lift_height"), "duration": traj.stages[-1][2] - traj.stages[-1][1]},
        "capture_estimate": plan.get("capture_estimate"),
        "settings": {
            "object_mass": list(opts.object_mass), "table_friction": list(opts.table_friction), "finger_friction": list(opts.finger_friction),
            **gains, "timestep": opts.timestep, "impratio": opts.impratio, "tracking_bound": opts.tracking_bound,
        },  # fmt: skip
        "runs": runs,
    }


class NoRenderer(RuntimeError):
    """MuJoCo's offscreen renderer does not work in this process."""


def render_stages(robot, scene, plan: dict, goal: str, seed: int = 0, options: SimOptions | None = None, size: tuple[int, int] = (240, 320), trial: int = 0):
    """Images of trial ``trial`` of :func:`simulate_plan` (same seed) at the start and the end of each stage.

    Returns ([(stage, time, image [h, w, 3])], the trial's :class:`Execution`).
    Raises :class:`NoRenderer` where no offscreen OpenGL works (EGL or OSMesa:
    ``MUJOCO_GL`` must be set before MuJoCo is first imported).
    """
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
    try:
        import mujoco

        probe = mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>"), 16, 16)
        probe.close()
    except Exception as exc:  # noqa: BLE001 - no GL here: the caller says so and skips
        raise NoRenderer(f"MuJoCo's offscreen renderer does not work here ({exc}); install libegl1 or libosmesa6 (MUJOCO_GL=osmesa)") from None
    opts = options or SimOptions()
    traj, aperture = planned_trajectory(robot, plan)
    _, world = next(itertools.islice(trial_worlds(robot, scene, seed, opts), trial, None))
    renderer = mujoco.Renderer(world.model, *size)
    names = ["start"] + [n for n, _, _ in traj.stages]
    times = [0.0] + [min(b, traj.duration - 1e-3) for _, _, b in traj.stages]
    frames = []

    def grab(t, world):
        cam = mujoco.MjvCamera()
        cam.lookat[:] = world.data.xpos[world.objects[goal]]
        cam.distance, cam.azimuth, cam.elevation = 1.3, 150.0, -30.0
        renderer.update_scene(world.data, camera=cam)
        frames.append((names[len(frames)], t, renderer.render().copy()))

    try:
        e = execute(world, robot, traj, goal, aperture, opts, on_frame=grab, frame_times=times)
    finally:
        renderer.close()
    return frames, e
