"""VAMP beside OMPL for the Panda's approach: its environment from our scene, its paths checked by Coal, the option."""

import numpy as np
import pytest

import pushgrasp_ros.bench.robot as bench_robot
from pushgrasp_ros.config import ConfigError
from pushgrasp_ros.planning.factory import build_planner
from pushgrasp_ros.robot import vamp_approach
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.config import load_robot_config
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.robot.motion import ApproachOptions, edge_step, plan_approach

needs_vamp = pytest.mark.skipif(not vamp_approach.available(), reason="VAMP is not installed (make vamp; third_party/vamp/build.py)")


@pytest.fixture(scope="module")
def panda():
    return RobotModel(load_robot_config(robot="panda"))


@pytest.fixture(scope="module")
def wam():
    return RobotModel()


def _arm_down(robot):
    """The home pose with the hand pointing down, and where its tool point is in the world."""
    q = np.array(robot.config.home_joints)
    return q, robot.tool_pose(robot.full_q(q, robot.hand_q(robot.config.hand.apertures[0]))).translation


def test_the_panda_has_a_vamp_model_and_the_wam_none(panda, wam):
    assert vamp_approach.model_name(panda) == "panda" and vamp_approach.model_name(wam) is None
    assert "no model of wam_barrett" in vamp_approach.unavailable(wam)


def test_asking_for_vamp_for_an_arm_it_does_not_model_is_a_clear_config_error(tmp_path):
    cfg = tmp_path / "planner.yaml"
    cfg.write_text("approach:\n  planner: vamp\n")
    with pytest.raises(ConfigError, match="approach.planner: vamp: VAMP has no model of wam_barrett"):
        build_planner(planner_config=cfg, catalog="none")
    cfg.write_text("approach:\n  planner: vampp\n")
    with pytest.raises(ConfigError, match="planner must be one of"):
        build_planner(planner_config=cfg, catalog="none")


def test_the_coal_check_refuses_a_path_through_an_obstacle_and_outside_the_limits(panda):
    q, tool = _arm_down(panda)
    hq = panda.hand_q(panda.config.hand.apertures[0])
    tall = tool[2] - panda.config.table.height + 0.1  # up past the hand
    box = Obstacle("box", "box", {"x": 0.1, "y": 0.1, "z": tall}, (tool[0], tool[1] + 0.25, 0.0))
    scene = CollisionScene(panda, obstacles=[box])
    assert vamp_approach.coal_check(scene, np.array([q, q]), hq, 0.02) is None
    # Turning the first joint sweeps the hand through the box beside it, though both ends are clear.
    a, b = q.copy(), q.copy()
    a[0], b[0] = -0.6, 1.2
    assert not scene.in_collision(panda.full_q(a, hq)) and not scene.in_collision(panda.full_q(b, hq))
    assert "in collision in our scene" in vamp_approach.coal_check(scene, np.array([a, b]), hq, 0.02)
    far = q.copy()
    far[3] = 0.05  # VAMP's model allows up to 0.087 rad here; Franka's limit (ours) is -0.0698
    assert vamp_approach.coal_check(scene, np.array([q, far]), hq, 0.02) == "a state outside the joint limits"


@needs_vamp
def test_vamps_environment_holds_our_obstacles_in_the_robots_base_frame(panda):
    mod = vamp_approach.module_for(panda)
    q, tool = _arm_down(panda)
    free = CollisionScene(panda)
    assert mod.validate(np.float32(q), vamp_approach.environment(free, mod))  # the base stands in the table's hole
    # A box where the hand is (world frame): VAMP, in the base frame, must see the hand inside it.
    tall = tool[2] - panda.config.table.height + 0.1
    on_hand = CollisionScene(panda, obstacles=[Obstacle("b", "box", {"x": 0.08, "y": 0.08, "z": tall}, (tool[0], tool[1], 0.3))])
    assert not mod.validate(np.float32(q), vamp_approach.environment(on_hand, mod))
    beside = CollisionScene(panda, obstacles=[Obstacle("c", "cylinder", {"radius": 0.04, "height": tall}, (tool[0], tool[1] + 0.3, 0.0))])
    assert mod.validate(np.float32(q), vamp_approach.environment(beside, mod))


@needs_vamp
def test_the_vamp_option_plans_paths_that_our_scene_passes(panda):
    rng = np.random.default_rng(3)
    obstacles = bench_robot.cluttered_obstacles(rng, 6)
    scene = CollisionScene(panda, obstacles=obstacles)
    hq = panda.hand_q(panda.config.hand.apertures[0])
    home = np.array(panda.config.home_joints)
    step = edge_step(panda, ApproachOptions())
    by = []
    for _ in range(12):
        goal = panda.random_arm_q(rng)
        if scene.in_collision(panda.full_q(goal, hq)):
            continue
        res = plan_approach(scene, home, goal, hq, ApproachOptions(planner="vamp", seed=1))
        assert res.ok, res.message
        assert np.allclose(res.path[0], home) and np.allclose(res.path[-1], goal)
        assert vamp_approach.coal_check(scene, res.path, hq, step) is None
        by.append(res.planner)
    assert "vamp" in by, by  # VAMP planned some; OMPL only where its path failed our check
    # The same seed, the same path.
    goal = next(g for g in (panda.random_arm_q(np.random.default_rng(k)) for k in range(50)) if not scene.in_collision(panda.full_q(g, hq)))
    p1 = vamp_approach.plan(scene, home, goal, hq, step=step, max_iterations=20000, seed=5)[0]
    p2 = vamp_approach.plan(scene, home, goal, hq, step=step, max_iterations=20000, seed=5)[0]
    assert (p1 is None and p2 is None) or np.array_equal(p1, p2)


@needs_vamp
def test_bench_robot_for_the_panda_puts_vamp_beside_ompl(monkeypatch, capsys):
    monkeypatch.setattr(bench_robot, "_roboplan_runs", lambda *a, **k: None)
    out = bench_robot.run_robot_bench(problems=4, robot="panda")
    text = capsys.readouterr().out
    assert "VAMP success rate (paths our Coal scene passes)" in text and "approach with planner: vamp" in text
    assert out["vamp_option_success"] >= out["ours_success"] and np.isfinite(out["vamp_option_ms"])


def test_bench_robot_for_the_panda_without_vamp_says_missed(monkeypatch, capsys):
    monkeypatch.setattr(bench_robot, "_roboplan_runs", lambda *a, **k: None)
    monkeypatch.setattr(vamp_approach, "module_for", lambda robot: None)
    out = bench_robot.run_robot_bench(problems=3, robot="panda", compare_roboplan=False)
    text = capsys.readouterr().out
    assert not out["met"]
    assert len([line for line in text.splitlines() if line.strip().startswith("MISSED:") and "(VAMP not installed: make vamp)" in line]) == 2, text
