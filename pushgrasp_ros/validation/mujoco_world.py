"""A robot, its hand, the table and a scene's objects in MuJoCo, built from the robot's URDF at
run time: the world that :mod:`pushgrasp_ros.validation.mujoco_arm` executes plans in.

The model (:func:`build_world`) is MuJoCo's own import of the robot's URDF through
``MjSpec`` (no second copy of the kinematics): our primitive URDF for the WAM, or an
example-robot-data URDF with meshes (:func:`mujoco_urdf`: its ``package://`` meshes resolved,
its visual shapes dropped; MuJoCo collides the convex hull of each collision mesh).  Completed
with what a URDF does not say:

- **Mimic joints**: each distal joint follows its proximal at the URDF's
  ratio (1/3) and F2's spread follows F1's, as joint equality constraints.
- **Masses**: our URDF has none (the planner never needed them).  Bodies with
  shapes get MuJoCo's inertia from their shapes at ``link_density``; bodies
  without (joint frames) get ``frame_mass``.  A URDF's own inertials are kept.  Every robot body is gravity
  compensated (``gravcomp``), as the WAM's controller is.
- **Actuators**: position servos with damping on the arm joints, their set
  point offset by the trajectory's velocity (:func:`servo`: PD with velocity
  feed-forward; stiffness from the robot file's ``sim`` section, its
  ``arm_kp`` or ``M_ii (2 pi servo_frequency)^2`` from the arm's inertia at
  home; damping critical for each joint's inertia at home, integrated
  implicitly), and position servos on the hand joints that stall on the object
  at the robot file's ``hand.stall_force`` (default the URDF's ``effort``); the
  arm's force limits are the URDF's ``effort``.
- **The tool frame**: a body at the planner's tool frame when the URDF has none
  (the Panda's is made on its hand link: :class:`~pushgrasp_ros.robot.model.RobotModel`).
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

from pushgrasp_ros.shapes import Cylinder

ROBOT_CONTYPE, ROBOT_CONAFFINITY = 1, 0
WORLD_CONTYPE, WORLD_CONAFFINITY = 2, 3


@dataclass(frozen=True)
class SimOptions:
    """Physics and success settings of a 3-D execution (SI units)."""

    timestep: float = 0.002
    link_density: float = 500.0  # kg / m^3 of the robot's collision shapes
    frame_mass: float = 0.05  # kg, bodies without shapes
    arm_kp: tuple[float, ...] | None = None  # N m / rad per arm joint; None: the robot file's (``sim``)
    arm_damping_ratio: float = 1.0
    hand_kp: float | None = None  # the finger servos' stiffness; None: the robot file's stall force / stall error
    object_mass: tuple[float, float] = (0.3, 0.5)  # kg, uniform per object and trial
    table_friction: tuple[float, float] = (0.2, 0.6)
    finger_friction: tuple[float, float] = (0.3, 0.8)
    settle_time: float = 0.5  # s before the trajectory and after the lift
    lifted_above: float = 0.05  # m the goal must rise above its resting height
    obstacle_moved: float = 0.02  # m an obstacle may be displaced
    tracking_bound: float = 0.05  # rad, largest arm joint error over the run
    #: MuJoCo's ratio of frictional to normal constraint impedance, with elliptic cones: 10 keeps a
    #: sticking contact from creeping, as the capture validation's pushes have it
    #: (:mod:`~pushgrasp_ros.validation.mujoco_capture`).  At MuJoCo's default, 1, a lone soup can
    #: (r 3.3 cm, h 10.1 cm) crept out of the BarrettHand's closed fingers 1.8 s into every lift,
    #: held by 60 N a finger at friction 0.77 (0 of 10 at every aperture; 6 of 6 at 10).
    impratio: float = 10.0

    def __post_init__(self) -> None:
        for name in ("object_mass", "table_friction", "finger_friction"):
            lo, hi = getattr(self, name)
            if not (0 <= lo <= hi and math.isfinite(hi)):
                raise ValueError(f"SimOptions.{name} must be a range lo <= hi, got {(lo, hi)}")
        if not (0 < self.timestep <= 0.01):
            raise ValueError("SimOptions.timestep must be in (0, 0.01] s")
        if not (math.isfinite(self.impratio) and self.impratio >= 1.0):
            raise ValueError(f"SimOptions.impratio must be at least 1, got {self.impratio}")


@dataclass
class World:
    """A compiled MuJoCo world and where things are in it."""

    model: object  # mujoco.MjModel
    data: object  # mujoco.MjData
    arm_qpos: np.ndarray  # [n_arm] qpos addresses of the arm joints
    hand_qpos: np.ndarray  # [n_hand] the hand joints (the WAM: spread, F1/F2/F3 proximal)
    arm_dof: np.ndarray  # [n_arm] dof addresses
    actuators: np.ndarray  # [n_arm + n_hand] arm then hand actuator ids
    objects: dict[str, int]  # object id -> body id
    object_qpos: dict[str, int]  # object id -> qpos address of its free joint
    robot_geoms: np.ndarray  # geom ids of the robot
    hand_geoms: np.ndarray  # geom ids of the hand
    table_geom: int
    tool_body: int
    frictions: dict[str, float] = field(default_factory=dict)
    masses: dict[str, float] = field(default_factory=dict)
    arm_kp: np.ndarray = field(default_factory=lambda: np.zeros(0))
    arm_kd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    hand_kp: np.ndarray = field(default_factory=lambda: np.zeros(0))
    hand_force: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def n_arm(self) -> int:
        return len(self.arm_qpos)

    def settings(self) -> dict:
        """The servo gains this world was built with (for a report)."""
        return {"arm_kp": [round(float(k), 3) for k in self.arm_kp], "arm_kd": [round(float(k), 4) for k in self.arm_kd], "hand_kp": [float(k) for k in self.hand_kp], "hand_force": [float(f) for f in self.hand_force]}


def servo(world: World, arm_q: np.ndarray, arm_v: np.ndarray, hand_q: np.ndarray) -> None:
    """One control step: the arm towards (arm_q, arm_v), the hand towards its set points.

    The arm's servos exert kp (q_set - q) - kd qdot; with q_set = arm_q + kd / kp arm_v that is
    kp (arm_q - q) + kd (arm_v - qdot), within the joints' effort.
    """
    d, n = world.data, world.n_arm
    d.ctrl[world.actuators[:n]] = arm_q + world.arm_kd / world.arm_kp * arm_v
    d.ctrl[world.actuators[n:]] = hand_q


def _quat_yaw(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _root_link(robot) -> str:
    """The URDF's root link (the base the mounting places)."""
    m = robot.model
    return m.frames[m.frames[m.getFrameId(m.names[1])].parentFrame].name


