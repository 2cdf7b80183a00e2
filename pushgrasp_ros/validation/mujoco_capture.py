"""Check capture regions against an independent physics engine (MuJoCo).

Like the paper's 150 robot trials (Fig. 5): object poses are sampled inside
and outside the predicted region, the same planar hand pushes each one the
predicted minimum distance (or, outside the region, far enough to reach the
palm), and the object counts as captured by the same criterion as the model
(its centre inside the hand polygon at the end of the push).  An object
that falls over has left the planar model's domain (it slides, it does not
tip): such pushes are counted as ``tipped``, apart from false positives, with
the static reason when there is one (support half-width below
``mu_s x push height``).

The MuJoCo scene
----------------
- a table plane with friction ``mu_s`` against the object's support;
- the hand: each planar capsule becomes a horizontal 3-D capsule at the
  pushing height on one kinematic (mocap) body moved at a slow constant
  speed, so the cross-section the object meets is the planar hand; a hand
  that knows its parts' true sections (:attr:`PlanarHand.outlines`: a
  parallel gripper's boxes and meshes, which its capsules trace with rounded
  corners) pushes with those instead, as 2 cm tall convex prisms, so the
  check is against the real shape, not the model's;
- the object: a free body whose side (cylinder or box) touches only the hand,
  standing on small support spheres ("feet") that carry all of its weight.
  Where the feet sit sets the pressure distribution: ``rim`` (on the
  periphery), ``uniform`` (spread over the footprint) or ``centre``
  (on a ring at half the radius: the most rotational case; on a small box,
  e.g. the juice box, it tips over when pushed at the pushing height);
- hand-object friction ``mu_c`` is set per contact pair, independent of the
  table's.  Elliptic friction cones with ``impratio`` 10 keep sticking
  contacts from creeping.
"""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.capture.region import CaptureRegion
from pushgrasp_ros.hand.barrett import PlanarHand, points_in_convex_polygon
from pushgrasp_ros.mechanics.contacts import HandContactModel
from pushgrasp_ros.objects import ObjectSpec
from pushgrasp_ros.shapes import Cylinder

PRESSURES = ("rim", "uniform", "centre")


@dataclass(frozen=True)
class ValidationOptions:
    """Options of a validation run.

    trials: pushes per (pressure, mu_c) combination; half are sampled inside
        the predicted region, half outside.
    pressures: support pressure distributions to simulate.
    mu_values: finger-object friction values (default: 0.1, 0.3 and the
        region's bound); each must not exceed the bound the region assumes.
    mu_s: object-table friction.
    speed: hand speed (m/s); slow enough to be quasi-static.
    push_height: height of the hand's capsules above the table (m).
    x_range, y_range: sampling window of object positions in the hand frame (m).
    """

    trials: int = 100
    pressures: tuple[str, ...] = PRESSURES
    mu_values: tuple[float, ...] | None = None
    mu_s: float = 0.4
    speed: float = 0.05
    push_height: float = 0.02
    x_range: tuple[float, float] = (0.0, 0.45)
    y_range: tuple[float, float] = (-0.2, 0.2)
    seed: int = 0
    workers: int | None = None

    def __post_init__(self) -> None:
        if self.trials < 2:
            raise ValueError(f"trials must be at least 2, got {self.trials}")
        for p in self.pressures:
            if p not in PRESSURES:
                raise ValueError(f"unknown pressure distribution {p!r}; expected some of {', '.join(PRESSURES)}")
        if self.mu_values is not None:
            for m in self.mu_values:
                if not (math.isfinite(m) and m >= 0):
                    raise ValueError(f"mu value {m!r} must be a non-negative number")
        if not (0 < self.speed <= 0.5):
            raise ValueError(f"speed must be in (0, 0.5] m/s, got {self.speed}")


