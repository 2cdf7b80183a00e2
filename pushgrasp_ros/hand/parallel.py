"""A parallel-jaw gripper's planar hand, taken from the robot model's collision geometry.

The push-grasp mechanics see the hand as planar capsules in the hand frame
(x: the pushing direction, the palm normal; y: left, towards the left finger),
the cross-section an upright object meets while the hand pushes with its palm
normal horizontal and its fingers side by side (:class:`~pushgrasp_ros.hand.
barrett.PlanarHand`).  For a gripper described by a URDF this module builds
that cross-section from the model at the aperture asked for, nothing typed in:

1. the finger joint for the aperture is set (the mimic finger follows), and
   every collision shape of the palm and finger links is put in the tool frame;
2. each shape is projected along the tool's x axis (vertical while pushing:
   every height of the hand counts, which errs on the side of the hand being
   larger) onto the table plane, and covered by the capsule of least area whose
   segment runs along a side of the projection's smallest bounding rectangle
   (exact for boxes seen face-on: the capsule's sides are the box's);
3. the fingertip of each finger is its front-most capsule; the aperture is the
   distance between the two fingertips' centre lines, as for the BarrettHand,
   so an object of width ``w`` fits where ``aperture >= w + 2 * finger_radius``;
4. the captured polygon (where an object's centre must end for a grasp) is the
   convex hull of the two fingertip segments and their feet on the palm front:
   closing jaws move an object that ends there towards the palm, one beyond the
   fingertip line out of the hand.

Shapes of links rigid with the tool that are not part of the hand (the wrist
flange) become :attr:`PlanarHand.body`: kept clear of every sample, not pushed
with.  The tool frame itself sits on the palm surface: see
:meth:`pushgrasp_ros.robot.model.RobotModel` (``tool_frame.parent``).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pinocchio as pin

from pushgrasp_ros.hand.barrett import Capsule, PlanarHand


def geometry_vertices(geom) -> np.ndarray:
    """Points whose convex hull contains a Coal shape, in the shape's own frame [m, 3].

    Boxes: their corners; meshes (BVH) and convex hulls: their vertices;
    cylinders and capsules: a circumscribed 16-gon at each end (capsules with
    their caps' extent along the axis); spheres: a circumscribed cube.
    """
    import coal

    if isinstance(geom, coal.Box):
        h = geom.halfSide
        return np.array([[sx * h[0], sy * h[1], sz * h[2]] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    if isinstance(geom, (coal.Cylinder, coal.Capsule)):
        n = 16
        r = geom.radius / math.cos(math.pi / n)
        h = geom.halfLength + (geom.radius if isinstance(geom, coal.Capsule) else 0.0)
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        ring = np.stack([r * np.cos(t), r * np.sin(t)], 1)
        return np.concatenate([np.column_stack([ring, np.full(n, -h)]), np.column_stack([ring, np.full(n, h)])])
    if isinstance(geom, coal.Sphere):
        r = geom.radius
        return np.array([[sx * r, sy * r, sz * r] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    vertices = getattr(geom, "vertices", None)
    if callable(vertices):
        return np.asarray(vertices(), dtype=float).reshape(-1, 3)
    raise TypeError(f"no vertices for a {type(geom).__name__} collision shape")


def fit_capsule(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The covering capsule (p0 [2], p1 [2], radius) of least area of 2-D ``points`` [n, 2].

    Candidates: for each edge direction of the points' convex hull, the
    bounding rectangle along it, covered by the capsule whose segment runs
    along the rectangle's long mid-line with half its short side as radius.
    """
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=float)
    try:
        hull = pts[ConvexHull(pts).vertices]
    except Exception:  # noqa: BLE001 - degenerate (collinear) projections: use the points as they are
        hull = pts
    edges = np.roll(hull, -1, axis=0) - hull
    best = None
    for e in edges:
        n = math.hypot(*e)
        if n < 1e-12:
            continue
        for u in (e / n, np.array([-e[1], e[0]]) / n):
            v = np.array([-u[1], u[0]])
            s, t = hull @ u, hull @ v
            length, width = s.max() - s.min(), t.max() - t.min()
            if width > length:
                continue  # the other direction of the same rectangle covers it with less
            r = width / 2
            area = 2 * r * length + math.pi * r * r
            if best is None or area < best[0] - 1e-15:
                tc = (t.max() + t.min()) / 2
                best = (area, s.min() * u + tc * v, s.max() * u + tc * v, r)
    if best is None:  # a single point
        return hull[0].copy(), hull[0].copy(), 0.0
    return best[1], best[2], float(best[3])


