"""Looks at a still world, fused: each object's detections combined while nothing moved it.

A detector that reports an object's pose with a covariance, look after look, gives
independent errors where the object stands still (the model ``pushgrasp bench
closed-loop`` and ``pushgrasp sim`` use: the true pose plus fresh noise from the
covariance).  Then ``k`` looks at an unmoved object pin its pose down ``k`` times
better than one (the covariance divides by ``k``), and a push-grasp whose capture
region cannot hold one look's samples may hold the fused ones.

:class:`LookFusion` keeps one Gaussian per object over (x, y, yaw) and updates it
with each new look (the Kalman update of a static state).  It forgets an object:

- after :meth:`LookFusion.reset`: call it whenever the robot acted on the world;
- where a look is inconsistent with what it holds (the squared Mahalanobis distance
  of the two above :data:`GATE`, 99.9 % of a chi-square of 3 degrees of freedom):
  something else moved it;
- where a look leaves it out (the latest look is the scene), or gives it another
  shape or size.

Yaw differences are taken modulo the footprint's symmetry period (a box's pi), so
two looks of a symmetric object fuse to one of its equivalent poses.  An exact look
(a zero covariance) replaces what was held.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pushgrasp_ros.scene import Scene, SceneObject

#: The chi-square quantile (3 dof, 99.9 %) past which two looks are of an object that moved.
GATE = 16.266


def _wrap(angle: float, period: float) -> float:
    """``angle`` moved by whole periods into (-period/2, period/2]."""
    if not period > 0:
        return 0.0  # a disk: every yaw is the same pose
    return angle - period * math.floor(angle / period + 0.5)


@dataclasses.dataclass
class LookFusion:
    """The fused looks since the last :meth:`reset` (see the module)."""

    gate: float = GATE
    _held: dict[str, SceneObject] = dataclasses.field(default_factory=dict)
    looks: dict[str, int] = dataclasses.field(default_factory=dict)

    def reset(self) -> None:
        """Forget every look: the world may have changed (the robot acted on it)."""
        self._held.clear()
        self.looks.clear()

    def add(self, seen: Scene) -> Scene:
        """``seen`` with each object's pose and covariance fused with the looks held; remembered."""
        out = []
        for o in seen.objects:
            prev = self._held.get(o.id)
            fused = self._fuse(prev, o) if prev is not None and prev.spec == o.spec else None
            self.looks[o.id] = self.looks.get(o.id, 0) + 1 if fused is not None else 1
            out.append(fused if fused is not None else o)
        self._held = {o.id: o for o in out}
        self.looks = {k: v for k, v in self.looks.items() if k in self._held}
        return dataclasses.replace(seen, objects=tuple(out))

    def _fuse(self, prev: SceneObject, new: SceneObject) -> SceneObject | None:
        """The Kalman update of ``prev`` by ``new``; ``None`` where the gate says it moved."""
        p1, p2 = prev.covariance, new.covariance
        if not np.any(p2):
            return None  # an exact look: nothing to fuse it with
        if not np.any(p1):
            return prev if np.allclose(prev.pose, new.pose, atol=1e-9) else None
        x1 = np.asarray(prev.pose, dtype=float)
        v = np.asarray(new.pose, dtype=float) - x1
        v[2] = _wrap(float(v[2]), prev.spec.footprint().symmetry_period)
        s_inv = np.linalg.pinv(p1 + p2)
        if float(v @ s_inv @ v) > self.gate:
            return None
        gain = p1 @ s_inv
        x = x1 + gain @ v
        p = p1 - gain @ p1
        p = 0.5 * (p + p.T)
        w, u = np.linalg.eigh(p)  # round-off may leave a tiny negative eigenvalue
        p = (u * np.clip(w, 0.0, None)) @ u.T
        return dataclasses.replace(new, pose=(float(x[0]), float(x[1]), float(x[2])), covariance=p)
