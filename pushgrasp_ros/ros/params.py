"""The planning node's ROS parameters (declared with types, ranges and descriptions) and its statuses."""

from __future__ import annotations

import math

from pushgrasp_msgs.srv import PlanPushGrasp
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult

from pushgrasp_ros.planning.options import Outcome
from pushgrasp_ros.robot.config import robot_names

Response = PlanPushGrasp.Response
STATUS = {
    Outcome.SUCCESS: Response.SUCCESS,
    Outcome.NO_PLAN: Response.NO_PLAN,
    Outcome.INVALID_INPUT: Response.INVALID_INPUT,
    Outcome.TIMEOUT: Response.TIMEOUT,
}

PARAMS = {
    # name: (default, description, range or choices)
    "detections_topic": ("detections", "DetectedObjectArray input topic", None),
    "detections_3d_topic": ("detections_3d", "vision_msgs/Detection3DArray input topic (the latest set from it or detections_topic is the scene)", None),
    "min_score": (0.0, "vision_msgs detections whose best hypothesis scores below this are dropped", (0.0, 1.0)),
    "default_sigma": ([0.01, 0.01, 0.1], "prior std devs (x m, y m, yaw rad) of a vision_msgs detection whose pose covariance is all zero", (0.0, 1.0)),
    "joint_states_topic": ("joint_states", "JointState input topic (start configuration)", None),
    "trajectory_topic": ("planned_trajectory", "JointTrajectory output topic", None),
    "markers_topic": ("markers", "MarkerArray output topic for RViz", None),
    "robot_description_topic": ("robot_description", "std_msgs/String output topic (transient local): the URDF with a frame_id link at the robot's mounting", None),
    "service_name": ("plan_push_grasp", "PlanPushGrasp service name", None),
    "action_name": ("plan_push_grasp", "PlanPushGrasp action name (pushgrasp_msgs/action/PlanPushGrasp: the service's request and answer, with feedback and cancel)", None),
    "frame_id": ("world", "frame of detections and outputs (the table frame)", None),
    "detection_timeout": (10.0, "seconds after which a detection set is stale", (0.1, 3600.0)),
    "joint_state_timeout": (2.0, "seconds after which the last joint state is not used as start", (0.0, 3600.0)),
    "default_samples": (30, "pose samples per object when a request says 0", (1, 500)),
    "max_samples": (500, "most pose samples per object a request may ask for", (1, 5000)),
    "max_objects": (64, "most objects in a detection set", (1, 1000)),
    "max_sample_poses": (1000, "most distinct pose samples of all objects together (each a collision object)", (1, 20000)),
    "time_budget": (5.0, "planning time budget (s) when a request says 0", (0.1, 120.0)),
    "default_planner": ("pushgrasp", "planner when a request leaves it empty: pushgrasp, tsr or rearrange", ("pushgrasp", "tsr", "rearrange")),
    "sequence_topic": ("planned_sequence", "PlanPushGraspResponse output topic: every successful plan, its actions in order (a sequence's trajectories go here, not to trajectory_topic)", None),
    "checks": ("samples", "samples: every obstacle sample is a wall; risk: bound the collision estimate's 95 % upper end by max_collision_risk", ("samples", "risk")),
    "seed": (0, "seed of the pose samples and IK restarts", (0, 2**31 - 1)),
    "max_collision_risk": (0.05, "reject plans whose trajectory touches another object in more of 1000 fresh pose draws", (0.0, 1.0)),
    "min_capture_estimate": (0.0, "plan only pushes that capture at least this share of 1000 fresh goal samples (0: every planner sample, the paper's)", (0.0, 1.0)),
    "support_friction": (0.6, "object-table friction up to which no push may tip the goal over: capture lines whose first contact with the hand is higher than half-width / support_friction are left out (0: nothing tips)", (0.0, 2.0)),
    "clearance": (0.005, "distance (m) kept between the hand at a static grasp or push start and every obstacle pose sample (from the goal's: the robot file's grasp.palm_clearance)", (0.0, 0.05)),
    "view_dir": ("", "write a 3-D view (self-contained HTML, pushgrasp view) of every successful plan into this directory; empty: off (read-only: set at start)", None),
    "view_keep": (20, "how many of its newest 3-D views the node keeps in view_dir; older ones are deleted (read-only: set at start)", (1, 1000)),
    "robot": ("wam_barrett", "the robot: a name of config/robots/ (wam_barrett, panda)", tuple(robot_names())),
    "robot_config": ("", "a robot file (config/robots/*.yaml format) instead of robot's (empty: config/robots/<robot>.yaml)", None),
    "planner_config": ("", "planner config YAML (empty: config/planner.yaml)", None),
    "capture_config": ("", "capture-region config YAML (empty: config/capture.yaml)", None),
    "catalog": ("", "object catalog YAML (empty: config/objects.yaml; 'none': no catalog)", None),
    "catalog_tolerance": (0.005, "largest dimension difference (m) for a detection to match a catalog entry", (0.0, 0.05)),
    "warm_catalog": (True, "load or compute every catalog object's capture regions in the background at start", None),
}
#: Read-only (set at start): what names a path or a name others reach the node by, or changes what it
#: writes, so that no DDS peer on the domain can point the node's files elsewhere at run time.
STARTUP_ONLY = {"robot", "catalog", "catalog_tolerance", "warm_catalog", "service_name", "action_name", "view_dir", "view_keep"}


