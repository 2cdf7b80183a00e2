"""The WAM and BarrettHand in MuJoCo, built from ``urdf/wam_barrett.urdf`` at run time, executing
a plan's trajectory in 3-D: approach, push, close, lift.

The model (:func:`build_world`) is MuJoCo's own import of our URDF through
``MjSpec`` (no second copy of the kinematics), completed with what a URDF
does not say:

- **Mimic joints**: each distal joint follows its proximal at the URDF's
  ratio (1/3) and F2's spread follows F1's, as joint equality constraints.
- **Masses**: the URDF has none (the planner never needed them).  Bodies with
  shapes get MuJoCo's inertia from their shapes at ``link_density``; bodies
  without (joint frames) get ``frame_mass``.  Every robot body is gravity
  compensated (``gravcomp``), as the WAM's controller is.
- **Actuators**: position servos with damping on the 7 arm joints, their set
  point offset by the trajectory's velocity (:func:`servo`: PD with velocity
  feed-forward; stiffness in :class:`SimOptions`, damping critical for each
  joint's inertia at home, integrated implicitly),
  position servos on the spread and the three proximal joints that stall on
  the object at their force limit; force limits from the URDF's ``effort``,
  gains chosen here (robot-facts gives none).
- **The world**: the table (a box), each scene object a free body (its shape,
  a mass drawn in ``object_mass``), frictions drawn per trial: object-table
  in ``table_friction``, object-finger in ``finger_friction`` (the latter
  reaching above the planner's conservative ``mu_c`` bound, 0.5).

Contacts: the robot's shapes touch the table and objects, not each other
(``contype``/``conaffinity``); objects touch each other and the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

ARM_KP = (800.0, 800.0, 400.0, 400.0, 200.0, 200.0, 100.0)  # N m / rad
HAND_KP = 20.0  # N m / rad, spread and proximal joints
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 1, 0
WORLD_CONTYPE, WORLD_CONAFFINITY = 2, 3


@dataclass(frozen=True)
class SimOptions:
    """Physics and success settings of a 3-D execution (SI units)."""

    timestep: float = 0.002
    link_density: float = 500.0  # kg / m^3 of the robot's collision shapes
    frame_mass: float = 0.05  # kg, bodies without shapes
    arm_kp: tuple[float, ...] = ARM_KP
    arm_damping_ratio: float = 1.0
    hand_kp: float = HAND_KP
    object_mass: tuple[float, float] = (0.3, 0.5)  # kg, uniform per object and trial
    table_friction: tuple[float, float] = (0.2, 0.6)
    finger_friction: tuple[float, float] = (0.3, 0.8)
    lift_height: float = 0.10  # m, straight up after closing
    lift_speed: float = 0.05  # m/s
    settle_time: float = 0.5  # s before the trajectory and after the lift
    lifted_above: float = 0.05  # m the goal must rise above its resting height
    obstacle_moved: float = 0.02  # m an obstacle may be displaced
    tracking_bound: float = 0.05  # rad, largest arm joint error over the run

    def __post_init__(self) -> None:
        for name in ("object_mass", "table_friction", "finger_friction"):
            lo, hi = getattr(self, name)
            if not (0 <= lo <= hi and math.isfinite(hi)):
                raise ValueError(f"SimOptions.{name} must be a range lo <= hi, got {(lo, hi)}")
        if not (0 < self.timestep <= 0.01):
            raise ValueError("SimOptions.timestep must be in (0, 0.01] s")


@dataclass
class World:
    """A compiled MuJoCo world and where things are in it."""

    model: object  # mujoco.MjModel
    data: object  # mujoco.MjData
    arm_qpos: np.ndarray  # [7] qpos addresses of the arm joints
    hand_qpos: np.ndarray  # [4] spread, F1/F2/F3 proximal
    arm_dof: np.ndarray  # [7] dof addresses
    actuators: np.ndarray  # [11] arm then hand actuator ids
    objects: dict[str, int]  # object id -> body id
    object_qpos: dict[str, int]  # object id -> qpos address of its free joint
    robot_geoms: np.ndarray  # geom ids of the robot
    hand_geoms: np.ndarray  # geom ids of the hand
    table_geom: int
    tool_body: int
    frictions: dict[str, float] = field(default_factory=dict)
    masses: dict[str, float] = field(default_factory=dict)
    arm_kp: np.ndarray = field(default_factory=lambda: np.zeros(7))
    arm_kd: np.ndarray = field(default_factory=lambda: np.zeros(7))


def servo(world: World, arm_q: np.ndarray, arm_v: np.ndarray, hand_q: np.ndarray) -> None:
    """One control step: the arm towards (arm_q, arm_v), the hand towards its set points.

    The arm's servos exert kp (q_set - q) - kd qdot; with q_set = arm_q + kd / kp arm_v that is
    kp (arm_q - q) + kd (arm_v - qdot), within the joints' effort.
    """
    d = world.data
    d.ctrl[world.actuators[:7]] = arm_q + world.arm_kd / world.arm_kp * arm_v
    d.ctrl[world.actuators[7:]] = hand_q


def _quat_yaw(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _root_link(robot) -> str:
    """The URDF's root link (the base the mounting places)."""
    m = robot.model
    return m.frames[m.frames[m.getFrameId(m.names[1])].parentFrame].name