def _feet(obj: ObjectSpec, pressure: str) -> np.ndarray:
    """Support points [n, 2] in the object frame for a pressure distribution."""
    fp = obj.footprint()
    inset = 0.006
    if fp.is_round:
        R = fp.radius - inset
        if pressure == "rim":
            t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
            return R * np.stack([np.cos(t), np.sin(t)], 1)
        if pressure == "centre":
            t = np.linspace(0, 2 * np.pi, 6, endpoint=False)
            return 0.5 * R * np.stack([np.cos(t), np.sin(t)], 1)
        pts = [np.zeros(2)]
        for rad, n in ((0.45 * R, 6), (0.9 * R, 12)):
            t = np.linspace(0, 2 * np.pi, n, endpoint=False)
            pts.extend(rad * np.stack([np.cos(t), np.sin(t)], 1))
        return np.array(pts)
    d = obj.dim
    hx, hy = d["x"] / 2 - inset, d["y"] / 2 - inset
    if pressure == "rim":
        return np.array([[sx * hx, sy * hy] for sx in (-1, 1) for sy in (-1, 1)] + [[0, hy], [0, -hy], [hx, 0], [-hx, 0]])
    if pressure == "centre":
        return 0.5 * np.array([[sx * hx, sy * hy] for sx in (-1, 1) for sy in (-1, 1)])
    g = np.linspace(-1, 1, 3)
    return np.array([[a * hx, b * hy] for a in g for b in g])


def support_half_width(obj: ObjectSpec, pressure: str) -> float:
    """Smallest distance (m) from the object's centre to the edge of its support polygon (the feet).

    A push at height ``h`` with table friction ``mu_s`` tips the object over
    when ``mu_s * h`` exceeds it (the friction at the feet and the push form a
    couple that the weight must balance): outside what the planar model
    describes.
    """
    from scipy.spatial import ConvexHull

    feet = _feet(obj, pressure)
    hull = ConvexHull(feet)
    # Hull facets: n . x + offset <= 0 inside; the centre's distance to each is -offset.
    return float(np.min(-hull.equations[:, 2]))


def build_mjcf(obj: ObjectSpec, hand: PlanarHand, pressure: str, mu_c: float, opts: ValidationOptions) -> str:
    """MJCF text of the validation scene."""
    foot_r = 0.004
    lift = 0.002  # the side geom floats this far above the table: only feet touch it
    h = obj.height
    z0 = foot_r * 2 + lift
    solid = obj.solid
    if isinstance(solid, Cylinder):
        side = f'<geom name="side" type="cylinder" size="{solid.radius} {h / 2}" pos="0 0 {z0 + h / 2}" contype="0" conaffinity="0" rgba="0.9 0.5 0.1 1"/>'
    else:
        side = f'<geom name="side" type="box" size="{solid.x / 2} {solid.y / 2} {h / 2}" pos="0 0 {z0 + h / 2}" contype="0" conaffinity="0" rgba="0.2 0.5 0.9 1"/>'
    feet = _feet(obj, pressure)
    foot_geoms = "\n".join(
        f'<geom name="foot{i}" type="sphere" size="{foot_r}" pos="{p[0]} {p[1]} {foot_r}" contype="0" conaffinity="0" mass="0"/>' for i, p in enumerate(feet)
    )
    zc = opts.push_height
    caps, meshes, names = [], [], []
    for k, ring in enumerate(hand.outlines):
        verts = " ".join(f"{x} {y} {z}" for z in (zc - 0.01, zc + 0.01) for x, y in ring)
        meshes.append(f'<mesh name="m_part{k}" vertex="{verts}"/>')
        caps.append(f'<geom name="part{k}" type="mesh" mesh="m_part{k}" contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/>')
        names.append(f"part{k}")
    for cap in () if hand.outlines else hand.capsules:
        names.append(cap.name)
        (x0, y0), (x1, y1) = cap.p0, cap.p1
        if math.hypot(x1 - x0, y1 - y0) < 1e-6:
            x1 += 1e-4
        caps.append(f'<geom name="{cap.name}" type="capsule" fromto="{x0} {y0} {zc} {x1} {y1} {zc}" size="{cap.radius}" contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/>')
    pairs = [f'<pair geom1="{n}" geom2="side" friction="{mu_c} {mu_c} 0.001 0.0001 0.0001" condim="3"/>' for n in names]
    pairs += [f'<pair geom1="foot{i}" geom2="table" friction="{opts.mu_s} {opts.mu_s} 0.001 0.0001 0.0001" condim="3"/>' for i in range(len(feet))]
    mass = 0.3
    r_in = obj.footprint().bounding_radius
    return f"""
<mujoco model="pushgrasp_validation">
  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>
  <asset>{"".join(meshes)}</asset>
  <worldbody>
    <geom name="table" type="plane" size="3 3 0.1" contype="0" conaffinity="0"/>
    <body name="hand" mocap="true" pos="0 0 0">
      {"".join(caps)}
    </body>
    <body name="object" pos="0 0 0">
      <freejoint name="object"/>
      <inertial pos="0 0 {z0 + 0.02}" mass="{mass}" diaginertia="{mass * r_in**2 / 2} {mass * r_in**2 / 2} {mass * r_in**2 / 2}"/>
      {side}
      {foot_geoms}
    </body>
  </worldbody>
  <contact>
    {"".join(pairs)}
  </contact>
</mujoco>
"""


