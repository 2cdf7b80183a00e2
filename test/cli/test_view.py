"""The 3-D view: `pushgrasp view` writes one self-contained page, and a real browser draws it."""

import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.image import imread

from pushgrasp_ros.drawing.view import camera_projection
from pushgrasp_ros.robot.model import RobotModel

CLI = [sys.executable, "-m", "pushgrasp_ros.cli.main"]
W, H = 800, 600


def _chromium() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("chromium is missing: `make test` installs it (apt-get install chromium) when it can; install it by hand otherwise")
    return path


def _screenshot(html, png):
    out = subprocess.run(
        [_chromium(), "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", f"--window-size={W},{H}",
         "--virtual-time-budget=8000", f"--screenshot={png}", html.as_uri()],
        capture_output=True, text=True, timeout=180,
    )
    assert png.is_file(), out.stderr[-2000:]
    return imread(png)[:, :, :3]


@pytest.fixture(scope="module")
def plan_page(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("view")
    plan = subprocess.run([*CLI, "plan", "--json", str(tmp / "plan.json")], capture_output=True, text=True, timeout=600)
    assert plan.returncode == 0, plan.stderr[-2000:]
    html = tmp / "plan.html"
    view = subprocess.run([*CLI, "view", "--plan", str(tmp / "plan.json"), "--html", str(html)], capture_output=True, text=True, timeout=600)
    assert view.returncode == 0, view.stderr[-2000:]
    return tmp, html, json.loads(view.stdout), json.loads((tmp / "plan.json").read_text())


def test_page_is_self_contained_and_holds_everything(plan_page):
    _, html, info, plan = plan_page
    text = html.read_text()
    assert not re.search(r"""<script[^>]+src=["']?https?:""", text), "the page loads a script from the network"
    assert not re.search(r"""<link[^>]+href=["']?https?:""", text)
    assert set(info["drawn"]) >= {"robot", "table", "objects", "samples", "swept_hand", "capture_region", "animation"}
    # One animation frame per 1/30 s of the trajectory.
    assert info["frames"] == pytest.approx(plan["trajectory"][-1]["t"] * info["fps"], abs=2)


def test_browser_draws_the_robot_where_its_base_projects(plan_page):
    tmp, html, _, _ = plan_page
    img = _screenshot(html, tmp / "shot.png")
    assert img.shape[:2] == (H, W)
    assert len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 200, "the page rendered (almost) nothing"
    # The base box: grey (the arm's colour, shaded), not the blue sky around it.
    col, row = camera_projection(RobotModel().config.X_WB[:3, 3], W, H)
    patch = img[int(row) - 3 : int(row) + 4, int(col) - 3 : int(col) + 4].reshape(-1, 3)
    r, g, b = patch.mean(axis=0)
    assert abs(r - g) < 0.08 and abs(g - b) < 0.12 and 0.25 < g < 0.9, f"pixel at the base's projection ({col:.0f}, {row:.0f}) is {r:.2f} {g:.2f} {b:.2f}"
    # Elsewhere in the sky: blue, so the grey above is the robot and not the page.
    r, g, b = img[10, 10]
    assert b > r + 0.15


def test_scene_alone_and_bad_plans(tmp_path):
    ok = subprocess.run([*CLI, "view", "--html", str(tmp_path / "scene.html")], capture_output=True, text=True, timeout=600)
    assert ok.returncode == 0, ok.stderr
    info = json.loads(ok.stdout)
    assert info["frames"] == 0 and "robot" in info["drawn"] and "samples (drawn for the view)" in info["drawn"]
    (tmp_path / "bad.json").write_text("{not json")
    bad = subprocess.run([*CLI, "view", "--plan", str(tmp_path / "bad.json"), "--html", str(tmp_path / "x.html")], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "not valid JSON" in bad.stderr
    (tmp_path / "other.json").write_text(json.dumps({"status": "success", "goal": "nothing_here"}))
    other = subprocess.run([*CLI, "view", "--plan", str(tmp_path / "other.json"), "--html", str(tmp_path / "x.html")], capture_output=True, text=True, timeout=120)
    assert other.returncode == 2 and "do not match" in other.stderr
    assert not (tmp_path / "x.html").exists()


def test_the_page_holds_the_goal_from_the_close_and_lifts_it():
    from pushgrasp_ros.config import DEFAULT_SCENE
    from pushgrasp_ros.drawing.view import held_goal
    from pushgrasp_ros.scene import load_scene

    scene = load_scene(DEFAULT_SCENE)
    goal = scene.object(scene.goal)
    stages = {"push": (4.0, 5.0), "close": (5.0, 6.0), "lift": (6.0, 8.0)}
    held = held_goal(scene, goal.id, {"goal_end": [0.61, 0.02, 0.3]}, stages)
    assert held["close"] == 5.0 and held["lift"] == 6.0
    z = scene.table.height + goal.solid.height / 2
    np.testing.assert_allclose(held["start"][:3, 3], [goal.pose[0], goal.pose[1], z])
    np.testing.assert_allclose(held["transform"](0.1)[:3, 3], [0.61, 0.02, z + 0.1])
    assert held_goal(scene, goal.id, {"goal_end": [0.61, 0.02, 0.3]}, {"close": (5.0, 6.0)}) is None  # a plan without a lift


def test_a_sequence_page_plays_every_action_in_turn(tmp_path):
    """A rearrangement plan: the page animates each action's trajectory one after another."""
    from pushgrasp_ros.drawing.view import FPS, write_view
    from pushgrasp_ros.planning.factory import build_planner
    from pushgrasp_ros.planning.rearrange import Rearranger
    from pushgrasp_ros.scene import load_scene

    scene = load_scene("config/scenes/blocked.yaml")
    res = Rearranger(build_planner()).plan(scene, overrides={"time_budget": 300.0})  # generous: the machine may be busy
    assert res.ok and len(res.actions) >= 2, res.message
    doc = res.to_json()
    out = write_view(res.scene, doc, tmp_path / "seq.html")
    assert f"animation of {len(res.actions)} actions" in out["drawn"]
    # Every action's frames, one after another.
    assert out["frames"] == sum(len(np.arange(0.0, a.trajectory.duration + 1e-9, 1.0 / FPS)) for a in res.actions)