def build_world(robot, scene, poses: dict[str, np.ndarray] | None = None, rng: np.random.Generator | None = None, options: SimOptions | None = None) -> World:
    """The robot, the table and the scene's objects (at ``poses``: id -> (x, y, yaw), default their means)."""
    import mujoco

    ARM_JOINTS, HAND_JOINTS, HAND_LINKS = robot.arm_joints, robot.hand_joints, set(robot.hand_links)  # noqa: N806
    if robot.config.example_robot_data:
        raise ValueError(f"3-D execution models our own URDFs (their shapes are primitives); {robot.config.name!r} comes from example-robot-data")
    opts = options or SimOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    spec = mujoco.MjSpec.from_file(str(robot.urdf_path))
    spec.compiler.fusestatic = False  # keep the tool frame's body
    spec.option.timestep = opts.timestep
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Mounting: the URDF's root body where config/robots/wam_barrett.yaml puts the base.
    x, y, z, yaw = robot.config.base
    root = spec.body(_root_link(robot))
    root.pos = [x, y, z]
    root.quat = _quat_yaw(yaw)
    finger_mu = float(rng.uniform(*opts.finger_friction))
    for body in spec.bodies:
        if body.name == "world":
            continue
        body.gravcomp = 1.0
        if not body.geoms:
            body.mass = opts.frame_mass
            body.inertia = [1e-5, 1e-5, 1e-5]
            body.explicitinertial = True
        for g in body.geoms:
            g.rgba = [0.25, 0.27, 0.32, 1.0] if body.name in HAND_LINKS else [0.62, 0.65, 0.72, 1.0]
            g.density = opts.link_density
            g.contype, g.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY
            g.friction = [finger_mu if body.name in HAND_LINKS else 0.5, 0.01, 0.001]
            g.condim = 4
    # Mimic joints as equality constraints: follower = multiplier * leader.  MuJoCo's URDF import
    # reads the mimic tags itself (4.x); any it did not are added here, from the same tags.
    present = {(e.name1, e.name2) for e in spec.equalities}
    for follower, leader, ratio in _mimics(robot.urdf_path):
        if (follower, leader) in present:
            continue
        eq = spec.add_equality()
        eq.type = mujoco.mjtEq.mjEQ_JOINT
        eq.objtype = mujoco.mjtObj.mjOBJ_JOINT
        eq.name1, eq.name2 = follower, leader
        eq.data = np.array([0.0, ratio, 0.0, 0.0, 0.0] + [0.0] * 7)
    # Position servos, force limits from the URDF's effort.
    efforts = {j.name: float(robot.model.effortLimit[robot.model.joints[robot.model.getJointId(j.name)].idx_v]) for j in spec.joints if robot.model.existJointName(j.name)}
    names = list(ARM_JOINTS) + list(HAND_JOINTS)
    for k, name in enumerate(names):
        act = spec.add_actuator()
        act.name = f"servo_{name}"
        act.target = name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        if k < 7:
            # Arm: position servos with damping (set below, once the inertia is known); :func:`servo`
            # offsets the set point by the trajectory's velocity: PD with velocity feed-forward,
            # its damping integrated implicitly by MuJoCo (stable with stiff gains).
            act.set_to_position(kp=opts.arm_kp[k], kv=1.0)
        else:
            # Hand: position servos that stall on the object at their force limit, as the BarrettHand's do.
            act.set_to_position(kp=opts.hand_kp, kv=0.0)
        act.forcelimited = True
        act.forcerange = [-efforts.get(name, 10.0), efforts.get(name, 10.0)]
        act.ctrllimited = False
    # The table and the objects.
    t = scene.table
    table_mu = float(rng.uniform(*opts.table_friction))
    tb = spec.worldbody.add_geom()
    tb.name = "table"
    tb.type = mujoco.mjtGeom.mjGEOM_BOX
    tb.size = [t.size[0] / 2, t.size[1] / 2, t.thickness / 2]
    tb.pos = [t.center[0], t.center[1], t.height - t.thickness / 2]
    tb.friction = [table_mu, 0.01, 0.001]
    tb.contype, tb.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    tb.rgba = [0.82, 0.74, 0.6, 1.0]
    for pos in ([0.5, -1.0, 2.5], [0.0, 1.5, 2.0]):
        light = spec.worldbody.add_light()
        light.pos = pos
        light.dir = [0.4 - pos[0], -pos[1], -pos[2]]
        light.diffuse = [0.6, 0.6, 0.6]
    masses = {}
    for o in scene.objects:
        px, py, pyaw = (poses or {}).get(o.id, o.pose)
        h = o.dims["height"] if o.shape == "cylinder" else o.dims["z"]
        b = spec.worldbody.add_body()
        b.name = f"obj_{o.id}"
        b.pos = [float(px), float(py), t.height + h / 2 + 1e-4]
        b.quat = _quat_yaw(float(pyaw))
        b.add_freejoint()
        g = b.add_geom()
        g.name = f"obj_{o.id}"
        if o.shape == "cylinder":
            g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
            g.size = [o.dims["radius"], h / 2, 0.0]
        else:
            g.type = mujoco.mjtGeom.mjGEOM_BOX
            g.size = [o.dims["x"] / 2, o.dims["y"] / 2, h / 2]
        masses[o.id] = float(rng.uniform(*opts.object_mass))
        g.mass = masses[o.id]
        # MuJoCo takes the larger friction of two touching shapes: the object's own is the
        # smallest, so the table's and the fingers' values decide.
        g.friction = [0.05, 0.005, 0.0005]
        g.condim = 4
        g.contype, g.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
        g.rgba = [0.95, 0.55, 0.1, 1.0] if o.id == scene.goal else [0.2, 0.45, 0.8, 1.0]
    model = spec.compile()
    data = mujoco.MjData(model)
    jid = lambda n: model.joint(n).id  # noqa: E731
    # Damping gains: critically damped (times arm_damping_ratio) for each joint's own inertia at home.
    arm_dof = np.array([model.jnt_dofadr[jid(n)] for n in ARM_JOINTS])
    data.qpos[[model.jnt_qposadr[jid(n)] for n in ARM_JOINTS]] = robot.config.home_joints
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    kp = np.asarray(opts.arm_kp, dtype=float)
    kd = 2.0 * opts.arm_damping_ratio * np.sqrt(kp * np.diag(M)[arm_dof])
    for k, name in enumerate(ARM_JOINTS):
        model.actuator_biasprm[model.actuator(f"servo_{name}").id, 2] = -kd[k]
    robot_bodies = {model.body(b.name).id for b in spec.bodies if b.name != "world" and not b.name.startswith("obj_")}
    hand_bodies = {model.body(n).id for n in HAND_LINKS}
    robot_geoms = np.array([i for i in range(model.ngeom) if model.geom_bodyid[i] in robot_bodies])
    return World(
        model=model,
        data=data,
        arm_qpos=np.array([model.jnt_qposadr[jid(n)] for n in ARM_JOINTS]),
        hand_qpos=np.array([model.jnt_qposadr[jid(n)] for n in HAND_JOINTS]),
        arm_dof=arm_dof,
        actuators=np.array([model.actuator(f"servo_{n}").id for n in names]),
        objects={o.id: model.body(f"obj_{o.id}").id for o in scene.objects},
        object_qpos={o.id: int(model.jnt_qposadr[model.body(f"obj_{o.id}").jntadr[0]]) for o in scene.objects},
        robot_geoms=robot_geoms,
        hand_geoms=np.array([i for i in robot_geoms if model.geom_bodyid[i] in hand_bodies]),
        table_geom=model.geom("table").id,
        tool_body=model.body("bh_tool").id,
        frictions={"finger": finger_mu, "table": table_mu},
        masses=masses,
        arm_kp=kp,
        arm_kd=kd,
    )


