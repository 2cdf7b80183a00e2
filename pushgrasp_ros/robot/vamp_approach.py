"""VAMP's RRTConnect for the approach, beside OMPL's, for the arms VAMP models (the Panda).

VAMP (Kingston, Thomason, Ramsey et al., ``vamp-planner``; ``make vamp`` builds it, see
``third_party/vamp/build.py``) checks its own sphere model of the arm, SIMD-vectorised, against
spheres, cuboids and capsules.  Here it plans against the approach's scene turned into those
primitives, in the robot's base frame:

- a box obstacle is a cuboid, a cylinder a capsule around it (a little larger: rounded ends);
- the table is four cuboids around a square hole at the robot's base, whose spheres stand on
  the table top (our scene never checks the base's own shapes against the table);
- the arm's clearance slab over the table top (``arm_table_clearance``) is part of the table.

Its path is then checked in our Coal scene, every edge at the approach's resolution (as OMPL's
motion validator steps) and every state within our joint limits, before it is used: VAMP's
spheres are not our meshes, and its limits are not quite ours (the Panda's fourth joint).  A
path that fails is reported as such; :func:`~pushgrasp_ros.robot.motion.plan_approach` then
plans with OMPL.  Importing this module does not import VAMP; :func:`module_for` does.
"""

from __future__ import annotations

import functools
import time

import numpy as np
import pinocchio as pin

from pushgrasp_ros.robot.collision import CollisionScene
from pushgrasp_ros.shapes import Box

#: The arms ``make vamp`` builds VAMP's models of, by name, with their joints in order: an arm
#: whose arm joints are these is that model.
MODELS = {"panda": tuple(f"panda_joint{i}" for i in range(1, 8))}


@functools.cache
def _vamp():
    try:
        import vamp
    except ImportError:
        return None
    return vamp


def available() -> bool:
    """Whether VAMP is installed (``make vamp``)."""
    return _vamp() is not None


def model_name(robot) -> str | None:
    """The VAMP model of ``robot`` (:data:`MODELS`), whether VAMP is installed or not; None if none."""
    return next((name for name, joints in MODELS.items() if tuple(robot.arm_joints) == joints), None)


def unavailable(robot) -> str | None:
    """Why VAMP cannot plan for ``robot`` (None: it can)."""
    if model_name(robot) is None:
        return f"VAMP has no model of {robot.config.name} (models: {', '.join(MODELS)})"
    if not available():
        return "VAMP is not installed (make vamp)"
    return None if module_for(robot) is not None else f"this VAMP build has no {model_name(robot)} module (make vamp)"


def module_for(robot):
    """VAMP's module for ``robot``, or None (no model of it, or VAMP not installed)."""
    vamp, name = _vamp(), model_name(robot)
    if vamp is None or name is None or name not in vamp.robots:
        return None
    mod = getattr(vamp, name)
    return mod if tuple(mod.joint_names()) == MODELS[name] else None


def _base_hole(mod, home) -> float:
    """Half-width of the square around the base that the table leaves out: the base's spheres
    that reach below its top at home (they are fixed to the base), plus 1 cm."""
    low = [s for s in mod.fk(np.asarray(home, dtype=np.float32)) if s.z - s.r < 0.0]
    return max((max(abs(s.x), abs(s.y)) + s.r for s in low), default=0.0) + 0.01


#: How much larger than our obstacles VAMP's are (m): its spheres do not hold our finger boxes.
#: ``bench robot --robot panda``'s 100 problems: 0 -> 71 paths passed our check (23 failed it,
#: mostly a finger on an obstacle), 0.01 -> 72 (5 failed; the rest VAMP's own model refused),
#: 0.02 -> 61 (none failed; 39 refused).
PADDING = 0.01


