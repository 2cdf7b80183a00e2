"""What the ``pushgrasp`` subcommands share: option types checked when parsed, the usage error,
JSON output, and building a robot, a scene and a planner from the options."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

DEFAULT_APERTURE = 0.20


APERTURE_HELP = f"hand aperture between the fingertips' centre lines (m; default {DEFAULT_APERTURE} for the BarrettHand, another hand's widest search aperture)"


class UsageError(Exception):
    """Bad input from the user: exit status 2."""


def finite_float(name: str):
    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return v

    return conv


def float_in(name: str, low: float, high: float):
    """A finite number option in [low, high], checked when parsed."""

    def conv(text: str) -> float:
        v = finite_float(name)(text)
        if not low <= v <= high:
            raise argparse.ArgumentTypeError(f"{name} must be in [{low:g}, {high:g}], got {v:g}")
        return v

    return conv


def int_in(name: str, low: int, high: int = 2**31 - 1):
    """An integer option in [low, high] (counts, seeds), checked when parsed."""

    def conv(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if not low <= v <= high:
            raise argparse.ArgumentTypeError(f"{name} must be in [{low}, {high}], got {v}")
        return v

    return conv


SEED = int_in("--seed", 0, 2**32 - 1)


def float_list(name: str):
    """Comma-separated finite numbers."""
    one = finite_float(name)

    def conv(text: str) -> tuple[float, ...]:
        return tuple(one(v) for v in text.split(","))

    return conv


def writable(name: str, *, directory: bool = False):
    """An output path we can create: the nearest existing ancestor is a writable directory.

    A file output must not be an existing directory; ``-`` (stdout) passes.
    Checked when parsed, so a typo fails before any work is done.
    """

    def conv(text: str) -> str:
        if text == "-" and not directory:
            return text
        if not text:
            raise argparse.ArgumentTypeError(f"{name} must not be empty")
        path = Path(text)
        if not directory and path.is_dir():
            raise argparse.ArgumentTypeError(f"{name} {text} is a directory, not a file")
        anc = path.parent if not directory else path
        while not anc.exists() and anc != anc.parent:
            anc = anc.parent
        if not anc.is_dir() or not os.access(anc, os.W_OK | os.X_OK):
            raise argparse.ArgumentTypeError(f"{name} {text}: cannot create it ({anc} is not a writable directory)")
        return text

    return conv


def readable(name: str):
    """An input file that exists (checked when parsed)."""

    def conv(text: str) -> str:
        if not Path(text).is_file():
            raise argparse.ArgumentTypeError(f"{name} {text}: no such file")
        return text

    return conv


def emit(doc: dict | list, out: str | None) -> None:
    text = json.dumps(doc, indent=2)
    if out in (None, "-"):
        sys.stdout.write(text + "\n")
    else:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(text + "\n")


def add_robot(p) -> None:
    from pushgrasp_ros.robot.config import DEFAULT_ROBOT, robot_names

    p.add_argument("--robot", choices=robot_names(), default=None, help=f"robot of config/robots/ (default {DEFAULT_ROBOT})")
    p.add_argument("--robot-config", type=readable("--robot-config"), default=None, help="a robot file instead of --robot's")


def robot_config(args):
    """The robot config of ``--robot`` / ``--robot-config``; UsageError naming the problem."""
    from pushgrasp_ros.config import ConfigError
    from pushgrasp_ros.robot.config import load_robot_config

    if getattr(args, "robot", None) and getattr(args, "robot_config", None):
        raise UsageError("give --robot or --robot-config, not both")
    try:
        return load_robot_config(getattr(args, "robot_config", None), getattr(args, "robot", None))
    except ConfigError as exc:
        raise UsageError(str(exc)) from None


def robot_model(args):
    from pushgrasp_ros.robot.model import RobotModel

    try:
        return RobotModel(robot_config(args))
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def joints(values, n: int, what: str) -> np.ndarray:
    if values is None:
        return None
    if len(values) != n:
        raise UsageError(f"{what} needs {n} joint values, got {len(values)}")
    return np.array(values, dtype=float)


# ---------------------------------------------------------------------------
def aperture_arg(args, robot) -> float:
    """``--aperture``, else the robot's default one."""
    if args.aperture is not None:
        return float(args.aperture)
    return DEFAULT_APERTURE if robot.config.hand.kind == "barrett" else float(robot.config.hand.apertures[0])


def object_by_name(text: str):
    """An object spec, or the name of a catalog entry (``cracker_box``): :func:`pushgrasp_ros.catalog.object_by_name`."""
    from pushgrasp_ros.catalog import object_by_name as by_name

    return by_name(text)


def load_scene_arg(path: str):
    """The scene file at ``path``; a bad one is a usage error naming the problem."""
    from pushgrasp_ros.scene import SceneError, load_scene

    try:
        return load_scene(path)
    except SceneError as exc:
        raise UsageError(str(exc)) from None


