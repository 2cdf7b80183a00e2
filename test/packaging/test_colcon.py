"""The repository as a ROS 2 package: colcon builds both packages in a workspace, the installed
node runs from the install space and answers, and the launch file names what the code has."""

import json
import os
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)
DOMAIN = str(200 + os.getpid() % 30)


def _source_files() -> list[str]:
    """What a clone holds (tracked and untracked, not ignored): the workspace's copy of the repository."""
    out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, capture_output=True, text=True, check=True)
    return [f for f in out.stdout.splitlines() if (ROOT / f).is_file()]


def _readme_colcon_command() -> str:
    """The build command the README documents (the test runs exactly that)."""
    for line in (ROOT / "README.md").read_text().splitlines():
        if line.strip().startswith("colcon build"):
            return line.strip()
    pytest.fail("README shows no `colcon build` command")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    ws = tmp_path_factory.mktemp("ws")
    src = ws / "src" / "pushgrasp"
    for f in _source_files():
        (src / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, src / f)
    env = dict(os.environ, PATH=f"{VENV / 'bin'}{os.pathsep}{os.environ['PATH']}", AMENT_PREFIX_PATH=str(VENV), CMAKE_PREFIX_PATH=str(VENV))
    env.pop("PYTHONPATH", None)
    words = _readme_colcon_command().split()
    paths = words[words.index("--base-paths") : next((i for i, w in enumerate(words) if i > words.index("--base-paths") and w.startswith("--")), len(words))]
    listed = subprocess.run(["colcon", "list", "--names-only", *paths], cwd=ws, env=env, capture_output=True, text=True)
    assert sorted(listed.stdout.split()) == ["control_msgs", "pushgrasp_msgs", "pushgrasp_ros", "vision_msgs"], listed.stdout + listed.stderr
    build = subprocess.run(["bash", "-c", _readme_colcon_command()], cwd=ws, env=env, capture_output=True, text=True, timeout=1800)
    assert build.returncode == 0, build.stdout[-4000:] + build.stderr[-4000:]
    return ws, env


