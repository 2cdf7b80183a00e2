"""Conversions between ROS messages and the core's types (the node's boundary)."""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point, Pose, PoseStamped, PoseWithCovariance, Vector3
from pushgrasp_msgs.msg import DetectedObject, DetectedObjectArray, PlanPushGraspResponse, PushGrasp, PushGraspAction
from std_msgs.msg import ColorRGBA, Header
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray

from pushgrasp_ros.scene import Scene, SceneError, parse_scene

XY_YAW = [0, 1, 5]  # rows/columns of (x, y, rot z) in ROS's 6x6 pose covariance


def yaw_of(q) -> float:
    n = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
    if not math.isfinite(n) or n < 1e-9:
        raise SceneError(f"orientation quaternion ({q.x}, {q.y}, {q.z}, {q.w}) is not a rotation")
    x, y, z, w = q.x / n, q.y / n, q.z / n, q.w / n
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


#: Largest |C[i][j] - C[j][i]| of a pose covariance (ROS's 6x6, row-major) still read as symmetric.
SYMMETRY_TOLERANCE = 1e-9


def check_finite_pose(pose, where: str) -> None:
    """A ``geometry_msgs/PoseWithCovariance`` whose every number is finite and whose covariance is
    symmetric (within :data:`SYMMETRY_TOLERANCE`), else a :class:`SceneError` naming the field.

    The planner reads x, y, the yaw and the (x, y, rot z) block alone, but a NaN or an
    asymmetry elsewhere says the sender is broken, and a plan on its other numbers is not to
    be trusted."""
    p, q = pose.pose.position, pose.pose.orientation
    for name, v in (("position.x", p.x), ("position.y", p.y), ("position.z", p.z), ("orientation.x", q.x), ("orientation.y", q.y), ("orientation.z", q.z), ("orientation.w", q.w)):
        if not math.isfinite(v):
            raise SceneError(f"{where}: pose.pose.{name} is non-finite ({v}); every number of a pose must be finite")
    cov = np.asarray(pose.covariance, dtype=float)
    if cov.size != 36:
        raise SceneError(f"{where}: pose.covariance has {cov.size} entries, not 36")
    bad = np.flatnonzero(~np.isfinite(cov))
    if bad.size:
        k = int(bad[0])
        raise SceneError(f"{where}: pose.covariance[{k}] (row {k // 6}, column {k % 6}) is non-finite ({cov[k]}); every entry must be finite")
    c6 = cov.reshape(6, 6)
    asym = np.abs(c6 - c6.T)
    if asym.max() > SYMMETRY_TOLERANCE:
        i, j = np.unravel_index(int(np.argmax(asym)), asym.shape)
        i, j = (int(i), int(j)) if i < j else (int(j), int(i))
        raise SceneError(
            f"{where}: pose.covariance is not symmetric: row {i}, column {j} is {c6[i, j]} but row {j}, column {i} is {c6[j, i]} "
            f"(they may differ by at most {SYMMETRY_TOLERANCE:g})"
        )