class MujocoPushScene:
    """One compiled scene: run pushes from object poses in the hand frame."""

    def __init__(self, obj: ObjectSpec, hand: PlanarHand, pressure: str, mu_c: float, opts: ValidationOptions):
        import mujoco

        self.mj = mujoco
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(obj, hand, pressure, mu_c, opts))
        self.data = mujoco.MjData(self.model)
        self.hand = hand
        self.opts = opts

    def push(self, pose: np.ndarray, distance: float) -> tuple[np.ndarray, bool]:
        """Push ``distance`` m from object pose (x, y, theta) in the hand frame.

        Returns the final object pose in the hand frame and whether the object
        stayed upright.
        """
        m, d = self.model, self.data
        self.mj.mj_resetData(m, d)
        x, y, th = map(float, pose)
        d.qpos[:3] = [x, y, 0.0]
        d.qpos[3:7] = [math.cos(th / 2), 0.0, 0.0, math.sin(th / 2)]
        d.mocap_pos[0] = [0.0, 0.0, 0.0]
        self.mj.mj_forward(m, d)
        # Let the object settle on its feet before the push.
        for _ in range(50):
            self.mj.mj_step(m, d)
        dt = m.opt.timestep
        steps = int(math.ceil(distance / (self.opts.speed * dt)))
        for i in range(steps):
            d.mocap_pos[0, 0] = min(distance, (i + 1) * self.opts.speed * dt)
            self.mj.mj_step(m, d)
        for _ in range(100):  # hand stopped: let the object come to rest
            self.mj.mj_step(m, d)
        q = d.qpos[3:7]
        yaw = math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))
        # Upright: the object's z axis stays within 15 deg of vertical.
        tilt_cos = 1 - 2 * (q[1] ** 2 + q[2] ** 2)
        final = np.array([d.qpos[0] - distance, d.qpos[1], yaw])
        return final, tilt_cos > math.cos(math.radians(15))

    def captured(self, pose: np.ndarray, distance: float) -> bool:
        final, upright = self.push(pose, distance)
        return bool(upright and points_in_convex_polygon(final[None, :2], self.hand.captured_polygon)[0])


