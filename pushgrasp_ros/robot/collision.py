"""Collision checking of the arm and hand with Coal, through Pinocchio's geometry model.

- :class:`Obstacle`: an upright cylinder or box standing on the table at a
  planar pose (x, y, yaw) in the world.
- :class:`CollisionScene`: robot geometry (from the URDF) against the table and
  obstacles.  One configuration, a batch (Pinocchio's ``GeometryPool`` and
  ``computeCollisionsInParallel`` for few pairs), and a straight joint-space segment checked
  at a resolution of ``segment_resolution`` rad of the largest joint motion
  between checks (default 0.02 rad; at the WAM's 1.2 m reach that is at most
  about 2.4 cm of motion at the hand).
- :meth:`CollisionScene.push_sweep_hits`: the swept volume of each hand link
  along a straight push (its convex hull at both ends: exact for a
  translation of a convex link) against many copies of each obstacle, one
  per pose sample, with a vectorized bounding-sphere broad phase before Coal.
  The goal object is left out of that check: touching it is the point of the
  push; every other object and the table count.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.robot.config import TableConfig
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.shapes import Shape, geometry_points, hull_of, shape_of, swept_points


@dataclass(frozen=True)
class Obstacle:
    """An upright object on the table top.

    shape: ``"cylinder"`` (dims: radius, height) or ``"box"`` (dims: x, y, z): its
    typed shape is :attr:`solid`.  pose: (x, y, yaw) of its centre on the table, world frame.
    """

    name: str
    shape: str
    dims: dict
    pose: tuple[float, float, float]
    solid: Shape = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "solid", shape_of(self.shape, self.dims))
        except ValueError as exc:
            raise ValueError(f"obstacle {self.name!r}: {exc}") from None
        if len(self.pose) != 3 or not all(math.isfinite(v) for v in self.pose):
            raise ValueError(f"obstacle {self.name!r}: pose must be three finite numbers (x, y, yaw), got {self.pose!r}")

    @property
    def height(self) -> float:
        return self.solid.height

    @property
    def bounding_radius(self) -> float:
        """Radius of a sphere around the centre that holds the whole object (m)."""
        return self.solid.sphere_radius

    def geometry(self) -> coal.CollisionGeometry:
        return self.solid.coal()


def overlaps(a: Obstacle, b: Obstacle, poses: np.ndarray, table_height: float) -> np.ndarray:
    """Per pose [n, 3] of ``b``: whether ``b`` there interpenetrates ``a`` at its pose, both standing on the table (Coal)."""
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    ga, gb = a.geometry(), b.geometry()
    ta = coal.Transform3s(pin.utils.rpyToMatrix(0.0, 0.0, float(a.pose[2])), np.array([a.pose[0], a.pose[1], table_height + a.height / 2]))
    req, res = coal.CollisionRequest(), coal.CollisionResult()
    # Both stand on the table: they can meet only where their footprints' bounding circles do.
    near = np.linalg.norm(poses[:, :2] - np.asarray(a.pose[:2]), axis=1) < a.solid.planar_radius + b.solid.planar_radius + 1e-6
    out = np.zeros(len(poses), dtype=bool)
    for k in np.flatnonzero(near):
        x, y, yaw = poses[k]
        res.clear()
        out[k] = coal.collide(ga, ta, gb, coal.Transform3s(pin.utils.rpyToMatrix(0.0, 0.0, float(yaw)), np.array([x, y, table_height + b.height / 2])), req, res)
    return out


def _placement(x: float, y: float, z: float, yaw: float) -> pin.SE3:
    return pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, z]))


#: Above this many robot-object pairs, batches use the broad phase one configuration at a
#: time instead of every pair in the parallel pool.  Per configuration, measured with 23 robot
#: shapes: the table alone (23 pairs) 2.8 us pool against 5.1 us loop; table and 8 objects
#: (207 pairs) 15.9 us against 6.8 us.
POOL_MAX_PAIRS = 80

#: Up to this many world objects (table included) the yes/no check tests every AABB pair
#: (coal's naive manager); above it, a dynamic AABB tree.  Measured per check on the WAM's 23
#: collision shapes: 0 objects 4.9 us naive against 12.3 us tree, 9: 6.7 / 13.0, 40: 12.4 / 20.6,
#: 80: 22.5 / 30.3, 160: 69.1 / 58.6 (the tree rebuilds itself on every update, the naive
#: manager only recomputes boxes).
NAIVE_MAX_OBJECTS = 100
#: Robot-object pairs from which freeing a scene yields the GIL between its pieces (:meth:`CollisionScene.release`).
YIELD_PAIRS = 512


@dataclass(frozen=True)
class _RobotShapes:
    n: int  # the robot's collision shapes
    names: list[str]
    frames: list[str]  # each shape's parent frame


def _robot_meta(robot: RobotModel) -> _RobotShapes:
    """The robot's collision shapes' count, names and parent frames (read once per robot model)."""
    meta = getattr(robot, "_collision_shapes", None)
    if meta is None:
        gm = robot.collision_model()
        objs = list(gm.geometryObjects)
        meta = _RobotShapes(len(objs), [g.name for g in objs], [robot.model.frames[g.parentFrame].name for g in objs])
        robot._collision_shapes = meta
    return meta


class CollisionScene:
    """The robot against the table and a set of obstacles."""

    def __init__(
        self,
        robot: RobotModel,
        table: TableConfig | None = None,
        obstacles: list[Obstacle] | tuple[Obstacle, ...] = (),
        *,
        segment_resolution: float = 0.02,
        pool_size: int = 2,
        deadline: Deadline | None = None,
        groups: list[tuple[Obstacle, list[int]]] | None = None,
        include_table: bool = True,
        arm_table_clearance: float = 0.0,
        shared: tuple[CollisionScene, list[tuple[CollisionScene, CollisionScene]]] | None = None,
        front: CollisionScene | None = None,
    ):
        """``deadline``: checked every 64 obstacles while building and per obstacle in the
        sweep checks; once passed, :class:`~pushgrasp_ros.deadline.DeadlinePassed` is raised.

        ``groups``: (bounding obstacle, indices of the obstacles it contains) covering every
        obstacle, e.g. one cylinder around all pose samples of an object.  The yes/no checks
        then test the table, each group's bound, and only inside a bound that the robot
        touches that group's obstacles: the same answers as testing every obstacle, several
        times faster for scenes of many samples.  A grouped scene's own model of every
        obstacle (for :meth:`collisions` and the parallel batches) is built when first asked for.
        ``shared``: the table-alone scene and each group's (bound, contents) scenes, built
        already (:meth:`group_scenes`) and shared with other grouped scenes of the same robot and
        table (a request's scenes with and without the goal).  ``front``: the table and every
        group's bound in one scene (built here if not given): a robot clear of it is clear of the
        whole grouped scene after one broad phase.  ``include_table``: False leaves
        the table out (the groups' own scenes).  ``arm_table_clearance`` (m): the arm's links
        (not the hand's, which push just above the table) must keep this distance from the
        table top: a slab of that thickness on the table, checked against the arm's shapes only.
        """
        self.robot = robot
        self.deadline = deadline
        self.table = table or robot.config.table
        self.obstacles = tuple(obstacles)
        names = [o.name for o in self.obstacles]
        if len(set(names)) != len(names) or "table" in names:
            raise ValueError(f"obstacle names must be unique and not 'table': {names}")
        self.segment_resolution = segment_resolution
        self._include_table, self._arm_table_clearance = include_table, arm_table_clearance
        meta = _robot_meta(robot)
        self.n_robot = meta.n
        self._data = None  # pinocchio's Data (kinematics scratch), made on first use
        # The geometry data behind the broad phase of the yes/no check.  The
        # per-pair data (collision and distance requests and results) take about 5 kB a
        # pair, so the copies for the per-pair report and the parallel batches are made
        # only when first used, and a grouped scene makes its own only when asked for a report.
        self._n_world = int(include_table) + int(include_table and arm_table_clearance > 0) + len(self.obstacles)
        self._gmodel = None
        self._world_ids: list[int] = []
        self._bp = None
        self._groups = None
        if groups is not None:
            covered = sorted(i for _, idx in groups for i in idx)
            if covered != list(range(len(self.obstacles))):
                raise ValueError("groups must cover every obstacle exactly once")
            if shared is None:
                shared = self.group_scenes(robot, self.table, [(bound, [self.obstacles[i] for i in idx]) for bound, idx in groups], segment_resolution, arm_table_clearance, deadline)
            elif len(shared[1]) != len(groups):
                raise ValueError("shared group scenes must be one (bound, contents) pair per group")
            self._table_only, self._groups = shared[0], list(shared[1])
            self._front = front or CollisionScene(robot, self.table, [bound for bound, _ in groups], segment_resolution=segment_resolution, arm_table_clearance=arm_table_clearance)
        else:
            self._build_world()
            self._broadphase_manager()
        self._gdata = None
        self._pool = None
        self.pool_size = pool_size
        self._robot_names = meta.names
        self._parent_frame_names = meta.frames
        self._hand_geoms = [i for i, f in enumerate(meta.frames) if f in robot.hand_links]

    @staticmethod
    def group_scenes(robot, table, groups, segment_resolution: float = 0.02, arm_table_clearance: float = 0.0, deadline: Deadline | None = None):
        """The scenes a grouped scene checks: the table alone and, per group (bound obstacle, its obstacles),
        the bound's scene and its obstacles' (no table).  Pass them as ``shared`` to several grouped scenes.

        A group of one obstacle (an object whose pose is known) has no bound's scene (``None``): its
        bound holds it, so the robot touches both or the obstacle alone answers."""
        table_only = CollisionScene(robot, table, [], segment_resolution=segment_resolution, arm_table_clearance=arm_table_clearance)
        parts = [
            (None if len(inside) == 1 else CollisionScene(robot, table, [bound], include_table=False), CollisionScene(robot, table, inside, include_table=False, deadline=deadline))
            for bound, inside in groups
        ]
        return table_only, parts

    @property
    def include_table(self) -> bool:
        """Whether the table is one of this scene's world objects."""
        return self._include_table

    @property
    def arm_table_clearance(self) -> float:
        """The slab over the table top (m) that the arm's links keep clear of (0: none)."""
        return self._arm_table_clearance

    @property
    def gmodel(self) -> pin.GeometryModel:
        """The robot's shapes and every world object's, each robot shape paired with each object."""
        if self._gmodel is None:
            self._build_world()
        return self._gmodel

    @property
    def world_ids(self) -> list[int]:
        """Geometry ids of the world objects in :attr:`gmodel`: the table (and its clearance slab), then the obstacles."""
        if self._gmodel is None:
            self._build_world()
        return self._world_ids

    def _build_world(self) -> None:
        robot, t, deadline = self.robot, self.table, self.deadline
        include_table, arm_table_clearance = self._include_table, self._arm_table_clearance
        m = robot.model
        gmodel = robot.collision_model()  # the URDF's shapes, parsed once per robot model
        X_BW = robot.X_BW
        table_box = coal.Box(t.size[0], t.size[1], t.thickness)
        world_objects = [("table", table_box, _placement(t.center[0], t.center[1], t.height - t.thickness / 2, 0.0))] if include_table else []
        if include_table and arm_table_clearance > 0:
            slab = coal.Box(t.size[0], t.size[1], arm_table_clearance)
            world_objects.append(("table_clearance", slab, _placement(t.center[0], t.center[1], t.height + arm_table_clearance / 2, 0.0)))
        for o in self.obstacles:
            x, y, yaw = o.pose
            world_objects.append((o.name, o.geometry(), _placement(x, y, t.height + o.height / 2, yaw)))
        world_ids = []
        for k, (name, geom, X_WO) in enumerate(world_objects):
            if deadline is not None and k % 64 == 63:
                deadline.check(f"building a collision scene ({k} of {len(world_objects)} objects)")
            go = pin.GeometryObject(name, 0, X_BW * X_WO, geom)
            world_ids.append(gmodel.addGeometryObject(go))
        # Every robot geometry against every world object, set in one call: adding the pairs
        # one by one is quadratic in their number (pinocchio looks each one up first).
        n = gmodel.ngeoms
        pairs = np.zeros((n, n), dtype=bool)
        pairs[: self.n_robot, world_ids] = True
        if include_table and arm_table_clearance > 0:
            slab_id = world_ids[1]
            for i in range(self.n_robot):
                if m.frames[gmodel.geometryObjects[i].parentFrame].name in robot.hand_links:
                    pairs[i, slab_id] = False
        if include_table:
            # Shapes fixed to the base (no joint moves them) stand where the robot is mounted, on
            # the table for a table-mounted arm: never checked against it.
            for i in range(self.n_robot):
                if gmodel.geometryObjects[i].parentJoint == 0:
                    pairs[i, world_ids[: 2 if arm_table_clearance > 0 else 1]] = False
        gmodel.setCollisionPairs(pairs, True)
        self._gmodel, self._world_ids = gmodel, world_ids

    @property
    def data(self) -> pin.Data:
        """The scene's kinematics scratch (every check computes it from its ``q``): one per scene,
        shared by the broad phase and the reports (a grouped scene that makes no report makes none)."""
        if self._data is None:
            self._data = self.robot.model.createData()
        return self._data

    def _broadphase_manager(self):
        if self._bp is None:
            gdata = pin.GeometryData(self.gmodel)
            data = self.data
            manager = pin.BroadPhaseManager_NaiveCollisionManager if self._n_world <= NAIVE_MAX_OBJECTS else pin.BroadPhaseManager_DynamicAABBTreeCollisionManager
            self._bp = (data, gdata, manager(self.robot.model, self.gmodel, gdata))
        return self._bp

    def release(self) -> None:
        """Free this scene's pinocchio and Coal data a piece at a time, yielding the GIL between:
        freeing the pair data of a scene of many samples takes tens of milliseconds, with the GIL
        held, while the node's other threads (a cancel request) wait.  The scene is unusable after.
        ``sleep(0)`` releases the GIL, and a thread that has waited for it past the switch interval
        (5 ms) has asked for it, so it takes it there; ``sleep(1e-4)`` slept 0.16 ms a piece, 1.6 ms a
        plan of Table I.  A scene of fewer than ``YIELD_PAIRS`` pairs frees its data in microseconds and
        does not yield: each ``sleep(0)`` is a system call (50-80 us here, about 1 ms a plan of Table I
        when every small scene yielded)."""
        for _, inside in self._groups or []:
            inside.release()
        big = self.n_robot * self._n_world >= YIELD_PAIRS
        for attr in ("_pool", "_gdata", "_bp", "_groups", "_gmodel"):
            if getattr(self, attr, None) is not None:
                setattr(self, attr, None)
                if big:
                    time.sleep(0)

    def _robot_geometry(self):
        """The robot's shapes alone and their data (no pairs: cheap to make, unlike :attr:`gdata`
        of a scene of many samples), for their placements; the same indices as in ``gmodel``."""
        if getattr(self, "_robot_gm", None) is None:
            self._robot_gm = self.robot.collision_model()
            self._robot_gd = pin.GeometryData(self._robot_gm)
        return self._robot_gm, self._robot_gd

    @property
    def gdata(self):
        if self._gdata is None:
            self._gdata = pin.GeometryData(self.gmodel)
        return self._gdata

    @property
    def pool(self):
        if self._pool is None:
            self._pool = pin.GeometryPool(self.robot.model, self.gmodel, self.pool_size)
        return self._pool

    # ------------------------------------------------------------------
    def in_collision(self, q: np.ndarray) -> bool:
        """Whether the robot at full ``q`` touches the table or an obstacle (a broad phase, then Coal)."""
        if self._groups is not None:
            if not self._front.in_collision(q):  # clear of the table and of every group's bound
                return False
            if self._table_only.in_collision(q):
                return True
            return any((bound is None or bound.in_collision(q)) and inside.in_collision(q) for bound, inside in self._groups)
        data, _, manager = self._broadphase_manager()
        return bool(pin.computeCollisions(self.robot.model, data, manager, q, True))

    def collisions(self, q: np.ndarray) -> list[tuple[str, str]]:
        """All (robot link, object) pairs in contact at ``q``."""
        pin.computeCollisions(self.robot.model, self.data, self.gmodel, self.gdata, q, False)
        out = []
        for k, res in enumerate(self.gdata.collisionResults):
            if res.isCollision():
                pair = self.gmodel.collisionPairs[k]
                link = self._parent_frame_names[pair.first]
                obj = self.gmodel.geometryObjects[pair.second].name
                if (link, obj) not in out:
                    out.append((link, obj))
        return out

    def links_touch(self, q: np.ndarray, links) -> bool:
        """Whether a robot shape on one of ``links`` (frame names) touches a world object at full ``q``:
        :meth:`collisions` asked of those shapes' pairs alone (each pair's test the same)."""
        key = frozenset(links)
        cache = self.__dict__.setdefault("_link_pairs", {})
        if key not in cache:
            active = self.gdata.activeCollisionPairs
            cache[key] = [k for k, p in enumerate(self.gmodel.collisionPairs) if active[k] and p.first < self.n_robot and self._parent_frame_names[p.first] in key]
        gm, gd = self.gmodel, self.gdata
        pin.updateGeometryPlacements(self.robot.model, self.data, gm, gd, q)
        return any(pin.computeCollision(gm, gd, k) for k in cache[key])

    def first_hit(self, q: np.ndarray) -> str | None:
        """The name of a world object (``"table"``, an obstacle) that the robot at full ``q`` touches, or ``None``.

        The table's clearance slab counts as the table.  A grouped scene asks only the
        groups whose bound the robot touches (their own scenes are small).
        """
        if self._groups is not None:
            if not self._front.in_collision(q):
                return None
            hit = self._table_only.first_hit(q)
            if hit is not None:
                return hit
            for bound, inside in self._groups:
                if (bound is None or bound.in_collision(q)) and (hit := inside.first_hit(q)) is not None:
                    return hit
            return None
        if not self.in_collision(q):
            return None
        pairs = self.collisions(q)
        if not pairs:
            return None
        name = pairs[0][1]
        return "table" if name == "table_clearance" else name

    def segment_samples(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """The configurations [k, nq] at which the segment q0 -> q1 is checked, both ends included."""
        n = max(1, int(math.ceil(float(np.max(np.abs(q1 - q0))) / self.segment_resolution)))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        return q0[None, :] + t * (q1 - q0)[None, :]

    def segment_first_hit(self, q0: np.ndarray, q1: np.ndarray) -> str | None:
        """What the straight segment q0 -> q1 first touches (see :meth:`first_hit`), or ``None`` when it is clear."""
        Q = self.segment_samples(q0, q1)
        k = self._first_colliding(Q)
        return None if k is None else self.first_hit(Q[k]) or "an obstacle"

    def _first_colliding(self, Q: np.ndarray, stride: int = 8) -> int | None:
        """The index of the first configuration of ``Q`` [n, nq] in collision, ``None`` if none is.

        Every ``stride``-th configuration (and the last) is checked first: a segment that hits
        something is then settled by the few before the first coarse hit, not by all of them (the
        close check of a crowded scene: most closes hit).  The answer is the same as checking in order."""
        n = len(Q)
        coarse = np.unique(np.append(np.arange(0, n, stride), n - 1))
        hit = np.flatnonzero(self.in_collision_batch(Q[coarse]))
        rest = np.setdiff1d(np.arange(n if hit.size == 0 else coarse[hit[0]]), coarse)
        bad = np.flatnonzero(self.in_collision_batch(Q[rest])) if rest.size else np.zeros(0, dtype=int)
        if bad.size:
            return int(rest[bad[0]])
        return None if hit.size == 0 else int(coarse[hit[0]])

    def in_collision_batch(self, Q: np.ndarray) -> np.ndarray:
        """Collision flags for a batch of full configurations [n, nq] -> [n] bool."""
        Q = np.asarray(Q, dtype=float)
        if Q.shape[0] == 0:
            return np.zeros(0, dtype=bool)
        if self._groups is not None or len(self.gmodel.collisionPairs) > POOL_MAX_PAIRS:
            # More than a few objects: the broad phase, one configuration at a time, is faster
            # than testing every pair in parallel, and needs no per-thread copies of the pair data.
            out = np.zeros(len(Q), dtype=bool)
            for k, q in enumerate(Q):
                if self.deadline is not None and k % 4 == 3:
                    self.deadline.check(f"in a collision check ({k} of {len(Q)} configurations)")
                out[k] = self.in_collision(q)
            return out
        res = pin.computeCollisionsInParallel(self.pool_size, self.pool, np.asfortranarray(Q.T), True, False)
        return np.asarray(res, dtype=bool)

    def segment_in_collision(self, q0: np.ndarray, q1: np.ndarray) -> bool:
        """Whether the straight joint-space segment q0 -> q1 (full q) touches anything.

        Checked at configurations no more than ``segment_resolution`` rad apart
        in any joint, both ends included.
        """
        return bool(np.any(self.in_collision_batch(self.segment_samples(q0, q1))))

    # ------------------------------------------------------------------
    def _hand_sweeps(self, q: np.ndarray, push: np.ndarray) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
        """Per hand link swept by the translation ``push`` (world, [3]) from ``q`` (the push's start):
        (name, its points at both ends of the push [m, 3] (world), their bounding sphere's centre and
        radius); the hull of the points (:func:`~pushgrasp_ros.shapes.hull_of`) is the link's swept volume."""
        m = self.robot.model
        pin.framesForwardKinematics(m, self.data, q)
        gm, gd = self._robot_geometry()
        pin.updateGeometryPlacements(m, self.data, gm, gd)
        X_WB = self.robot.X_WB
        if getattr(self, "_hand_points", None) is None:  # each hand shape's points in its own frame
            self._hand_points = [geometry_points(gm.geometryObjects[i].geometry) for i in self._hand_geoms]
        pts_by_link: dict[str, list[np.ndarray]] = {}
        for i, local in zip(self._hand_geoms, self._hand_points, strict=True):
            X = X_WB * gd.oMg[i]
            pts_by_link.setdefault(self._parent_frame_names[i], []).append(local @ X.rotation.T + X.translation)
        d = np.asarray(push, dtype=float)
        return [(link, *swept_points(np.concatenate(plist), d)) for link, plist in pts_by_link.items()]

    def push_sweep_hits(
        self,
        q: np.ndarray,
        push: np.ndarray,
        samples: list[tuple[Obstacle, np.ndarray]],
        *,
        include_table: bool = True,
        stop_at_first: bool = True,
    ) -> list[tuple[str, str, int]]:
        """Hand-link sweeps that hit obstacle samples.

        samples: per obstacle, its pose samples [n, 3] (x, y, yaw, world).
        Returns (hand link, obstacle name, sample index) for each hit
        (index -1 for the table); empty when the push is clear.
        """
        sweeps = self._hand_sweeps(q, push)
        built: dict[int, coal.ConvexBase] = {}

        def hull(li: int) -> coal.ConvexBase:  # each link's swept hull, made when a check needs it
            if li not in built:
                built[li] = hull_of(sweeps[li][1])
            return built[li]

        req = coal.CollisionRequest()
        res = coal.CollisionResult()
        identity = coal.Transform3s()
        hits: list[tuple[str, str, int]] = []
        t = self.table
        if include_table:
            table_box = coal.Box(t.size[0], t.size[1], t.thickness)
            tf = coal.Transform3s(np.eye(3), np.array([t.center[0], t.center[1], t.height - t.thickness / 2]))
            for li, (link, points, _, _) in enumerate(sweeps):
                if float(points[:, 2].min()) > t.height + 1e-9:
                    continue  # every point above the table top: so is their hull
                res.clear()
                if coal.collide(hull(li), identity, table_box, tf, req, res):
                    hits.append((link, "table", -1))
                    if stop_at_first:
                        return hits
        centres = np.array([h[2] for h in sweeps])  # [L, 3]
        radii = np.array([h[3] for h in sweeps])  # [L]
        for k, (obst, poses) in enumerate(samples):
            if self.deadline is not None:
                self.deadline.check(f"in the push sweep check ({k} of {len(samples)} obstacles)")
            poses = np.asarray(poses, dtype=float).reshape(-1, 3)
            z = t.height + obst.height / 2
            oc = np.column_stack([poses[:, :2], np.full(len(poses), z)])  # [n, 3]
            dist = np.linalg.norm(centres[:, None, :] - oc[None, :, :], axis=-1)  # [L, n]
            near = dist < radii[:, None] + obst.bounding_radius
            if not near.any():
                continue
            geom = obst.geometry()
            for li, si in zip(*np.nonzero(near), strict=True):
                x, y, yaw = poses[si]
                tf = coal.Transform3s(pin.utils.rpyToMatrix(0.0, 0.0, float(yaw)), np.array([x, y, z]))
                res.clear()
                if coal.collide(hull(li), identity, geom, tf, req, res):
                    hits.append((sweeps[li][0], obst.name, int(si)))
                    if stop_at_first:
                        return hits
        return hits