def _mimics(urdf_path) -> list[tuple[str, str, float]]:
    """(follower joint, leader joint, multiplier) of every URDF mimic tag (offsets must be 0)."""
    import xml.etree.ElementTree as ET

    out = []
    for joint in ET.parse(urdf_path).getroot().findall("joint"):
        mimic = joint.find("mimic")
        if mimic is not None:
            if float(mimic.get("offset", 0.0)) != 0.0:
                raise ValueError(f"mimic joint {joint.get('name')}: non-zero offsets are not supported")
            out.append((joint.get("name"), mimic.get("joint"), float(mimic.get("multiplier", 1.0))))
    return out


def set_configuration(world: World, q_full_pin: np.ndarray, robot) -> None:
    """Put the robot at a Pinocchio configuration (arm + hand, mimics applied), at rest, servos holding it."""
    import mujoco

    m, d = world.model, world.data
    q = np.asarray(q_full_pin, dtype=float)
    arm = q[robot.arm_q_idx]
    hand = q[robot.hand_q_idx]
    d.qpos[world.arm_qpos] = arm
    d.qpos[world.hand_qpos] = hand
    for follower, leader, ratio in _mimics(robot.urdf_path):
        d.qpos[m.jnt_qposadr[m.joint(follower).id]] = ratio * d.qpos[m.jnt_qposadr[m.joint(leader).id]]
    d.qvel[:] = 0.0
    d.ctrl[world.actuators[:7]] = arm
    d.ctrl[world.actuators[7:]] = hand
    mujoco.mj_forward(m, d)