def read_plan(path: str) -> dict:
    """A plan's JSON (`pushgrasp plan --json`, `pushgrasp call --json`); anything else is a usage error."""
    try:
        plan = json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise UsageError(f"--plan {path} is not valid JSON: {exc}") from None
    if not isinstance(plan, dict) or "status" not in plan:
        raise UsageError(f"--plan {path} is not a plan (`pushgrasp plan --json` or `pushgrasp call --json` writes one)")
    return plan


def planner_for(args):
    """``scene -> Planner``: the planner of the options (robot, planner, capture and catalog
    files, region cache) for a scene's robot set-up (its table, base and start joints)."""
    from tqdm import tqdm

    from pushgrasp_ros.config import ConfigError
    from pushgrasp_ros.planning.factory import build_planner

    robot = robot_model(args)
    catalog = getattr(args, "catalog", None)
    tol = catalog_tolerance(args)

    def bar(total: int):
        return tqdm(total=total, desc="capture region (one-off, cached)", unit="line", file=sys.stderr)

    def make(scene):
        try:
            return build_planner(
                scene_config=scene.robot_config(robot.config), planner_config=args.planner_config, capture_config=getattr(args, "config", None),
                catalog=catalog, catalog_tolerance=tol, cache_dir=args.cache_dir, progress_factory=bar,
            )  # fmt: skip
        except ConfigError as exc:
            raise UsageError(str(exc)) from None

    return make


def catalog_tolerance(args) -> float:
    """``--catalog-tolerance`` checked (m)."""
    from pushgrasp_ros.catalog import DEFAULT_TOLERANCE

    tol = getattr(args, "catalog_tolerance", DEFAULT_TOLERANCE)
    if not (math.isfinite(tol) and 0 <= tol <= 0.05):
        raise UsageError(f"--catalog-tolerance must be in [0, 0.05] m, got {tol}")
    return tol


def add_planner_args(p) -> None:
    """What builds a planner: planner config, robot, region cache, catalog (plan, validate-plan, simulate)."""
    p.add_argument("--planner-config", type=readable("--planner-config"), default=None)
    add_robot(p)
    p.add_argument("--cache-dir", type=writable("--cache-dir", directory=True), default=None)
    add_catalog_args(p)


def add_catalog_args(p) -> None:
    p.add_argument("--catalog", default=None, help="object catalog YAML (default config/objects.yaml; 'none': match nothing)")
    p.add_argument("--catalog-tolerance", type=finite_float("--catalog-tolerance"), default=0.005, help="largest dimension difference (m) for a match")


def at_least(name: str, value, low, *, strict: bool = False) -> None:
    """UsageError unless ``value`` >= ``low`` (> with ``strict``)."""
    if value < low or (strict and value == low):
        raise UsageError(f"{name} must be {'>' if strict else '>='} {low}, got {value}")


def ros_name(option: str, name: str, kind: str) -> None:
    """UsageError unless ``name`` is a valid ROS 2 topic or service name."""
    from rclpy.exceptions import InvalidServiceNameException, InvalidTopicNameException
    from rclpy.validate_topic_name import validate_topic_name

    try:
        validate_topic_name(name, is_service=kind == "service")
    except (InvalidTopicNameException, InvalidServiceNameException) as exc:
        raise UsageError(f"{option} {name!r} is not a valid ROS {kind} name: {str(exc).splitlines()[0]}") from None


#: A Ray cluster's address as ``--ray`` takes it (besides ``auto``).
RAY_ADDRESS = re.compile(r"(ray://)?[A-Za-z0-9_.\-]+:[0-9]{1,5}")


def add_ray(p, what: str) -> None:
    """``--ray [ADDRESS]`` and ``--ray-cpus`` on a subcommand whose ``what`` runs as Ray tasks."""
    p.add_argument(
        "--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
        help=f"{what} as Ray tasks: a local Ray without ADDRESS, the cluster at ADDRESS (auto, HOST:PORT or ray://HOST:PORT) with one",
    )  # fmt: skip
    p.add_argument("--ray-cpus", type=int_in("--ray-cpus", 1, 4096), default=None, help="with --ray and no address: the local Ray's workers (default: every core)")


def check_ray(args) -> None:
    """UsageError for a ``--ray`` address that is none, or ``--ray-cpus`` without a local Ray."""
    ray = getattr(args, "ray", None)
    if ray not in (None, "local", "auto") and not RAY_ADDRESS.fullmatch(ray):
        raise UsageError(f"--ray: {ray!r} is not a Ray address (auto, HOST:PORT or ray://HOST:PORT)")
    if getattr(args, "ray_cpus", None) is not None and ray != "local":
        raise UsageError("--ray-cpus sizes a local Ray: give it with --ray and no address")
