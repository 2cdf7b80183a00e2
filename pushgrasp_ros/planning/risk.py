"""How likely a planned trajectory is to hit something the planner could not see.

The planner avoids its own pose samples (30-50 per object); the true poses are
fresh draws from the same distributions.  :class:`CollisionRisk` estimates the
fraction of fresh joint draws of every non-goal object's pose in which any
robot link, at any point of the trajectory, touches one of them, or the
robot touches the table.  The goal is left out: the hand pushes and grasps
it, and how often the start pose already overlaps it is reported apart
(:func:`start_overlap`).

Every check is Coal's.  To keep it fast, pinocchio computes each link's
distance to every object at its mean pose, once per configuration; a draw
moves each point of its object by at most ``|d_xy| + rho |d_yaw|`` (``rho``
the object's largest horizontal radius, 0 for a cylinder), so only draws
that move further than that distance need a narrow-phase test, and of those
only the draws where the robot shape's bounding sphere meets the upright cylinder that holds the
object (its footprint's circle, table top to its top).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.mechanics.contacts import HandContactModel
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle, _placement


def densify(positions: np.ndarray, step: float) -> np.ndarray:
    """Configurations [n, nq] with linear steps inserted so that no joint moves more than ``step`` rad between two.

    Segment ``a -> b`` of ``n`` steps gives ``a + (k / n) (b - a)``, k = 1..n: all segments at once
    (a trajectory of 500 samples took 6 ms a segment at a time)."""
    P = np.asarray(positions, dtype=float)
    if len(P) < 2:
        return P[:1].copy()
    a, d = P[:-1], P[1:] - P[:-1]
    n = np.maximum(1, np.ceil(np.max(np.abs(d), axis=1) / step).astype(int))
    seg = np.repeat(np.arange(len(n)), n)
    k = np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n) + 1  # 1..n within each segment
    t = (k / n[seg])[:, None]
    return np.concatenate([P[:1], a[seg] + t * d[seg]])


class CollisionRisk:
    """The non-goal objects of one scene, at their mean poses, and fresh draws of their poses."""

    def __init__(self, robot, table, obstacles: list[tuple[Obstacle, np.ndarray]], *, resolution: float = 0.01):
        """``obstacles``: per non-goal object, its geometry at the mean pose and its draws [n, 3] (x, y, yaw).

        Every object has the same number of draws; draw ``j`` of all objects together is one joint draw.
        """
        self.robot = robot
        self.table = table
        self.obstacles = obstacles
        self.n = len(obstacles[0][1]) if obstacles else 0
        if any(len(d) != self.n for _, d in obstacles):
            raise ValueError("every object needs the same number of draws")
        self.resolution = resolution
        self.scene = CollisionScene(robot, table, [o for o, _ in obstacles])
        self.table_scene = CollisionScene(robot, table, [])
        gm = self.scene.gmodel
        obj_of = {gid: k for k, gid in enumerate(self.scene.world_ids[1:])}  # world_ids[0] is the table
        self._pairs = [(p.first, obj_of.get(p.second, -1)) for p in gm.collisionPairs]
        self._geoms = [o.geometry() for o, _ in obstacles]
        # How far each draw moves its object's points from the mean pose (an upper bound).
        self._moved = []
        self._draw_tf: dict[int, list[coal.Transform3s]] = {}  # made when an object first comes near
        for o, draws in obstacles:
            d = np.asarray(draws, dtype=float).reshape(-1, 3)
            dxy = np.hypot(d[:, 0] - o.pose[0], d[:, 1] - o.pose[1])
            dyaw = np.abs((d[:, 2] - o.pose[2] + np.pi) % (2 * np.pi) - np.pi)
            rho = o.solid.turn_reach
            self._moved.append(dxy + rho * dyaw)
        # For a cheap per-draw test before Coal's, each robot shape's bounding sphere in its own frame
        # and, per object, its draws' positions [n, 2] (world) and its upright span (bottom, top,
        # footprint radius): a sphere clear of that cylinder at a draw cannot touch the object there.
        self._draw_xy = [np.asarray(d, dtype=float).reshape(-1, 3)[:, :2] for _, d in obstacles]
        self._spans = [(table.height, table.height + o.height, o.solid.planar_radius) for o, _ in obstacles]
        self._robot_spheres = []
        for r in range(self.scene.n_robot):
            g = gm.geometryObjects[r].geometry
            g.computeLocalAABB()
            self._robot_spheres.append((np.array(g.aabb_center, dtype=float), float(g.aabb_radius)))
        # Per pair: the farthest any draw moves its object (-inf: a table pair, never narrow-phased).
        self._reach = np.array([self._moved[k].max() if k >= 0 else -np.inf for _, k in self._pairs])
        # A configuration with no link within that reach of any object's mean pose is skipped
        # after one broad check: each pair's security margin is its reach.
        for k, reach in enumerate(self._reach):
            self.scene.gdata.collisionRequests[k].security_margin = float(max(reach, 0.0))
        # Per object, an upright cylinder about its mean that holds it at every draw (its footprint's
        # circle grown by the farthest any draw moves a point of it, and 1 um), with the table: a
        # configuration clear of them all touches no draw and not the table, found for a whole
        # trajectory in one batch.
        bounds = [
            Obstacle(f"{o.name}_draws", "cylinder", {"radius": o.solid.planar_radius + float(moved.max(initial=0.0)) + 1e-6, "height": o.height}, o.pose)
            for (o, _), moved in zip(obstacles, self._moved, strict=True)
        ]
        self.bounds = CollisionScene(robot, table, bounds) if bounds else None

    def estimate(self, positions: np.ndarray, deadline: Deadline | None = None, moved: tuple | None = None) -> float:
        """Fraction of the joint draws in which the robot along ``positions`` [k, nq] (full q) touches an object or the table.

        ``moved``: (shape, runs, skip) of an object the trajectory moves (a rearrangement's move):
        a draw counts too where that object touches another (:meth:`object_hits`)."""
        if not self.n:
            return float(self._touches_table(positions))
        hit = self.hits(positions, deadline)
        if moved is not None and not hit.all():
            hit |= self.object_hits(*moved)
        return float(hit.mean())

    def object_hits(self, solid, runs: np.ndarray, skip=()) -> np.ndarray:
        """Per joint draw [n]: whether an object of footprint ``solid``, moved along one of its predicted
        ``runs`` [r, p, 3] (poses x, y, yaw, world: its way and where it ends; draw ``j`` takes run
        ``j % r``), touches another object at that draw (their covering discs overlap).  Objects named
        in ``skip`` are left out (a sweep's nudged goal: its distribution afterwards says where it goes)."""
        runs = np.asarray(runs, dtype=float)
        hit = np.zeros(self.n, dtype=bool)
        if not self.n or runs.size == 0:
            return hit
        runs = runs.reshape(len(runs), -1, 3)
        P = runs[np.arange(self.n) % len(runs)].reshape(-1, 3)  # [n * p, 3]
        xy, r = solid.covering_discs(P)
        xy, r = xy.reshape(self.n, -1, 2), r.reshape(self.n, -1)  # [n, p * k]
        for o, draws in self.obstacles:
            if o.name in skip:
                continue
            oxy, orad = o.solid.covering_discs(np.asarray(draws, dtype=float).reshape(-1, 3))
            oxy, orad = oxy.reshape(self.n, -1, 2), orad.reshape(self.n, -1)  # [n, m]
            gap = np.linalg.norm(xy[:, :, None] - oxy[:, None], axis=3) - r[:, :, None] - orad[:, None]
            hit |= (gap < 0.0).reshape(self.n, -1).any(axis=1)
        return hit

    def _touches_table(self, positions: np.ndarray) -> bool:
        return bool(np.any(self.table_scene.in_collision_batch(densify(positions, self.resolution))))

    def _transforms(self, obj: int) -> list[coal.Transform3s]:
        if obj not in self._draw_tf:
            o, draws = self.obstacles[obj]
            z = self.table.height + o.height / 2
            X_BW = self.robot.X_BW
            self._draw_tf[obj] = [_tf(X_BW * _placement(x, y, z, yaw)) for x, y, yaw in np.asarray(draws, dtype=float).reshape(-1, 3)]
        return self._draw_tf[obj]

    def hits(self, positions: np.ndarray, deadline: Deadline | None = None) -> np.ndarray:
        """Per joint draw [n]: whether the robot along ``positions`` touches an object at that draw, or the table.

        ``positions`` are densified to ``resolution`` rad per step first.
        ``deadline`` is checked every 16 configurations (:class:`~pushgrasp_ros.deadline.DeadlinePassed`).
        """
        Q = densify(positions, self.resolution)
        near = np.flatnonzero(self.bounds.in_collision_batch(Q))  # the others touch no draw and not the table
        if near.size and np.any(self.table_scene.in_collision_batch(Q[near])):
            return np.ones(self.n, dtype=bool)
        hit = np.zeros(self.n, dtype=bool)
        m, gm = self.robot.model, self.scene.gmodel
        data, gdata = self.scene.data, self.scene.gdata
        X_BW = self.robot.X_BW
        req, res = coal.CollisionRequest(), coal.CollisionResult()
        for count, i in enumerate(near):
            q = Q[i]
            if deadline is not None and count % 16 == 0:
                deadline.check(f"in the collision estimate ({i} of {len(Q)} configurations)")
            if not pin.computeCollisions(m, data, gm, gdata, q, False):
                continue  # no link within any draw's reach of any object
            # The distances of the pairs within their reach alone (each pair's security margin): the
            # others' draws cannot touch (computing every pair's distance took most of this loop).
            within = [k for k, r in enumerate(gdata.collisionResults) if r.isCollision()]
            dist = dict(zip(within, (pin.computeDistance(gm, gdata, k).min_distance for k in within), strict=True))
            for k in (k for k in within if dist[k] <= self._reach[k]):
                r, obj = self._pairs[k]
                cand = np.flatnonzero(~hit & (self._moved[obj] >= dist[k]))
                if cand.size == 0:
                    continue
                X_r = gdata.oMg[r]
                centre, radius = self._robot_spheres[r]
                c = (X_r.act(centre) - X_BW.translation) @ X_BW.rotation  # the shape's sphere centre, world frame
                # Its sphere against the upright cylinder that holds the object at each draw (any yaw):
                # clear of it, the shape cannot touch the object there.
                lo, hi, r_obj = self._spans[obj]
                dh = np.maximum(np.linalg.norm(self._draw_xy[obj][cand] - c[:2], axis=1) - r_obj, 0.0)
                dv = max(c[2] - hi, lo - c[2], 0.0)
                cand = cand[dh * dh + dv * dv <= radius * radius]
                if cand.size == 0:
                    continue
                g_robot, tf_r = gm.geometryObjects[r].geometry, _tf(X_r)
                g_obj, tfs = self._geoms[obj], self._transforms(obj)
                for j in cand:
                    res.clear()
                    if coal.collide(g_robot, tf_r, g_obj, tfs[j], req, res):
                        hit[j] = True
            if hit.all():
                break
        return hit


def _tf(X: pin.SE3) -> coal.Transform3s:
    return coal.Transform3s(X.rotation, X.translation)


def start_overlap(hand, footprint, poses_hand: np.ndarray) -> float:
    """Fraction of object poses [n, 3] (hand frame, hand at its start pose) that overlap the planar hand."""
    poses_hand = np.asarray(poses_hand, dtype=float).reshape(-1, 3)
    if len(poses_hand) == 0:
        return 0.0
    contact = HandContactModel(*hand.segments(), footprint)
    if footprint.is_round:
        # Vectorized: a disc overlaps when its centre is closer than r + capsule radius to a capsule's axis.
        c = poses_hand[:, None, :2]
        p0, p1 = contact.p0[None], contact.p1[None]
        d = p1 - p0
        t = np.clip(np.sum((c - p0) * d, axis=-1) / np.maximum(np.sum(d * d, axis=-1), 1e-18), 0.0, 1.0)
        gap = np.linalg.norm(c - (p0 + t[..., None] * d), axis=-1) - footprint.radius - contact.radius[None]
        return float(np.mean(gap.min(axis=1) < 0.0))
    return float(np.mean(contact.min_gaps(poses_hand) < 0.0))
