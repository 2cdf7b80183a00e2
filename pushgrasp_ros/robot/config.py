"""Robot set-up (mounting, table, home configuration, push height) as typed, validated dataclasses."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pushgrasp_ros.config import CONFIG_DIR, ConfigError, check_sections, read_yaml_mapping

DEFAULT_ROBOT_CONFIG = CONFIG_DIR / "robot.yaml"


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


@dataclass(frozen=True)
class RobotConfig:
    """Mounting and home of the arm, in the world frame (z up, metres, radians).

    base: (x, y, z, yaw) of the WAM's base bottom.
    home_joints: the 7 arm joints of the home configuration.
    push_height: tool-frame height above the table top during a push (m).
    """

    urdf: Path = field(default_factory=lambda: CONFIG_DIR.parent / "urdf" / "wam_barrett.urdf")
    base: tuple[float, float, float, float] = (-0.25, 0.0, 0.564, 0.0)
    home_joints: tuple[float, ...] = (0.0, 0.3, 0.0, 2.6, 0.0, 0.5, 0.0)
    table: TableConfig = field(default_factory=TableConfig)
    push_height: float = 0.055

    def __post_init__(self) -> None:
        _finite("robot.base", self.base, 4)
        _finite("robot.home_joints", self.home_joints, 7)
        if not (0.0 < self.push_height < 0.3):
            raise ValueError(f"push.height must be in (0, 0.3) m, got {self.push_height!r}")

    @property
    def X_WB(self) -> np.ndarray:
        """Base pose in the world as a 4x4 homogeneous matrix."""
        x, y, z, yaw = self.base
        c, s = math.cos(yaw), math.sin(yaw)
        T = np.eye(4)
        T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        T[:3, 3] = [x, y, z]
        return T


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
    """Read ``config/robot.yaml`` (or ``path``) into a :class:`RobotConfig`."""
    path = Path(path) if path else DEFAULT_ROBOT_CONFIG
    secs = check_sections(str(path), read_yaml_mapping(path), {"robot": {"urdf", "base", "home_joints"}, "table": {"height", "size", "center", "thickness"}, "push": {"height"}})
    r, t, p = secs["robot"], secs["table"], secs["push"]
    try:
        table = TableConfig(
            height=float(t.get("height", TableConfig.height)),
            size=_finite("table.size", t.get("size", TableConfig.size), 2),
            center=_finite("table.center", t.get("center", TableConfig.center), 2),
            thickness=float(t.get("thickness", TableConfig.thickness)),
        )
        kwargs = {}
        if "urdf" in r:
            u = Path(r["urdf"])
            kwargs["urdf"] = u if u.is_absolute() else CONFIG_DIR.parent / u
        return RobotConfig(
            base=_finite("robot.base", r.get("base", RobotConfig.base), 4),
            home_joints=_finite("robot.home_joints", r.get("home_joints", RobotConfig.home_joints), 7),
            table=table,
            push_height=float(p.get("height", RobotConfig.push_height)),
            **kwargs,
        )
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{path}: {exc}") from None
