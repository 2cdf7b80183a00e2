"""A plan in 3-D, in one self-contained HTML file (meshcat): robot, table, objects, samples,
the swept hand, the capture region and the trajectory as an animation, the close and the lift
with the goal held included.

Pinocchio's ``MeshcatVisualizer`` loads the robot from our URDF (its collision
shapes: the URDF has no separate visuals); meshcat's ``static_html`` writes
the scene and its animation (play, pause, a time scrubber in the page's
"Animations" panel) with three.js inlined, so the page opens offline in any
browser.  meshcat needs its local server only while the file is written
(started and stopped here, on 127.0.0.1).  Not imported by the core.
"""

from __future__ import annotations

import contextlib
import io
import math
from pathlib import Path

import meshcat
import meshcat.animation as anim_mod
import meshcat.geometry as g
import numpy as np
import pinocchio as pin
from pinocchio.visualize import MeshcatVisualizer
from scipy.spatial import ConvexHull

from pushgrasp_ros.drawing.plots import capsule_outline
from pushgrasp_ros.hand.barrett import planar_hand
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.shapes import Cylinder

#: Colours (RGB 0-1).
ARM_COLOR = (0.55, 0.58, 0.65)
HAND_COLOR = (0.25, 0.27, 0.32)
GOAL_COLOR = (0.95, 0.55, 0.1)
OBSTACLE_COLOR = (0.2, 0.45, 0.8)
TABLE_COLOR = (0.82, 0.74, 0.6)
SWEEP_COLOR = (0.2, 0.75, 0.3)
REGION_COLOR = (0.0, 0.55, 0.2)
FPS = 30
#: The camera: in front of the table and to the right of the robot, looking at the table.
CAMERA = (1.2, -1.6, 2.1)
CAMERA_TARGET = (0.45, 0.0, 0.75)
CAMERA_FOV_DEG = 50.0


def _hex(rgb) -> int:
    r, g, b = (int(round(255 * c)) for c in rgb)
    return (r << 16) | (g << 8) | b


def _upright(x: float, y: float, z: float, yaw: float) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    T[:3, 3] = [x, y, z]
    return T


def _cylinder_transform(x: float, y: float, z: float) -> np.ndarray:
    # meshcat's cylinders stand along y: turn them upright.
    T = np.eye(4)
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
    T[:3, 3] = [x, y, z]
    return T


def _object_transform(solid, pose, z: float) -> np.ndarray:
    """Where meshcat puts an object's geometry for ``pose`` (x, y, yaw), its centre ``z`` high."""
    return _cylinder_transform(pose[0], pose[1], z) if isinstance(solid, Cylinder) else _upright(pose[0], pose[1], z, pose[2])


def _prism(polygon: np.ndarray, z0: float, z1: float):
    """A triangle mesh of the convex ``polygon`` [m, 2] extruded from z0 to z1."""

    m = len(polygon)
    verts = np.concatenate([np.column_stack([polygon, np.full(m, z0)]), np.column_stack([polygon, np.full(m, z1)])])
    faces = [[0, k + 1, k] for k in range(1, m - 1)] + [[m, m + k, m + k + 1] for k in range(1, m - 1)]
    for k in range(m):
        j = (k + 1) % m
        faces += [[k, j, m + j], [k, m + j, m + k]]
    return g.TriangularMeshGeometry(verts, np.array(faces))