def descriptor(name: str, default, desc: str, rng) -> ParameterDescriptor:
    d = ParameterDescriptor(name=name, description=desc, read_only=name.endswith("_config") or name.endswith("_topic") or name in STARTUP_ONLY)
    if isinstance(default, bool):
        d.type = ParameterType.PARAMETER_BOOL
    elif isinstance(default, list):
        d.type = ParameterType.PARAMETER_DOUBLE_ARRAY
    elif isinstance(default, float) and rng:
        d.type = ParameterType.PARAMETER_DOUBLE
        d.floating_point_range = [FloatingPointRange(from_value=float(rng[0]), to_value=float(rng[1]), step=0.0)]
    elif isinstance(default, int) and rng:
        d.type = ParameterType.PARAMETER_INTEGER
        d.integer_range = [IntegerRange(from_value=int(rng[0]), to_value=int(rng[1]), step=1)]
    else:
        d.type = ParameterType.PARAMETER_STRING
        if rng:
            d.additional_constraints = "one of: " + ", ".join(rng)
    return d


def check_params(params) -> SetParametersResult:
    """The node's check of new parameter values: a number in its range, one of a choice."""
    for prm in params:
        spec = PARAMS.get(prm.name)
        if spec is None:
            continue
        default, _, rng = spec
        v = prm.value
        if isinstance(default, list):
            vals = list(v) if isinstance(v, list | tuple) else None
            if vals is None or len(vals) != len(default) or not all(isinstance(x, float | int) and math.isfinite(x) and rng[0] <= x <= rng[1] for x in vals):
                return SetParametersResult(successful=False, reason=f"{prm.name} must be {len(default)} numbers in [{rng[0]}, {rng[1]}], got {v!r}")
        if isinstance(default, float) and rng and not (isinstance(v, float | int) and math.isfinite(v) and rng[0] <= v <= rng[1]):
            return SetParametersResult(successful=False, reason=f"{prm.name} must be a number in [{rng[0]}, {rng[1]}], got {v!r}")
        if isinstance(default, int) and not isinstance(default, bool) and rng and not isinstance(default, float):
            if not (isinstance(v, int) and rng[0] <= v <= rng[1]):
                return SetParametersResult(successful=False, reason=f"{prm.name} must be an integer in [{rng[0]}, {rng[1]}], got {v!r}")
        if isinstance(default, str) and rng and v not in rng:
            return SetParametersResult(successful=False, reason=f"{prm.name} must be one of {', '.join(rng)}, got {v!r}")
    return SetParametersResult(successful=True)