def mujoco_urdf(urdf_path, package_dirs) -> str:
    """The URDF's text as MuJoCo's importer should read it: each mesh's ``package://`` (or
    relative) path made absolute through ``package_dirs``, the visual shapes dropped (only the
    collision shapes are simulated, and MuJoCo reads no COLLADA), the tool body kept.

    Raises ``ValueError`` naming a mesh that is in none of the package directories.
    """
    import os
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf_path).getroot()
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    base = os.path.dirname(os.path.abspath(urdf_path))
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        rel = name[len("package://") :] if name.startswith("package://") else name
        found = [p for p in ([os.path.join(d, rel) for d in package_dirs] + [os.path.join(base, rel)]) if os.path.isfile(p)]
        if not found:
            raise ValueError(f"{urdf_path}: mesh {name!r} is in none of {', '.join(package_dirs) or base}")
        mesh.set("filename", os.path.abspath(found[0]))
    ext = ET.SubElement(root, "mujoco")
    ET.SubElement(ext, "compiler", {"strippath": "false", "discardvisual": "true", "fusestatic": "false"})
    return ET.tostring(root, encoding="unicode")


def _robot_spec(robot):
    """The robot's ``MjSpec``: our primitive URDF as it is, a URDF with meshes through :func:`mujoco_urdf`."""
    import mujoco

    if not robot.config.example_robot_data:
        return mujoco.MjSpec.from_file(str(robot.urdf_path))
    return mujoco.MjSpec.from_string(mujoco_urdf(robot.urdf_path, robot.config.package_dirs))