def camera_projection(point, width: int, height: int) -> tuple[float, float]:
    """Pixel (column, row) where a world point appears in the page's initial view (pinhole model of the camera set below)."""
    eye, target = np.array(CAMERA, float), np.array(CAMERA_TARGET, float)
    fwd = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(fwd, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    d = np.asarray(point, float) - eye
    xc, yc, zc = d @ right, d @ up, d @ fwd
    f = (height / 2) / math.tan(math.radians(CAMERA_FOV_DEG) / 2)
    return width / 2 + f * xc / zc, height / 2 - f * yc / zc


def write_view(scene, plan: dict | None, html_path: str | Path, robot=None, *, samples: int = 30, seed: int = 0) -> dict:
    """Write the 3-D view of ``scene`` (and ``plan``, a plan's JSON, if given) to ``html_path``.

    The pose samples shown are the plan's own (``pushgrasp plan --json`` carries
    them); a plan without them (a service response) or no plan gets ``samples``
    per object drawn from the scene's covariances with ``seed``.  Returns a
    summary: path, size, frames of the animation, what was drawn.
    """


    robot = robot or RobotModel()
    html_path = Path(html_path)
    drawn = []
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its server's URL: not ours to show
        vis = meshcat.Visualizer()
    try:
        vis.delete()
        vis["/Grid"].set_property("visible", False)
        vis["/Axes"].set_property("visible", False)
        # The page orbits about its origin: the scene is shifted so that the camera's target is there.
        root = vis["world"]
        shift = np.eye(4)
        shift[:3, 3] = -np.array(CAMERA_TARGET)
        root.set_transform(shift)
        # Robot: its collision shapes, coloured by arm and hand, placed at its mounting.
        gm = robot.collision_model()
        for go in gm.geometryObjects:
            frame = robot.model.frames[go.parentFrame].name
            go.meshColor = np.array([*(HAND_COLOR if frame in robot.hand_links else ARM_COLOR), 1.0])
        viz = MeshcatVisualizer(robot.model, gm, gm)
        viz.initViewer(viewer=vis)
        viz.loadViewerModel(rootNodeName="world/robot")
        root["robot"].set_transform(np.asarray(robot.config.X_WB, dtype=float))
        drawn.append("robot")
        t = scene.table
        root["table"].set_object(g.Box([t.size[0], t.size[1], t.thickness]), g.MeshLambertMaterial(color=_hex(TABLE_COLOR)))
        root["table"].set_transform(_upright(t.center[0], t.center[1], t.height - t.thickness / 2, 0.0))
        drawn.append("table")
        goal = (plan or {}).get("goal") or scene.goal
        own = (plan or {}).get("samples")
        rng = np.random.default_rng(seed)
        samples = own or ({o.id: o.sample_poses(samples, rng).tolist() for o in scene.objects if np.any(o.covariance)} if samples else {})
        for o in scene.objects:
            color = GOAL_COLOR if o.id == goal else OBSTACLE_COLOR
            s = o.solid
            h = s.height
            z = t.height + h / 2
            node = root["objects"][o.id]
            node.set_object(g.Cylinder(h, s.radius) if isinstance(s, Cylinder) else g.Box([s.x, s.y, h]), g.MeshLambertMaterial(color=_hex(color), opacity=0.9))
            node.set_transform(_object_transform(s, o.pose, z))
            pts = np.asarray(samples.get(o.id) or [], dtype=float).reshape(-1, 3)
            if len(pts):
                # Each sample: its centre at the top face and a short arrow along its yaw.
                top = t.height + h + 0.004
                centres = np.column_stack([pts[:, :2], np.full(len(pts), top)])
                tips = centres + 0.03 * np.column_stack([np.cos(pts[:, 2]), np.sin(pts[:, 2]), np.zeros(len(pts))])
                root["samples"][o.id]["centres"].set_object(g.PointCloud(centres.T, np.tile(np.array(color)[:, None], len(pts)), size=0.012))
                seg = np.stack([centres, tips], axis=1).reshape(-1, 3).T
                root["samples"][o.id]["yaw"].set_object(g.LineSegments(g.PointsGeometry(seg), g.LineBasicMaterial(color=_hex(color))))
        drawn += ["objects", "samples" if own else "samples (drawn for the view)"] if samples else ["objects"]
        frames = 0
        push = (plan or {}).get("push")
        if push is not None:
            hand = planar_hand(push["aperture"], robot.hand)
            v = np.array(push["direction"], dtype=float)
            ph = np.array([-v[1], v[0]])
            h0 = np.array(push["hand_start"][:2])
            h1 = np.array(push["hand_end"][:2]) if push.get("hand_end") else h0 + push["distance"] * v  # a service response has no end
            z_push = float(push["hand_start"][2])
            for k, cap in enumerate(hand.capsules):
                outline = capsule_outline(cap.p0, cap.p1, cap.radius)
                world = np.concatenate([h0 + outline[:, :1] * v + outline[:, 1:2] * ph, h1 + outline[:, :1] * v + outline[:, 1:2] * ph])
                hull = world[ConvexHull(world).vertices]
                root["swept_hand"][str(k)].set_object(_prism(hull, z_push - 0.02, z_push + 0.02), g.MeshLambertMaterial(color=_hex(SWEEP_COLOR), opacity=0.3))
            drawn.append("swept_hand")
            region = (plan or {}).get("capture_region")
            if region and region.get("outline_world"):
                xy = np.asarray(region["outline_world"], dtype=float)
                pts = np.column_stack([xy, np.full(len(xy), t.height + 0.002)])
                root["capture_region"].set_object(g.LineLoop(g.PointsGeometry(pts.T), g.LineBasicMaterial(color=_hex(REGION_COLOR), linewidth=3)))
                drawn.append("capture_region")
        traj = (plan or {}).get("trajectory")
        actions = (plan or {}).get("actions") or []
        if len(actions) > 1:  # a sequence: every action's trajectory in turn, each moved object with it
            frames = _animate_sequence(vis, viz, gm, robot, scene, actions)
            drawn.append(f"animation of {len(actions)} actions")
        elif traj:
            names = plan["joint_names"]
            idx = [robot.model.joints[robot.model.getJointId(n)].idx_q for n in names]
            times = np.array([p["t"] for p in traj])
            Q = np.array([p["positions"] for p in traj])
            ts = np.arange(0.0, times[-1] + 1e-9, 1.0 / FPS)
            Qs = np.stack([np.interp(ts, times, Q[:, j]) for j in range(Q.shape[1])], axis=1)
            data, gdata = robot.model.createData(), pin.GeometryData(gm)
            animation = anim_mod.Animation(default_framerate=FPS)
            q = np.zeros(robot.model.nq)
            # The goal held: from the close on it stands where the push leaves it (the plan's nominal
            # end pose), and it rises with the hand through the lift.
            stages = {st["name"]: (st["start"], st["end"]) for st in plan.get("stages") or []}
            held = held_goal(scene, goal, push, stages)
            z_lift = None
            for i, row in enumerate(Qs):
                q[idx] = row
                with animation.at_frame(vis, i) as frame:
                    _place_robot(frame, viz, robot, gm, data, gdata, q)
                    if held is not None:
                        tool_z = float((robot.config.X_WB @ data.oMf[robot.tool_id].homogeneous)[2, 3])
                        if ts[i] >= held["close"]:
                            z_lift = tool_z if z_lift is None or ts[i] < held["lift"] else z_lift
                            rise = max(0.0, tool_z - z_lift) if ts[i] >= held["lift"] else 0.0
                            frame[f"world/objects/{goal}"].set_transform(held["transform"](rise))
                        else:
                            frame[f"world/objects/{goal}"].set_transform(held["start"])
            vis.set_animation(animation, play=False)
            frames = len(Qs)
            # The page opens on the first frame.
            q[idx] = Qs[0]
            viz.display(q)
            drawn.append("animation")
        else:
            viz.display(robot.full_q(np.array(robot.config.home_joints), None))
        # The camera: where camera_projection() says it is.
        eye, target = np.array(CAMERA), np.array(CAMERA_TARGET)
        vis["/Cameras/default/rotated/<object>"].set_property("position", [float(v) for v in _three_axes(eye - target)])
        vis["/Cameras/default/rotated/<object>"].set_property("fov", CAMERA_FOV_DEG)
        html = vis.static_html()
    finally:
        proc = getattr(vis.window, "server_proc", None)
        if proc is not None:
            proc.kill()
            proc.wait()
    html_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = html_path.with_name(html_path.name + ".tmp")
    tmp.write_text(html)
    tmp.replace(html_path)
    return {"html": str(html_path), "bytes": len(html), "frames": frames, "fps": FPS, "drawn": drawn}


def _place_robot(frame, viz, robot, gm, data, gdata, q: np.ndarray) -> None:
    """One animation frame of the robot at ``q`` (forward kinematics into ``data``/``gdata``)."""
    pin.framesForwardKinematics(robot.model, data, q)
    pin.updateGeometryPlacements(robot.model, data, gm, gdata)
    for k, go in enumerate(gm.geometryObjects):
        frame[viz.getViewerNodeName(go, pin.GeometryType.VISUAL)].set_transform(gdata.oMg[k].homogeneous)


def _animate_sequence(vis, viz, gm, robot, scene, actions: list[dict]) -> int:
    """The actions one after another: the robot along each trajectory; the object an action moves
    at its start pose until the action's close (a sweep: its sweep; a push away: its push), then with
    the hand (held from the close to the release or the end, where the push left it in the hand;
    swept or pushed away: along the motion to where the action says it ends), then at that end pose.  Returns the frames."""
    objs = {o.id: o for o in scene.objects}
    poses = {o.id: tuple(o.pose) for o in scene.objects}
    z_of = {o.id: scene.table.height + o.solid.height / 2 for o in scene.objects}
    data, gdata = robot.model.createData(), pin.GeometryData(gm)
    animation = anim_mod.Animation(default_framerate=FPS)
    q = np.zeros(robot.model.nq)
    X_WB = np.asarray(robot.config.X_WB, dtype=float)
    i = 0
    for a in actions:
        names = a["joint_names"]
        idx = [robot.model.joints[robot.model.getJointId(n)].idx_q for n in names]
        times = np.array([p["t"] for p in a["trajectory"]])
        Q = np.array([p["positions"] for p in a["trajectory"]])
        ts = np.arange(0.0, times[-1] + 1e-9, 1.0 / FPS)
        stages = {st["name"]: (st["start"], st["end"]) for st in a.get("stages") or []}
        oid, o = a["object"], objs.get(a["object"])
        end = tuple(a["after"]["mean"]) if a.get("after") else poses.get(oid)
        grip = stages.get("close", (np.inf, np.inf))[0]
        release = stages.get("release", (np.inf, np.inf))[0]
        sweep = stages.get("sweep") or (stages.get("push") if a.get("kind") == "push_away" else None)  # moved along with the hand
        rel = None
        for t in ts:
            q[idx] = [np.interp(t, times, Q[:, j]) for j in range(Q.shape[1])]
            with animation.at_frame(vis, i) as frame:
                _place_robot(frame, viz, robot, gm, data, gdata, q)
                if o is not None:
                    tool = X_WB @ data.oMf[robot.tool_id].homogeneous
                    if sweep is not None and t >= sweep[0]:
                        f = min(1.0, (t - sweep[0]) / max(sweep[1] - sweep[0], 1e-9))
                        start = poses[oid]
                        at = tuple(start[j] + f * (end[j] - start[j]) for j in range(3))
                        T = _object_transform(o.solid, at, z_of[oid])
                    elif grip <= t < release:
                        if rel is None:  # held where the push left it: fixed to the tool from here on
                            held = a["push"].get("goal_end") or poses[oid]
                            rel = np.linalg.inv(tool) @ _object_transform(o.solid, held, z_of[oid])
                        T = tool @ rel
                    elif t >= release:
                        T = _object_transform(o.solid, end, z_of[oid])
                    else:
                        T = _object_transform(o.solid, poses[oid], z_of[oid])
                    frame[f"world/objects/{oid}"].set_transform(T)
            i += 1
        if oid in poses and end is not None:
            poses[oid] = end
    vis.set_animation(animation, play=False)
    viz.display(robot.full_q(np.array(robot.config.home_joints), None))
    return i


def held_goal(scene, goal: str, push: dict | None, stages: dict) -> dict | None:
    """Where the 3-D page draws the goal: at its mean pose until the close, then at the plan's
    nominal end pose, raised with the hand through the lift; ``None`` when the plan has no lift."""
    if not push or not push.get("goal_end") or "lift" not in stages or "close" not in stages:
        return None
    o = next((o for o in scene.objects if o.id == goal), None)
    if o is None:
        return None
    z = scene.table.height + o.solid.height / 2
    end = push["goal_end"]
    return {
        "close": stages["close"][0],
        "lift": stages["lift"][0],
        "start": _object_transform(o.solid, o.pose, z),
        "transform": lambda rise: _object_transform(o.solid, end, z + rise),
    }


def _three_axes(d: np.ndarray) -> np.ndarray:
    """A world offset in the camera's ``rotated`` frame (meshcat turns three.js's y-up into z-up)."""
    return np.array([d[0], d[2], -d[1]])