def tool_pose(world: World) -> np.ndarray:
    """The tool frame's pose in the world (4x4)."""
    T = np.eye(4)
    T[:3, :3] = world.data.xmat[world.tool_body].reshape(3, 3)
    T[:3, 3] = world.data.xpos[world.tool_body]
    return T


def _contacts(world: World) -> list[tuple[int, int]]:
    d = world.data
    return [(int(d.contact[i].geom1), int(d.contact[i].geom2)) for i in range(d.ncon)]


def _in_hand(world: World, goal_id: str, aperture: float) -> bool:
    """Whether the goal's centre lies between the fingers: in front of the palm, within the aperture."""
    T = tool_pose(world)
    p = T[:3, :3].T @ (world.data.xpos[world.objects[goal_id]] - T[:3, 3])
    return bool(0.0 < p[2] < 0.2 and abs(p[1]) < max(aperture, 0.05) / 2 + 0.01 and abs(p[0]) < 0.08)


@dataclass(frozen=True)
class Execution:
    """One executed trial: success, why not, and what was measured."""

    success: bool
    reason: str  # "success", "not captured", "dropped on lift", "obstacle moved", "arm hit something", "tracking error"
    goal_rise: float  # m the goal rose above where it rested
    max_tracking_error: float  # rad, arm joints
    obstacle_moved: float  # m, the most any obstacle moved
    hits: list[str]  # robot shape - object (not the goal) or table pairs that touched, each when it first did
    sim_time: float  # s simulated
    wall_time: float  # s it took

    def to_json(self) -> dict:
        return {k: getattr(self, k) for k in ("success", "reason", "goal_rise", "max_tracking_error", "obstacle_moved", "hits", "sim_time", "wall_time")}