def detections3d_to_objects(msg, catalog, tolerance: float, min_score: float, default_sigma) -> tuple[DetectedObjectArray, int]:
    """A ``vision_msgs/Detection3DArray`` as our ``DetectedObjectArray`` (then :func:`detections_to_scene`).

    Per detection: the hypothesis with the highest score names the class and gives the pose
    (with its covariance); a detection whose best score is below ``min_score`` is dropped.  The
    id is ``Detection3D.id``, or ``<class_id>_<k>`` (k: 0, 1, ... in the array's order per class)
    where it is empty.  The class is looked up in ``catalog`` (a name or an alias): its shape and
    dimensions; an unknown class is a cylinder where the bounding box's x and y sizes agree
    within ``tolerance`` (diameter their mean, height z), else a box of the bounding box's size.
    A pose covariance that is all zero gets the prior ``default_sigma`` (x, y, yaw std devs).
    Returns the array and how many detections got the prior; bad numbers raise :class:`SceneError`
    naming the detection and the field.
    """
    out = DetectedObjectArray(header=msg.header)
    per_class: dict[str, int] = {}
    priors = 0
    for i, d in enumerate(msg.detections):
        where = f"detection {i} ({d.id!r})"
        if not d.results:
            raise SceneError(f"{where}: no hypotheses (results is empty): the class and the pose come from its best hypothesis")
        scores = [h.hypothesis.score for h in d.results]
        if not all(math.isfinite(v) for v in scores):
            raise SceneError(f"{where}: a hypothesis score is non-finite ({scores})")
        best = d.results[int(np.argmax(scores))]
        if best.hypothesis.score < min_score:
            continue
        cls = best.hypothesis.class_id
        k = per_class.get(cls, 0)
        per_class[cls] = k + 1
        oid = d.id or f"{cls}_{k}"
        where = f"detection {i} ({oid!r})"
        check_finite_pose(best.pose, where)
        size = d.bbox.size
        if not all(math.isfinite(v) for v in (size.x, size.y, size.z)):
            raise SceneError(f"{where}: bbox.size ({size.x}, {size.y}, {size.z}) is non-finite")
        entry = catalog.by_name(cls) if (catalog is not None and cls) else None
        if entry is not None:
            dims = dict(entry.spec.dims)
            shape = DetectedObject.SHAPE_CYLINDER if entry.spec.shape == "cylinder" else DetectedObject.SHAPE_BOX
            values = [dims["radius"], dims["height"]] if entry.spec.shape == "cylinder" else [dims["x"], dims["y"], dims["z"]]
        elif abs(size.x - size.y) <= tolerance:
            shape, values = DetectedObject.SHAPE_CYLINDER, [(size.x + size.y) / 4.0, size.z]
        else:
            shape, values = DetectedObject.SHAPE_BOX, [size.x, size.y, size.z]
        cov = np.asarray(best.pose.covariance, dtype=float).reshape(6, 6)
        if not np.any(cov):
            sx, sy, syaw = (float(v) for v in default_sigma)
            cov[0, 0], cov[1, 1], cov[5, 5] = sx * sx, sy * sy, syaw * syaw
            priors += 1
        pose = PoseWithCovariance(pose=best.pose.pose, covariance=cov.ravel().tolist())
        out.objects.append(DetectedObject(id=oid, shape=shape, dimensions=[float(v) for v in values], pose=pose))
    return out, priors


def detections_to_scene(objects: list[DetectedObject], goal: str, table, samples: int | None, limits=None) -> Scene:
    """Validate detected objects into a :class:`Scene` (errors name the object and field).

    ``limits``: a :class:`pushgrasp_ros.scene.Limits` (default: its defaults).
    """
    if not objects:
        raise SceneError("the detection set is empty")
    if limits is not None and len(objects) > limits.max_objects:
        raise SceneError(f"the detection set has {len(objects)} objects, more than the limit of {limits.max_objects} (parameter max_objects)")
    doc_objects = []
    for i, o in enumerate(objects):
        where = f"detection {i} ({o.id!r})"
        if o.shape == DetectedObject.SHAPE_CYLINDER:
            shape, keys = "cylinder", ("radius", "height")
        elif o.shape == DetectedObject.SHAPE_BOX:
            shape, keys = "box", ("x", "y", "z")
        else:
            raise SceneError(f"{where}: unknown shape {o.shape} (0 cylinder, 1 box)")
        check_finite_pose(o.pose, where)
        dims = list(o.dimensions)
        bad = [k for k, v in enumerate(dims) if not math.isfinite(v)]
        if bad:
            raise SceneError(f"{where}: dimensions[{bad[0]}] is non-finite ({dims[bad[0]]})")
        if len(dims) != len(keys):
            raise SceneError(f"{where}: {shape} needs {len(keys)} dimensions ({', '.join(keys)}), got {len(dims)}")
        p = o.pose.pose.position
        try:
            yaw = yaw_of(o.pose.pose.orientation)
        except SceneError as exc:
            raise SceneError(f"{where}: {exc}") from None
        cov6 = np.asarray(o.pose.covariance, dtype=float).reshape(6, 6)
        cov = cov6[np.ix_(XY_YAW, XY_YAW)]
        doc_objects.append(
            {"id": o.id, "shape": shape, "dims": dict(zip(keys, dims, strict=True)), "pose": [p.x, p.y, yaw], "covariance": cov.tolist()}
        )
    doc = {
        "table": {"height": table.height, "size": list(table.size), "center": list(table.center), "thickness": table.thickness},
        "objects": doc_objects,
    }
    if samples:
        doc["samples"] = int(samples)
    scene = parse_scene(doc, "detections", limits)
    scene.object(goal)  # raises for an unknown id, listing the known ones
    return scene


