"""Scene files: the input of the offline planner, the benchmark and the `check` command.

Schema (YAML; world frame, z up, metres, radians)::

    table: {height: 0.74, size: [1.2, 0.8], center: [0.6, 0.0]}
    robot: {base: [x, y, z, yaw], start_joints: [7 values]}   # optional
    objects:
      - id: bottle
        shape: cylinder                  # cylinder | box
        dims: {radius: 0.034, height: 0.177}   # box: {x: , y: , z: }
        pose: [x, y, yaw]
        sigma: [0.02, 0.02, 0.175]       # std dev of x, y, yaw; or
        # covariance: 3x3 over (x, y, yaw)
    goal: bottle
    samples: 50                          # optional

Unknown keys, missing fields, NaN, negative sizes and a covariance that is
not symmetric positive semi-definite are errors naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml

from pushgrasp_ros.config import load_yaml
from pushgrasp_ros.objects import SHAPE_KEYS, ObjectSpec
from pushgrasp_ros.robot.collision import Obstacle, overlaps
from pushgrasp_ros.robot.config import RobotConfig, TableConfig
from pushgrasp_ros.shapes import Shape, shape_of

#: The smallest standard deviations (x, y in m, yaw in rad) of a moved object's pose: what the
#: mechanics leave out (the fingers' settling, the servos' tracking) is never taken as certain.
#: A moved object's samples spread this much about the poses predicted for it, and its
#: distribution's covariance has this floor (:class:`~pushgrasp_ros.planning.actions.PoseDistribution`).
PARTICLE_SPREAD = (0.005, 0.005, 0.05)


class SceneError(ValueError):
    """A scene that does not match the schema; the message names the field."""


@dataclass(frozen=True)
class Limits:
    """Bounds on a scene's size: each keeps a request's time and memory bounded.

    max_objects: objects per scene (detection set).
    min_dim, max_dim: every dimension (m).
    max_samples: pose samples per object.
    max_sigma_xy: largest standard deviation of a position (m), along any direction.
    max_sigma_yaw: largest standard deviation of the yaw (rad).
    """

    max_objects: int = 64
    min_dim: float = 0.005
    max_dim: float = 2.0
    max_samples: int = 500
    max_sigma_xy: float = 1.0
    max_sigma_yaw: float = 2 * math.pi

    def __post_init__(self) -> None:
        if not (self.max_objects >= 1 and self.max_samples >= 1 and 0 < self.min_dim <= self.max_dim and self.max_sigma_xy > 0 and self.max_sigma_yaw > 0):
            raise ValueError(f"inconsistent scene limits: {self}")


@dataclass(frozen=True)
class SceneObject:
    id: str
    shape: str
    dims: dict
    pose: tuple[float, float, float]
    covariance: np.ndarray  # [3, 3] over (x, y, yaw)
    #: Where a move predicted the object ends (the samples of its distribution afterwards, [k, 3]):
    #: its later samples are drawn from them, each spread by :data:`PARTICLE_SPREAD`, not from the
    #: Gaussian of ``covariance``. A push's ends are not Gaussian: the two frictions of a sweep leave a
    #: turned box in two clusters 10 cm apart, whose Gaussian (4.7 cm across) fills the goal's way.
    particles: np.ndarray | None = field(default=None, compare=False, repr=False)

    def obstacle(self) -> Obstacle:
        return Obstacle(self.id, self.shape, dict(self.dims), self.pose)

    @property
    def solid(self) -> Shape:
        """The typed shape (:mod:`pushgrasp_ros.shapes`)."""
        return shape_of(self.shape, self.dims)

    @property
    def spec(self) -> ObjectSpec:
        """The object's shape and size (what capture regions and the catalog are keyed by)."""
        return ObjectSpec(self.shape, tuple(self.solid.dims.items()))

    def sample_poses(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` pose samples [n, 3]; the mean pose alone when the covariance is zero; where a move
        predicted the object's poses (:attr:`particles`), each a random one of them spread by
        :data:`PARTICLE_SPREAD`."""
        if self.particles is not None:
            p = np.asarray(self.particles, dtype=float).reshape(-1, 3)
            return p[rng.integers(len(p), size=n)] + rng.normal(size=(n, 3)) * np.asarray(PARTICLE_SPREAD)
        if not np.any(self.covariance):
            return np.repeat(np.asarray(self.pose, dtype=float)[None], n, 0)
        return rng.multivariate_normal(np.asarray(self.pose, dtype=float), self.covariance, size=n, method="eigh")


def possible_samples(scene: Scene, oid: str, n: int, rng: np.random.Generator, redraw: np.random.Generator, rounds: int = 10, deadline=None) -> np.ndarray:
    """``n`` pose samples [n, 3] of object ``oid``, none inside an object whose pose is exact.

    Two solids cannot stand in one place: where an object's pose is known, a sample of
    another that interpenetrates it is not a pose that object may be in.  The samples
    are the object's Gaussian conditioned on that (rejection sampling): the draws from
    ``rng`` are kept where they are possible and the rest drawn again from ``redraw``
    (so a scene where nothing overlaps gets exactly ``rng``'s draws).  After ``rounds``
    redraws the samples still impossible are kept as drawn.  Where more than half of the
    first draws are impossible (the object's mean stands in a known object: the detections
    contradict each other), they are all kept as drawn: conditioning would only redraw.
    ``deadline``: checked every round (:class:`~pushgrasp_ros.deadline.Deadline`).
    """
    o = scene.object(oid)
    out = o.sample_poses(n, rng)
    known = [k.obstacle() for k in scene.objects if k.id != oid and not np.any(k.covariance)]
    if not known or not np.any(o.covariance):
        return out

    def impossible(poses: np.ndarray) -> np.ndarray:
        bad = np.zeros(len(poses), dtype=bool)
        for k in known:
            bad |= overlaps(k, o.obstacle(), poses, scene.table.height)
        return bad

    bad = impossible(out)
    if bad.mean() > 0.5:
        return out
    for _ in range(rounds):
        if not bad.any():
            break
        if deadline is not None:
            deadline.check(f"drawing the pose samples of {oid!r}")
        idx = np.flatnonzero(bad)
        new = o.sample_poses(len(idx), redraw)
        out[idx] = new
        bad[idx] = impossible(new)
    return out


def possible_truth(scene: Scene, rng: np.random.Generator, tries: int = 200) -> dict[str, np.ndarray]:
    """One draw of every object's true pose from its covariance, no two objects interpenetrating
    (joint rejection sampling: the whole draw again while any pair overlaps; the last draw after ``tries``)."""
    for _ in range(tries):
        poses = {o.id: o.sample_poses(1, rng)[0] for o in scene.objects}
        objs = list(scene.objects)
        clash = any(
            overlaps(replace(a, pose=tuple(poses[a.id])).obstacle(), b.obstacle(), poses[b.id][None], scene.table.height)[0]
            for i, a in enumerate(objs) for b in objs[i + 1:]
        )  # fmt: skip
        if not clash:
            return poses
    return poses


@dataclass(frozen=True)
class Scene:
    table: TableConfig
    base: tuple[float, float, float, float] | None
    start_joints: tuple[float, ...] | None
    objects: tuple[SceneObject, ...]
    goal: str | None
    samples: int | None

    def object(self, oid: str) -> SceneObject:
        for o in self.objects:
            if o.id == oid:
                return o
        raise SceneError(f"unknown object id {oid!r}; the scene has: {', '.join(o.id for o in self.objects) or 'none'}")

    def robot_config(self, base: RobotConfig | None = None) -> RobotConfig:
        """The robot config with this scene's table, base and start joints applied."""
        cfg = base or RobotConfig()
        kw: dict = {"table": self.table}
        if self.base is not None:
            kw["base"] = self.base
        if self.start_joints is not None:
            kw["home_joints"] = self.start_joints
        return replace(cfg, **kw)


def _keys(where: str, d, allowed: set[str], required: set[str] = frozenset()) -> dict:
    if not isinstance(d, dict):
        raise SceneError(f"{where} must be a mapping, got {type(d).__name__}")
    unknown = set(d) - allowed
    if unknown:
        raise SceneError(f"{where}: unknown key(s) {', '.join(sorted(map(str, unknown)))}; allowed: {', '.join(sorted(allowed))}")
    missing = required - set(d)
    if missing:
        raise SceneError(f"{where}: missing {', '.join(sorted(missing))}")
    return d


def _numbers(where: str, v, n: int | None = None) -> list[float]:
    if not isinstance(v, list | tuple):
        raise SceneError(f"{where} must be a list of numbers, got {v!r}")
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise SceneError(f"{where} must hold numbers, got {x!r}")
        if not math.isfinite(x):
            raise SceneError(f"{where} has a non-finite value ({x!r})")
        out.append(float(x))
    if n is not None and len(out) != n:
        raise SceneError(f"{where} must have {n} values, got {len(out)}")
    return out


def _positive(where: str, v) -> float:
    (x,) = _numbers(where, [v])
    if x <= 0:
        raise SceneError(f"{where} must be positive, got {x}")
    return x


def parse_scene(doc, where: str = "scene", limits: Limits | None = None) -> Scene:
    """Validate a scene document (the parsed YAML) into a :class:`Scene`.

    Besides the schema, ``limits`` bound its size (:class:`Limits`), and every
    object must stand at least partly on the table.
    """
    limits = limits or Limits()
    _keys(where, doc, {"table", "robot", "objects", "goal", "samples"}, {"objects"})
    t = _keys(f"{where}: table", doc.get("table", {}), {"height", "size", "center", "thickness"})
    try:
        table = TableConfig(
            height=_numbers(f"{where}: table.height", [t.get("height", TableConfig.height)])[0],
            size=tuple(_numbers(f"{where}: table.size", list(t.get("size", TableConfig.size)), 2)),
            center=tuple(_numbers(f"{where}: table.center", list(t.get("center", TableConfig.center)), 2)),
            thickness=_positive(f"{where}: table.thickness", t.get("thickness", TableConfig.thickness)),
        )
    except ValueError as exc:
        raise SceneError(f"{where}: {exc}") from None
    r = _keys(f"{where}: robot", doc.get("robot", {}) or {}, {"base", "start_joints"})
    base = tuple(_numbers(f"{where}: robot.base", r["base"], 4)) if "base" in r else None
    start = tuple(_numbers(f"{where}: robot.start_joints", r["start_joints"])) if "start_joints" in r else None  # the planner checks the count against its arm
    objs = doc["objects"]
    if not isinstance(objs, list):
        raise SceneError(f"{where}: objects must be a list")
    if len(objs) > limits.max_objects:
        raise SceneError(f"{where}: {len(objs)} objects, more than the limit of {limits.max_objects}")
    objects = []
    for i, o in enumerate(objs):
        w = f"{where}: objects[{i}]"
        _keys(w, o, {"id", "shape", "dims", "pose", "sigma", "covariance"}, {"id", "shape", "dims", "pose"})
        oid = o["id"]
        if not isinstance(oid, str) or not oid:
            raise SceneError(f"{w}.id must be a non-empty string")
        w = f"{where}: object {oid!r}"
        shape = o["shape"]
        need = set(SHAPE_KEYS[shape]) if isinstance(shape, str) and shape in SHAPE_KEYS else None
        if need is None:
            raise SceneError(f"{w}: shape must be cylinder or box, got {shape!r}")
        dims = _keys(f"{w}.dims", o["dims"], need, need)
        dims = {k: _positive(f"{w}.dims.{k}", v) for k, v in dims.items()}
        for k, v in dims.items():
            if not limits.min_dim <= v <= limits.max_dim:
                raise SceneError(f"{w}.dims.{k} = {v:g} m is outside [{limits.min_dim:g}, {limits.max_dim:g}] m")
        pose = tuple(_numbers(f"{w}.pose", o["pose"], 3))
        _check_on_table(w, shape, dims, pose, table)
        if "sigma" in o and "covariance" in o:
            raise SceneError(f"{w}: give sigma or covariance, not both")
        if "covariance" in o:
            rows = o["covariance"]
            if not isinstance(rows, list) or len(rows) != 3:
                raise SceneError(f"{w}.covariance must be a 3x3 list of lists over (x, y, yaw)")
            cov = np.array([_numbers(f"{w}.covariance row {k}", row, 3) for k, row in enumerate(rows)])
            check_covariance(cov, f"{w}.covariance")
        else:
            sig = _numbers(f"{w}.sigma", o.get("sigma", [0.0, 0.0, 0.0]), 3)
            if any(s < 0 for s in sig):
                raise SceneError(f"{w}.sigma must be non-negative, got {sig}")
            cov = np.diag(np.square(sig))
        _check_spread(w, cov, limits)
        objects.append(SceneObject(oid, shape, dims, pose, cov))
    ids = [o.id for o in objects]
    dup = {x for x in ids if ids.count(x) > 1}
    if dup:
        raise SceneError(f"{where}: duplicate object id(s) {', '.join(sorted(dup))}")
    goal = doc.get("goal")
    if goal is not None and goal not in ids:
        raise SceneError(f"{where}: goal {goal!r} is not an object id ({', '.join(ids)})")
    samples = doc.get("samples")
    if samples is not None and (isinstance(samples, bool) or not isinstance(samples, int) or samples < 1):
        raise SceneError(f"{where}: samples must be a positive integer, got {samples!r}")
    if samples is not None and samples > limits.max_samples:
        raise SceneError(f"{where}: samples = {samples} is more than the limit of {limits.max_samples} per object")
    return Scene(table, base, start, tuple(objects), goal, samples)


def _check_on_table(where: str, shape: str, dims: dict, pose, table: TableConfig) -> None:
    """The object's footprint must overlap the table top (an object entirely off it is not on the table)."""
    r = shape_of(shape, dims).planar_radius
    cx, cy = table.center
    hx, hy = table.size[0] / 2, table.size[1] / 2
    dx = max(abs(pose[0] - cx) - hx, 0.0)
    dy = max(abs(pose[1] - cy) - hy, 0.0)
    if math.hypot(dx, dy) >= r:
        raise SceneError(
            f"{where} at ({pose[0]:g}, {pose[1]:g}) is off the table (x in [{cx - hx:g}, {cx + hx:g}], y in [{cy - hy:g}, {cy + hy:g}] m)"
        )


def _check_spread(where: str, cov: np.ndarray, limits: Limits) -> None:
    w = np.linalg.eigvalsh(cov[:2, :2])
    if w.max() > limits.max_sigma_xy**2:
        raise SceneError(f"{where}: position standard deviation {math.sqrt(w.max()):.3g} m is more than the limit of {limits.max_sigma_xy:g} m")
    if cov[2, 2] > limits.max_sigma_yaw**2:
        raise SceneError(f"{where}: yaw standard deviation {math.sqrt(cov[2, 2]):.3g} rad is more than the limit of {limits.max_sigma_yaw:.3g} rad")


def check_covariance(cov: np.ndarray, where: str) -> None:
    """Raise unless ``cov`` is a finite, symmetric, positive semi-definite 3x3 matrix."""
    if cov.shape != (3, 3) or not np.all(np.isfinite(cov)):
        raise SceneError(f"{where} must be a finite 3x3 matrix")
    if not np.allclose(cov, cov.T, atol=1e-12, rtol=1e-9):
        raise SceneError(f"{where} is not symmetric")
    w = np.linalg.eigvalsh(cov)
    if w.min() < -1e-12 * max(1.0, abs(w).max()):
        raise SceneError(f"{where} is not positive semi-definite (smallest eigenvalue {w.min():.3g})")


def load_scene(path: str | Path) -> Scene:
    path = Path(path)
    try:
        doc = load_yaml(path.read_text())
    except OSError as exc:
        raise SceneError(f"cannot read scene {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise SceneError(f"scene {path} is not valid YAML: {exc}") from None
    return parse_scene(doc, str(path))
