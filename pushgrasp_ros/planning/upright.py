"""The capture regions the planner uses: less the lines whose push tips the object over.

:class:`UprightRegions` takes each region as the store has it (computed by the
planar mechanics, which keep every object upright) and leaves out the lines
along which the hand first meets the object high enough to tip it over on a
table of friction up to ``support_friction``
(:meth:`~pushgrasp_ros.capture.region.CaptureRegion.without_toppling`,
:mod:`pushgrasp_ros.mechanics.topple`).  Each answer, and the note on what was
left out, is kept per region object, bounded as the store bounds its own
regions.
"""

from __future__ import annotations

import threading

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.capture.store import RegionStore
from pushgrasp_ros.objects import ObjectSpec


class UprightRegions:
    """Regions less their toppling lines for one robot's hand, and what they lost, once per region."""

    def __init__(self, robot, store: RegionStore):
        self.robot, self.store = robot, store
        self._cache: dict = {}
        self._lock = threading.Lock()

    def of(self, aperture: float, region: CaptureRegion, mu: float) -> CaptureRegion:
        """``region`` less the lines whose first contact with the hand tips its object over on a table of
        friction up to ``mu``."""
        key = (id(region), mu)
        hit = self._cache.get(key)
        if hit is not None and hit[0] is region:
            return hit[1]
        out = region.without_toppling(self.robot.pusher_parts(aperture), mu)
        self._remember(key, (region, out))
        return out

    def note(self, obj: ObjectSpec, regions: list[tuple[float, CaptureRegion]], mu: float) -> str | None:
        """What toppling took from ``obj``'s ``regions`` (the planner's, with their apertures), or None."""
        key = ("note", tuple(id(r) for _, r in regions), mu)
        hit = self._cache.get(key)
        if hit is not None and all(a is b for a, b in zip(hit[0], (r for _, r in regions), strict=True)):
            return hit[1]
        aps = [a for a, _ in regions]
        raw = self.store.regions(obj, aps, None) if aps else {}
        lost = sum(int(raw[a].valid.sum() - r.valid.sum()) for a, r in regions)
        note = None
        if lost:
            note = f"{lost} of {sum(int(raw[a].valid.sum()) for a in aps)} capturing lines left out: " + self.tipping(obj, [raw[a] for a in aps], mu, " along them")
        self._remember(key, ([r for _, r in regions], note))
        return note

    def tipping(self, obj: ObjectSpec, raw: list[CaptureRegion], mu: float, along: str = "") -> str:
        """Where the hand first meets ``obj`` on the lines of ``raw`` (regions as computed) that tip it, in words."""
        h = np.concatenate([r.contact_heights(self.robot.pusher_parts(r.aperture))[r.toppling(self.robot.pusher_parts(r.aperture), mu)] for r in raw])
        lo, hi = (float(h.min()), float(h.max())) if h.size else (0.0, 0.0)
        span = lambda a, b: f"{a:.3f}" if abs(a - b) < 5e-4 else f"{a:.3f}-{b:.3f}"  # noqa: E731
        return (
            f"the hand meets it first {span(lo, hi)} m above the table{along}, and on a table of friction up to "
            f"support_friction {mu:g} a push that high tips over an object narrower than {span(2 * mu * lo, 2 * mu * hi)} m "
            f"(it is {obj.solid.min_width:.3f} m)"
        )

    def _remember(self, key, value) -> None:
        with self._lock:
            self._cache[key] = value
            while len(self._cache) > 2 * self.store.max_regions:
                self._cache.pop(next(iter(self._cache)))
