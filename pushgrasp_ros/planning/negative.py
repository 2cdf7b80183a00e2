"""The negative goal region: the volume that later actions need free (Dogar & Srinivasa 2012).

A later action (the goal's push-grasp, planned as if its blockers were gone)
sweeps the robot through the workspace from its start pose on, and pushes the
goal along the table. The transit to its start (the approach) is not part of
it: it is planned again in the scene the earlier moves leave. An object moved
earlier must end clear of both: no sample of its new pose distribution may
touch the robot anywhere along those trajectories (Coal, every configuration),
nor the goal's footprint on its way from its mean pose to where the push
leaves it. The goal's own samples are not part of the region: where a moved
object may stand against them is each move's own check (every other object's
samples), and the goal's grasp is planned again against the moved object's new
distribution. A planar outline (the tool's path near the table as discs)
rejects most places at once.
"""

from __future__ import annotations

import numpy as np

from pushgrasp_ros.robot.collision import Obstacle

#: Radius (m) around the tool's path within which the hand's parts may pass (palm to fingertips, sideways).
HAND_REACH = 0.17
#: Height (m) above the table below which the tool's path counts for the planar outline.
LOW = 0.30
#: Joint step (rad) at which the later paths are checked (the collision estimate's).
RESOLUTION = 0.01
#: From this many poses, :meth:`NegativeRegion.hits` bounds the tests of a (configuration, shape) pair
#: near at least this many of them by one distance at a reference pose (fewer: a test each is cheaper).
MANY_POSES = 8
#: Added (m) to how far a pose moves the object, for the tolerance of Coal's distance.
DISTANCE_TOLERANCE = 1e-4