def duration(t: float) -> Duration:
    sec = int(math.floor(t))
    return Duration(sec=sec, nanosec=int(round((t - sec) * 1e9)) % 1_000_000_000)


def trajectory_msg(traj, frame_id: str, stamp) -> JointTrajectory:
    msg = JointTrajectory(header=Header(frame_id=frame_id), joint_names=list(traj.joint_names))
    if stamp is not None:
        msg.header.stamp = stamp
    pos, vel = traj.positions.tolist(), traj.velocities.tolist()
    msg.points = [
        JointTrajectoryPoint(positions=q, velocities=v, time_from_start=duration(t))
        for t, q, v in zip(traj.times.tolist(), pos, vel, strict=True)
    ]
    return msg


def pose_msg(xyzquat) -> Pose:
    p = Pose()
    p.position.x, p.position.y, p.position.z = map(float, xyzquat[:3])
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = map(float, xyzquat[3:])
    return p


def push_grasp_msg(result, frame_id: str, stamp) -> PushGrasp:
    """The PushGrasp message of a successful :class:`PlanResult`."""
    return push_msg(result.push, result.capture_estimate, result.collision_estimate, result.start_overlap, frame_id, stamp)


def push_msg(push, capture: float | None, collision: float | None, overlap: float | None, frame_id: str, stamp) -> PushGrasp:
    """A :class:`~pushgrasp_ros.planning.result.PushGrasp` and its estimates as a message."""
    return PushGrasp(
        direction=Vector3(x=float(push.direction[0]), y=float(push.direction[1]), z=0.0),
        distance=float(push.distance),
        aperture=float(push.aperture),
        lateral_offset=float(push.lateral_offset),
        hand_start=PoseStamped(header=Header(frame_id=frame_id, stamp=stamp), pose=pose_msg(push.hand_start)),
        capture_estimate=float(capture or 0.0),
        collision_estimate=float(collision or 0.0),
        start_overlap=float(overlap or 0.0),
    )


def response_msg(res) -> PlanPushGraspResponse:
    """The service's response as the message of the same fields (``planned_sequence``, the bags)."""
    out = PlanPushGraspResponse()
    for f in res.get_fields_and_field_types():
        setattr(out, f, getattr(res, f))
    return out


def _color(r, g, b, a=1.0) -> ColorRGBA:
    return ColorRGBA(r=float(r), g=float(g), b=float(b), a=float(a))


ACTION_KINDS = {"push_grasp": PushGraspAction.PUSH_GRASP, "sweep": PushGraspAction.SWEEP, "pick_and_place": PushGraspAction.PICK_AND_PLACE, "push_away": PushGraspAction.PUSH_AWAY}