def environment(scene: CollisionScene, mod=None, padding: float | None = None):
    """The scene's table and obstacles as a ``vamp.Environment`` in the robot's base frame, each
    obstacle ``padding`` (default :data:`PADDING`) larger on every side."""
    pad = PADDING if padding is None else float(padding)
    vamp = _vamp()
    robot = scene.robot
    mod = mod or module_for(robot)
    env = vamp.Environment()
    X_BW = robot.X_BW
    t = scene.table
    top = t.height + scene.arm_table_clearance
    bottom = t.height - t.thickness

    def place(x, y, z, yaw):
        X = X_BW * pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, z]))
        return X.translation.tolist(), pin.rpy.matrixToRpy(X.rotation).tolist()

    if scene.include_table:
        # The table in the world frame, minus a square of half-width h around the base (x0, y0).
        h = _base_hole(mod, robot.config.home_joints)
        x0, y0 = robot.X_WB.translation[:2]
        xl, xh = t.center[0] - t.size[0] / 2, t.center[0] + t.size[0] / 2
        yl, yh = t.center[1] - t.size[1] / 2, t.center[1] + t.size[1] / 2
        pieces = [(xl, x0 - h, yl, yh), (x0 + h, xh, yl, yh), (max(xl, x0 - h), min(xh, x0 + h), yl, y0 - h), (max(xl, x0 - h), min(xh, x0 + h), y0 + h, yh)]
        for a, b, c, d in pieces:
            if b - a > 1e-6 and d - c > 1e-6:
                centre, rpy = place((a + b) / 2, (c + d) / 2, (top + bottom) / 2, 0.0)
                env.add_cuboid(vamp.Cuboid(centre, rpy, [(b - a) / 2, (d - c) / 2, (top - bottom) / 2]))
    for o in scene.obstacles:
        x, y, yaw = o.pose
        s = o.solid
        centre, rpy = place(x, y, t.height + s.height / 2, yaw)
        if isinstance(s, Box):
            env.add_cuboid(vamp.Cuboid(centre, rpy, [s.x / 2 + pad, s.y / 2 + pad, s.z / 2 + pad]))
        else:
            env.add_capsule(vamp.Cylinder(centre, rpy, s.radius + pad, s.height))
    return env


def coal_check(scene: CollisionScene, path: np.ndarray, hand_q: np.ndarray, step: float) -> str | None:
    """Why ``path`` [n, n_arm] is not a valid approach in our scene (None: it is): a state outside
    the joint limits, or a state in collision on an edge checked every ``step`` rad (Euclidean)."""
    robot = scene.robot
    if not all(robot.within_limits(q) for q in path):
        return "a state outside the joint limits"
    qs = [path[:1]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        qs.append(a + np.outer(np.arange(1, n + 1) / n, b - a))
    Q = np.concatenate(qs)
    full = np.repeat(robot.full_q(np.zeros(robot.n_arm), hand_q)[None], len(Q), axis=0)
    full[:, robot.arm_q_idx] = Q
    hits = scene.in_collision_batch(full)
    if np.any(hits):
        return f"a state in collision in our scene ({int(np.count_nonzero(hits))} of {len(Q)} checked)"
    return None


def plan(scene: CollisionScene, start, goal, hand_q, *, step: float, max_iterations: int, seed: int = 0, simplify: bool = True):
    """VAMP's RRTConnect (and its shortcut and B-spline smoothing) from ``start`` to ``goal``.

    Returns (path [n, n_arm] or None, message, solve seconds, simplify seconds).  ``step``: the
    Coal check's spacing; ``seed``: how many of VAMP's Halton samples to skip first (its streams
    take no seed), so that a seeded plan repeats."""
    vamp = _vamp()
    mod = module_for(scene.robot)
    if mod is None:
        return None, unavailable(scene.robot), 0.0, 0.0
    t0 = time.perf_counter()
    env = environment(scene, mod)
    settings = vamp.RRTCSettings()
    settings.range = vamp.ROBOT_RRT_RANGES.get(model_name(scene.robot), settings.range)
    settings.max_iterations = settings.max_samples = int(max_iterations)
    rng = mod.halton()
    rng.reset()
    for _ in range(int(seed) % 64):
        rng.next()
    a, b = np.asarray(start, dtype=np.float32), np.asarray(goal, dtype=np.float32)
    res = mod.rrtc(a, b, env, settings, rng)
    t_solve = time.perf_counter() - t0
    if not res.solved:
        return None, f"VAMP's RRTConnect found no path in {res.iterations} iterations", t_solve, 0.0
    t1 = time.perf_counter()
    path = res.path
    if simplify:
        path = mod.simplify(path, env, vamp.SimplifySettings(), rng).path
    pts = np.array(path.numpy(), dtype=float)
    pts[0], pts[-1] = start, goal  # VAMP works in float32
    why = coal_check(scene, pts, hand_q, step)
    t_simp = time.perf_counter() - t1
    if why is not None:
        return None, f"VAMP's path fails our Coal check: {why}", t_solve, t_simp
    return pts, f"VAMP: {len(pts)} waypoints", t_solve, t_simp
