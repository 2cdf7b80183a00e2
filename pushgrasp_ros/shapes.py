"""The object shapes (one typed shape, :data:`Shape`: an upright :class:`Cylinder` or :class:`Box`) for the
scene, the objects, the collision checks, the catalog and the mechanics; and point sets of Coal's
primitives, the convex hulls that the swept-volume checks and the planar hands are built from."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import ClassVar

import coal
import numpy as np


def geometry_points(geom: coal.CollisionGeometry, n: int = 16) -> np.ndarray:
    """Points whose convex hull contains the primitive, in its own frame [m, 3]."""
    if isinstance(geom, (coal.Cylinder, coal.Capsule)):
        r = geom.radius / math.cos(math.pi / n)  # circumscribed polygon
        h = geom.halfLength + (geom.radius if isinstance(geom, coal.Capsule) else 0.0)  # a capsule's caps
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        ring = np.stack([r * np.cos(t), r * np.sin(t)], 1)
        return np.concatenate([np.column_stack([ring, np.full(n, -h)]), np.column_stack([ring, np.full(n, h)])])
    if isinstance(geom, coal.Sphere):
        # Octahedron-and-cube points scaled to circumscribe the sphere.
        r = geom.radius * math.sqrt(3.0)
        cube = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float) / math.sqrt(3.0)
        return r * cube
    if isinstance(geom, coal.Box):
        h = geom.halfSide
        return np.array([[sx * h[0], sy * h[1], sz * h[2]] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    vertices = getattr(geom, "vertices", None)  # meshes (BVH) and convex hulls
    if callable(vertices):
        return np.asarray(vertices(), dtype=float).reshape(-1, 3)
    raise TypeError(f"no point set for {type(geom).__name__}")


def surface_points(geom: coal.CollisionGeometry, spacing: float = 0.002) -> np.ndarray:
    """Points on the primitive's surface about ``spacing`` apart, in its own frame [m, 3]; a mesh's
    vertices (its faces between them are flat)."""
    if isinstance(geom, (coal.Cylinder, coal.Capsule)):
        r, h = geom.radius, geom.halfLength
        t = np.linspace(0, 2 * math.pi, max(12, int(math.ceil(2 * math.pi * r / spacing))), endpoint=False)
        z = np.linspace(-h, h, max(2, int(math.ceil(2 * h / spacing)) + 1))
        side = np.column_stack([np.repeat(np.cos(t) * r, len(z)), np.repeat(np.sin(t) * r, len(z)), np.tile(z, len(t))])
        if isinstance(geom, coal.Capsule):
            caps = surface_points(coal.Sphere(r), spacing)
            return np.concatenate([side, caps + [0, 0, h], caps - [0, 0, h]])
        rr = np.linspace(0, r, max(2, int(math.ceil(r / spacing)) + 1))
        disk = np.column_stack([np.outer(rr, np.cos(t)).ravel(), np.outer(rr, np.sin(t)).ravel()])
        return np.concatenate([side, np.column_stack([disk, np.full(len(disk), h)]), np.column_stack([disk, np.full(len(disk), -h)])])
    if isinstance(geom, coal.Sphere):
        r = geom.radius
        n = max(6, int(math.ceil(math.pi * r / spacing)))
        lat = np.linspace(-math.pi / 2, math.pi / 2, n + 1)
        lon = np.linspace(0, 2 * math.pi, 2 * n, endpoint=False)
        la, lo = np.meshgrid(lat, lon)
        return r * np.column_stack([(np.cos(la) * np.cos(lo)).ravel(), (np.cos(la) * np.sin(lo)).ravel(), np.sin(la).ravel()])
    if isinstance(geom, coal.Box):
        h = np.asarray(geom.halfSide, dtype=float)
        axes = [np.linspace(-v, v, max(2, int(math.ceil(2 * v / spacing)) + 1)) for v in h]
        faces = []
        for i in range(3):
            j, k = [a for a in range(3) if a != i]
            A, B = np.meshgrid(axes[j], axes[k])
            for sign in (-1.0, 1.0):
                f = np.zeros((A.size, 3))
                f[:, i], f[:, j], f[:, k] = sign * h[i], A.ravel(), B.ravel()
                faces.append(f)
        return np.concatenate(faces)
    return geometry_points(geom)


def convex_hull_2d(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D ``points`` [n, 2], counter-clockwise from the point of least (x, y), [m, 2].

    Andrew's monotone chain: what scipy's ``ConvexHull`` gives in 2-D (the same vertices, maybe from
    another first one), without importing scipy.spatial (0.3 s of a plan's start-up)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]  # sorted by x, then y
    pts = pts[np.concatenate([[True], np.any(pts[1:] != pts[:-1], axis=1)])] if len(pts) else pts  # distinct
    if len(pts) < 3:
        raise ValueError(f"a convex hull needs 3 points not on one line, got {len(pts)} distinct")

    tol = 1e-12 * float(np.ptp(pts, axis=0).max()) ** 2  # a turn this small is a straight edge (as Qhull merges it)

    def chain(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and (out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0]) <= tol:
                out.pop()
            out.append(p)
        return out

    seq = pts.tolist()  # Python floats: the same doubles, without numpy's per-element cost
    lower, upper = chain(seq), chain(seq[::-1])
    hull = np.array(lower[:-1] + upper[:-1], dtype=float)
    if len(hull) < 3:
        raise ValueError("a convex hull needs 3 points not on one line: these are collinear")
    return hull


def swept_points(points: np.ndarray, move: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """``points`` [m, 3] and the same moved by ``move`` [3] (their hull is the straight sweep's
    volume: :func:`swept_hull`), with a bounding sphere (centre, radius)."""
    p = np.concatenate([points, points + np.asarray(move, dtype=float)])
    centre = p.mean(axis=0)
    radius = float(np.max(np.linalg.norm(p - centre, axis=1)))
    return p, centre, radius


def hull_of(points: np.ndarray) -> coal.ConvexBase:
    """Coal's convex hull of ``points`` [m, 3] (Qhull)."""
    verts = coal.StdVec_Vec3s()
    verts.extend(list(np.asarray(points, dtype=float)))
    return coal.Convex.convexHull(verts, False, None)


