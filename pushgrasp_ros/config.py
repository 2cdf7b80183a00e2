"""Typed YAML configuration: files load into the core's frozen dataclasses.

Unknown keys, missing sections and bad values are errors that name the key.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import yaml

SOURCE_ROOT = Path(__file__).resolve().parent.parent


def share_dir(package: str, source: Path, marker: str) -> Path:
    """A package's data: ``source`` in a source tree (editable install), else its installed share.

    ``source`` counts when it holds ``marker``.  Installed: ``<prefix>/share/<package>``
    of this interpreter (pip or colcon into a venv), else the ament index's
    (a sourced ROS workspace).
    """
    if (source / marker).exists():
        return source
    installed = Path(sys.prefix) / "share" / package
    if (installed / marker).exists():
        return installed
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(package))
    except Exception:  # noqa: BLE001 - no ament index: report the source layout's path
        return source


CONFIG_DIR = share_dir("pushgrasp_ros", SOURCE_ROOT, "config/pushgrasp.yaml") / "config"
DEFAULT_SCENE = CONFIG_DIR / "scenes" / "default.yaml"
DEFAULT_PARAMS = CONFIG_DIR / "pushgrasp.yaml"
DEFAULT_CAPTURE_CONFIG = CONFIG_DIR / "capture.yaml"


class ConfigError(ValueError):
    """A configuration file that does not match its schema."""


#: libyaml's loader where PyYAML has it (the same documents, 5-10x faster than the pure-Python one).
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(text: str):
    """``yaml.safe_load`` with :data:`SAFE_LOADER`."""
    return yaml.load(text, Loader=SAFE_LOADER)  # noqa: S506 - a safe loader


def read_yaml_mapping(path: Path) -> dict:
    """A YAML file whose top level is a mapping (empty file: {}); ConfigError naming the file otherwise."""
    try:
        doc = load_yaml(path.read_text()) or {}
    except OSError as exc:
        raise ConfigError(f"cannot read config {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path} is not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise ConfigError(f"{path}: top level must be a mapping")
    return doc


def check_sections(where: str, doc: dict, schema: dict[str, set[str]]) -> dict[str, dict]:
    """Check ``doc``'s sections and their keys against ``schema``; returns each section (missing: {})."""
    unknown = set(doc) - set(schema)
    if unknown:
        raise ConfigError(f"{where}: unknown section(s) {', '.join(sorted(map(str, unknown)))}; allowed: {', '.join(schema)}")
    return {name: _section(doc, name, keys, where) for name, keys in schema.items()}


def _section(doc: dict, name: str, allowed: set[str], where: str) -> dict:
    sec = doc.get(name, {}) or {}
    if not isinstance(sec, dict):
        raise ConfigError(f"{where}: '{name}' must be a mapping")
    unknown = set(sec) - allowed
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) in '{name}': {', '.join(sorted(unknown))}; allowed: {', '.join(sorted(allowed))}")
    return sec


def load_capture_config(path: str | Path | None = None):
    """Read ``bounds`` and ``grid`` from a capture config file: (ParameterBounds, GridOptions)."""
    from pushgrasp_ros.capture.region import GridOptions, ParameterBounds  # here: the CLI starts without scipy

    path = Path(path) if path else DEFAULT_CAPTURE_CONFIG
    where = str(path)
    secs = check_sections(where, read_yaml_mapping(path), {"bounds": {"mu_max", "mu_levels", "c_fractions", "step"}, "grid": {"dmax", "dy", "dtheta_deg"}})
    b, g = secs["bounds"], secs["grid"]
    try:
        bounds = ParameterBounds(
            mu_max=float(b.get("mu_max", ParameterBounds.mu_max)),
            mu_levels=int(b.get("mu_levels", ParameterBounds.mu_levels)),
            c_fractions=tuple(float(v) for v in b.get("c_fractions", ParameterBounds.c_fractions)),
            step=float(b.get("step", ParameterBounds.step)),
        )
        grid = GridOptions(
            dmax=float(g.get("dmax", GridOptions.dmax)),
            dy=float(g.get("dy", GridOptions.dy)),
            dtheta=math.radians(float(g.get("dtheta_deg", math.degrees(GridOptions.dtheta)))),
        )
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: {exc}") from None
    return bounds, grid
