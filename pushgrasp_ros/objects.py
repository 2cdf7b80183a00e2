"""Objects the planner pushes: specs, parsing and planar footprints.

An object is an upright prism standing on the table: a cylinder (footprint a
disk) or a rectangular box (footprint a rectangle).  The mechanics accept any
convex polygon footprint through :class:`Footprint`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from pushgrasp_ros.hand.barrett import points_in_convex_polygon
from pushgrasp_ros.shapes import SHAPES, Shape, shape_of

#: Default objects, from HERB's set (shared/notes/robot-facts.md).
DEFAULT_OBJECTS = {
    "bottle": "cylinder:radius=0.034,height=0.177",
    "box": "box:x=0.093,y=0.097,z=0.141",
}

SHAPE_KEYS = {kind: tuple(f.name for f in fields(cls)) for kind, cls in SHAPES.items()}


@dataclass(frozen=True)
class Footprint:
    """The object's contact with the table, in the object frame (metres).

    ``kind`` is ``"disk"`` (``radius``) or ``"polygon"`` (``vertices`` CCW
    around the origin, the object's centre, which is also taken as its centre
    of friction).
    """

    kind: str
    radius: float = 0.0
    vertices: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        if self.kind == "disk":
            if not (math.isfinite(self.radius) and self.radius > 0):
                raise ValueError(f"disk radius must be positive and finite, got {self.radius!r}")
        elif self.kind == "polygon":
            v = np.asarray(self.vertices, dtype=float)
            if v.ndim != 2 or v.shape[0] < 3 or v.shape[1] != 2 or not np.all(np.isfinite(v)):
                raise ValueError("polygon footprint needs at least 3 finite (x, y) vertices")
            e = np.roll(v, -1, axis=0) - v
            e2 = np.roll(e, -1, axis=0)
            cross = e[:, 0] * e2[:, 1] - e[:, 1] * e2[:, 0]
            if np.any(cross <= 0):
                raise ValueError("polygon footprint must be strictly convex and counter-clockwise")
        else:
            raise ValueError(f"unknown footprint kind {self.kind!r}")

    @property
    def is_round(self) -> bool:
        return self.kind == "disk"

    @property
    def vertex_array(self) -> np.ndarray:
        return np.asarray(self.vertices, dtype=float)

    @property
    def bounding_radius(self) -> float:
        """Largest distance from the centre to a footprint point (m)."""
        if self.is_round:
            return self.radius
        return float(np.max(np.hypot(*self.vertex_array.T)))

    @property
    def symmetry_period(self) -> float:
        """Smallest rotation (rad) mapping the footprint onto itself; 0 for a disk."""
        if self.is_round:
            return 0.0
        v = self.vertex_array
        n = len(v)
        for k in range(1, n):
            if n % k:
                continue
            ang = 2 * math.pi * k / n
            # Rotating by the k-step angle must map the vertex set to itself.
            c, s = math.cos(ang), math.sin(ang)
            rot = v @ np.array([[c, s], [-s, c]])
            if np.allclose(rot, np.roll(v, -k, axis=0), atol=1e-9):
                return ang
        return 2 * math.pi

    def contains(self, pts: np.ndarray) -> np.ndarray:
        """Mask of points [n, 2] (object frame) inside the footprint."""
        if self.is_round:
            return np.hypot(pts[:, 0], pts[:, 1]) <= self.radius + 1e-12
        return points_in_convex_polygon(pts, self.vertex_array)

    def to_json(self) -> dict:
        if self.is_round:
            return {"kind": "disk", "radius": self.radius}
        return {"kind": "polygon", "vertices": [list(map(float, p)) for p in self.vertices]}


@dataclass(frozen=True)
class ObjectSpec:
    """An upright object: ``shape`` with its ``dims`` (metres)."""

    shape: str
    dims: tuple[tuple[str, float], ...]

    def __post_init__(self) -> None:
        if self.shape not in SHAPE_KEYS:
            raise ValueError(f"unknown object shape {self.shape!r}; expected one of {sorted(SHAPE_KEYS)}")
        d = dict(self.dims)
        need = SHAPE_KEYS[self.shape]
        missing = [k for k in need if k not in d]
        extra = [k for k in d if k not in need]
        if missing:
            raise ValueError(f"{self.shape} needs {', '.join(need)}; missing {', '.join(missing)}")
        if extra:
            raise ValueError(f"{self.shape} takes {', '.join(need)}; unknown {', '.join(extra)}")
        for k, v in d.items():
            if not math.isfinite(v) or v <= 0:
                raise ValueError(f"{self.shape} dimension {k}={v!r} must be a positive finite length in metres")

    @property
    def dim(self) -> dict[str, float]:
        return dict(self.dims)

    @property
    def solid(self) -> Shape:
        """The typed shape (:mod:`pushgrasp_ros.shapes`)."""
        return shape_of(self.shape, self.dim)

    @property
    def height(self) -> float:
        return self.solid.height

    def footprint(self) -> Footprint:
        solid = self.solid
        corners = solid.footprint_vertices()
        if corners is None:
            return Footprint("disk", radius=solid.planar_radius)
        return Footprint("polygon", vertices=tuple(tuple(map(float, p)) for p in corners))

    def spec_string(self) -> str:
        return f"{self.shape}:" + ",".join(f"{k}={v:g}" for k, v in self.dims)

    def to_json(self) -> dict:
        return {"shape": self.shape, "dims": self.dim}


def parse_object_spec(text: str) -> ObjectSpec:
    """Parse ``cylinder:radius=R,height=H`` or ``box:x=X,y=Y,z=Z`` (metres).

    The names ``bottle`` and ``box`` stand for HERB's juice bottle and
    Pop-Tarts box.  Raises ``ValueError`` naming what is wrong.
    """
    text = text.strip()
    if text in DEFAULT_OBJECTS:
        text = DEFAULT_OBJECTS[text]
    shape, sep, rest = text.partition(":")
    if not sep:
        raise ValueError(
            f"object spec {text!r} must look like 'cylinder:radius=0.034,height=0.177' or 'box:x=0.093,y=0.097,z=0.141'"
        )
    dims: list[tuple[str, float]] = []
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, value = item.partition("=")
        if not eq:
            raise ValueError(f"object spec item {item!r} must be key=value")
        try:
            val = float(value)
        except ValueError:
            raise ValueError(f"object spec value for {key!r} is not a number: {value!r}") from None
        if any(k == key.strip() for k, _ in dims):
            raise ValueError(f"object spec gives {key!r} twice")
        dims.append((key.strip(), val))
    order = SHAPE_KEYS.get(shape.strip())
    if order is not None:
        dims.sort(key=lambda kv: order.index(kv[0]) if kv[0] in order else len(order))
    return ObjectSpec(shape.strip(), tuple(dims))