def swept_hull(points: np.ndarray, move: np.ndarray) -> tuple[coal.ConvexBase, np.ndarray, float]:
    """The volume that ``points`` [m, 3] sweep moved by ``move`` [3] in a straight line: their convex
    hull at both ends (exact for a convex body's translation), with a bounding sphere (centre, radius)."""
    p, centre, radius = swept_points(points, move)
    return hull_of(p), centre, radius


@dataclass(frozen=True)
class Cylinder:
    """An upright cylinder standing on the table (m): its axis vertical, its pose's yaw irrelevant."""

    radius: float
    height: float
    kind: ClassVar[str] = "cylinder"

    @property
    def dims(self) -> dict[str, float]:
        return {"radius": self.radius, "height": self.height}

    @property
    def extents(self) -> tuple[float, float, float]:
        """Its bounding box's sides along its own x, y, z."""
        return (2 * self.radius, 2 * self.radius, self.height)

    @property
    def planar_radius(self) -> float:
        """Radius of the smallest circle about its centre that holds its footprint."""
        return self.radius

    @property
    def turn_reach(self) -> float:
        """How far a point of it moves per radian of yaw about its centre, at most (0: turning does not move it)."""
        return 0.0

    @property
    def min_width(self) -> float:
        """Its narrowest width across, what a hand closing on it must open to at least."""
        return 2 * self.radius

    @property
    def sphere_radius(self) -> float:
        """Radius of a sphere about its centre that holds it all."""
        return math.hypot(self.radius, self.height / 2)

    def footprint_vertices(self) -> None:
        return None  # a disk

    def coal(self) -> coal.CollisionGeometry:
        return coal.Cylinder(self.radius, self.height)

    def outline(self, pose, n: int = 48) -> np.ndarray:
        """Its footprint's boundary at ``pose`` (x, y, yaw, world): [n, 2]."""
        t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
        return np.column_stack([pose[0] + self.radius * np.cos(t), pose[1] + self.radius * np.sin(t)])

    def covering_discs(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Discs that cover its footprint at each pose [n, 3]: centres [m, 2], radii [m] (one disc a pose)."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        return poses[:, :2].copy(), np.full(len(poses), self.radius)


@dataclass(frozen=True)
class Box:
    """An upright box standing on the table (m): sides ``x``, ``y`` in its own frame, ``z`` tall."""

    x: float
    y: float
    z: float
    kind: ClassVar[str] = "box"

    @property
    def dims(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "z": self.z}

    @property
    def height(self) -> float:
        return self.z

    @property
    def extents(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.z)

    @property
    def planar_radius(self) -> float:
        return 0.5 * math.hypot(self.x, self.y)

    @property
    def turn_reach(self) -> float:
        return self.planar_radius

    @property
    def min_width(self) -> float:
        return min(self.x, self.y)

    @property
    def sphere_radius(self) -> float:
        return 0.5 * math.sqrt(self.x**2 + self.y**2 + self.z**2)

    def footprint_vertices(self) -> np.ndarray:
        """Its footprint's corners in its own frame, counter-clockwise [4, 2]."""
        hx, hy = self.x / 2, self.y / 2
        return np.array([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)])

    def coal(self) -> coal.CollisionGeometry:
        return coal.Box(self.x, self.y, self.z)

    def outline(self, pose, n: int = 4) -> np.ndarray:
        c, s = math.cos(pose[2]), math.sin(pose[2])
        v = self.footprint_vertices()
        return np.column_stack([pose[0] + c * v[:, 0] - s * v[:, 1], pose[1] + s * v[:, 0] + c * v[:, 1]])

    def covering_discs(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A row of ``k = ceil(long / short)`` discs along its long side at each pose [n, 3], each of radius
        ``hypot(short / 2, long / (2 k))``: centres [n k, 2], radii [n k]."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        hx, hy = self.x / 2, self.y / 2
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


#: The object shapes: an upright prism on the table, a cylinder or a box.
Shape = Cylinder | Box
SHAPES: dict[str, type] = {"cylinder": Cylinder, "box": Box}


def shape_of(kind: str, dims) -> Shape:
    """The typed shape of ``kind`` (``cylinder``: radius, height; ``box``: x, y, z) and its ``dims``
    (a mapping, metres); ValueError naming an unknown kind, a missing or unknown dimension, or
    one that is not a positive finite length."""
    cls = SHAPES.get(kind)
    if cls is None:
        raise ValueError(f"unknown shape {kind!r}; expected one of {', '.join(SHAPES)}")
    need = [f.name for f in fields(cls)]
    d = dict(dims)
    missing, extra = [k for k in need if k not in d], [k for k in d if k not in need]
    if missing:
        raise ValueError(f"{kind} needs {', '.join(need)}; missing {', '.join(missing)}")
    if extra:
        raise ValueError(f"{kind} takes {', '.join(need)}; unknown {', '.join(map(str, extra))}")
    for k in need:
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{kind} dimension {k}={v!r} must be a positive finite length in metres")
    return cls(**{k: float(d[k]) for k in need})