def execute(world: World, robot, trajectory, goal_id: str, aperture: float, options: SimOptions | None = None, on_frame=None, frame_times=()) -> Execution:
    """Run ``trajectory`` (a :class:`~pushgrasp_ros.robot.planning.JointTrajectory` with a ``lift``
    stage) on the position servos and judge it: the goal lifted ``lifted_above`` and between the
    fingers at the end; no obstacle moved more than ``obstacle_moved``; the robot touched neither
    the table nor an obstacle; the arm tracked within ``tracking_bound``.

    ``on_frame(t, world)`` is called when the simulated time passes each of ``frame_times``
    (seconds from the trajectory's start), e.g. to render a filmstrip."""
    import time

    import mujoco

    opts = options or SimOptions()
    m, d = world.model, world.data
    t_start = time.perf_counter()
    q0 = trajectory.positions[0]
    set_configuration(world, robot.full_q(q0[:7], q0[7:]), robot)
    # Let the objects settle on the table with the robot held still.
    for _ in range(int(opts.settle_time / opts.timestep)):
        servo(world, q0[:7], np.zeros(7), q0[7:])
        mujoco.mj_step(m, d)
    rest = {k: d.xpos[b].copy() for k, b in world.objects.items()}
    goal_body = world.objects[goal_id]
    others = {world.model.geom(f"obj_{k}").id: k for k in world.objects if k != goal_id}
    robot_geoms = set(world.robot_geoms.tolist())
    times, P, V = trajectory.times, trajectory.positions, trajectory.velocities
    close_end = next((b for n, a, b in trajectory.stages if n == "close"), trajectory.duration)
    steps = int((trajectory.duration + opts.settle_time) / opts.timestep)
    close_start = next((a for n, a, b in trajectory.stages if n == "close"), trajectory.duration)
    # From the close stage on, the fingers close as the BarrettHand's do: towards fully closed
    # until they stall on the object (their servos' force limit), not to the planned angle.
    closed = np.array([robot.model.upperPositionLimit[i] for i in robot.hand_q_idx[1:]])
    worst_err, hits, captured, first_hits = 0.0, set(), None, []
    frames_at, next_frame = (sorted(frame_times) if on_frame is not None else []), 0
    for i in range(steps):
        t = i * opts.timestep
        target = np.array([np.interp(t, times, P[:, j]) for j in range(P.shape[1])])
        speed = np.array([np.interp(t, times, V[:, j]) for j in range(7)]) if t < times[-1] else np.zeros(7)
        if t >= close_start:
            frac = min(1.0, (t - close_start) / max(close_end - close_start, 1e-6))
            target[8:] = target[8:] + frac * (closed - target[8:])
        servo(world, target[:7], speed, target[7:])
        mujoco.mj_step(m, d)
        worst_err = max(worst_err, float(np.max(np.abs(d.qpos[world.arm_qpos] - target[:7]))))
        for g1, g2 in _contacts(world):
            a, b = (g1, g2) if g1 in robot_geoms else (g2, g1)
            if a in robot_geoms and (b == world.table_geom or b in others):
                hit = f"{m.geom(a).name}-{'table' if b == world.table_geom else others[b]}"
                if hit not in hits:
                    first_hits.append((round(t, 3), hit, round(float(np.max(np.abs(d.qpos[world.arm_qpos] - target[:7]))), 4)))
                hits.add(hit)
        if captured is None and t >= close_end:
            captured = _in_hand(world, goal_id, aperture)
        while next_frame < len(frames_at) and frames_at[next_frame] < t + opts.timestep:
            on_frame(frames_at[next_frame], world)
            next_frame += 1
    moved = max((float(np.linalg.norm(d.xpos[world.objects[k]][:2] - rest[k][:2])) for k in world.objects if k != goal_id), default=0.0)
    rise = float(d.xpos[goal_body][2] - rest[goal_id][2])
    held = _in_hand(world, goal_id, aperture)
    if worst_err > opts.tracking_bound:
        reason = "tracking error"
    elif hits:
        reason = "arm hit something"
    elif moved > opts.obstacle_moved:
        reason = "obstacle moved"
    elif not captured:
        reason = "not captured"
    elif rise < opts.lifted_above or not held:
        reason = "dropped on lift"
    else:
        reason = "success"
    return Execution(reason == "success", reason, rise, worst_err, moved, [f"{h} at t = {t} s (tracking error {e} rad)" for t, h, e in first_hits], steps * opts.timestep, time.perf_counter() - t_start)