class ParallelGripper:
    """A parallel gripper's hand model for the planner, from a :class:`RobotModel`'s geometry.

    ``robot`` provides the Pinocchio model, its collision shapes, the tool frame
    and the hand's joints (one actuated finger joint; a mimic finger follows).
    ``palm``: the link whose front face the object is pushed against;
    ``fingers``: (left, right) finger links, left towards the tool's +y.
    """

    name = "parallel"

    def __init__(self, robot, palm: str, fingers: tuple[str, str]):
        m = robot.model
        for link in (palm, *fingers):
            if not m.existFrame(link):
                raise ValueError(f"hand link {link!r} is not in {robot.urdf_path}")
        if len(robot.hand_q_idx) != 1:
            raise ValueError(f"a parallel gripper has one actuated finger joint, got {len(robot.hand_q_idx)}")
        self._robot = robot
        self.palm, self.fingers = palm, tuple(fingers)
        self._q_index = int(robot.hand_q_idx[0])
        self._q_lo = float(m.lowerPositionLimit[self._q_index])
        self._q_hi = float(m.upperPositionLimit[self._q_index])
        gm = robot.collision_model()
        tool_joint = m.frames[robot.tool_id].parentJoint
        self._parts: list[tuple[str, int, np.ndarray]] = []  # (side, geometry index, vertices in its frame)
        self._body: list[tuple[int, np.ndarray]] = []
        for i, go in enumerate(gm.geometryObjects):
            link = m.frames[go.parentFrame].name
            side = {palm: "palm", fingers[0]: "left", fingers[1]: "right"}.get(link)
            if side is not None:
                self._parts.append((side, i, geometry_vertices(go.geometry)))
            elif go.parentJoint == tool_joint:
                self._body.append((i, geometry_vertices(go.geometry)))
        for side in ("palm", "left", "right"):
            if not any(s == side for s, _, _ in self._parts):
                raise ValueError(f"the {side} hand link has no collision shapes in {robot.urdf_path}")
        self._gm = gm
        self._gd = pin.GeometryData(gm)
        self._data = m.createData()
        a_lo, a_hi = self._aperture_at(self._q_lo), self._aperture_at(self._q_hi)
        if not a_hi > a_lo:
            raise ValueError(f"the fingers of {robot.urdf_path} do not open as {robot.hand_joints[0]} grows")
        self.min_aperture, self.max_aperture = a_lo, a_hi
        mid = 0.5 * (self._q_lo + self._q_hi)
        #: The fingers move linearly with the joint (prismatic jaws): the map inverts exactly.
        self._linear = abs(self._aperture_at(mid) - 0.5 * (a_lo + a_hi)) < 1e-12
        self.finger_radius = float(min(c.radius for c in self._tips(self._capsules(self._q_hi))))

    # --- geometry at a joint value ---------------------------------------------
    def _capsules(self, q_finger: float) -> tuple[list[Capsule], list[Capsule]]:
        r = self._robot
        q = pin.neutral(r.model)
        q[self._q_index] = q_finger
        pin.framesForwardKinematics(r.model, self._data, q)
        pin.updateGeometryPlacements(r.model, self._data, self._gm, self._gd)
        X_T = self._data.oMf[r.tool_id]

        def planar(i: int, v: np.ndarray) -> np.ndarray:
            X = X_T.actInv(self._gd.oMg[i])
            p = v @ X.rotation.T + X.translation  # tool frame
            return np.column_stack([p[:, 2], p[:, 1]])  # (x_H, y_H) = (z_T, y_T)

        counts: dict[str, int] = {}
        parts = []
        for side, i, v in self._parts:
            p0, p1, rad = fit_capsule(planar(i, v))
            k = counts[side] = counts.get(side, -1) + 1
            if p0[0] > p1[0]:
                p0, p1 = p1, p0  # back to front
            parts.append(Capsule(f"{side}_{k}" if side != "palm" else f"palm_{k}", tuple(map(float, p0)), tuple(map(float, p1)), rad))
        body = []
        for k, (i, v) in enumerate(self._body):
            p0, p1, rad = fit_capsule(planar(i, v))
            body.append(Capsule(f"body_{k}", tuple(map(float, p0)), tuple(map(float, p1)), rad))
        return parts, body

    @staticmethod
    def _tips(caps: tuple[list[Capsule], list[Capsule]]) -> tuple[Capsule, Capsule]:
        parts = caps[0]

        def front(c: Capsule) -> float:
            return max(c.p0[0], c.p1[0]) + c.radius

        left = max((c for c in parts if c.name.startswith("left")), key=front)
        right = max((c for c in parts if c.name.startswith("right")), key=front)
        return left, right

    def _aperture_at(self, q_finger: float) -> float:
        left, right = self._tips(self._capsules(q_finger))
        return min(left.p0[1], left.p1[1]) - max(right.p0[1], right.p1[1])

    # --- the hand interface ------------------------------------------------------
    def check_aperture(self, aperture: float) -> None:
        lo, hi = self.min_aperture, self.max_aperture
        if not math.isfinite(aperture) or not lo - 1e-12 <= aperture <= hi + 1e-12:
            raise ValueError(
                f"aperture {aperture!r} m is outside the gripper's range [{lo:.4f}, {hi:.4f}] m "
                f"(fingertip centre lines; the jaws' gap is {2 * self.finger_radius:.4f} m less)"
            )

    def joint_value(self, aperture: float) -> float:
        """The finger joint's value (m or rad) that opens the fingertips to ``aperture``."""
        self.check_aperture(aperture)
        a = min(max(aperture, self.min_aperture), self.max_aperture)
        f = (a - self.min_aperture) / (self.max_aperture - self.min_aperture)
        if self._linear:
            return self._q_lo + f * (self._q_hi - self._q_lo)
        from scipy.optimize import brentq

        return float(brentq(lambda q: self._aperture_at(q) - a, self._q_lo, self._q_hi, xtol=1e-13))

    def joint_positions(self, aperture: float | None) -> np.ndarray:
        """The hand joint [1] for an aperture (m); ``None``: closed (the joint's lower limit)."""
        return np.array([self._q_lo if aperture is None else self.joint_value(aperture)])

    def aperture_from_joints(self, hand_q) -> float:
        q = float(np.asarray(hand_q, dtype=float).reshape(-1)[0])
        if self._linear:
            return self.min_aperture + (q - self._q_lo) / (self._q_hi - self._q_lo) * (self.max_aperture - self.min_aperture)
        return self._aperture_at(q)

    def finger_joints(self, aperture: float) -> dict[str, float]:
        return {self._robot.hand_joints[0]: self.joint_value(aperture)}

    @functools.lru_cache(maxsize=64)  # noqa: B019 - one gripper per robot model, apertures from a short list
    def planar(self, aperture: float) -> PlanarHand:
        parts, body = self._capsules(self.joint_value(aperture))
        left, right = self._tips((parts, body))
        palm_front = max(max(c.p0[0], c.p1[0]) + c.radius for c in parts if c.name.startswith("palm"))
        corners = [np.array(p) for c in (left, right) for p in (c.p0, c.p1)]
        for c in (left, right):
            rear = min((c.p0, c.p1), key=lambda p: p[0])
            corners.append(np.array([palm_front, rear[1]]))
        from scipy.spatial import ConvexHull

        pts = np.array(corners)
        polygon = pts[ConvexHull(pts).vertices]  # CCW in 2-D
        return PlanarHand(aperture=float(aperture), capsules=tuple(parts), captured_polygon=polygon, geometry=self, body=tuple(body))

    def to_json(self) -> dict:
        """What the capture regions depend on: the capsules at both ends of the range."""

        def caps(a: float) -> list:
            return [[round(v, 9) for v in (*c.p0, *c.p1, c.radius)] for c in self.planar(a).capsules]

        return {
            "type": "parallel",
            "palm": self.palm,
            "fingers": list(self.fingers),
            "apertures": [round(self.min_aperture, 9), round(self.max_aperture, 9)],
            "capsules_closed": caps(self.min_aperture),
            "capsules_open": caps(self.max_aperture),
        }