def sample_poses(region: CaptureRegion, opts: ValidationOptions, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Poses [trials, 3] (half predicted capturable) and their predicted d (NaN: not)."""
    hand = region.planar_hand
    fp = region.object.footprint()
    contact = HandContactModel(*hand.segments(), fp)
    want_in = opts.trials // 2
    want_out = opts.trials - want_in
    # Outside samples near the region are the informative ones: keep the
    # lateral window within 3 cm of the widest capturable line.
    y_cap = float(np.max(np.abs(region.ys[region.valid.any(axis=0)]), initial=0.0)) + 0.03
    y_lo, y_hi = max(opts.y_range[0], -y_cap), min(opts.y_range[1], y_cap)
    inside, outside = [], []
    for _ in range(10000):
        if len(inside) >= want_in and len(outside) >= want_out:
            break
        batch = np.stack(
            [
                rng.uniform(*opts.x_range, 256),
                rng.uniform(y_lo, y_hi, 256),
                np.zeros(256) if fp.is_round else rng.uniform(-math.pi, math.pi, 256),
            ],
            1,
        )
        d = region.min_push_distance(batch)
        for p, dd in zip(batch, d, strict=True):
            if contact.min_gap(p) < 0.003:
                continue  # starts touching or overlapping the hand
            if np.isfinite(dd) and len(inside) < want_in:
                inside.append((p, dd))
            elif not np.isfinite(dd) and len(outside) < want_out:
                outside.append((p, dd))
    allp = inside + outside
    return np.array([p for p, _ in allp]), np.array([dd for _, dd in allp])


def _run_combo(args) -> dict:
    region, opts, pressure, mu, poses, pred_d = args
    scene = MujocoPushScene(region.object, region.planar_hand, pressure, mu, opts)
    predicted = np.isfinite(pred_d)
    captured = np.zeros(len(poses), dtype=bool)
    upright = np.zeros(len(poses), dtype=bool)
    for i, (p, dd) in enumerate(zip(poses, pred_d, strict=True)):
        # Outside the region: push far enough to bring anything to the palm.
        dist = dd if np.isfinite(dd) else min(region.dmax, p[0] + 0.3)
        final, upright[i] = scene.push(p, max(dist, 1e-3))
        captured[i] = upright[i] and points_in_convex_polygon(final[None, :2], scene.hand.captured_polygon)[0]
    # A false positive: predicted captured, and the object slid (upright) but did not end in
    # the hand.  An object that fell over left the planar model's domain (it assumes sliding,
    # not tipping): counted apart, as tipped.
    fp = int(np.sum(predicted & upright & ~captured))
    tipped = int(np.sum(~upright))
    n_mj = int(captured.sum())
    return {
        "pressure": pressure,
        "mu_c": mu,
        "trials": len(poses),
        "predicted_captured": int(predicted.sum()),
        "mujoco_captured": n_mj,
        "false_positives": fp,
        "false_positive_poses": poses[predicted & upright & ~captured].tolist(),
        "tipped": tipped,
        "tipped_predicted": int(np.sum(predicted & ~upright)),
        "support_half_width": support_half_width(region.object, pressure),
        "tips_statically": bool(opts.mu_s * opts.push_height >= support_half_width(region.object, pressure)),
        "coverage": float(np.sum(predicted & captured) / n_mj) if n_mj else None,
        "captured": captured.tolist(),
    }


def validate(region: CaptureRegion, opts: ValidationOptions) -> dict:
    """Run every (pressure, mu_c) combination on one shared set of poses."""
    if not region.valid.any():
        raise ValueError(
            f"the capture region of {region.object.spec_string()} at aperture {region.aperture} m is empty: "
            "no push ends with the object inside the hand (the hand is too open to hold it)"
        )
    mus = opts.mu_values or tuple(sorted({0.1, 0.3, region.mu_c}))
    for m in mus:
        if m > region.mu_c + 1e-12:
            raise ValueError(f"mu value {m} exceeds the friction bound {region.mu_c} the region was computed for")
    rng = np.random.default_rng(opts.seed)
    poses, pred_d = sample_poses(region, opts, rng)
    tasks = [(region, opts, p, m, poses, pred_d) for p in opts.pressures for m in mus]
    workers = opts.workers or min(len(tasks), 8)
    if workers <= 1:
        combos = [_run_combo(t) for t in tasks]
    else:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            combos = list(ex.map(_run_combo, tasks))
    total_fp = sum(c["false_positives"] for c in combos)
    total_tipped = sum(c["tipped"] for c in combos)
    covs = [c["coverage"] for c in combos if c["coverage"] is not None]
    return {
        "object": region.object.to_json(),
        "aperture": region.aperture,
        "model_mu_c": region.mu_c,
        "model_c": region.c,
        "trials_per_combination": len(poses),
        "false_positives": total_fp,
        "tipped": total_tipped,
        "coverage_mean": float(np.mean(covs)) if covs else None,
        "coverage_min": float(np.min(covs)) if covs else None,
        "combinations": combos,
        "poses": poses.tolist(),
        "predicted_distance": [None if not np.isfinite(v) else float(v) for v in pred_d],
    }


def _plan_trials(args) -> list[bool]:
    obj, aperture, hand_geometry, trials, opts = args
    from pushgrasp_ros.hand.barrett import planar_hand

    hand = planar_hand(aperture, hand_geometry)
    contact = HandContactModel(*hand.segments(), obj.footprint())
    scenes: dict[tuple[str, float], MujocoPushScene] = {}
    out = []
    for pose, distance, pressure, mu in trials:
        if contact.min_gap(np.asarray(pose)) < 0.0:
            out.append(False)  # the true object overlaps the hand's start pose
            continue
        key = (pressure, round(mu, 3))
        if key not in scenes:
            scenes[key] = MujocoPushScene(obj, hand, pressure, mu, opts)
        out.append(scenes[key].captured(np.asarray(pose), max(distance, 1e-3)))
    return out


def validate_plan(plan, goal, obj: ObjectSpec, hand_geometry, mu_max: float, trials: int, seed: int = 0, workers: int | None = None) -> dict:
    """Execute a plan's push in MuJoCo on ``trials`` true goal poses.

    True poses are drawn from the goal's pose distribution with their own
    seed (independent of the planner's samples); each trial draws a pressure
    distribution and a finger friction in [0.1, mu_max].  Only the goal and
    the hand are simulated: the question is whether the push captures it.
    The hand starts where the approach's last straight line does (``lead_in``
    behind the push start, along the push) and moves through it and the
    whole push: a goal the approach already touches is pushed from there.
    """
    rng = np.random.default_rng(seed + 7_777_777)
    true = goal.sample_poses(trials, rng)
    p = plan.push
    v = np.array(p.direction)
    ph = np.array([-v[1], v[0]])
    h0 = np.array(p.hand_start[:2])
    rel = true[:, :2] - h0
    yaw_v = math.atan2(v[1], v[0])
    lead_in = float(getattr(p, "lead_in", 0.0))
    poses = np.column_stack([rel @ v + lead_in, rel @ ph, true[:, 2] - yaw_v])
    pressures = rng.choice(PRESSURES, trials)
    mus = rng.uniform(0.1, mu_max, trials)
    opts = ValidationOptions(trials=max(2, trials))
    items = [(poses[i].tolist(), p.distance + lead_in, str(pressures[i]), float(mus[i])) for i in range(trials)]
    workers = workers or 2
    chunks = [items[i::workers] for i in range(workers)]
    with ProcessPoolExecutor(max_workers=workers) as ex:
        parts = list(ex.map(_plan_trials, [(obj, p.aperture, hand_geometry, c, opts) for c in chunks]))
    captured = np.zeros(trials, dtype=bool)
    for w, part in enumerate(parts):
        captured[w::workers] = part
    return {
        "trials": trials,
        "captured": int(captured.sum()),
        "executed_capture_rate": float(captured.mean()),
        "capture_estimate": plan.capture_estimate,
        "push": {"distance": p.distance, "lead_in": lead_in, "aperture": p.aperture, "direction": list(p.direction)},
        "failures_hand_frame": (poses[~captured] - [lead_in, 0.0, 0.0]).round(4).tolist(),  # hand frame at the push start
    }
