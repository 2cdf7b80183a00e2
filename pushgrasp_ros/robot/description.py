"""The robot description that RViz and robot_state_publisher read: our URDF, rooted in the world.

The URDF in ``urdf/`` starts at the robot's base link; where the base stands on
the table is configuration (``config/robots/wam_barrett.yaml``: ``base``).  :func:`world_urdf`
adds a ``world`` link (the frame of detections, markers and plans; named by
the node's ``frame_id``) and a fixed joint to the base at that mounting, so
that ``robot_state_publisher`` with this description puts the arm where the
planner has it.  Plain XML, no ROS imports.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from pushgrasp_ros.robot.config import RobotConfig


def _root_link(robot: ET.Element) -> str:
    links = [link.get("name") for link in robot.findall("link")]
    children = {j.find("child").get("link") for j in robot.findall("joint") if j.find("child") is not None}
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        raise ValueError(f"the URDF needs exactly one root link, found {roots}")
    return roots[0]


def _rpy(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    pitch = math.asin(-max(-1.0, min(1.0, float(R[2, 0]))))
    if abs(math.cos(pitch)) > 1e-9:
        return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])
    return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0


def world_urdf(config: RobotConfig | None = None, world_frame: str = "world") -> str:
    """The URDF text with a ``world_frame`` link and a fixed joint to the base at ``config``'s mounting."""
    config = config or RobotConfig()
    if not world_frame or any(c.isspace() for c in world_frame):
        raise ValueError(f"world frame name must be a non-empty word, got {world_frame!r}")
    tree = ET.parse(config.urdf)
    robot = tree.getroot()
    root = _root_link(robot)
    root_link = next(link for link in robot.findall("link") if link.get("name") == root)
    if root == world_frame and not list(root_link):
        # The URDF's own root is an empty link named as the world frame (example-robot-data's Z1: a
        # "world" link fixed to its base): the robot's mounting frame, renamed so the world is ours.
        root = f"{config.name}_{world_frame}"
        for link in robot.findall("link"):
            if link.get("name") == world_frame:
                link.set("name", root)
        for j in robot.findall("joint"):
            for tag in ("parent", "child"):
                e = j.find(tag)
                if e is not None and e.get("link") == world_frame:
                    e.set("link", root)
    elif world_frame in {link.get("name") for link in robot.findall("link")}:
        raise ValueError(f"the URDF already has a link named {world_frame!r}")
    X = np.asarray(config.X_WB, dtype=float)
    roll, pitch, yaw = _rpy(X[:3, :3])
    link = ET.Element("link", name=world_frame)
    joint = ET.Element("joint", name=f"{world_frame}_to_{root}", type="fixed")
    ET.SubElement(joint, "parent", link=world_frame)
    ET.SubElement(joint, "child", link=root)
    ET.SubElement(joint, "origin", xyz=" ".join(f"{v:.9g}" for v in X[:3, 3]), rpy=f"{roll:.9g} {pitch:.9g} {yaw:.9g}")
    robot.insert(0, joint)
    robot.insert(0, link)
    return ET.tostring(robot, encoding="unicode", xml_declaration=True)
