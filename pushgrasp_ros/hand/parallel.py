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
   larger) onto the table plane: its section, a convex polygon
   (:attr:`PlanarHand.outlines`);
3. the mechanics see a section as capsules of :data:`EDGE_RADIUS` along its
   edges, moved inward by that radius: flat faces stay flat and corners are
   rounded by 0.3 mm only (one capsule around a whole fingertip box rounded its
   face into a funnel the real box is not: false positives in MuJoCo);
4. the fingertip of each finger is its front-most section; the aperture is the
   distance between the two fingertips' centre lines, as for the BarrettHand,
   so an object of width ``w`` fits where ``aperture >= w + 2 * finger_radius``
   (the fingertip's half width);
5. the captured polygon (where an object's centre must end for a grasp) runs
   from the palm front to the fingertips' front between those centre lines:
   closing jaws move an object that ends there towards the palm, one beyond the
   fingertip line out of the hand.

Shapes of links rigid with the tool that are not part of the hand (the wrist
flange) become :attr:`PlanarHand.body`: kept clear of every sample, not pushed
with (one covering capsule each, :func:`fit_capsule`).  The tool frame itself
sits on the palm surface: ``robot.tool_parent`` in the robot's file
(:meth:`pushgrasp_ros.robot.model.RobotModel._add_tool_frame`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pushgrasp_ros.hand import bracketed_root
from pushgrasp_ros.hand.barrett import Capsule, PlanarHand, shrink_convex_polygon
from pushgrasp_ros.shapes import geometry_points

#: Radius of the capsules along a hand part's section edges (m).  MuJoCo pushes against the
#: true (sharp-cornered) boxes: 2 mm gave 5 false positives in 900 pushes of the juice box at
#: aperture 0.08, 1 mm none there but 28 in 1800 of the soup can at 0.088 (a can whose centre
#: meets a fingertip's face within 1 mm of its inner edge: the rounded corner turns it in, the
#: sharp one holds it where it is), 0.3 mm none (README, "Robots").
EDGE_RADIUS = 0.0003


def edge_capsules(ring: np.ndarray, radius: float) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """Capsules (p0, p1, radius) whose union is the convex section ``ring`` [m, 2] (CCW) with corners rounded by ``radius``.

    The edges of the section moved inward by ``radius`` (:func:`shrink_convex_polygon`); a
    section too thin for that is covered by one capsule (:func:`fit_capsule`).
    """
    try:
        inner = shrink_convex_polygon(ring, radius)
    except (ValueError, np.linalg.LinAlgError):
        return [fit_capsule(ring)]
    return [(inner[i].copy(), inner[(i + 1) % len(inner)].copy(), radius) for i in range(len(inner))]


def convex_outline(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D ``points`` [n, 2], CCW [m, 2]."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=float)
    return pts[ConvexHull(pts).vertices]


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


@dataclass(frozen=True)
class GripperShapes:
    """What a robot hands its parallel gripper: its kinematics and collision shapes, never the robot itself.

    ``q_index``: the finger joint's index in the model's q; ``rebuild``: (function, args) that
    builds the same gripper again in another process (the model's data do not pickle).
    """

    model: pin.Model
    collision_model: pin.GeometryModel
    tool_id: int
    q_index: int
    joint_name: str
    source: str  # the URDF, for messages
    rebuild: tuple


def split_points(points: np.ndarray, triangles: np.ndarray | None, at: float) -> tuple[np.ndarray, np.ndarray]:
    """A shape's points [n, 3] (its own frame) behind and ahead of the plane x = ``at``, each side with
    the points where the mesh's edges (``triangles`` [t, 3] vertex indices) cross the plane, so that
    the two convex sections meet there with no gap between them."""
    x = points[:, 0]
    extra = np.zeros((0, 3))
    if triangles is not None and len(triangles):
        e = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
        a, b = points[e[:, 0]], points[e[:, 1]]
        cross = (a[:, 0] - at) * (b[:, 0] - at) < 0
        if cross.any():
            a, b = a[cross], b[cross]
            t = (at - a[:, 0]) / (b[:, 0] - a[:, 0])
            extra = a + t[:, None] * (b - a)
    back, front = points[x <= at], points[x > at]
    return np.concatenate([back, extra]), np.concatenate([front, extra])


def supporting_polygon(ring: np.ndarray, keep: int = 12, fixed: int = 8) -> np.ndarray:
    """A convex polygon of at most ``keep + fixed`` vertices that contains the convex ``ring`` [m, 2] (CCW):
    the intersection of its supporting half-planes along its ``keep`` longest edges (exact there) and
    along ``fixed`` evenly spaced directions (bounding its rounded corners).  A mesh section's hull has
    hundreds of edges; the mechanics' cost grows with every one."""
    nxt = np.roll(ring, -1, axis=0)
    e = nxt - ring
    length = np.hypot(e[:, 0], e[:, 1])
    ok = length > 1e-9
    normals = np.column_stack([e[ok, 1], -e[ok, 0]]) / length[ok, None]  # outward for CCW
    longest = normals[np.argsort(-length[ok])[:keep]]
    t = np.arange(fixed) * (2 * math.pi / fixed)
    normals = np.concatenate([longest, np.column_stack([np.cos(t), np.sin(t)])])
    ang = np.arctan2(normals[:, 1], normals[:, 0])
    normals = normals[np.argsort(ang)]
    ang = np.sort(ang)
    keep_ = np.concatenate([[True], np.diff(ang) > 1e-9])  # one half-plane per direction
    normals = normals[keep_]
    c = (ring @ normals.T).max(axis=0)
    out = []
    for i in range(len(normals)):
        j = (i + 1) % len(normals)
        A = np.array([normals[i], normals[j]])
        if abs(np.linalg.det(A)) < 1e-12:
            continue
        out.append(np.linalg.solve(A, np.array([c[i], c[j]])))
    return convex_outline(np.array(out))


def _front(section: np.ndarray, band: float = 0.01) -> np.ndarray:
    """The part of the convex ``section`` [m, 2] within ``band`` (m) of its front (largest x): its vertices there
    and where its edges cross x = front - band."""
    x0 = float(section[:, 0].max()) - band
    out = [section[section[:, 0] >= x0]]
    nxt = np.roll(section, -1, axis=0)
    for a, b in zip(section, nxt, strict=True):
        if (a[0] - x0) * (b[0] - x0) < 0:
            out.append((a + (x0 - a[0]) / (b[0] - a[0]) * (b - a))[None])
    return np.concatenate(out)


def _triangles(geom) -> np.ndarray | None:
    """A mesh's triangles [t, 3] (vertex indices); ``None`` for a primitive."""
    n = int(getattr(geom, "num_tris", 0) or 0)
    if not n:
        return None
    return np.array([[t[0], t[1], t[2]] for t in (geom.tri_indices(i) for i in range(n))], dtype=np.int64)


class ParallelGripper:
    """A two-jaw gripper's hand model for the planner, from a robot's :class:`GripperShapes`.

    ``shapes`` provides the Pinocchio model, its collision shapes, the tool frame
    and the hand's one actuated finger joint (a mimic finger follows, or the other
    jaw is fixed).  ``palm``: the link whose front face the object is pushed against;
    ``fingers``: (left, right) finger links, left towards the tool's +y.

    ``split`` (link: x in the link's frame): the shapes of such a link are cut at that
    plane into a section behind it and one ahead, each convex.  A link that is the palm and
    a finger at once (a fixed jaw of one piece with the palm, the Unitree Z1's stator) is the
    palm behind its plane and the finger ahead; a hinged jaw's hub behind the plane stays part
    of its finger.  The joint may open the jaws at either of its limits (the Z1's hinge
    opens towards its lower limit), and the aperture may follow it non-linearly (a hinge).
    """

    name = "parallel"

    def __init__(
        self, shapes: GripperShapes, palm: str, fingers: tuple[str, str], capture_margin: float = 0.010, settle_push: float = 0.0,
        split: dict | None = None, open_limit: float | None = None, hold_friction: float | None = None,
    ):  # fmt: skip
        m = shapes.model
        #: How far inside the captured polygon a push must leave the object's centre (m).
        self.capture_margin = float(capture_margin)
        #: How much further than a region's minimum every push goes (m).
        self.settle_push = float(settle_push)
        for link in (palm, *fingers):
            if not m.existFrame(link):
                raise ValueError(f"hand link {link!r} is not in {shapes.source}")
        self._shapes = shapes
        self.palm, self.fingers = palm, tuple(fingers)
        self.split = dict(split or {})
        #: A hinged jaw's finger friction that holds what it closes on (None: no hold check).
        self.hold_friction = None if hold_friction is None else float(hold_friction)
        for link in self.split:
            if link not in (palm, *fingers):
                raise ValueError(f"hand.split names {link!r}, which is neither the palm nor a finger")
        if palm in fingers and palm not in self.split:
            raise ValueError(f"the palm {palm!r} is also a finger: hand.split must say where along it the palm ends")
        self._q_index = int(shapes.q_index)
        self._q_lo = float(m.lowerPositionLimit[self._q_index])
        self._q_hi = float(m.upperPositionLimit[self._q_index])
        gm = shapes.collision_model
        tool_joint = m.frames[shapes.tool_id].parentJoint
        self._parts: list[tuple[str, int, np.ndarray]] = []  # (side, geometry index, points in its frame)
        self._body: list[tuple[int, np.ndarray]] = []
        finger_side = {fingers[0]: "left", fingers[1]: "right"}
        for i, go in enumerate(gm.geometryObjects):
            link = m.frames[go.parentFrame].name
            if link in (palm, *fingers):
                pts = geometry_points(go.geometry)
                if link in self.split:
                    # The cut is in the link's frame: the shape's points moved there first (a shape's
                    # placement is on its parent joint, the link's frame too).
                    X = m.frames[go.parentFrame].placement.actInv(go.placement)
                    tris = _triangles(go.geometry)
                    in_link = pts @ X.rotation.T + X.translation
                    back, front = split_points(in_link, tris, float(self.split[link]))
                    behind = "palm" if link == palm else finger_side[link]
                    for side, q in ((behind, back), (finger_side.get(link, "palm"), front)):
                        if len(q) >= 3:
                            self._parts.append((side, i, (q - X.translation) @ X.rotation))  # back in the shape's frame
                else:
                    self._parts.append(({palm: "palm", **finger_side}[link], i, pts))
            elif go.parentJoint == tool_joint:
                self._body.append((i, geometry_points(go.geometry)))
        for side in ("palm", "left", "right"):
            if not any(s == side for s, _, _ in self._parts):
                raise ValueError(f"the {side} hand link has no collision shapes in {shapes.source}")
        self._gm = gm
        self._gd = pin.GeometryData(gm)
        self._data = m.createData()
        if self.split:  # a hinged jaw's tip is slanted: the thinner tip's front centimetre, at both ends of the joint
            ends = [q for q in (self._q_lo, self._q_hi, open_limit) if q is not None]
            self.finger_radius = float(min(0.5 * np.ptp(_front(t)[:, 1]) for q in ends for t in self._tip_sections(q)))
        if open_limit is not None:  # the widest opening used (a hinged jaw's wedge: see the robot file)
            if not min(self._q_lo, self._q_hi) < open_limit < max(self._q_lo, self._q_hi):
                raise ValueError(f"hand.open_limit {open_limit!r} is not inside the range of {shapes.joint_name} [{self._q_lo}, {self._q_hi}]")
            # The closed end: the limit from which the aperture grows steadily to open_limit.
            grows = [q for q in (self._q_lo, self._q_hi) if np.all(np.diff([self._aperture_at(v) for v in np.linspace(q, open_limit, 9)]) > 0)]
            if len(grows) != 1:
                raise ValueError(f"hand.open_limit {open_limit!r}: the jaws do not open steadily from exactly one end of {shapes.joint_name} to it")
            self._q_lo, self._q_hi = grows[0], float(open_limit)
        a_lo, a_hi = self._aperture_at(self._q_lo), self._aperture_at(self._q_hi)
        if a_lo > a_hi:  # the jaws open towards the joint's lower limit: "lo" is then closed, "hi" open
            self._q_lo, self._q_hi = self._q_hi, self._q_lo
            a_lo, a_hi = a_hi, a_lo
        if not a_hi > a_lo:
            raise ValueError(f"the fingers of {shapes.source} do not open as {shapes.joint_name} moves")
        self.min_aperture, self.max_aperture = a_lo, a_hi
        mid = 0.5 * (self._q_lo + self._q_hi)
        #: The fingers move linearly with the joint (prismatic jaws): the map inverts exactly.
        self._linear = abs(self._aperture_at(mid) - 0.5 * (a_lo + a_hi)) < 1e-12
        if not self.split:
            self.finger_radius = float(min(0.5 * np.ptp(t[:, 1]) for t in self._tip_sections(self._q_hi)))
        self.hold = self._hold() if self.hold_friction is not None else ()

    def __reduce__(self):
        # Pinocchio's data do not pickle: a worker process builds the gripper from the robot's config.
        return self._shapes.rebuild

    # --- geometry at a joint value ---------------------------------------------
    def _capsules(self, q_finger: float, outlines: list | None = None) -> tuple[list[Capsule], list[Capsule]]:
        """The hand's capsules and the body's at a finger joint value; ``outlines``: gets each hand part's section.

        A hand part is its section's boundary: capsules of radius :data:`EDGE_RADIUS` along the
        section's edges moved inward by that radius (flat faces stay flat, corners are rounded
        by 1 mm only: a capsule around a whole box would round its face into a funnel that the
        real box is not).  Parts thinner than that are one covering capsule.
        """
        m = self._shapes.model
        q = pin.neutral(m)
        q[self._q_index] = q_finger
        pin.framesForwardKinematics(m, self._data, q)
        pin.updateGeometryPlacements(m, self._data, self._gm, self._gd)
        X_T = self._data.oMf[self._shapes.tool_id]

        def planar(i: int, v: np.ndarray) -> np.ndarray:
            X = X_T.actInv(self._gd.oMg[i])
            p = v @ X.rotation.T + X.translation  # tool frame
            return np.column_stack([p[:, 2], p[:, 1]])  # (x_H, y_H) = (z_T, y_T)

        counts: dict[str, int] = {}
        parts = []
        for side, i, v in self._parts:
            ring = convex_outline(planar(i, v))
            if self.split and len(ring) > 20:  # a mesh's section: a few edges that contain it
                ring = supporting_polygon(ring)
            k = counts[side] = counts.get(side, -1) + 1
            if outlines is not None:
                outlines.append((f"{side}_{k}", ring))
            for e, (p0, p1, rad) in enumerate(edge_capsules(ring, EDGE_RADIUS)):
                parts.append(Capsule(f"{side}_{k}_{e}", tuple(map(float, p0)), tuple(map(float, p1)), rad))
        body = []
        for k, (i, v) in enumerate(self._body):
            p0, p1, rad = fit_capsule(planar(i, v))
            body.append(Capsule(f"body_{k}", tuple(map(float, p0)), tuple(map(float, p1)), rad))
        return parts, body

    def _hold(self) -> tuple[float, float, float, float]:
        """(hinge x, hinge y, the closed moving jaw's inner face offset from the hinge, the largest wedge
        angle that ``hold_friction`` holds: 2 atan(mu)), hand frame (:attr:`PlanarHand.hold`).

        A wedge of angle phi squeezes what it holds out unless tan(phi / 2) <= mu at both faces."""
        m = self._shapes.model
        q = pin.neutral(m)
        q[self._q_index] = self._q_lo
        pin.framesForwardKinematics(m, self._data, q)
        if not self._moves(self.fingers[0]):
            raise ValueError("hand.hold_friction: the moving jaw must be the left finger (towards the tool's +y)")
        h = self._data.oMf[self._shapes.tool_id].actInv(self._data.oMi[self._finger_joint()]).translation  # the hinge in the tool frame
        hx, hy = float(h[2]), float(h[1])
        face = float(_front(self._tip_sections(self._q_lo)[0])[:, 1].min())  # the closed left jaw's inner face
        return (hx, hy, face - hy, 2.0 * math.atan(self.hold_friction))

    def _finger_joint(self) -> int:
        """The finger joint's index in the model."""
        m = self._shapes.model
        return next(j for j in range(1, m.njoints) if m.joints[j].idx_q == self._q_index)

    def split_pieces(self) -> list[tuple[str, np.ndarray]]:
        """The convex pieces the split links' shapes are cut into: (link, points [n, 3] in the link's frame)."""
        m, out = self._shapes.model, []
        for _, i, pts in self._parts:
            go = self._gm.geometryObjects[i]
            frame = m.frames[go.parentFrame]
            if frame.name in self.split:
                X = frame.placement.actInv(go.placement)
                out.append((frame.name, np.asarray(pts) @ X.rotation.T + X.translation))
        return out

    def _moves(self, link: str) -> bool:
        """Whether ``link`` moves with the finger joint."""
        m, j = self._shapes.model, self._finger_joint()
        f = m.frames[m.getFrameId(link, pin.FrameType.BODY)].parentJoint
        while f > 0:
            if f == j:
                return True
            f = m.parents[f]
        return False

    @staticmethod
    def _tips(outlines: list) -> tuple[np.ndarray, np.ndarray]:
        """The front-most section of the left and of the right finger [m, 2] each, of (name, section) pairs."""
        left = max((o for n, o in outlines if n.startswith("left")), key=lambda o: o[:, 0].max())
        right = max((o for n, o in outlines if n.startswith("right")), key=lambda o: o[:, 0].max())
        return left, right

    def _tip_sections(self, q_finger: float) -> tuple[np.ndarray, np.ndarray]:
        outlines: list = []
        self._capsules(q_finger, outlines)
        return self._tips(outlines)

    @staticmethod
    def _mid(section: np.ndarray) -> float:
        return 0.5 * float(section[:, 1].min() + section[:, 1].max())

    def _centre_lines(self, left: np.ndarray, right: np.ndarray) -> tuple[float, float]:
        """The fingertips' centre lines (y, m): a parallel jaw's tip section's middle; a split (hinged)
        jaw's inner edge at its front centimetre, less the finger radius (the middle, for a parallel tip)."""
        if not self.split:
            return self._mid(left), self._mid(right)
        r = self.finger_radius
        return float(_front(left)[:, 1].min()) + r, float(_front(right)[:, 1].max()) - r

    def _aperture_at(self, q_finger: float) -> float:
        y_left, y_right = self._centre_lines(*self._tip_sections(q_finger))
        return y_left - y_right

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
        lo, hi = sorted((self._q_lo, self._q_hi))
        return bracketed_root(lambda q: self._aperture_at(q) - a, lo, hi, xtol=1e-13)

    def joint_positions(self, aperture: float | None) -> np.ndarray:
        """The hand joint [1] for an aperture (m); ``None``: closed (the joint's limit where the jaws meet)."""
        return np.array([self._q_lo if aperture is None else self.joint_value(aperture)])

    def aperture_from_joints(self, hand_q) -> float:
        q = float(np.asarray(hand_q, dtype=float).reshape(-1)[0])
        if self._linear:
            return self.min_aperture + (q - self._q_lo) / (self._q_hi - self._q_lo) * (self.max_aperture - self.min_aperture)
        return self._aperture_at(q)

    def finger_joints(self, aperture: float) -> dict[str, float]:
        return {self._shapes.joint_name: self.joint_value(aperture)}

    #: The one joint (the other finger mimics it) that closes the gripper.
    finger_slots = (0,)
    #: How far past contact (the joint's unit, m for a prismatic finger) the planned close goes.
    squeeze = 0.005

    def closed_positions(self, hand_q) -> np.ndarray:
        """The hand state [1] closed to the joint's limit."""
        return np.array([self._q_lo])

    @functools.lru_cache(maxsize=64)  # noqa: B019 - one gripper per robot model, apertures from a short list
    def planar(self, aperture: float) -> PlanarHand:
        outlines: list = []
        parts, body = self._capsules(self.joint_value(aperture), outlines)
        left, right = self._tips(outlines)
        palm_front = max(float(o[:, 0].max()) for n, o in outlines if n.startswith("palm"))
        corners = []
        for o, y in zip((left, right), self._centre_lines(left, right), strict=True):
            # (A hinged jaw's blade reaches back past the palm's front to its hub: the polygon does not.)
            corners += [(float(o[:, 0].max()), y), (max(float(o[:, 0].min()), palm_front), y), (palm_front, y)]
        polygon = convex_outline(np.array(corners))
        return PlanarHand(
            aperture=float(aperture), capsules=tuple(parts), captured_polygon=polygon, geometry=self, body=tuple(body), outlines=tuple(o for _, o in outlines),
            capture_margin=self.capture_margin, hold=self.hold,
        )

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
            **({"hold": [round(v, 9) for v in self.hold], "split": {k: round(v, 9) for k, v in sorted(self.split.items())}} if self.hold or self.split else {}),
        }
