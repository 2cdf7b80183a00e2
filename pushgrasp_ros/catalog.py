"""Catalog of known objects (``config/objects.yaml``) and matching detections to it.

A perception node reports an object's dimensions with millimetres of noise
from frame to frame; every such variant would be a new capture-region cache
key.  A detection that matches a catalog entry plans with the entry's
dimensions instead, whose regions are precomputed:

1. by id: the detection's id (or the id less an instance suffix such as
   ``_2``, ``-2`` or ``#2``) is the entry's name or one of its aliases, the
   shape agrees and every dimension is within :data:`ID_MATCH_BOUND` (2 cm:
   a classifier's label is trusted over a noisy size, not over a different
   object);
2. by shape and dimensions: every dimension within ``tolerance`` (default
   5 mm) of the entry's; for a box the footprint may also be reported with
   x and y swapped, which is the same box turned by 90 degrees (the matched
   pose's yaw is turned accordingly).  The closest entry wins.

Anything else is planned as detected (its regions are computed on first use).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

from pushgrasp_ros.config import CONFIG_DIR, ConfigError, read_yaml_mapping
from pushgrasp_ros.objects import DEFAULT_OBJECTS, SHAPE_KEYS, ObjectSpec, parse_object_spec

DEFAULT_CATALOG = CONFIG_DIR / "objects.yaml"
DEFAULT_TOLERANCE = 0.005  # m
ID_MATCH_BOUND = 0.02  # m

_SUFFIX = re.compile(r"^(.*?)(?:[_\-#.: ]?\d+)$")


@dataclass(frozen=True)
class CatalogEntry:
    name: str
    spec: ObjectSpec
    aliases: tuple[str, ...]
    source: str


@dataclass(frozen=True)
class Match:
    """A catalog match: the entry, how it matched, the largest dimension difference (m), yaw added (rad)."""

    entry: CatalogEntry
    how: str  # "id" | "dimensions"
    difference: float
    yaw_offset: float

    def describe(self, oid: str) -> str:
        turn = ", x and y swapped" if self.yaw_offset else ""
        return f"{oid!r} matched catalog entry {self.entry.name!r} by {self.how} (dimensions differ by {self.difference * 1000:.1f} mm{turn})"


class Catalog:
    def __init__(self, entries: list[CatalogEntry], tolerance: float = DEFAULT_TOLERANCE):
        if not (math.isfinite(tolerance) and 0 <= tolerance <= 0.05):
            raise ValueError(f"catalog tolerance must be in [0, 0.05] m, got {tolerance!r}")
        self.entries = tuple(entries)
        self.tolerance = float(tolerance)
        self._names: dict[str, CatalogEntry] = {}
        for e in self.entries:
            for n in (e.name, *e.aliases):
                key = n.lower()
                if key in self._names:
                    raise ValueError(f"catalog name {n!r} is used twice ({self._names[key].name}, {e.name})")
                self._names[key] = e

    def with_tolerance(self, tolerance: float) -> Catalog:
        return Catalog(list(self.entries), tolerance)

    def by_name(self, name: str) -> CatalogEntry | None:
        key = name.strip().lower()
        if key in self._names:
            return self._names[key]
        m = _SUFFIX.match(key)
        return self._names.get(m.group(1)) if m and m.group(1) else None

    def match(self, oid: str, spec: ObjectSpec) -> Match | None:
        """The entry a detection ``oid`` of ``spec`` stands for, or ``None``."""
        named = self.by_name(oid)
        if named is not None and named.spec.shape == spec.shape:
            diff, yaw = _difference(named.spec, spec)
            if diff <= max(ID_MATCH_BOUND, self.tolerance):
                return Match(named, "id", diff, yaw)
        best: Match | None = None
        for e in self.entries:
            if e.spec.shape != spec.shape:
                continue
            diff, yaw = _difference(e.spec, spec)
            if diff <= self.tolerance + 1e-12 and (best is None or diff < best.difference):
                best = Match(e, "dimensions", diff, yaw)
        return best


def _difference(entry: ObjectSpec, spec: ObjectSpec) -> tuple[float, float]:
    """Largest dimension difference (m), with the yaw offset that gives it (boxes may be turned by 90 deg)."""
    a, b = entry.dim, spec.dim
    straight = max(abs(a[k] - b[k]) for k in a)
    if entry.shape != "box":
        return straight, 0.0
    turned = max(abs(a["x"] - b["y"]), abs(a["y"] - b["x"]), abs(a["z"] - b["z"]))
    return (turned, math.pi / 2) if turned < straight else (straight, 0.0)


def load_catalog(path: str | Path | None = None, tolerance: float = DEFAULT_TOLERANCE) -> Catalog:
    """Read a catalog file; ConfigError naming the entry and key on any problem."""
    path = Path(path) if path else DEFAULT_CATALOG
    doc = read_yaml_mapping(path)
    unknown = set(doc) - {"objects"}
    if unknown:
        raise ConfigError(f"{path}: unknown section(s) {', '.join(sorted(map(str, unknown)))}; allowed: objects")
    objs = doc.get("objects") or {}
    if not isinstance(objs, dict):
        raise ConfigError(f"{path}: 'objects' must be a mapping of name to entry")
    entries = []
    for name, e in objs.items():
        where = f"{path}: objects.{name}"
        if not isinstance(e, dict):
            raise ConfigError(f"{where} must be a mapping")
        extra = set(e) - {"shape", "dims", "aliases", "source"}
        if extra:
            raise ConfigError(f"{where}: unknown key(s) {', '.join(sorted(extra))}; allowed: aliases, dims, shape, source")
        for key in ("shape", "dims", "source"):
            if key not in e:
                raise ConfigError(f"{where}: missing '{key}'")
        shape, dims = e["shape"], e["dims"]
        if shape not in SHAPE_KEYS:
            raise ConfigError(f"{where}: shape must be one of {', '.join(sorted(SHAPE_KEYS))}, got {shape!r}")
        if not isinstance(dims, dict):
            raise ConfigError(f"{where}: dims must be a mapping")
        try:
            order = SHAPE_KEYS[shape]
            spec = ObjectSpec(shape, tuple(sorted(((str(k), float(v)) for k, v in dims.items()), key=lambda kv: order.index(kv[0]) if kv[0] in order else 9)))
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{where}: {exc}") from None
        aliases = e.get("aliases") or []
        if not isinstance(aliases, list) or not all(isinstance(a, str) and a for a in aliases):
            raise ConfigError(f"{where}: aliases must be a list of names")
        entries.append(CatalogEntry(str(name), spec, tuple(aliases), str(e["source"])))
    try:
        return Catalog(entries, tolerance)
    except ValueError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def object_by_name(text: str) -> ObjectSpec:
    """An object spec (``cylinder:radius=R,height=H``, ``box:x=X,y=Y,z=Z``, ``bottle``, ``box``), or the
    name of a catalog entry (``cracker_box``); ValueError naming both kinds where it is neither."""
    if ":" not in text and text not in DEFAULT_OBJECTS:
        entry = load_catalog().by_name(text)
        if entry is None:
            names = ", ".join(e.name for e in load_catalog().entries)
            raise ValueError(f"object {text!r} is neither a spec ('cylinder:radius=R,height=H', 'box:x=X,y=Y,z=Z') nor a catalog entry ({names})")
        return entry.spec
    return parse_object_spec(text)


def snap_scene(scene, catalog: Catalog | None, goal: str | None = None, known=()):
    """The scene with every object that matches the catalog given the entry's dimensions: (scene, notes).

    ``known``: object specs whose regions are at hand; the ``goal``, if it
    matches no entry, takes the dimensions of the closest one of its shape
    within the catalog's tolerance.
    """
    if catalog is None:
        return scene, []
    objects, notes = [], []
    for o in scene.objects:
        spec = o.spec
        m = catalog.match(o.id, spec)
        if m is None and o.id == goal:
            near = [(d, y, k) for k in known if k.shape == spec.shape for d, y in [_difference(k, spec)] if d <= catalog.tolerance + 1e-12]
            if near:
                d, yaw, k = min(near, key=lambda t: t[0])
                m = Match(CatalogEntry(f"seen {k.spec_string()}", k, (), "an earlier request"), "dimensions", d, yaw)
        if m is None:
            objects.append(o)
            continue
        pose = (o.pose[0], o.pose[1], o.pose[2] + m.yaw_offset)
        objects.append(replace(o, dims=m.entry.spec.dim, pose=pose))
        if m.difference > 0 or m.yaw_offset:
            notes.append(m.describe(o.id))
    return replace(scene, objects=tuple(objects)), notes
