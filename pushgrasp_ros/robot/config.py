"""Robot set-up (mounting, table, home configuration, push height) as typed, validated dataclasses."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pushgrasp_ros.config import CONFIG_DIR, ConfigError, check_sections, read_yaml_mapping

ROBOTS_DIR = CONFIG_DIR / "robots"
DEFAULT_ROBOT = "wam_barrett"
DEFAULT_ROBOT_CONFIG = ROBOTS_DIR / f"{DEFAULT_ROBOT}.yaml"

WAM_ARM_JOINTS = ("wam_j1", "wam_j2", "wam_j3", "wam_j4", "wam_j5", "wam_j6", "wam_j7")
BARRETT_JOINTS = ("bh_f1_spread", "bh_f1_proximal", "bh_f2_proximal", "bh_f3_proximal")
#: The WAM's arm servo stiffness in MuJoCo (N m / rad), tuned on its 3-D executions.
WAM_ARM_KP = (800.0, 800.0, 400.0, 400.0, 200.0, 200.0, 100.0)
BARRETT_LINKS = ("bh_base", "bh_f1_proximal_link", "bh_f1_distal_link", "bh_f2_proximal_link", "bh_f2_distal_link", "bh_f3_proximal_link", "bh_f3_distal_link")


def _finite(name: str, values, n: int | None = None) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of numbers, got {values!r}") from None
    if n is not None and len(vals) != n:
        raise ValueError(f"{name} must have {n} values, got {len(vals)}")
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"{name} has a non-finite value: {vals!r}")
    return vals


@dataclass(frozen=True)
class TableConfig:
    """The table: ``height`` of its top (m), ``size`` (x, y) and ``center`` (x, y) of the top."""

    height: float = 0.74
    size: tuple[float, float] = (1.2, 0.8)
    center: tuple[float, float] = (0.6, 0.0)
    thickness: float = 0.04

    def __post_init__(self) -> None:
        _finite("table.height", [self.height])
        if any(s <= 0 for s in _finite("table.size", self.size, 2)):
            raise ValueError(f"table.size must be positive, got {self.size!r}")
        _finite("table.center", self.center, 2)
        if not self.thickness > 0:
            raise ValueError(f"table.thickness must be positive, got {self.thickness!r}")

    def holds(self, xy, margin: float = 0.0):
        """Per point [..., 2] (x, y): whether it lies on the top at least ``margin`` (m) inside its edge."""
        d = np.abs(np.asarray(xy, dtype=float) - np.asarray(self.center))
        return (d[..., 0] <= self.size[0] / 2 - margin) & (d[..., 1] <= self.size[1] / 2 - margin)


@dataclass(frozen=True)
class HandConfig:
    """The hand: its kind, joints and links, and the apertures the planner searches.

    kind: ``barrett`` (the BH8-280's finger kinematics map an aperture to
    ``joints`` = spread, F1, F2, F3 proximal) or ``parallel`` (one finger joint,
    the other finger a URDF mimic; the aperture map and the planar hand come
    from the model's collision shapes, :mod:`pushgrasp_ros.hand.parallel`).
    links: every hand link (swept in the push check, exempt from the arm's table
    clearance: the hand pushes just above the table).  palm, fingers: a
    parallel gripper's palm link and (left, right) finger links.
    apertures: the planner's search apertures (m, fingertip centre lines), widest first.
    stall_force, stall_error: the finger servos of a 3-D execution stall on the object at
    ``stall_force`` (N m on a revolute finger joint, N on a prismatic one), which they reach
    ``stall_error`` (rad or m) short of their set point (stiffness = force / error).
    ``stall_force`` 0: each finger joint's URDF ``effort``.
    """

    kind: str = "barrett"
    joints: tuple[str, ...] = BARRETT_JOINTS
    #: ``jaw``: (link, x) pairs: where along each link's x its shapes are cut (:class:`~pushgrasp_ros.hand.parallel.ParallelGripper`).
    split: tuple[tuple[str, float], ...] = ()
    #: ``jaw``: the finger joint's value at the widest opening used (``None``: its limit).
    open_limit: float | None = None
    #: ``jaw``: the finger friction (lowest) that must hold what the hinged jaw closes on: a capture
    #: also needs the jaw to meet the object within 2 atan(hold_friction) of closed.
    hold_friction: float | None = None
    links: tuple[str, ...] = BARRETT_LINKS
    palm: str = ""
    fingers: tuple[str, ...] = ()
    apertures: tuple[float, ...] = (0.30, 0.26, 0.22, 0.18, 0.14, 0.12)
    stall_force: float = 0.0
    stall_error: float = 0.25

    def __post_init__(self) -> None:
        if not (math.isfinite(self.stall_force) and self.stall_force >= 0.0):
            raise ValueError(f"hand.stall_force must be a force >= 0 (0: the URDF's effort), got {self.stall_force!r}")
        if not (math.isfinite(self.stall_error) and self.stall_error > 0.0):
            raise ValueError(f"hand.stall_error must be > 0, got {self.stall_error!r}")
        if self.kind not in ("barrett", "parallel", "jaw"):
            raise ValueError(f"hand.kind must be barrett, parallel or jaw, got {self.kind!r}")
        if self.kind in ("parallel", "jaw") and (not self.palm or len(self.fingers) != 2):
            raise ValueError(f"a {self.kind} hand needs hand.palm (a link) and hand.fingers: [left, right]")
        if self.kind == "jaw" and not self.split:
            raise ValueError("a jaw hand needs hand.split: {link: x} (where along the fixed jaw's link its palm ends)")
        aps = _finite("hand.apertures", self.apertures)
        if not aps or any(not 0 < a < 0.5 for a in aps):
            raise ValueError(f"hand.apertures must be a non-empty list of widths in (0, 0.5) m, got {self.apertures!r}")


@dataclass(frozen=True)
class GraspMargins:
    """How much room a grasp needs in this hand (m), each measured in MuJoCo (README, "Robots").

    palm_clearance: the gap kept between the hand and every goal sample at a static grasp
    and at a push's start (the goal's discs are inflated by it).
    centre_depth: how far inside the fingertip line the goal's centre must be for a static
    grasp (no push): closing fingers then carry the object into the hand.
    capture_margin: how far inside the hand polygon a push must leave the object's centre
    to count it captured (the capture regions' model; part of their cache key).
    settle_push: how much further (m) than the capture region's minimum a push goes where the
    object enters the hand only after the hand meets it (a push that captures stays captured
    for any longer push up to D_max): an object still turning flush against the palm when the
    quasi-static model has it in.  A line whose object is in the hand on contact needs none.
    min_capture_estimate: the least capture estimate (fresh goal samples the push captures) of
    any push-grasp plan for this hand: a floor under the planner's ``min_capture_estimate``, which
    a request may raise but not lower (the TSR baseline keeps its static grasp's own rule).  A hand whose capture region is narrow against the goal's spread
    captures every planner sample where fresh ones fall out (the Panda at sigma3).
    """

    palm_clearance: float = 0.005
    centre_depth: float = 0.010
    capture_margin: float = 0.010
    settle_push: float = 0.0
    min_capture_estimate: float = 0.0

    def __post_init__(self) -> None:
        for name in ("palm_clearance", "centre_depth", "capture_margin", "settle_push"):
            v = getattr(self, name)
            if not (isinstance(v, float) and math.isfinite(v) and 0.0 <= v <= 0.05):
                raise ValueError(f"grasp.{name} must be a distance in [0, 0.05] m, got {v!r}")
        v = self.min_capture_estimate
        if not (isinstance(v, float) and math.isfinite(v) and 0.0 <= v <= 1.0):
            raise ValueError(f"grasp.min_capture_estimate must be a share in [0, 1], got {v!r}")


@dataclass(frozen=True)
class SimConfig:
    """Servo gains of a 3-D execution (MuJoCo).

    arm_kp: the arm's position-servo stiffness per joint (N m / rad); empty: from the arm's
    inertia at home, ``M_ii (2 pi servo_frequency)^2``, so every joint answers at that frequency.
    """

    arm_kp: tuple[float, ...] = ()
    servo_frequency: float = 6.0

    def __post_init__(self) -> None:
        if any(not (math.isfinite(k) and k > 0) for k in self.arm_kp):
            raise ValueError(f"sim.arm_kp must be positive stiffnesses, got {self.arm_kp!r}")
        if not (math.isfinite(self.servo_frequency) and 0.5 <= self.servo_frequency <= 100.0):
            raise ValueError(f"sim.servo_frequency must be in [0.5, 100] Hz, got {self.servo_frequency!r}")


@dataclass(frozen=True)
class RobotConfig:
    """One robot and its set-up, in the world frame (z up, metres, radians): ``config/robots/NAME.yaml``.

    name: the robot's name (``--robot NAME``).
    urdf: the model (ours, or example-robot-data's for ``example_robot_data``, the loader's name).
    arm_joints: the arm's joints, base to tool.
    tool_frame: the tool frame (palm centre on the palm surface, z out of the palm, y towards
    the left finger); with ``tool_parent`` it is made on that frame's z axis, on the palm's front,
    or at ``tool_origin`` (x, y, z, roll, pitch, yaw on ``tool_parent``: m, rad) where that is given
    (a hand whose palm does not face along its link's z, the Z1's).
    base: (x, y, z, yaw) of the robot's base link.
    home_joints: the arm joints of the home configuration.
    push_height: tool-frame height above the table top during a push (m).
    """

    urdf: Path = field(default_factory=lambda: CONFIG_DIR.parent / "urdf" / "wam_barrett.urdf")
    base: tuple[float, float, float, float] = (-0.25, 0.0, 0.564, 0.0)
    home_joints: tuple[float, ...] = (0.0, 0.3, 0.0, 2.6, 0.0, 0.5, 0.0)
    table: TableConfig = field(default_factory=TableConfig)
    push_height: float = 0.055
    name: str = DEFAULT_ROBOT
    example_robot_data: str = ""
    arm_joints: tuple[str, ...] = WAM_ARM_JOINTS
    tool_frame: str = "bh_tool"
    tool_parent: str = ""
    tool_origin: tuple[float, ...] = ()
    hand: HandConfig = field(default_factory=HandConfig)
    grasp: GraspMargins = field(default_factory=GraspMargins)
    sim: SimConfig = field(default_factory=lambda: SimConfig(arm_kp=WAM_ARM_KP))

    def __post_init__(self) -> None:
        _finite("robot.base", self.base, 4)
        if self.sim.arm_kp and len(self.sim.arm_kp) != len(self.arm_joints):
            raise ValueError(f"sim.arm_kp must have one stiffness per arm joint ({len(self.arm_joints)}), got {len(self.sim.arm_kp)}")
        _finite("robot.home_joints", self.home_joints, len(self.arm_joints))
        if not (0.0 < self.push_height < 0.3):
            raise ValueError(f"push.height must be in (0, 0.3) m, got {self.push_height!r}")
        if not self.arm_joints or len(set(self.arm_joints)) != len(self.arm_joints):
            raise ValueError(f"robot.arm_joints must name distinct joints, got {self.arm_joints!r}")

    @property
    def package_dirs(self) -> list[str]:
        """Where the URDF's ``package://`` meshes resolve."""
        if not self.example_robot_data:
            return []
        import os

        from example_robot_data.robots_loader import getModelPath

        return [os.path.normpath(os.path.join(getModelPath(f"{self.example_robot_data}_description"), "..", ".."))]

    @property
    def X_WB(self) -> np.ndarray:
        """Base pose in the world as a 4x4 homogeneous matrix."""
        x, y, z, yaw = self.base
        c, s = math.cos(yaw), math.sin(yaw)
        T = np.eye(4)
        T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        T[:3, 3] = [x, y, z]
        return T


def robot_names() -> list[str]:
    """The robots of ``config/robots/`` (``--robot NAME``)."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def robot_config_path(name: str) -> Path:
    """``config/robots/NAME.yaml``; ConfigError naming the robots there if there is none."""
    path = ROBOTS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"unknown robot {name!r}; robots: {', '.join(robot_names())} (config/robots/*.yaml)")
    return path


def _example_robot_data_urdf(name: str) -> Path:
    from example_robot_data.robots_loader import ROBOTS, getModelPath

    if name not in ROBOTS:
        raise ValueError(f"robot.example_robot_data: no loader {name!r}; loaders: {', '.join(sorted(ROBOTS))}")
    loader = ROBOTS[name]
    root = getModelPath(loader.path)
    return Path(root) / loader.path / loader.urdf_subpath / loader.urdf_filename


def _split(value) -> tuple[tuple[str, float], ...]:
    if not isinstance(value, dict) or not value:
        raise ValueError(f"hand.split must be a mapping link: x (m), got {value!r}")
    return tuple((str(k), _finite(f"hand.split.{k}", [v])[0]) for k, v in value.items())


def _strings(name: str, values, n: int | None = None) -> tuple[str, ...]:
    if isinstance(values, str) or not isinstance(values, (list, tuple)) or not all(isinstance(v, str) and v for v in values):
        raise ValueError(f"{name} must be a list of names, got {values!r}")
    if n is not None and len(values) != n:
        raise ValueError(f"{name} must have {n} names, got {len(values)}")
    return tuple(values)


def load_robot_config(path: str | Path | None = None, robot: str | None = None) -> RobotConfig:
    """Read a robot file (``path``, or ``config/robots/ROBOT.yaml``; default the WAM) into a :class:`RobotConfig`."""
    path = Path(path) if path else robot_config_path(robot) if robot else DEFAULT_ROBOT_CONFIG
    schema = {
        "robot": {"name", "urdf", "example_robot_data", "base", "home_joints", "arm_joints", "tool_frame", "tool_parent", "tool_origin"},
        "hand": {"kind", "joints", "links", "palm", "fingers", "apertures", "stall_force", "stall_error", "split", "open_limit", "hold_friction"},
        "table": {"height", "size", "center", "thickness"},
        "push": {"height"},
        "grasp": {"palm_clearance", "centre_depth", "capture_margin", "settle_push", "min_capture_estimate"},
        "sim": {"arm_kp", "servo_frequency"},
    }
    secs = check_sections(str(path), read_yaml_mapping(path), schema)
    r, h, t, p, g, sm = secs["robot"], secs["hand"], secs["table"], secs["push"], secs["grasp"], secs["sim"]
    try:
        table = TableConfig(
            height=float(t.get("height", TableConfig.height)),
            size=_finite("table.size", t.get("size", TableConfig.size), 2),
            center=_finite("table.center", t.get("center", TableConfig.center), 2),
            thickness=float(t.get("thickness", TableConfig.thickness)),
        )
        kwargs = {}
        if "urdf" in r and "example_robot_data" in r:
            raise ValueError("robot: give urdf or example_robot_data, not both")
        if "urdf" in r:
            u = Path(r["urdf"])
            kwargs["urdf"] = u if u.is_absolute() else CONFIG_DIR.parent / u
        if "example_robot_data" in r:
            kwargs["example_robot_data"] = str(r["example_robot_data"])
            kwargs["urdf"] = _example_robot_data_urdf(kwargs["example_robot_data"])
        hd = HandConfig()
        hand = HandConfig(
            kind=str(h.get("kind", hd.kind)),
            joints=_strings("hand.joints", h.get("joints", hd.joints)),
            links=_strings("hand.links", h.get("links", hd.links)),
            palm=str(h.get("palm", hd.palm)),
            fingers=_strings("hand.fingers", h["fingers"], 2) if "fingers" in h else hd.fingers,
            apertures=_finite("hand.apertures", h.get("apertures", hd.apertures)),
            stall_force=_finite("hand.stall_force", [h.get("stall_force", hd.stall_force)])[0],
            stall_error=_finite("hand.stall_error", [h.get("stall_error", hd.stall_error)])[0],
            split=_split(h["split"]) if "split" in h else (),
            open_limit=_finite("hand.open_limit", [h["open_limit"]])[0] if "open_limit" in h else None,
            hold_friction=_finite("hand.hold_friction", [h["hold_friction"]])[0] if "hold_friction" in h else None,
        )
        gd = GraspMargins()
        grasp = GraspMargins(**{k: _finite(f"grasp.{k}", [g.get(k, getattr(gd, k))])[0] for k in ("palm_clearance", "centre_depth", "capture_margin", "settle_push", "min_capture_estimate")})
        sim = SimConfig(
            arm_kp=_finite("sim.arm_kp", sm.get("arm_kp", ())),
            servo_frequency=_finite("sim.servo_frequency", [sm.get("servo_frequency", SimConfig.servo_frequency)])[0],
        )
        arm = _strings("robot.arm_joints", r.get("arm_joints", RobotConfig.arm_joints))
        return RobotConfig(
            name=str(r.get("name", Path(path).stem)),
            base=_finite("robot.base", r.get("base", RobotConfig.base), 4),
            home_joints=_finite("robot.home_joints", r.get("home_joints", RobotConfig.home_joints), len(arm)),
            arm_joints=arm,
            tool_frame=str(r.get("tool_frame", RobotConfig.tool_frame)),
            tool_parent=str(r.get("tool_parent", "")),
            tool_origin=_finite("robot.tool_origin", r["tool_origin"], 6) if "tool_origin" in r else (),
            hand=hand,
            grasp=grasp,
            sim=sim,
            table=table,
            push_height=float(p.get("height", RobotConfig.push_height)),
            **kwargs,
        )
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{path}: {exc}") from None