def trajectory_from_json(doc: dict, robot):
    """A :class:`~pushgrasp_ros.robot.planning.JointTrajectory` from a plan's JSON (``pushgrasp plan --json``)."""
    from pushgrasp_ros.robot.planning import JointTrajectory

    names = list(doc.get("joint_names") or [])
    points = doc.get("trajectory") or []
    if not points or sorted(names) != sorted(robot.joint_names):
        raise ValueError("the plan has no trajectory of the robot's joints (a successful `pushgrasp plan --json` has one)")
    order = [names.index(n) for n in robot.joint_names]
    t = np.array([p["t"] for p in points], dtype=float)
    q = np.array([p["positions"] for p in points], dtype=float)[:, order]
    if not (np.all(np.isfinite(q)) and np.all(np.diff(t) > 0)):
        raise ValueError("the plan's trajectory has non-finite positions or times that do not increase")
    v = np.gradient(q, t, axis=0) if len(t) > 1 else np.zeros_like(q)
    stages = [(s["name"], float(s["start"]), float(s["end"])) for s in doc.get("stages") or []]
    return JointTrajectory(tuple(robot.joint_names), t, q, v, stages)


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % confidence interval of a success rate (Wilson score)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def _with_lift(robot, scene, plan: dict, goal: str, opts: SimOptions):
    """The plan's trajectory with its lift, planned against the table and every non-goal object at
    each of the plan's samples (their mean poses when the plan carries none); and its aperture."""
    from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
    from pushgrasp_ros.robot.planning import add_lift

    samples = plan.get("samples") or {}
    obstacles = []
    for o in scene.objects:
        if o.id == goal:
            continue
        for k, p in enumerate(samples.get(o.id) or [o.pose]):
            obstacles.append(Obstacle(f"{o.id}#{k}", o.shape, dict(o.dims), tuple(map(float, p))))
    traj = add_lift(robot, trajectory_from_json(plan, robot), CollisionScene(robot, scene.table, obstacles), opts.lift_height, speed=opts.lift_speed)
    return traj, float(plan["push"]["aperture"])


