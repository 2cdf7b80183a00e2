"""BarrettHand BH8-280 geometry: the one source of truth for hand numbers.

Every other module (the planar pushing model, the capture regions, and later
the URDF/IK code) takes its hand dimensions from :class:`BarrettHandGeometry`.

Frames
------
Tool frame ``T``: origin at the palm centre on the palm surface, ``z`` along
the palm normal (out of the palm), ``y`` towards finger F3.  The planar hand
frame ``H`` used by the mechanics is the projection of the hand onto the
table plane while it pushes with the palm normal horizontal:
``x_H = z_T`` (the pushing direction) and ``y_H = y_T`` (left, towards F3).

Projection: during a push the palm normal and the F3 <-> F1/F2 axis are
horizontal, so F1 and F2 (which sit +-0.025 m apart along ``x_T``, i.e.
vertically) project onto the same planar finger.  The planar hand therefore
has a left finger (F3), a right finger (F1 and F2 stacked) and the palm.  This
is the cross-section an upright object (bottle, box) meets over its height.

Finger kinematics (spread = 0): a finger's proximal link leaves its base at
the palm's edge, and at a proximal angle ``q2 = 0`` lies in the palm plane
pointing radially outward; ``q2`` rotates it towards the palm normal.  The
distal link carries a fixed bend ``distal_bend`` and is coupled to the
proximal joint, ``q3 = coupling * q2``.  In the finger's plane, with
``phi`` the angle from "radially outward" towards the palm normal::

    knuckle = base + L1 (sin q2, cos q2)            # (x_H, |y_H|)
    tip     = knuckle + l2 (sin phi, cos phi),  phi = q2 + distal_bend + q3

Aperture: ``a`` is the lateral distance between the two fingertip points
(the ends of the distal links' centre segments).  It decreases monotonically
with ``q2`` on ``[0, q2_max_aperture]`` and is inverted numerically.

With these numbers the hand opens to about 0.31 m at ``q2 = 0``, about 0.17 m
at 45 deg and closes near 90 deg, matching the published apertures (0.30-0.33
m, 0.16-0.18 m, about 0.03 m).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from pushgrasp_ros.hand import bracketed_root


@dataclass(frozen=True)
class Capsule:
    """A planar capsule: the set of points within ``radius`` of segment p0-p1.

    Coordinates are metres in the planar hand frame (x: pushing direction,
    y: left).
    """

    name: str
    p0: tuple[float, float]
    p1: tuple[float, float]
    radius: float

    def to_json(self) -> dict:
        return {
            "name": self.name,
            "p0": [float(self.p0[0]), float(self.p0[1])],
            "p1": [float(self.p1[0]), float(self.p1[1])],
            "radius": float(self.radius),
        }


@dataclass(frozen=True)
class BarrettHandGeometry:
    """Published BarrettHand BH8-280 dimensions (metres, radians).

    Sources: ``shared/notes/robot-facts.md`` (Barrett BH8-280 datasheet,
    HERB/OpenRAVE models).  Where sources disagree the chosen value is named.
    """

    #: Palm diameter 0.089 m (BH8-280 datasheet); the palm is a disk seen
    #: edge-on in the planar model.
    palm_diameter: float = 0.089
    #: Planar thickness given to the palm's front face (modelling choice).
    palm_radius: float = 0.005
    #: Palm surface above the mounting face, 0.079-0.080 m; 0.0795 chosen.
    palm_height: float = 0.0795
    #: Finger proximal joints: 0.0754 m above the mounting face (datasheet).
    finger_joint_height: float = 0.0754
    #: Proximal joints 0.05 m radially out from the palm centre (F3) / spread
    #: axes (F1, F2); at spread 0 all three sit 0.05 m from the centre line.
    finger_base_offset: float = 0.05
    #: F1/F2 spread axes at x_T = +-0.025 m (datasheet).
    spread_axis_offset: float = 0.025
    #: Proximal link, joint to joint: 0.070 m.
    proximal_length: float = 0.070
    #: Distal link, joint to tip: 0.05-0.059 m; 0.055 m chosen.
    distal_length: float = 0.055
    #: Finger cross-section about 0.02 x 0.02 m; tip capsule radius
    #: 0.010-0.0115 m, 0.010 chosen (a round finger of 0.02 m diameter).
    finger_radius: float = 0.010
    #: Fixed distal bend at zero: sources give 40, 42, 45, 50 deg; 45 chosen
    #: (with it the apertures at 0 and 45 deg match the published 0.30-0.33
    #: and 0.16-0.18 m).
    distal_bend: float = math.radians(45.0)
    #: Distal joint coupled at about 1/3 of the proximal angle.
    coupling: float = 1.0 / 3.0
    #: Proximal range 0..2.443 rad (140 deg); distal 0..0.838 rad (48 deg).
    proximal_max: float = 2.443
    distal_max: float = 0.838
    #: Spread range 0..pi (F1, F2 together).
    spread_max: float = math.pi
    #: Upper end of the proximal angle used for push-grasp apertures: beyond
    #: it the fingertips cross the centre line.
    q2_max_aperture: float = field(default=math.radians(90.0))
    #: The WAM's wrist behind the hand's mounting face (m), and the radius of the palm
    #: body and wrist seen from above while pushing: the clearance-only capsule behind the palm.
    wrist_length: float = 0.06
    body_radius: float = 0.047
    #: How far inside the captured polygon a push must leave the object's centre (m): the robot
    #: file's ``grasp.capture_margin`` (:class:`~pushgrasp_ros.robot.config.GraspMargins`); a
    #: region's cache key holds it apart from the geometry.
    capture_margin: float = 0.010
    #: How much further than a region's minimum every push goes (m): ``grasp.settle_push``.
    settle_push: float = 0.0

    name = "barrett"

    def to_json(self) -> dict:
        return {k: float(v) for k, v in asdict(self).items() if k not in ("wrist_length", "body_radius", "capture_margin", "settle_push")}

    # --- the hand interface (see :class:`pushgrasp_ros.hand.parallel.ParallelGripper`) --------
    def planar(self, aperture: float) -> PlanarHand:
        """The planar hand at ``aperture`` (m)."""
        return planar_hand(aperture, self)

    def check_aperture(self, aperture: float) -> None:
        """ValueError naming the hand's range unless ``aperture`` (m) is within it."""
        self.q2_from_aperture(aperture)

    def joint_positions(self, aperture: float | None) -> np.ndarray:
        """Spread and the proximal angles of F1, F2, F3 [4] for an aperture (m); ``None``: all zero."""
        if aperture is None:
            return np.zeros(4)
        q2 = self.q2_from_aperture(aperture)
        return np.array([0.0, q2, q2, q2])

    def aperture_from_joints(self, hand_q) -> float:
        """The aperture (m) of a hand state [4] (spread 0: the first proximal angle)."""
        return self.aperture_from_q2(float(hand_q[1]))

    #: Where in the hand state [4] the fingers' closing joints are: the proximal angles of F1, F2, F3.
    finger_slots = (1, 2, 3)
    #: How far past contact (rad, proximal) the planned close goes: the trajectory's squeeze.
    squeeze = 0.1

    def closed_positions(self, hand_q) -> np.ndarray:
        """The hand state [4] with every finger closed to its joint limit, the spread as in ``hand_q``."""
        q = np.array(hand_q, dtype=float)
        q[list(self.finger_slots)] = self.proximal_max
        return q

    # --- finger kinematics in the finger plane -------------------------
    def distal_angle(self, q2: float) -> float:
        """Coupled distal joint angle for a proximal angle ``q2`` (rad)."""
        return min(self.coupling * q2, self.distal_max)

    def finger_points(self, q2: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Base, knuckle and tip centre of a finger in (x_H, |y_H|), metres.

        The tip point is the end of the distal capsule's centre segment: the
        distal link length minus the tip radius from the distal joint.
        """
        base = np.array([self.finger_joint_height - self.palm_height, self.finger_base_offset])
        knuckle = base + self.proximal_length * np.array([math.sin(q2), math.cos(q2)])
        phi = q2 + self.distal_bend + self.distal_angle(q2)
        seg = self.distal_length - self.finger_radius
        tip = knuckle + seg * np.array([math.sin(phi), math.cos(phi)])
        return base, knuckle, tip

    def aperture_from_q2(self, q2: float) -> float:
        """Aperture (m) for proximal angle ``q2`` (rad), spread 0."""
        return 2.0 * float(self.finger_points(q2)[2][1])

    @property
    def max_aperture(self) -> float:
        return self.aperture_from_q2(0.0)

    @property
    def min_aperture(self) -> float:
        return self.aperture_from_q2(self.q2_max_aperture)

    def q2_from_aperture(self, aperture: float) -> float:
        """Proximal angle (rad) that opens the hand to ``aperture`` (m).

        Raises ``ValueError`` naming the valid range if it cannot.
        """
        lo, hi = self.min_aperture, self.max_aperture
        if not math.isfinite(aperture) or not lo <= aperture <= hi:
            raise ValueError(
                f"aperture {aperture!r} m is outside the BarrettHand's range [{lo:.4f}, {hi:.4f}] m"
            )
        if aperture == hi:
            return 0.0
        return bracketed_root(lambda q: self.aperture_from_q2(q) - aperture, 0.0, self.q2_max_aperture, xtol=1e-12)

    def finger_joints(self, aperture: float) -> dict[str, float]:
        """Finger joint angles (rad) for an aperture: spread, proximal, distal."""
        q2 = self.q2_from_aperture(aperture)
        return {"spread": 0.0, "proximal": q2, "distal": self.distal_angle(q2)}


def jaw_hold_angle(pose, footprint, hold) -> float:
    """The angle (rad) a hinged jaw is open at when, closing, it first touches the object at ``pose``
    (x, y, theta, hand frame): the object's point that meets the jaw's inner face first.

    ``hold`` = (hx, hy, delta, _): the hinge and the closed inner face's offset from it; the face
    at rotation phi is n(phi).(p - h) = delta with n = (-sin phi, cos phi).  A point at distance rho
    and direction beta from the hinge meets it at phi = beta - asin(delta / rho); a disk's centre at
    phi = beta - asin((delta - r) / rho).  The face is taken as the straight line of the jaw's tip
    and closed position: a blade that bulges away from the object meets it later (at a smaller
    angle), so the angle found errs on the side of too large.
    """
    hx, hy, delta = hold[0], hold[1], hold[2]
    x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
    if footprint.is_round:
        pts, off = np.array([[x, y]]), delta - footprint.radius
    else:
        c, s = math.cos(th), math.sin(th)
        v = footprint.vertex_array
        pts, off = np.column_stack([x + c * v[:, 0] - s * v[:, 1], y + s * v[:, 0] + c * v[:, 1]]), delta
    d = pts - np.array([hx, hy])
    rho = np.hypot(d[:, 0], d[:, 1])
    beta = np.arctan2(d[:, 1], d[:, 0])
    return float(np.max(beta - np.arcsin(np.clip(off / np.maximum(rho, 1e-12), -1.0, 1.0))))


@dataclass(frozen=True)
class PlanarHand:
    """The hand's cross-section at the pushing height for one aperture.

    ``captured_polygon`` is the region an object's centre must end in for
    the push-grasp to count as a grasp: bounded by the palm, the inner sides
    of both fingers (their centre lines: no object centre can come closer to
    them than its own radius plus the finger's) and the segment joining the
    fingertips, the paper's conservative stand-in for the curve the closing
    fingers trace.  Vertices counter-clockwise, metres, hand frame.
    """

    aperture: float
    capsules: tuple[Capsule, ...]
    captured_polygon: np.ndarray  # [n_vertices, 2], CCW
    geometry: object  # the hand it came from: BarrettHandGeometry or ParallelGripper
    #: Parts behind the palm (the hand's body, the wrist) that no object reaches through the
    #: palm: kept clear of every sample at a push start, not part of the pushing mechanics.
    body: tuple[Capsule, ...] = ()
    #: The parts' true sections (convex polygons [m, 2], CCW) where the capsules only trace
    #: them (a parallel gripper's boxes and meshes); empty: the capsules are the parts.
    outlines: tuple[np.ndarray, ...] = ()
    #: How far inside ``captured_polygon`` a push must leave the object's centre (m): its hand's
    #: ``capture_margin`` (the robot file's ``grasp.capture_margin``).
    capture_margin: float = 0.010
    #: A hinged jaw's hold (:func:`jaw_hold_angle`): (hinge x, hinge y, the closed jaw face's offset
    #: from the hinge, the largest wedge angle friction holds), hand frame, m and rad; empty: none.
    hold: tuple[float, ...] = ()

    @property
    def finger_sides(self) -> np.ndarray:
        """Per capsule: +1 left finger, -1 right finger, 0 palm."""
        return np.array(
            [1 if c.name.startswith("left") else -1 if c.name.startswith("right") else 0 for c in self.capsules]
        )

    def segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Capsule data as arrays: p0 [k, 2], p1 [k, 2], radius [k]."""
        p0 = np.array([c.p0 for c in self.capsules], dtype=float)
        p1 = np.array([c.p1 for c in self.capsules], dtype=float)
        r = np.array([c.radius for c in self.capsules], dtype=float)
        return p0, p1, r

    def to_json(self) -> dict:
        return {
            "aperture": float(self.aperture),
            "frame": "hand: x = pushing direction (palm normal), y = left (towards F3), metres",
            "parts": [c.to_json() for c in self.capsules],
            "body": [c.to_json() for c in self.body],
            "captured_polygon": self.captured_polygon.tolist(),
            "finger_joints": self.geometry.finger_joints(self.aperture),
        }


def planar_hand(aperture: float, geometry=None) -> PlanarHand:
    """The planar hand for an aperture (m) of a hand (default: the BarrettHand)."""
    g = geometry or BarrettHandGeometry()
    if not isinstance(g, BarrettHandGeometry):
        return g.planar(aperture)
    q2 = g.q2_from_aperture(aperture)
    base, knuckle, tip = g.finger_points(q2)

    def mirror(p: np.ndarray, side: int) -> tuple[float, float]:
        return (float(p[0]), float(side * p[1]))

    half = g.palm_diameter / 2.0
    capsules = [
        Capsule("palm", (-g.palm_radius, -half), (-g.palm_radius, half), g.palm_radius),
    ]
    for side, name in ((1, "left"), (-1, "right")):
        capsules.append(Capsule(f"{name}_proximal", mirror(base, side), mirror(knuckle, side), g.finger_radius))
        capsules.append(Capsule(f"{name}_distal", mirror(knuckle, side), mirror(tip, side), g.finger_radius))
    polygon = np.array(
        [
            mirror(base, -1),
            mirror(knuckle, -1),
            mirror(tip, -1),
            mirror(tip, 1),
            mirror(knuckle, 1),
            mirror(base, 1),
        ]
    )
    body = (Capsule("body", (-(g.palm_height + g.wrist_length), 0.0), (-0.02, 0.0), g.body_radius),)
    return PlanarHand(aperture=float(aperture), capsules=tuple(capsules), captured_polygon=polygon, geometry=g, body=body, capture_margin=g.capture_margin)


def shrink_convex_polygon(polygon: np.ndarray, margin: float) -> np.ndarray:
    """Offset a CCW convex polygon inward by ``margin`` (m): [n, 2].

    Collinear and repeated vertices are dropped first; each edge's line moves
    inward and consecutive lines are intersected.
    """
    poly = np.asarray(polygon, dtype=float)
    keep = []
    n = len(poly)
    for i in range(n):
        a, b, c = poly[i - 1], poly[i], poly[(i + 1) % n]
        e1, e2 = b - a, c - b
        if np.hypot(*e1) < 1e-12:
            continue
        if abs(e1[0] * e2[1] - e1[1] * e2[0]) < 1e-12 and float(e1 @ e2) > 0:
            continue  # collinear: b lies inside an edge
        keep.append(b)
    poly = np.array(keep)
    if margin == 0.0:
        return poly
    n = len(poly)
    e = np.roll(poly, -1, axis=0) - poly
    u = e / np.hypot(e[:, 0], e[:, 1])[:, None]
    inward = np.stack([-u[:, 1], u[:, 0]], axis=1)
    p0 = poly + margin * inward  # a point on each moved edge line
    out = np.empty_like(poly)
    for i in range(n):
        j = i - 1  # lines of edge j (ending at vertex i) and edge i (starting there)
        # p0[j] + s u[j] = p0[i] + t u[i]
        A = np.array([u[j], -u[i]]).T
        s_t = np.linalg.solve(A, p0[i] - p0[j])
        out[i] = p0[j] + s_t[0] * u[j]
    e_out = np.roll(out, -1, axis=0) - out
    if np.any((e_out * e).sum(axis=1) <= 0):
        raise ValueError(f"margin {margin} m is too large for the hand polygon")
    return out


def points_in_convex_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Boolean mask of ``points`` [n, 2] inside (or on) a CCW convex polygon."""
    pts = np.atleast_2d(points)
    a = polygon  # [m, 2]
    b = np.roll(polygon, -1, axis=0)
    edge = b - a  # [m, 2]
    rel = pts[:, None, :] - a[None, :, :]  # [n, m, 2]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]  # [n, m]
    # Degenerate (zero-length) edges impose nothing.
    cross = np.where(np.hypot(edge[:, 0], edge[:, 1])[None, :] < 1e-12, 0.0, cross)
    return np.all(cross >= -1e-12, axis=1)