def action_msg(action, frame_id: str, stamp, table_height: float, trajectory: JointTrajectory | None = None) -> PushGraspAction:
    """A plan's :class:`~pushgrasp_ros.planning.actions.Action` as a message; ``trajectory``: its
    trajectory's message when already built (a one-action plan's is the answer's own: built once)."""
    m = PushGraspAction(kind=ACTION_KINDS[action.kind.value], object_id=action.object_id)
    m.push_grasp = push_msg(action.push, action.capture_estimate, action.collision_estimate, None, frame_id, stamp)
    m.trajectory = trajectory if trajectory is not None else trajectory_msg(action.trajectory, frame_id, stamp)
    m.stage_names = [n for n, _, _ in action.trajectory.stages]
    m.stage_starts = [float(a) for _, a, _ in action.trajectory.stages]
    m.stage_ends = [float(b) for _, _, b in action.trajectory.stages]
    m.capture_estimate, m.collision_estimate = float(action.capture_estimate), float(action.collision_estimate)
    m.success_estimate = float(action.success_estimate)
    x, y, yaw = action.after.mean
    m.pose_after = PoseWithCovariance()
    m.pose_after.pose.position = Point(x=float(x), y=float(y), z=float(table_height))
    m.pose_after.pose.orientation.z, m.pose_after.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    cov = np.zeros((6, 6))
    cov[np.ix_(XY_YAW, XY_YAW)] = action.after.covariance
    m.pose_after.covariance = [float(v) for v in cov.ravel()]
    return m


def action_json(msg: PushGraspAction) -> dict:
    """A :class:`PushGraspAction` message as one entry of the plan JSON's ``actions`` (what
    :func:`pushgrasp_ros.validation.mujoco_sequence.execute_sequence` runs)."""
    kinds = {v: k for k, v in ACTION_KINDS.items()}
    traj = msg.trajectory
    cov = np.array(msg.pose_after.covariance, dtype=float).reshape(6, 6)[np.ix_(XY_YAW, XY_YAW)]
    q = msg.pose_after.pose.orientation
    return {
        "kind": kinds.get(msg.kind, "push_grasp"),
        "object": msg.object_id,
        "joint_names": list(traj.joint_names),
        "trajectory": [{"t": p.time_from_start.sec + p.time_from_start.nanosec * 1e-9, "positions": list(p.positions)} for p in traj.points],
        "stages": [{"name": n, "start": a, "end": b} for n, a, b in zip(msg.stage_names, msg.stage_starts, msg.stage_ends, strict=True)],
        "after": {"mean": [msg.pose_after.pose.position.x, msg.pose_after.pose.position.y, 2 * math.atan2(q.z, q.w)], "covariance": cov.tolist()},
        "push": {"aperture": float(msg.push_grasp.aperture)},
    }


#: The marker of each shape kind.
MARKER_TYPES = {"cylinder": Marker.CYLINDER, "box": Marker.CUBE}


