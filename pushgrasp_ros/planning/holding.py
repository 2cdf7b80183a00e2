"""Where the hand holds the goal: the goal's pose after the push, each finger's contact with it,
and the goal carried up by the lift against the obstacle samples (the close and lift stages' geometry)."""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin

from pushgrasp_ros.mechanics.push import Pusher
from pushgrasp_ros.planning.context import PlanContext
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.shapes import geometry_points, swept_hull

#: Poses pushed per call of the compiled kernel between deadline checks (about 2-5 ms of pushing).
PUSH_CHUNK = 64


def goal_after_push(ctx: PlanContext, draft) -> tuple[float, float, float]:
    """The goal's mean pose (x, y, yaw, world) pushed ``draft.distance`` by the planar hand (quasi-static)."""
    return tuple(float(v) for v in pushed_poses(ctx, draft, np.asarray(ctx.goal.pose, dtype=float)[None])[0])


def pushed_poses(ctx: PlanContext, draft, poses: np.ndarray, until=None) -> np.ndarray:
    """Goal poses [n, 3] (x, y, yaw, world) after the draft's push (quasi-static, the planar hand):
    where the fingers close on each; a pose the hand never touches stays where it was.

    ``until``: a :class:`~pushgrasp_ros.deadline.Deadline`; once it has passed, the poses not yet
    pushed are left out (the first ``PUSH_CHUNK`` are always pushed), so a plan found in time is
    answered in time.  The pushes are the compiled kernel's (:meth:`Pusher.simulate_many`)."""
    v_hat, left = draft.v_hat, draft.left
    rel = np.asarray(poses[:, :2], dtype=float) - draft.h0
    p_HO = np.column_stack([rel @ v_hat, rel @ left, poses[:, 2] - draft.cand.v])  # in the hand frame at the start
    if draft.distance > 0:
        pusher = Pusher(draft.region.planar_hand, ctx.goal.spec.footprint())
        ends = []
        for k in range(0, len(p_HO), PUSH_CHUNK):
            if ends and until is not None and until.passed():
                break
            ends += [run.poses[-1] for run in pusher.simulate_many(p_HO[k : k + PUSH_CHUNK], draft.distance)]
        p_HO = np.array(ends)
    h1 = draft.h0 + draft.distance * v_hat
    xy = h1[None] + p_HO[:, :1] * v_hat[None] + p_HO[:, 1:2] * left[None]
    return np.column_stack([xy, p_HO[:, 2] + draft.cand.v])


def _finger_links(robot, slot: int) -> set[str]:
    """Links moved by the hand joint in ``slot`` of the hand state (with their mimic followers)."""
    m = robot.model
    jid = _joint_of_q(m, int(robot.hand_q_idx[slot]))
    return {f.name for f in m.frames if f.parentJoint == jid or jid in m.supports[f.parentJoint]}


def _joint_of_q(m, q_index: int) -> int:
    for j in range(1, m.njoints):
        if m.idx_qs[j] == q_index and m.nqs[j] > 0:
            return j
    raise ValueError(f"no joint at q index {q_index}")


def finger_contacts(ctx: PlanContext, draft, q_end: np.ndarray, closed: np.ndarray, step: float = 0.05) -> np.ndarray:
    """The hand state where the close ends: each finger at its first contact with the goal (at
    ``draft.goal_end``) plus the hand's squeeze, within its closing range; a finger that
    meets nothing closes to its limit."""
    robot, hand = ctx.robot, ctx.robot.hand
    goal = ctx.goal
    only_goal = CollisionScene(robot, ctx.scene.table, [Obstacle(goal.id, goal.shape, dict(goal.dims), draft.goal_end)], include_table=False)
    out = np.array(closed, dtype=float)
    for slot in hand.finger_slots:
        links = _finger_links(robot, slot)
        q0, q1 = float(draft.hand_open[slot]), float(closed[slot])

        def touches(value: float, slot=slot, links=links) -> bool:
            h = np.array(draft.hand_open, dtype=float)
            h[slot] = value
            return only_goal.links_touch(robot.full_q(q_end, h), links)

        n = max(4, int(math.ceil(abs(q1 - q0) / step)))
        values = np.linspace(q0, q1, n + 1)
        first = next((k for k, val in enumerate(values) if touches(float(val))), None)
        if first is None:
            continue  # meets nothing: to the limit
        if first == 0:
            contact = q0
        else:
            lo, hi = float(values[first - 1]), float(values[first])
            for _ in range(9):  # to within step / 512 (0.1 mrad)
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if touches(mid) else (mid, hi)
            contact = hi
        sign = math.copysign(1.0, q1 - q0)
        out[slot] = contact + sign * hand.squeeze
        out[slot] = min(out[slot], q1) if sign > 0 else max(out[slot], q1)
    return out


def lifted_goal_hit(
    ctx: PlanContext, pose: tuple[float, float, float], move: np.ndarray, samples: list[tuple[Obstacle, np.ndarray]], rise: float = 0.0
) -> str | None:
    """The first obstacle sample that the goal, at ``pose`` ``rise`` metres above the table and moved
    by ``move`` [3] (world), sweeps into: the convex hull of its shape at both ends (exact for a translation)."""
    goal = ctx.goal
    geom = goal.obstacle().geometry()
    z = ctx.scene.table.height + goal.spec.height / 2 + rise
    R = pin.utils.rpyToMatrix(0.0, 0.0, pose[2])
    hull, centre, radius = swept_hull(geometry_points(geom) @ R.T + np.array([pose[0], pose[1], z]), move)
    req, res, identity = coal.CollisionRequest(), coal.CollisionResult(), coal.Transform3s()
    for obst, poses in samples:
        zo = ctx.scene.table.height + obst.height / 2
        near = np.linalg.norm(np.column_stack([poses[:, :2], np.full(len(poses), zo)]) - centre, axis=1) < radius + obst.bounding_radius
        og = obst.geometry()
        for x, y, yaw in poses[near]:
            res.clear()
            if coal.collide(hull, identity, og, coal.Transform3s(pin.utils.rpyToMatrix(0.0, 0.0, float(yaw)), np.array([x, y, zo])), req, res):
                return obst.name
    return None