def simulate_plan(robot, scene, plan: dict, goal: str, trials: int, seed: int, options: SimOptions | None = None, on_trial=None) -> dict:
    """Execute ``plan`` (its JSON) ``trials`` times on true poses drawn from the scene's covariances.

    The lift is planned here (:func:`~pushgrasp_ros.robot.planning.add_lift`)
    against the table and every non-goal object at each of the plan's samples
    (their mean poses when the plan carries none).  True poses, masses and
    frictions are drawn from ``seed`` alone, independently of the planner's
    samples.  ``on_trial(k, world, execution)`` is called after each trial.
    """
    opts = options or SimOptions()
    traj, aperture = _with_lift(robot, scene, plan, goal, opts)
    rng = np.random.default_rng([seed, 3_141_592])
    runs = []
    for k in range(trials):
        poses = {o.id: o.sample_poses(1, rng)[0] for o in scene.objects}
        world = build_world(robot, scene, poses, rng, opts)
        e = execute(world, robot, traj, goal, aperture, opts)
        runs.append({"trial": k, **e.to_json(), "true_poses": {i: [float(v) for v in p] for i, p in poses.items()}, "frictions": world.frictions, "masses": world.masses})
        if on_trial is not None:
            on_trial(k, world, e)
    ok = sum(r["success"] for r in runs)
    reasons: dict[str, int] = {}
    for r in runs:
        reasons[r["reason"]] = reasons.get(r["reason"], 0) + 1
    lo, hi = wilson_interval(ok, trials)
    return {
        "goal": goal,
        "trials": trials,
        "successes": ok,
        "success_rate": ok / trials if trials else 0.0,
        "ci95": [lo, hi],
        "reasons": reasons,
        "lift": {"height": opts.lift_height, "duration": traj.stages[-1][2] - traj.stages[-1][1]},
        "capture_estimate": plan.get("capture_estimate"),
        "settings": {
            "object_mass": list(opts.object_mass), "table_friction": list(opts.table_friction), "finger_friction": list(opts.finger_friction),
            "arm_kp": list(opts.arm_kp), "hand_kp": opts.hand_kp, "timestep": opts.timestep, "tracking_bound": opts.tracking_bound,
        },  # fmt: skip
        "runs": runs,
    }


class NoRenderer(RuntimeError):
    """MuJoCo's offscreen renderer does not work in this process."""


def render_stages(robot, scene, plan: dict, goal: str, seed: int = 0, options: SimOptions | None = None, size: tuple[int, int] = (240, 320)):
    """Images of trial 0 of :func:`simulate_plan` (same seed) at the start and the end of each stage.

    Returns ([(stage, time, image [h, w, 3])], the trial's :class:`Execution`).
    Raises :class:`NoRenderer` where no offscreen OpenGL works (EGL or OSMesa:
    ``MUJOCO_GL`` must be set before MuJoCo is first imported).
    """
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
    try:
        import mujoco

        probe = mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>"), 16, 16)
        probe.close()
    except Exception as exc:  # noqa: BLE001 - no GL here: the caller says so and skips
        raise NoRenderer(f"MuJoCo's offscreen renderer does not work here ({exc}); install libegl1 or libosmesa6 (MUJOCO_GL=osmesa)") from None
    opts = options or SimOptions()
    traj, aperture = _with_lift(robot, scene, plan, goal, opts)
    rng = np.random.default_rng([seed, 3_141_592])
    poses = {o.id: o.sample_poses(1, rng)[0] for o in scene.objects}
    world = build_world(robot, scene, poses, rng, opts)
    renderer = mujoco.Renderer(world.model, *size)
    names = ["start"] + [n for n, _, _ in traj.stages]
    times = [0.0] + [min(b, traj.duration - 1e-3) for _, _, b in traj.stages]
    frames = []

    def grab(t, world):
        cam = mujoco.MjvCamera()
        cam.lookat[:] = world.data.xpos[world.objects[goal]]
        cam.distance, cam.azimuth, cam.elevation = 1.3, 150.0, -30.0
        renderer.update_scene(world.data, camera=cam)
        frames.append((names[len(frames)], t, renderer.render().copy()))

    try:
        e = execute(world, robot, traj, goal, aperture, opts, on_frame=grab, frame_times=times)
    finally:
        renderer.close()
    return frames, e
