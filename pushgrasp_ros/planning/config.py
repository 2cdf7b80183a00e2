"""``config/planner.yaml`` -> :class:`PlannerOptions` (unknown keys rejected)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from pushgrasp_ros.config import CONFIG_DIR, ConfigError, check_sections, read_yaml_mapping
from pushgrasp_ros.planning.options import PlannerOptions

DEFAULT_PLANNER_CONFIG = CONFIG_DIR / "planner.yaml"

_SCHEMA = {
    "search": {"direction_step_deg", "apertures", "offset_step", "backoff_margin", "min_push"},
    "samples": {"default", "fresh"},
    "budget": {"time", "max_full_checks", "ik_restarts", "fallback_time", "max_sample_poses"},
    "grasp": {"lift_height", "min_capture_estimate"},
    "approach": {"time_limit", "max_iterations", "planner"},
    "trajectory": {"push_speed", "push_accel"},
    "safety": {"clearance", "arm_table_clearance", "max_collision_risk", "collision_draws", "support_friction"},
}


def load_planner_config(path: str | Path | None = None) -> PlannerOptions:
    path = Path(path) if path else DEFAULT_PLANNER_CONFIG
    doc = check_sections(str(path), read_yaml_mapping(path), _SCHEMA)
    g = lambda sec, key, default: doc[sec].get(key, default)  # noqa: E731
    base = PlannerOptions()
    try:
        return PlannerOptions(
            direction_step_deg=float(g("search", "direction_step_deg", base.direction_step_deg)),
            apertures=tuple(float(a) for a in doc["search"]["apertures"]) if "apertures" in doc["search"] else None,
            offset_step=float(g("search", "offset_step", base.offset_step)),
            backoff_margin=float(g("search", "backoff_margin", base.backoff_margin)),
            min_push=float(g("search", "min_push", base.min_push)),
            samples=int(g("samples", "default", base.samples)),
            fresh_samples=int(g("samples", "fresh", base.fresh_samples)),
            time_budget=float(g("budget", "time", base.time_budget)),
            max_full_checks=int(g("budget", "max_full_checks", base.max_full_checks)),
            ik_restarts=int(g("budget", "ik_restarts", base.ik_restarts)),
            fallback_time=float(g("budget", "fallback_time", base.fallback_time)),
            max_sample_poses=int(g("budget", "max_sample_poses", base.max_sample_poses)),
            clearance=float(g("safety", "clearance", base.clearance)),
            arm_table_clearance=float(g("safety", "arm_table_clearance", base.arm_table_clearance)),
            max_collision_risk=float(g("safety", "max_collision_risk", base.max_collision_risk)),
            collision_draws=int(g("safety", "collision_draws", base.collision_draws)),
            support_friction=float(g("safety", "support_friction", base.support_friction)),
            lift_height=float(g("grasp", "lift_height", base.lift_height)),
            min_capture_estimate=float(g("grasp", "min_capture_estimate", base.min_capture_estimate)),
            approach=replace(
                base.approach, time_limit=float(g("approach", "time_limit", base.approach.time_limit)), max_iterations=int(g("approach", "max_iterations", base.approach.max_iterations)),
                planner=str(g("approach", "planner", base.approach.planner)),
            ),  # fmt: skip
            trajectory=replace(base.trajectory, push_speed=float(g("trajectory", "push_speed", base.trajectory.push_speed)), push_accel=float(g("trajectory", "push_accel", base.trajectory.push_accel))),
        )
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{path}: {exc}") from None