def _split_meshes(spec, robot) -> None:
    """A hand link whose shapes the hand model cuts (``hand.split``: a jaw of one piece with the palm)
    collides in MuJoCo as those pieces, each its own convex mesh: MuJoCo collides a mesh as its convex
    hull, and the hull of the Z1's stator (palm and fixed jaw) would fill the jaws' mouth.  The
    link's own mesh is removed (the URDF's inertials stay)."""
    import mujoco

    split = getattr(robot.hand, "split", {})
    if not split:
        return
    pieces = robot.hand.split_pieces()
    for link in split:
        body = spec.body(link)
        if body is None:
            raise ValueError(f"robot {robot.config.name!r}: hand.split link {link!r} is not a body of MuJoCo's model")
        for g in [g for g in body.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH]:
            spec.delete(g)
        for k, pts in enumerate(p for name, p in pieces if name == link):
            mesh = spec.add_mesh()
            mesh.name = f"{link}_piece{k}"
            mesh.uservert = pts.ravel().tolist()
            geom = body.add_geom()
            geom.name = f"{link}_piece{k}"
            geom.type = mujoco.mjtGeom.mjGEOM_MESH
            geom.meshname = mesh.name


def _tool_body(spec, robot) -> str:
    """The name of the body at the planner's tool frame: the URDF's link of that name, else a body
    added on the tool frame's parent link where the planner's model puts the frame."""
    import pinocchio as pin

    name = robot.model.frames[robot.tool_id].name
    if spec.body(name) is not None:
        return name
    m = robot.model
    parent = m.frames[m.frames[robot.tool_id].parentFrame]
    data = m.createData()
    pin.framesForwardKinematics(m, data, pin.neutral(m))
    X = data.oMf[m.frames[robot.tool_id].parentFrame].actInv(data.oMf[robot.tool_id])
    body = spec.body(parent.name)
    if body is None:
        raise ValueError(f"robot {robot.config.name!r}: the tool frame's parent {parent.name!r} is not a body of MuJoCo's model")
    tool = body.add_body()
    tool.name = name
    tool.pos = X.translation.tolist()
    q = pin.Quaternion(X.rotation)
    tool.quat = [q.w, q.x, q.y, q.z]
    return name


