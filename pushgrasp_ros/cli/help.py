"""Help text for options that several subcommands share, filled in where an option says nothing itself."""

from __future__ import annotations

import argparse

#: Help for options that several subcommands share (by argparse dest), and for a few by
#: (subcommand, dest); :func:`document` fills in what an option does not say itself and
#: appends every option's default.
SHARED_HELP = {
    "aperture": "hand aperture, fingertip to fingertip (m)",
    "seed": "seed of the random draws (pose samples, IK restarts, trials)",
    "robot_config": "a robot file (config/robots/*.yaml format) instead of --robot's",
    "planner_config": "planner config YAML (default: config/planner.yaml)",
    "cache_dir": "capture-region cache directory (default: $PUSHGRASP_CACHE_DIR, else ~/.cache/pushgrasp)",
    "out": "write the JSON here instead of stdout",
    "storage": "bag storage format",
    "planner": "pushgrasp (push-grasps) or tsr (the static-grasp baseline)",
    "scene": "scene YAML (default: the built-in default scene)",
    "goal": "goal object id (default: the scene's goal)",
}


COMMAND_HELP = {
    ("ik", "pose"): "target tool pose in the world: position (m) and quaternion",
    ("ik", "restarts"): "random restarts after the seeded attempt",
    ("check", "aperture"): "hand aperture (m); default: fingers at 0",
    ("cache warm", "json"): "write the summary here (default: stdout)",
    ("validate-plan", "scene"): "scene YAML to plan in",
    ("validate-plan", "trials"): "MuJoCo pushes on true poses drawn from the uncertainty",
    ("validate-plan", "json"): "write the report here (default: stdout)",
    ("call", "goal"): "id of the detected object to grasp",
    ("call", "planner"): "pushgrasp or tsr (default: the node's default_planner)",
    ("call", "time_budget"): "planning budget in seconds (0: the node's time_budget)",
    ("call", "service"): "the node's service name",
    ("call", "timeout"): "seconds to wait for the answer",
    ("call", "json"): "print the whole response as JSON",
    ("publish", "scene"): "scene YAML whose objects to publish (default: the built-in default scene)",
    ("publish", "topic"): "DetectedObjectArray topic",
    ("publish", "frame_id"): "header frame of the detections (the node's frame_id)",
    ("demo", "scene"): "scene YAML (default: the built-in default scene)",
    ("demo", "out"): "directory for plan_service.json, plan_service.png, plan.html and node.log",
    ("bag record", "out"): "the bag to create (a directory that must not exist yet)",
    ("bag play", "bag"): "the bag to play",
    ("bag play", "rate"): "playback speed factor",
    ("bag play", "loop"): "play again and again until Ctrl-C",
    ("bag plan", "bag"): "the bag of detections to plan for",
    ("bag plan", "out"): "the new bag: inputs, requests and results",
    ("bag example", "out"): "the bag to create",
    ("bench", "what"): "which benchmark",
    ("push-distance", "out"): "write the JSON here instead of stdout",
}


def document(parser: argparse.ArgumentParser, path: str = "") -> None:
    """Fill in missing option help (:data:`SHARED_HELP`, :data:`COMMAND_HELP`) and show every default."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                document(sub, f"{path} {name}".strip())
            continue
        if isinstance(action, argparse._HelpAction):
            continue
        if not action.help:
            action.help = COMMAND_HELP.get((path, action.dest)) or SHARED_HELP.get(action.dest)
        shown = action.help and ("default" in action.help or "%(default)" in action.help)
        if action.option_strings and not any(action.default is v for v in (None, False, argparse.SUPPRESS)) and not shown:
            action.help = f"{action.help or ''} (default: %(default)s)".strip()