def plan_markers(scene: Scene, result, goal: str, hand, region, frame_id: str, stamp, table_height: float) -> MarkerArray:
    """RViz markers: objects, pose samples, hand at start and end, swept region, the lift with the goal held, capture region."""
    arr = MarkerArray()
    arr.markers.append(Marker(header=Header(frame_id=frame_id, stamp=stamp), ns="pushgrasp", id=0, action=Marker.DELETEALL))
    mid = 1

    def new(ns: str, kind: int) -> Marker:
        nonlocal mid
        m = Marker(header=Header(frame_id=frame_id, stamp=stamp), ns=ns, id=mid, type=kind, action=Marker.ADD)
        m.pose.orientation.w = 1.0
        mid += 1
        return m

    def solid(ns: str, o, pose, z: float) -> Marker:
        """The object ``o`` as a marker at ``pose`` (x, y, yaw), its centre ``z`` high."""
        m = new(ns, MARKER_TYPES[o.solid.kind])
        m.pose.position = Point(x=float(pose[0]), y=float(pose[1]), z=float(z))
        m.pose.orientation.z, m.pose.orientation.w = math.sin(pose[2] / 2), math.cos(pose[2] / 2)
        m.scale = Vector3(**dict(zip("xyz", map(float, o.solid.extents), strict=True)))
        return m

    for o in scene.objects:
        m = solid("objects", o, o.pose, table_height + o.solid.height / 2)
        m.color = _color(1.0, 0.55, 0.1, 0.8) if o.id == goal else _color(0.2, 0.45, 0.9, 0.8)
        arr.markers.append(m)
        s = new("samples", Marker.SPHERE_LIST)
        s.scale = Vector3(x=0.006, y=0.006, z=0.006)
        s.color = m.color
        for p in result.samples.get(o.id, []):
            s.points.append(Point(x=float(p[0]), y=float(p[1]), z=table_height + 0.002))
        arr.markers.append(s)
    if result.push is None or hand is None:
        return arr
    p = result.push
    v = np.array(p.direction)
    ph = np.array([-v[1], v[0]])
    z = float(p.hand_start[2])

    def world(xy, origin):
        return [Point(x=float(origin[0] + a * v[0] + b * ph[0]), y=float(origin[1] + a * v[1] + b * ph[1]), z=z) for a, b in xy]

    for ns, origin, col in (("hand_start", np.array(p.hand_start[:2]), _color(0.2, 0.2, 0.2)), ("hand_end", np.array(p.hand_end[:2]), _color(0.1, 0.7, 0.2))):
        m = new(ns, Marker.LINE_LIST)
        m.color = col
        if hand.outlines:  # a parallel gripper: its parts' true sections, edge by edge
            m.scale.x = 0.004
            for ring in hand.outlines:
                for k in range(len(ring)):
                    m.points.extend(world([ring[k], ring[(k + 1) % len(ring)]], origin))
        else:  # the BarrettHand: its capsules' segments, as thick as its fingers
            m.scale.x = 0.02
            for c in hand.capsules:
                m.points.extend(world([c.p0, c.p1], origin))
        arr.markers.append(m)
    sw = new("swept_region", Marker.LINE_STRIP)
    sw.scale.x = 0.004
    sw.color = _color(0.1, 0.7, 0.2, 0.6)
    pts = np.array([q for c in hand.capsules for q in (c.p0, c.p1)])
    ymin, ymax = pts[:, 1].min() - 0.01, pts[:, 1].max() + 0.01
    xmin, xmax = pts[:, 0].min() - 0.01, pts[:, 0].max() + 0.01 + p.distance
    sw.points = world([(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax), (xmin, ymin)], np.array(p.hand_start[:2]))
    arr.markers.append(sw)
    if p.lift_height > 0 and p.goal_end:
        # The lift: the hand's rise after the close, and the goal held at the top of it.
        end = p.hand_end
        lift = new("lift", Marker.ARROW)
        lift.scale = Vector3(x=0.008, y=0.016, z=0.02)  # shaft and head diameters, head length
        lift.color = _color(0.55, 0.2, 0.8, 0.9)
        lift.points = [Point(x=float(end[0]), y=float(end[1]), z=z), Point(x=float(end[0]), y=float(end[1]), z=z + float(p.lift_height))]
        arr.markers.append(lift)
        goal_obj = next((o for o in scene.objects if o.id == goal), None)
        if goal_obj is not None:
            held = solid("lifted_goal", goal_obj, p.goal_end, table_height + goal_obj.solid.height / 2 + float(p.lift_height))
            held.color = _color(1.0, 0.55, 0.1, 0.35)
            arr.markers.append(held)
    if region is not None:
        cr = new("capture_region", Marker.LINE_STRIP)
        cr.scale.x = 0.003
        cr.color = _color(0.9, 0.1, 0.1, 0.8)
        row = 0
        valid = region.valid[row]
        ys = region.ys[valid]
        near = region.x_ref[row][valid]
        far = np.minimum(region.b[row][valid] + p.distance, region.dmax)
        outline = list(zip(near, ys, strict=True)) + list(zip(far[::-1], ys[::-1], strict=True))
        if outline:
            outline.append(outline[0])
            cr.points = world(outline, np.array(p.hand_start[:2]))
            arr.markers.append(cr)
    return arr