def build_world(robot, scene, poses: dict[str, np.ndarray] | None = None, rng: np.random.Generator | None = None, options: SimOptions | None = None) -> World:
    """The robot, the table and the scene's objects (at ``poses``: id -> (x, y, yaw), default their means)."""
    import mujoco

    ARM_JOINTS, HAND_JOINTS, HAND_LINKS = robot.arm_joints, robot.hand_joints, set(robot.hand_links)  # noqa: N806
    opts = options or SimOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    spec = _robot_spec(robot)
    _split_meshes(spec, robot)
    spec.compiler.fusestatic = False  # keep the tool frame's body
    tool_name = _tool_body(spec, robot)
    n_arm = len(ARM_JOINTS)
    spec.option.timestep = opts.timestep
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = opts.impratio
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
        if not body.geoms and not body.explicitinertial:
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
    # The coupling is a worm drive in the BarrettHand: a contact cannot push a distal link open
    # against it.  MuJoCo's default constraint (a 20 ms time constant) let a finger's contact with
    # the goal straighten its distal link to a third of the coupled angle, so that its tip reached
    # where no finger of the real hand goes: stiff, at twice the time step.
    for eq in spec.equalities:
        if eq.type == mujoco.mjtEq.mjEQ_JOINT:
            eq.solref = [2 * opts.timestep, 1.0]
            eq.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]
    # Position servos, the arm's force limits from the URDF's effort, the hand's from the robot file.
    efforts = {j.name: float(robot.model.effortLimit[robot.model.joints[robot.model.getJointId(j.name)].idx_v]) for j in spec.joints if robot.model.existJointName(j.name)}
    hc = robot.config.hand
    hand_force = {n: hc.stall_force or efforts.get(n, 10.0) for n in HAND_JOINTS}
    hand_kp = {n: opts.hand_kp if opts.hand_kp is not None else hand_force[n] / hc.stall_error for n in HAND_JOINTS}
    sim = robot.config.sim
    file_kp = opts.arm_kp if opts.arm_kp is not None else sim.arm_kp or None  # None: from the inertia, below
    if file_kp is not None and len(file_kp) != n_arm:
        raise ValueError(f"arm_kp has {len(file_kp)} stiffnesses for {n_arm} arm joints")
    names = list(ARM_JOINTS) + list(HAND_JOINTS)
    for k, name in enumerate(names):
        act = spec.add_actuator()
        act.name = f"servo_{name}"
        act.target = name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        if k < n_arm:
            # Arm: position servos with damping (set below, once the inertia is known); :func:`servo`
            # offsets the set point by the trajectory's velocity: PD with velocity feed-forward,
            # its damping integrated implicitly by MuJoCo (stable with stiff gains).
            act.set_to_position(kp=float(file_kp[k]) if file_kp is not None else 1.0, kv=1.0)  # damping set once the inertia is known
            force = efforts.get(name, 10.0)
        else:
            # Hand: position servos that stall on the object at their force limit, as the BarrettHand's do.
            act.set_to_position(kp=hand_kp[name], kv=0.0)
            force = hand_force[name]
        act.forcelimited = True
        act.forcerange = [-force, force]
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
        solid = o.solid
        h = solid.height
        b = spec.worldbody.add_body()
        b.name = f"obj_{o.id}"
        b.pos = [float(px), float(py), t.height + h / 2 + 1e-4]
        b.quat = _quat_yaw(float(pyaw))
        b.add_freejoint()
        g = b.add_geom()
        g.name = f"obj_{o.id}"
        if isinstance(solid, Cylinder):
            g.type, g.size = mujoco.mjtGeom.mjGEOM_CYLINDER, [solid.radius, h / 2, 0.0]
        else:
            g.type, g.size = mujoco.mjtGeom.mjGEOM_BOX, [solid.x / 2, solid.y / 2, h / 2]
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
    # Gains: stiffness from the options, the robot file, or each joint's own inertia at home;
    # damping critical (times arm_damping_ratio) for that inertia.
    arm_dof = np.array([model.jnt_dofadr[jid(n)] for n in ARM_JOINTS])
    data.qpos[[model.jnt_qposadr[jid(n)] for n in ARM_JOINTS]] = robot.config.home_joints
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    inertia = np.diag(M)[arm_dof]
    if file_kp is not None:
        kp = np.asarray(file_kp, dtype=float)
    else:
        kp = inertia * (2.0 * math.pi * sim.servo_frequency) ** 2
        for k, name in enumerate(ARM_JOINTS):
            a = model.actuator(f"servo_{name}").id
            model.actuator_gainprm[a, 0] = kp[k]
            model.actuator_biasprm[a, 1] = -kp[k]
        # The state as if compiled with these gains (the solver's warm start included).
        mujoco.mj_resetData(model, data)
        data.qpos[[model.jnt_qposadr[jid(n)] for n in ARM_JOINTS]] = robot.config.home_joints
        mujoco.mj_forward(model, data)
    kd = 2.0 * opts.arm_damping_ratio * np.sqrt(kp * inertia)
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
        tool_body=model.body(tool_name).id,
        frictions={"finger": finger_mu, "table": table_mu},
        masses=masses,
        arm_kp=kp,
        arm_kd=kd,
        hand_kp=np.array([hand_kp[n] for n in HAND_JOINTS], dtype=float),
        hand_force=np.array([hand_force[n] for n in HAND_JOINTS], dtype=float),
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
    d.ctrl[world.actuators[: world.n_arm]] = arm
    d.ctrl[world.actuators[world.n_arm :]] = hand
    mujoco.mj_forward(m, d)


def tool_pose(world: World) -> np.ndarray:
    """The tool frame's pose in the world (4x4)."""
    T = np.eye(4)
    T[:3, :3] = world.data.xmat[world.tool_body].reshape(3, 3)
    T[:3, 3] = world.data.xpos[world.tool_body]
    return T


def contact_pairs(world: World) -> list[tuple[int, int]]:
    d = world.data
    return [(int(d.contact[i].geom1), int(d.contact[i].geom2)) for i in range(d.ncon)]
