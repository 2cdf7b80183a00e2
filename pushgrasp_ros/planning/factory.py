"""One way to build a planner from the config files: the CLI, the node, the benchmarks and the bag tools all use it."""

from __future__ import annotations

from pathlib import Path

from pushgrasp_ros.capture.store import RegionStore
from pushgrasp_ros.catalog import DEFAULT_TOLERANCE, load_catalog
from pushgrasp_ros.config import ConfigError, load_capture_config
from pushgrasp_ros.planning.config import load_planner_config
from pushgrasp_ros.planning.planner import Planner
from pushgrasp_ros.robot.config import RobotConfig, load_robot_config
from pushgrasp_ros.robot.model import RobotModel

#: ``catalog=`` value that plans every object with its detected dimensions.
NO_CATALOG = "none"


def build_planner(
    *,
    robot: str | None = None,
    robot_config: str | Path | None = None,
    robot_model: RobotModel | None = None,
    planner_config: str | Path | None = None,
    capture_config: str | Path | None = None,
    catalog: str | Path | None = None,
    catalog_tolerance: float = DEFAULT_TOLERANCE,
    cache_dir: str | Path | None = None,
    progress_factory=None,
    on_region_done=None,
    scene_config: RobotConfig | None = None,
) -> Planner:
    """A planner from ``config/``'s files (or the given ones); raises ``ConfigError`` naming a bad file.

    ``robot``: a name of ``config/robots/`` (default the WAM) or ``robot_config``
    one's own file; ``robot_model``: an already loaded model (both ignored then).
    ``scene_config``: a scene's robot set-up (its table, base and start joints:
    :meth:`Scene.robot_config`).  ``catalog``: a catalog file, ``"none"`` for
    no catalog, default ``config/objects.yaml``.  ``on_region_done(info)``:
    called by the region store's background worker after each region.
    """
    if robot_model is None:
        config = scene_config or load_robot_config(robot_config, robot)
        robot_model = RobotModel(config)
    options = load_planner_config(planner_config)
    if options.approach.planner == "vamp":
        from pushgrasp_ros.robot import vamp_approach

        if (why := vamp_approach.unavailable(robot_model)) is not None:
            raise ConfigError(f"{planner_config or 'planner config'}: approach.planner: vamp: {why}")
    bounds, grid = load_capture_config(capture_config)
    cat = None if catalog == NO_CATALOG else load_catalog(catalog, catalog_tolerance)
    store = RegionStore(bounds, grid, robot_model.hand, cache_dir, progress_factory=progress_factory, on_done=on_region_done)
    return Planner(robot_model, options, bounds=bounds, grid=grid, cache_dir=cache_dir, catalog=cat, store=store)