class NegativeRegion:
    """What later actions sweep: their joint paths [k, nq] (full q) and the goal's planar corridor."""

    def __init__(self, robot, table, paths: list[np.ndarray], corridor: np.ndarray | None = None, corridor_radius: float = 0.0):
        """``corridor`` [m, 2]: the goal's centre along its push (from its mean to where it ends), ``corridor_radius`` its footprint's."""
        self.robot, self.table = robot, table
        self.paths = [np.asarray(p, dtype=float) for p in paths if len(p)]
        pts = []
        for Q in self.paths:
            for q in Q:
                t = robot.tool_pose(q).translation
                if t[2] < table.height + LOW:
                    pts.append(t[:2])
        self.points = np.array(pts).reshape(-1, 2)
        self.corridor = np.zeros((0, 2)) if corridor is None else np.asarray(corridor, dtype=float).reshape(-1, 2)
        self.corridor_radius = float(corridor_radius)
        self._swept = None  # per path: its configurations, densified, and the robot's bounding spheres at each

    def _spheres(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Per path, densified as the collision estimate densifies (``RESOLUTION``): each robot
        shape's bounding-sphere centre at each configuration [k, g, 3] in the world frame (the table's:
        z up), and its placement there in the model's frame, as Coal reads it (rotations [k, g, 3, 3],
        translations [k, g, 3]).  Made once per region."""
        if self._swept is None:
            import pinocchio as pin

            from pushgrasp_ros.planning.risk import densify

            gm = self._robot_gm = self.robot.collision_model()  # the robot's shapes alone
            n = len(gm.geometryObjects)
            local = []
            for r in range(n):
                g = gm.geometryObjects[r].geometry
                g.computeLocalAABB()
                local.append((np.array(g.aabb_center, dtype=float), float(g.aabb_radius)))
            self._geoms = [gm.geometryObjects[r].geometry for r in range(n)]
            self._radii = np.array([r for _, r in local])
            data, gdata = self.robot.model.createData(), pin.GeometryData(gm)
            self._swept = []
            for P in self.paths:
                Q = densify(P, RESOLUTION)
                rot, trans = np.empty((len(Q), n, 3, 3)), np.empty((len(Q), n, 3))
                for i, q in enumerate(Q):
                    pin.updateGeometryPlacements(self.robot.model, data, gm, gdata, q)
                    for r, X in enumerate(gdata.oMg):
                        rot[i, r], trans[i, r] = X.rotation, X.translation
                centres = np.einsum("kgij,gj->kgi", rot, np.array([c for c, _ in local])) + trans
                X_BW = self.robot.X_BW
                self._swept.append(((centres - X_BW.translation) @ X_BW.rotation, rot, trans))
        return self._swept

    def _band(self, bottom: float, top: float) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        """Per path, the (configuration, shape) pairs whose bounding sphere reaches the height band
        [bottom, top] (world z): their indices ``k``, ``g``, the spheres' centres [m, 2] (world x, y)
        and the squared horizontal room left, r^2 - dz^2.  Kept per band (an object's height)."""
        bands = self.__dict__.setdefault("_bands", {})
        key = (round(bottom, 9), round(top, 9))
        if key not in bands:
            out = []
            for world, _, _ in self._spheres():
                dv = np.maximum(np.maximum(world[:, :, 2] - top, bottom - world[:, :, 2]), 0.0)  # [k, g]
                k, g = np.nonzero(dv <= self._radii[None, :])
                out.append((k, g, world[k, g, :2], self._radii[g] ** 2 - dv[k, g] ** 2))
            bands[key] = out
        return bands[key]

    @classmethod
    def of_plans(cls, robot, table, plans) -> NegativeRegion:
        """The region of :class:`~pushgrasp_ros.planning.result.PlanResult` s (their trajectories, their goals' pushes)."""
        paths, corridor, radius = [], [], 0.0
        for res in plans:
            P = action_positions(res.trajectory)
            n_arm = len(robot.arm_q_idx)
            paths.append(np.array([robot.full_q(p[:n_arm], p[n_arm:]) for p in P[:: max(1, len(P) // 150)]] + [robot.full_q(P[-1][:n_arm], P[-1][n_arm:])]))
            if res.goal is not None and res.scene is not None:
                mean = np.asarray(res.scene.object(res.goal).pose[:2], dtype=float)
                end = np.asarray(res.push.goal_end[:2]) if res.push is not None and res.push.goal_end else mean
                corridor.append(np.linspace(mean, end, 8))
                radius = max(radius, res.scene.object(res.goal).solid.planar_radius)
        return cls(robot, table, paths, np.concatenate(corridor) if corridor else None, radius)

    def planar_gap(self, xy: np.ndarray, radius: float) -> np.ndarray:
        """Per position [n, 2] of an object of planar ``radius``: its gap (m) to the tool's low path
        (grown by the hand's reach) and to the goal's corridor; negative: inside."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        gap = np.full(len(xy), np.inf)
        for tree, r in ((self._tree("points"), HAND_REACH), (self._tree("corridor"), self.corridor_radius)):
            if tree is not None and len(xy):
                gap = np.minimum(gap, tree.query(xy)[0] - r - radius)
        return gap

    def _tree(self, which: str):
        """A k-d tree of ``self.points`` or ``self.corridor`` (the nearest of thousands of places at once); ``None``: empty."""
        trees = self.__dict__.setdefault("_trees", {})
        if which not in trees:
            from scipy.spatial import cKDTree

            pts = getattr(self, which)
            trees[which] = cKDTree(pts) if len(pts) else None
        return trees[which]

    def planar_clear(self, xy: np.ndarray, radius: float, margin: float = 0.01) -> np.ndarray:
        """Per position [n, 2] of an object of planar ``radius``: clear of the tool's low path and the goal's corridor."""
        return self.planar_gap(xy, radius) > margin

    def hits(self, obstacle: Obstacle, poses: np.ndarray) -> np.ndarray:
        """Per pose [n, 3] of ``obstacle``: whether the robot, anywhere along the later paths, touches it there."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        hit = np.zeros(len(poses), dtype=bool)
        if len(self.corridor):
            d = np.linalg.norm(poses[:, None, :2] - self.corridor[None], axis=2).min(axis=1)
            hit |= d < self.corridor_radius + obstacle.bounding_radius + 0.005
        if self.paths and len(poses):
            # Bounding spheres first: each robot shape's at each configuration against each pose's cylinder;
            # Coal only where they meet, until the pose is hit (most of an approach runs far above).
            import coal

            from pushgrasp_ros.robot.collision import _placement

            X_BW = self.robot.X_BW
            z = self.table.height + obstacle.height / 2
            bottom, top, r_obj = self.table.height, self.table.height + obstacle.height, obstacle.solid.planar_radius
            geom = obstacle.geometry()
            tfs: dict[int, coal.Transform3s] = {}
            req, res = coal.CollisionRequest(), coal.CollisionResult()
            xy = poses[:, :2]
            # Several poses (an object's samples): one reference pose, and how far each pose moves any
            # point of the object from where it stands there (|d_xy| + its turn reach |d_yaw|).  A robot
            # shape that Coal finds ``d`` from the object at the reference can touch it at a pose only
            # where that pose moves it at least ``d``: one distance per (configuration, shape) near the
            # samples in place of one test per pose.
            ref = int(np.argmin(np.sum((xy - xy.mean(axis=0)) ** 2, axis=1))) if len(poses) >= MANY_POSES else None
            if ref is not None:
                dyaw = np.abs((poses[:, 2] - poses[ref, 2] + np.pi) % (2 * np.pi) - np.pi)
                moved = np.linalg.norm(xy - xy[ref], axis=1) + obstacle.solid.turn_reach * dyaw + DISTANCE_TOLERANCE
                X = X_BW * _placement(float(poses[ref, 0]), float(poses[ref, 1]), z, float(poses[ref, 2]))
                tf_ref, dreq = coal.Transform3s(X.rotation, X.translation), coal.DistanceRequest()
            lo, hi = xy.min(axis=0) - r_obj, xy.max(axis=0) + r_obj  # the poses' cylinders' box
            for (_, rot, trans), (kk, gg, cxy, reach2) in zip(self._spheres(), self._band(bottom, top), strict=True):
                # Each robot shape's bounding sphere against the upright cylinder that holds the object
                # at any yaw (its footprint's circle, table top to its top): a sphere clear of it cannot
                # touch the object (tighter than the object's own sphere for a tall box).  The spheres
                # that reach the object's height band (``_band``), then those near the poses' box.
                reach = np.sqrt(reach2)
                box = np.all((cxy >= lo - reach[:, None]) & (cxy <= hi + reach[:, None]), axis=1)
                kk, gg, cxy, reach2 = kk[box], gg[box], cxy[box], reach2[box]
                for r0 in range(0, len(kk), 4096):  # [rows, n] at a time
                    d = cxy[r0 : r0 + 4096, None] - xy[None]  # [m, n, 2]
                    dh = np.maximum(np.sqrt(np.einsum("mnj,mnj->mn", d, d)) - r_obj, 0.0)
                    near = (dh * dh <= reach2[r0 : r0 + 4096, None]) & ~hit[None, :]
                    rows = np.arange(r0, r0 + len(near))
                    if ref is not None:  # the (configuration, shape) pairs near several poses: one distance each
                        for i in np.flatnonzero(near.sum(axis=1) >= MANY_POSES):
                            k, g = kk[rows[i]], gg[rows[i]]
                            dist = coal.distance(self._geoms[g], coal.Transform3s(rot[k, g], trans[k, g]), geom, tf_ref, dreq, coal.DistanceResult())
                            near[i] &= moved >= dist
                    for i, j in zip(*np.nonzero(near), strict=True):
                        if hit[j]:
                            continue
                        if j not in tfs:
                            X = X_BW * _placement(float(poses[j, 0]), float(poses[j, 1]), z, float(poses[j, 2]))
                            tfs[j] = coal.Transform3s(X.rotation, X.translation)
                        k, g = kk[rows[i]], gg[rows[i]]
                        res.clear()
                        if coal.collide(self._geoms[g], coal.Transform3s(rot[k, g], trans[k, g]), geom, tfs[j], req, res):
                            hit[j] = True
                    if hit.all():
                        return hit
        return hit


def action_positions(trajectory) -> np.ndarray:
    """The positions of ``trajectory`` [k, m] from where its action starts (the push, a sweep's
    side push) to its end: the transit before it (the hand opening, the approach) left out.

    The approach is the approach planner's, planned again in the scene that earlier moves leave
    (the goal's whole plan is checked there): what an earlier move must keep clear is the action
    itself, not one of the many ways to reach its start."""
    transit = ("open", "approach")
    starts = [a for name, a, _ in trajectory.stages if name not in transit]
    if not starts:
        return np.asarray(trajectory.positions)
    keep = np.asarray(trajectory.times) >= min(starts) - 1e-9
    return np.asarray(trajectory.positions)[keep]


class RegionUnion:
    """Several negative regions as one: a place is clear where it is clear of every region, and hit where any hits it.

    A move that clears the way for another move keeps out of both what the goal's grasp needs
    free and what the second move sweeps."""

    def __init__(self, *regions):
        self.regions = [r for r in regions if r is not None]

    def planar_gap(self, xy: np.ndarray, radius: float) -> np.ndarray:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        gap = np.full(len(xy), np.inf)
        for r in self.regions:
            gap = np.minimum(gap, r.planar_gap(xy, radius))
        return gap

    def planar_clear(self, xy: np.ndarray, radius: float, margin: float = 0.01) -> np.ndarray:
        return self.planar_gap(xy, radius) > margin

    def hits(self, obstacle: Obstacle, poses: np.ndarray) -> np.ndarray:
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        hit = np.zeros(len(poses), dtype=bool)
        for r in self.regions:
            if hit.all():
                break
            hit[~hit] = r.hits(obstacle, poses[~hit])
        return hit
