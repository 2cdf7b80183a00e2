"""Every option of every subcommand, given a bad value, exits 2 with a message: never a traceback, never work done.

The cases are checked against the parser itself: an option added without a
bad-value case here fails :func:`test_every_option_has_a_bad_value_case`.
"""

import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

from pushgrasp_ros.cli.main import build_parser

EXE = [sys.executable, "-m", "pushgrasp_ros.cli.main"]
NOPE = "NOPE/missing.yaml"  # an input file that does not exist
BADDIR = "BADDIR"  # an output that cannot be created: below a regular file
POSES = ["--poses", "POSES"]
SEVEN = ["0", "0.3", "0", "2.6", "0", "0.5", "0"]

# (subcommand words, option): the argument lists that give it a bad value (other arguments valid).
CASES = {
    ("hand", "--aperture"): [["hand", "--aperture", "5"]],
    ("hand", "--out"): [["hand", "--out", BADDIR]],
    **{
        (cmd, opt): [[cmd, *extra, opt, val]]
        for cmd, extra in (("capture-region", []), ("push-distance", POSES), ("validate-capture", []))
        for opt, val in (
            ("--object", "cylinder:radius=-1,height=0.1"),
            ("--aperture", "-0.1"),
            ("--dmax", "0"),
            ("--config", NOPE),
            ("--mu-c", "-1"),
            ("--cache-dir", BADDIR),
            ("--workers", "0"),
            ("--integrator", "fast"),
            ("--support-friction", "3"),
        )
    },
    ("capture-region", "--png"): [["capture-region", "--png", BADDIR]],
    ("compare-hands", "--object"): [["compare-hands", "--object", "cone:r=1"]],
    ("compare-hands", "--robots"): [["compare-hands", "--robots", "nope"]],
    ("compare-hands", "--config"): [["compare-hands", "--config", NOPE]],
    ("compare-hands", "--cache-dir"): [["compare-hands", "--cache-dir", BADDIR]],
    ("compare-hands", "--png"): [["compare-hands", "--png", BADDIR]],
    ("capture-region", "--json"): [["capture-region", "--json", BADDIR]],
    ("push-distance", "--poses"): [["push-distance", "--poses", NOPE]],
    ("push-distance", "--out"): [["push-distance", *POSES, "--out", BADDIR]],
    ("validate-capture", "--trials"): [["validate-capture", "--trials", "0"]],
    ("validate-capture", "--pressures"): [["validate-capture", "--pressures", "rim,bogus"]],
    ("validate-capture", "--mu-values"): [["validate-capture", "--mu-values", "0.1,x"], ["validate-capture", "--mu-values", "-0.2"]],
    ("validate-capture", "--seed"): [["validate-capture", "--seed", "-1"]],
    ("validate-capture", "--png"): [["validate-capture", "--png", BADDIR]],
    ("validate-capture", "--json"): [["validate-capture", "--json", BADDIR]],
    ("ik", "--pose"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "0"], ["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "nan"]],
    ("ik", "--seed-joints"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--seed-joints", "0", "0"]],
    ("ik", "--aperture"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--aperture", "5"]],
    ("ik", "--restarts"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--restarts", "0"]],
    ("ik", "--seed"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--seed", "-1"]],
    ("ik", "--robot-config"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--robot-config", NOPE]],
    ("ik", "--out"): [["ik", "--pose", "0.5", "0", "0.8", "0", "0", "0", "1", "--out", BADDIR]],
    ("view", "--scene"): [["view", "--scene", NOPE, "--html", "out/x.html"]],
    ("view", "--plan"): [["view", "--plan", NOPE], ["view", "--plan", "README.md"]],
    ("view", "--html"): [["view", "--html", BADDIR]],
    ("view", "--samples"): [["view", "--samples", "-1"], ["view", "--samples", "501"]],
    ("view", "--seed"): [["view", "--seed", "-1"]],
    ("view", "--robot-config"): [["view", "--robot-config", NOPE]],
    ("urdf", "--frame-id"): [["urdf", "--frame-id", ""], ["urdf", "--frame-id", "wam_base"]],
    ("urdf", "--robot-config"): [["urdf", "--robot-config", NOPE]],
    ("urdf", "--out"): [["urdf", "--out", BADDIR]],
    ("check", "--scene"): [["check", "--scene", NOPE, "--joints", *SEVEN]],
    ("check", "--joints"): [["check", "--scene", "config/scenes/default.yaml", "--joints", "0", "0"]],
    ("check", "--aperture"): [["check", "--scene", "config/scenes/default.yaml", "--joints", *SEVEN, "--aperture", "5"]],
    ("check", "--robot-config"): [["check", "--scene", "config/scenes/default.yaml", "--joints", *SEVEN, "--robot-config", NOPE]],
    ("check", "--out"): [["check", "--scene", "config/scenes/default.yaml", "--joints", *SEVEN, "--out", BADDIR]],
    **{
        (cmd, opt): [[cmd, *extra, opt, val]]
        for cmd, extra in (("plan", []), ("validate-plan", ["--scene", "config/scenes/default.yaml"]), ("simulate", []))
        for opt, val in (
            ("--goal", "nope"),
            ("--seed", "-1"),
            ("--json", BADDIR),
            ("--planner-config", NOPE),
            ("--robot-config", NOPE),
            ("--cache-dir", BADDIR),
            ("--catalog", NOPE),
            ("--catalog-tolerance", "1"),
        )
    },
    ("simulate", "--scene"): [["simulate", "--scene", NOPE]],
    ("simulate", "--plan"): [["simulate", "--plan", NOPE], ["simulate", "--plan", "README.md"], ["simulate", "--plan", "config/planner.yaml"]],
    ("simulate", "--planner"): [["simulate", "--planner", "bogus"]],
    ("simulate", "--trials"): [["simulate", "--trials", "0"]],
    ("simulate", "--filmstrip"): [["simulate", "--filmstrip", BADDIR]],
    ("sim", "--scene"): [["sim", "--scene", NOPE]],
    ("sim", "--goal"): [["sim", "--goal", "nope"]],
    ("sim", "--seed"): [["sim", "--seed", "-1"]],
    ("sim", "--frame-id"): [["sim", "--frame-id", ""], ["sim", "--frame-id", "a b"]],
    ("plan", "--scene"): [["plan", "--scene", NOPE]],
    ("plan", "--planner"): [["plan", "--planner", "bogus"]],
    ("plan", "--png"): [["plan", "--png", BADDIR]],
    ("plan", "--checks"): [["plan", "--checks", "all"]],
    ("bench", "--tiers"): [["bench", "clutter", "--tiers", "attic"]],
    ("bench", "--seeds"): [["bench", "clutter", "--seeds", "-1"], ["bench", "table1", "--seeds", "1"]],
    ("bench", "--clutter-trials"): [["bench", "clutter", "--clutter-trials", "-1"]],
    ("plan", "--time-budget"): [["plan", "--time-budget", "0"], ["plan", "--time-budget", "nan"]],
    ("validate-plan", "--scene"): [["validate-plan", "--scene", NOPE]],
    ("validate-plan", "--trials"): [["validate-plan", "--scene", "config/scenes/default.yaml", "--trials", "0"]],
    ("cache warm", "--object"): [["cache", "warm", "--object", "teapot"]],
    ("cache warm", "--planner-config"): [["cache", "warm", "--planner-config", NOPE]],
    ("cache warm", "--config"): [["cache", "warm", "--config", NOPE]],
    ("cache warm", "--cache-dir"): [["cache", "warm", "--cache-dir", BADDIR]],
    ("cache warm", "--catalog"): [["cache", "warm", "--catalog", NOPE]],
    ("cache warm", "--json"): [["cache", "warm", "--object", "bottle", "--json", BADDIR]],
    ("serve", "--params"): [["serve", "--params", NOPE]],
    ("run", "--goal"): [["run", "--goal", ""]],
    ("run", "--planner"): [["run", "--goal", "x", "--planner", "bogus"]],
    ("run", "--max-attempts"): [["run", "--goal", "x", "--max-attempts", "0"]],
    ("run", "--time-budget"): [["run", "--goal", "x", "--time-budget", "-1"], ["run", "--goal", "x", "--time-budget", "nan"]],
    ("run", "--check"): [["run", "--goal", "x", "--check", "bogus"]],
    ("run", "--lift-check"): [["run", "--goal", "x", "--lift-check", "-0.1"]],
    ("run", "--controller"): [["run", "--goal", "x", "--controller", "bad name!"]],
    ("run", "--wait"): [["run", "--goal", "x", "--wait", "0"]],
    ("sim", "--disturb"): [["sim", "--disturb", "nan"]],
    ("sim", "--robot"): [["sim", "--robot", "nope"]],
    ("bench", "--attempts"): [["bench", "closed-loop", "--attempts", "0"]],
    ("bench", "--cells"): [["bench", "closed-loop", "--cells", "sigma5-none"]],
    ("call", "--goal"): [["call", "--goal", ""]],
    ("call", "--planner"): [["call", "--goal", "x", "--planner", "bogus"]],
    ("call", "--samples"): [["call", "--goal", "x", "--samples", "-5"], ["call", "--goal", "x", "--samples", "4294967296"]],
    ("call", "--time-budget"): [["call", "--goal", "x", "--time-budget", "-1"]],
    ("call", "--service"): [["call", "--goal", "x", "--service", "bad name!"]],
    ("call", "--timeout"): [["call", "--goal", "x", "--timeout", "0"]],
    ("publish", "--scene"): [["publish", "--scene", NOPE]],
    ("publish", "--topic"): [["publish", "--topic", "bad topic!"]],
    ("publish", "--frame-id"): [["publish", "--frame-id", ""]],
    ("publish", "--duration"): [["publish", "--duration", "-1"]],
    ("publish", "--rate"): [["publish", "--rate", "0"]],
    ("demo", "--scene"): [["demo", "--scene", NOPE]],
    ("demo", "--out"): [["demo", "--out", BADDIR]],
    ("bag record", "out"): [["bag", "record", "EXISTING", "--duration", "1"]],
    ("bag record", "--duration"): [["bag", "record", "OUT", "--duration", "-1"]],
    ("bag record", "--storage"): [["bag", "record", "OUT", "--duration", "1", "--storage", "bogus"]],
    ("bag play", "bag"): [["bag", "play", NOPE]],
    ("bag play", "--wait"): [["bag", "play", "BAG", "--wait", "-1"]],
    ("bag play", "--rate"): [["bag", "play", "BAG", "--rate", "0"]],
    ("bag plan", "bag"): [["bag", "plan", NOPE, "OUT"]],
    ("bag plan", "out"): [["bag", "plan", "BAG", "EXISTING"], ["bag", "plan", "BAG", BADDIR]],
    ("bag plan", "--goal"): [["bag", "plan", "BAG", "OUT", "--goal", "nope"]],
    ("bag plan", "--storage"): [["bag", "plan", "BAG", "OUT", "--storage", "bogus"]],
    ("bag plan", "--seed"): [["bag", "plan", "BAG", "OUT", "--seed", "-1"]],
    ("bag example", "out"): [["bag", "example", "EXISTING"], ["bag", "example", BADDIR]],
    ("bag example", "--storage"): [["bag", "example", "OUT", "--storage", "bogus"]],
    ("bench", "what"): [["bench", "bogus"]],
    ("bench", "--scenes-per-cell"): [["bench", "table1", "--scenes-per-cell", "0"], ["bench", "execution", "--scenes-per-cell", "0"]],
    ("bench", "--out"): [["bench", "table1", "--scenes-per-cell", "1", "--out", BADDIR]],
    ("bench", "--trials"): [["bench", "execution", "--trials", "0"]],
    ("bench", "--obstacles"): [["bench", "table1", "--obstacles", "bogus"], ["bench", "execution", "--obstacles", "both"]],
    ("bench", "--high-gap"): [["bench", "table1", "--high-gap", "0.05", "0.01"], ["bench", "table1", "--high-gap", "nan", "0.01"]],
    ("bench", "--repeats"): [["bench", "mechanics", "--repeats", "0"]],
    ("bench", "--boxes"): [["bench", "mechanics", "--boxes", "-1"]],
    ("bench", "--problems"): [["bench", "robot", "--problems", "0"]],
    ("bench", "--requests"): [["bench", "service", "--requests", "0"]],
    ("bench", "--seed"): [["bench", "robot", "--seed", "-1"], ["bench", "table1", "--seed", "x"]],
    ("bench", "--goal"): [
        ["bench", "table1", "--goal", "nope"], ["bench", "robot", "--goal", "juice_box"], ["bench", "table1", "--goal", "juice_box,juice_bottle"],
        ["bench", "execution", "--3d", "--goal", "juice_box,nope"],
    ],  # fmt: skip
    ("bench", "--ray"): [["bench", "robot", "--ray"], ["bench", "table1", "--ray", "no such address"]],
    ("bench", "--ray-cpus"): [["bench", "table1", "--ray-cpus", "0"], ["bench", "table1", "--ray-cpus", "2"]],
    ("cache warm", "--ray"): [["cache", "warm", "--ray", "no such address"]],
    ("cache warm", "--ray-cpus"): [["cache", "warm", "--ray-cpus", "0"], ["cache", "warm", "--ray-cpus", "2"]],
    ("bench", "--robot"): [["bench", "table1", "--robot", "nope"], ["bench", "mechanics", "--robot", "panda"], ["bench", "execution", "--robot", "panda"]],
    # --robot: a name not in config/robots/, or given with --robot-config.
    **{
        (cmd, "--robot"): [[*cmd.split(), *extra, "--robot", "nope"], [*cmd.split(), *extra, "--robot", "panda", "--robot-config", "config/robots/panda.yaml"]]
        for cmd, extra in (
            ("hand", []), ("capture-region", []), ("push-distance", POSES), ("validate-capture", []),
            ("ik", ["--pose", "0.5", "0", "0.8", "0", "0", "0", "1"]), ("urdf", []), ("view", []),
            ("check", ["--scene", "config/scenes/default.yaml", "--joints", *SEVEN]), ("plan", []),
            ("validate-plan", ["--scene", "config/scenes/default.yaml"]), ("simulate", []), ("cache warm", []),
        )
    },
    **{(cmd, "--robot-config"): [[cmd, *extra, "--robot-config", NOPE]] for cmd, extra in (("hand", []), ("capture-region", []), ("push-distance", POSES), ("validate-capture", []))},
    ("cache warm", "--robot-config"): [["cache", "warm", "--robot-config", "config/planner.yaml"]],
}


def _options(parser: argparse.ArgumentParser, words=()):
    """(subcommand words, option or positional) for every argument that takes a value."""
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for name, sub in a.choices.items():
                yield from _options(sub, (*words, name))
        elif not isinstance(a, argparse._HelpAction) and a.nargs != 0:
            yield " ".join(words), a.option_strings[-1] if a.option_strings else a.dest


def test_every_option_has_a_bad_value_case():
    options = set(_options(build_parser()))
    assert options - set(CASES) == set(), "options without a bad-value case"
    assert set(CASES) - options == set(), "cases for options that do not exist"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    from pushgrasp_ros.ros import bags

    d = tmp_path_factory.mktemp("bad-values")
    (d / "existing").mkdir()
    (d / "a-file").write_text("not a directory")
    (d / "poses.json").write_text(json.dumps([[0.05, 0.0, 0.0]]))
    bags.write_example(d / "bag")
    return d


def _resolve(args, d):
    subs = {"POSES": str(d / "poses.json"), "EXISTING": str(d / "existing"), "BAG": str(d / "bag"), "OUT": str(d / "out-never"), BADDIR: str(d / "a-file" / "sub" / "out")}
    return [subs.get(a, str(d / a) if a == NOPE else a) for a in args]


def _run(args, d):
    env = dict(os.environ, PUSHGRASP_CACHE_DIR=str(d / "cache"), ROS_DOMAIN_ID=str(100 + os.getpid() % 100))
    return subprocess.run(EXE + _resolve(args, d), capture_output=True, text=True, env=env, timeout=120, cwd=os.getcwd())


def test_bad_values_exit_2_with_a_message_and_do_nothing(workdir):
    cases = [(key, args) for key, arglists in sorted(CASES.items()) for args in arglists]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda c: _run(c[1], workdir), cases))
    bad = []
    for (key, args), p in zip(cases, results, strict=True):
        if p.returncode != 2 or "error:" not in p.stderr or "Traceback" in p.stderr:
            bad.append(f"{' '.join(key)}: {' '.join(args)} -> exit {p.returncode}: {p.stderr.strip()[-300:]}")
    assert not bad, "\n".join(bad)
    assert not (workdir / "out-never").exists()
    assert not list((workdir / "existing").iterdir())