def _in_install_space(ws: Path, env: dict, command: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", f"source install/setup.bash && {command}"], cwd=ws, env=dict(env, ROS_DOMAIN_ID=DOMAIN), capture_output=True, text=True, **kw)


def test_install_space_has_the_node_config_and_launch_file(workspace):
    ws, env = workspace
    found = _in_install_space(
        ws, env,
        f"{sys.executable} -c 'from ament_index_python.packages import get_package_prefix as p, get_package_share_directory as s; print(p(\"pushgrasp_ros\")); print(s(\"pushgrasp_ros\"))'",
    )
    assert found.returncode == 0, found.stderr
    prefix, share = map(Path, found.stdout.split())
    # Where `ros2 run pushgrasp_ros pushgrasp_node` looks: <prefix>/lib/<package>/<executable>.
    assert os.access(prefix / "lib" / "pushgrasp_ros" / "pushgrasp_node", os.X_OK)
    for rel in ("config/pushgrasp.yaml", "config/planner.yaml", "config/robots/wam_barrett.yaml", "config/robots/panda.yaml", "config/scenes/default.yaml", "urdf/wam_barrett.urdf", "launch/pushgrasp.launch.xml"):
        assert (share / rel).is_file(), rel
    # The installed package, not the source tree, is what Python imports there.
    where = _in_install_space(ws, env, f"{sys.executable} -c 'import pushgrasp_ros, pushgrasp_msgs, vision_msgs, control_msgs; from pushgrasp_ros.config import CONFIG_DIR; print(pushgrasp_ros.__file__, pushgrasp_msgs.__file__, vision_msgs.__file__, control_msgs.__file__, CONFIG_DIR)'")
    assert where.returncode == 0, where.stderr
    assert all(str(ws / "install") in p for p in where.stdout.split()), where.stdout


def test_installed_node_starts_from_the_install_space_and_answers(workspace, tmp_path):
    ws, env = workspace
    lib = "$(python3 -c 'from ament_index_python.packages import get_package_prefix as p; print(p(\"pushgrasp_ros\"))')/lib/pushgrasp_ros"
    share = "$(python3 -c 'from ament_index_python.packages import get_package_share_directory as s; print(s(\"pushgrasp_ros\"))')"
    log = tmp_path / "node.log"
    node = subprocess.Popen(
        ["bash", "-c", f"source install/setup.bash && exec {lib}/pushgrasp_node --ros-args --params-file {share}/config/pushgrasp.yaml -p warm_catalog:=false -p detection_timeout:=600.0 -p time_budget:=60.0"],
        cwd=ws, env=dict(env, ROS_DOMAIN_ID=DOMAIN), stdout=open(log, "w"), stderr=subprocess.STDOUT,  # noqa: SIM115 - closed with the process
    )
    publisher = subprocess.Popen(
        ["bash", "-c", f"source install/setup.bash && exec {lib}/pushgrasp publish --scene {share}/config/scenes/default.yaml --duration 0"],
        cwd=ws, env=dict(env, ROS_DOMAIN_ID=DOMAIN), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )
    try:
        # "ready" once it offers its service (a fresh install compiles its kernels first: up to minutes).
        end = time.monotonic() + 600
        while "ready: service" not in log.read_text():
            assert node.poll() is None, "the installed node exited: " + log.read_text()[-3000:]
            assert time.monotonic() < end, "the installed node was not ready within 600 s: " + log.read_text()[-3000:]
            time.sleep(0.2)
        doc = None
        for _ in range(20):  # until the node has the detections (the first answer may come before them)
            called = _in_install_space(ws, env, f"{lib}/pushgrasp call --goal bottle --json --timeout 120", timeout=300)
            assert called.returncode in (0, 1), called.stderr + log.read_text()[-3000:]
            doc = json.loads(called.stdout)
            if doc["status"] != "no_detections":
                break
        assert doc["status"] == "success", doc["message"]
        assert doc["trajectory"], "a plan with no trajectory"
        assert "ready" in log.read_text()
    finally:
        publisher.terminate()
        node.terminate()
        assert publisher.wait(timeout=30) == 0, publisher.stderr.read()
        assert node.wait(timeout=30) == 0, log.read_text()[-3000:]


def test_launch_file_names_what_the_code_has():
    # No launch runtime from PyPI: parse the XML and check its names against the package.
    from setuptools import find_packages  # noqa: F401 - setup.py imports it

    root = ET.parse(ROOT / "launch" / "pushgrasp.launch.xml").getroot()
    assert root.tag == "launch"
    args = {a.get("name"): a.get("default") for a in root.findall("arg")}
    nodes = root.findall("node")
    ours = [n for n in nodes if n.get("pkg") == "pushgrasp_ros"]
    assert len(ours) == 1
    node = ours[0]
    setup = (ROOT / "setup.py").read_text()
    assert f'"{node.get("exec")} = ' in setup, f"executable {node.get('exec')!r} is not an entry point"
    assert node.get("name") == "pushgrasp"  # the node name the params file's ros__parameters belong to
    assert "pushgrasp" in yaml.safe_load((ROOT / "config" / "pushgrasp.yaml").read_text())
    from pushgrasp_ros.ros.node import PARAMS

    for prm in node.findall("param"):
        if prm.get("name") is not None:
            assert prm.get("name") in PARAMS, prm.get("name")
        else:
            assert "config/pushgrasp.yaml" in args["params_file"]
    # Every $(var X) names an argument.
    import re

    text = (ROOT / "launch" / "pushgrasp.launch.xml").read_text()
    for var in re.findall(r"\$\(var (\w+)\)", text):
        assert var in args, var
    # The state publisher gets the description from our own `pushgrasp urdf` subcommand.
    rsp = [n for n in nodes if n.get("pkg") == "robot_state_publisher"]
    assert rsp and "pushgrasp urdf" in rsp[0].find("param").get("value")
    from pushgrasp_ros.cli.main import build_parser

    build_parser().parse_args(["urdf", "--frame-id", "world", "--robot", args["robot"]])
