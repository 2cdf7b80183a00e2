"""The 3-D execution in MuJoCo: the model built from our URDF, a grasp that lifts, a plan that hits."""

import dataclasses
import json
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from pushgrasp_ros.planning.planner import Planner, PlannerKind
from pushgrasp_ros.robot.model import RobotModel
from pushgrasp_ros.scene import load_scene, parse_scene
from pushgrasp_ros.validation.mujoco_arm import (
    SimOptions,
    build_world,
    execute,
    servo,
    set_configuration,
    simulate_plan,
    tool_pose,
    trajectory_from_json,
    trial_worlds,
    wilson_interval,
)


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


@pytest.fixture(scope="module")
def default_plan():
    scene = load_scene("config/scenes/default.yaml")
    planner = Planner()
    planner.prepare_scene(scene, None)
    res = planner.plan(scene, kind=PlannerKind.PUSHGRASP, seed=0)
    assert res.ok, res.message
    return scene, res.to_json()


def test_model_kinematics_match_pinocchio(robot):
    world = build_world(robot, load_scene("config/scenes/default.yaml"))
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = robot.full_q(robot.random_arm_q(rng), rng.uniform(0.0, 1.5, 4))
        set_configuration(world, q, robot)
        T = tool_pose(world)
        X = robot.tool_pose(q).homogeneous
        assert np.linalg.norm(T[:3, 3] - X[:3, 3]) < 1e-3
        np.testing.assert_allclose(T[:3, :3], X[:3, :3], atol=1e-6)
    # The URDF's mimic tags hold in the simulation: distal = proximal / 3, F2 spread = F1 spread.
    m, d = world.model, world.data
    home = np.array(robot.config.home_joints)
    set_configuration(world, robot.full_q(home, 0.2), robot)
    for _ in range(1500):
        servo(world, home, np.zeros(7), np.array([0.3, 1.0, 0.8, 0.6]))
        mujoco.mj_step(m, d)
    for finger, prox in (("f1", 1.0), ("f2", 0.8), ("f3", 0.6)):
        q_p = d.qpos[m.jnt_qposadr[m.joint(f"bh_{finger}_proximal").id]]
        q_d = d.qpos[m.jnt_qposadr[m.joint(f"bh_{finger}_distal").id]]
        assert q_p == pytest.approx(prox, abs=0.02) and q_d == pytest.approx(q_p / 3, abs=0.01)
    assert d.qpos[m.jnt_qposadr[m.joint("bh_f2_spread").id]] == pytest.approx(d.qpos[m.jnt_qposadr[m.joint("bh_f1_spread").id]], abs=0.01)


def test_a_lone_bottle_without_uncertainty_is_grasped_and_lifted(robot):
    scene = parse_scene(
        {"objects": [{"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.6, 0.05, 0.0], "sigma": [0.0, 0.0, 0.0]}], "goal": "bottle"}
    )
    planner = Planner()
    planner.prepare_scene(scene, None)
    res = planner.plan(scene, kind=PlannerKind.TSR, seed=0)
    assert res.ok and res.push.distance == 0.0, res.message  # a static grasp
    doc = simulate_plan(robot, scene, res.to_json(), "bottle", trials=2, seed=0)
    assert doc["successes"] == 2, doc["runs"]
    assert all(r["goal_rise"] > 0.05 for r in doc["runs"])


def test_any_trial_is_built_again_as_it_was_simulated(robot, default_plan):
    """The failure filmstrip films the trial that failed: trial k of trial_worlds is simulate_plan's run k
    (its true poses, frictions and masses), not trial 0."""
    scene, plan = default_plan
    doc = simulate_plan(robot, scene, plan, scene.goal, trials=3, seed=7)
    worlds = trial_worlds(robot, scene, 7, SimOptions())
    for run, (poses, world) in zip(doc["runs"], worlds, strict=False):
        assert {k: [float(v) for v in p] for k, p in poses.items()} == run["true_poses"]
        assert world.frictions == run["frictions"] and world.masses == run["masses"]
    assert doc["runs"][1]["true_poses"] != doc["runs"][0]["true_poses"]


def test_plan_into_an_unseen_obstacle_is_reported(robot, default_plan):
    # A tall box the planner never saw, standing where the hand starts its push.
    scene, plan = default_plan
    x, y = plan["push"]["hand_start"][:2]
    doc = json.loads(json.dumps({"objects": [], "goal": scene.goal}))
    for o in scene.objects:
        doc["objects"].append({"id": o.id, "shape": o.shape, "dims": dict(o.dims), "pose": list(o.pose), "sigma": [0.0, 0.0, 0.0]})
    doc["objects"].append({"id": "unseen", "shape": "box", "dims": {"x": 0.05, "y": 0.05, "z": 0.3}, "pose": [x, y, 0.0], "sigma": [0.0, 0.0, 0.0]})
    world_scene = parse_scene(doc)
    traj = trajectory_from_json(plan, robot)
    assert [n for n, _, _ in traj.stages][-2:] == ["close", "lift"]  # the plan's own lift, executed as planned
    world = build_world(robot, world_scene, None, np.random.default_rng(0))
    e = execute(world, robot, traj, scene.goal, plan["push"]["aperture"])
    assert not e.success and e.reason in ("arm hit something", "obstacle moved"), e
    assert any("unseen" in h for h in e.hits)


def test_simulate_command_reports_rate_interval_and_trials(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "pushgrasp_ros.cli.main", "simulate", "--trials", "3", "--seed", "1", "--json", str(tmp_path / "sim.json")],
        capture_output=True, text=True, timeout=600,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    doc = json.loads((tmp_path / "sim.json").read_text())
    assert doc["trials"] == 3 and len(doc["runs"]) == 3 and "95 % CI" in out.stderr
    lo, hi = doc["ci95"]
    assert lo <= doc["success_rate"] <= hi
    for r in doc["runs"]:
        assert r["reason"] in ("success", "not captured", "dropped on lift", "obstacle moved", "arm hit something", "tracking error")
        assert 0.3 <= min(r["masses"].values()) and max(r["masses"].values()) <= 0.5
        assert r["sim_time"] > r["wall_time"]  # faster than real time
    bad = subprocess.run([sys.executable, "-m", "pushgrasp_ros.cli.main", "simulate", "--plan", "README.md"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "not valid JSON" in bad.stderr


def test_simulate_executes_every_action_of_a_rearrangement_in_turn(tmp_path):
    """A plan of several actions runs each trajectory in turn in one world (its top-level trajectory alone,
    the goal's grasp, would run into the can still standing in front)."""
    cli = [sys.executable, "-m", "pushgrasp_ros.cli.main"]
    plan = tmp_path / "plan.json"
    out = subprocess.run([*cli, "plan", "--planner", "rearrange", "--scene", "config/scenes/blocked.yaml", "--time-budget", "60", "--json", str(plan)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert len(json.loads(plan.read_text())["actions"]) >= 2
    sim = subprocess.run([*cli, "simulate", "--scene", "config/scenes/blocked.yaml", "--plan", str(plan), "--trials", "2", "--json", str(tmp_path / "sim.json")], capture_output=True, text=True, timeout=600)
    assert sim.returncode == 0, sim.stderr[-2000:]
    doc = json.loads((tmp_path / "sim.json").read_text())
    assert "actions in turn" in sim.stderr and doc["actions"] >= 2 and doc["trials"] == 2
    assert doc["successes"] == 2, doc["reasons"]


def test_wilson_interval():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    lo, hi = wilson_interval(95, 100)
    assert lo == pytest.approx(0.888, abs=0.002) and hi == pytest.approx(0.978, abs=0.002)
    assert dataclasses.is_dataclass(__import__("pushgrasp_ros.validation.mujoco_arm", fromlist=["SimOptions"]).SimOptions)


@pytest.fixture(scope="module")
def panda():
    from pushgrasp_ros.robot.config import load_robot_config

    return RobotModel(load_robot_config(robot="panda"))


def test_panda_world_from_its_urdf_matches_pinocchio(panda):
    """The Panda's MuJoCo world comes from example-robot-data's URDF (meshes as convex hulls): its
    tool body (made by the planner on panda_hand) and fingers sit where Pinocchio puts them."""
    world = build_world(panda, load_scene("config/scenes/panda.yaml"))
    assert world.model.nmesh >= 8 and world.n_arm == 7 and len(world.hand_qpos) == 1
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = panda.full_q(panda.random_arm_q(rng), float(rng.uniform(0.072, 0.095)))
        set_configuration(world, q, panda)
        X = panda.tool_pose(q).homogeneous
        T = tool_pose(world)
        assert np.linalg.norm(T[:3, 3] - X[:3, 3]) < 1e-6
        np.testing.assert_allclose(T[:3, :3], X[:3, :3], atol=1e-6)
    # Gains from the arm's inertia (no arm_kp in panda.yaml) and the gripper's stall force from its file.
    assert np.all(world.arm_kp > 0) and len(set(np.round(world.arm_kp, 3))) > 1
    assert world.hand_force.tolist() == [panda.config.hand.stall_force] == [70.0]


def test_panda_plan_executes_in_3d(panda):
    scene = load_scene("config/scenes/panda.yaml")
    planner = Planner(panda)
    planner.prepare_scene(scene, None)
    res = planner.plan(scene, kind=PlannerKind.PUSHGRASP, seed=0)
    assert res.ok, res.message
    doc = simulate_plan(panda, scene, res.to_json(), scene.goal, trials=3, seed=1)
    assert doc["successes"] >= 2, doc["reasons"]
    ok = [r for r in doc["runs"] if r["success"]]
    assert all(r["goal_rise"] > 0.05 and r["max_tracking_error"] < 0.05 and not r["hits"] for r in ok)
    assert doc["settings"]["hand_force"] == [70.0]


def test_grasp_margin_measurement_finds_the_pandas_window():
    """The measurement the Panda's grasp margins come from: a static grasp of a soup can holds with
    the can touching the palm and fails with its centre on the fingertip line or beyond."""
    from pushgrasp_ros.validation.grasp_margins import measure

    out = measure("panda", "tomato_soup_can", step=0.007, trials=1)
    rows = {round(r["palm_gap"], 3): r for r in out["rows"]}
    assert rows[0.0]["successes"] == 1, rows[0.0]
    assert all(r["successes"] == 0 for r in out["rows"] if r["depth"] <= 0.0), out["rows"]
    assert out["palm_clearance"] == 0.0 and 0.0 < out["centre_depth"] <= 0.015
    bad = subprocess.run([sys.executable, "-m", "pushgrasp_ros.validation.grasp_margins", "--object", "nope"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "'nope' is neither a spec" in bad.stderr, bad.stderr


def test_the_push_start_measurement_for_a_hand_that_holds_nothing_without_a_push():
    """The Z1's wedge holds nothing without a push, so its palm clearance is measured at a push's
    start: the planned gap (backoff_margin, 1 cm) lifts the can, and so does one of half that."""
    from pushgrasp_ros.validation.grasp_margins import measure_push_start

    out = measure_push_start("z1", "cylinder:radius=0.02,height=0.1", step=0.005, trials=1)
    assert 0.008 <= out["planned_gap"] <= 0.02 and out["aperture"] == pytest.approx(0.06)
    assert [r["successes"] for r in out["rows"][:2]] == [1, 1], out["rows"]
    assert out["palm_clearance"] is not None and out["palm_clearance"] <= out["planned_gap"] - 0.005


def test_the_z1_jaws_collide_as_their_pieces_and_a_plan_lifts_a_small_can():
    """The Z1 in 3-D: its stator and mover collide as the hand model's convex pieces (the stator's
    own hull would fill the mouth), its tool sits where Pinocchio's does, and a 6-joint plan of a
    2 cm can is lifted."""
    from pushgrasp_ros.planning.factory import build_planner

    planner = build_planner(robot="z1")
    z1 = planner.robot
    scene = parse_scene({"objects": [{"id": "can", "shape": "cylinder", "dims": {"radius": 0.02, "height": 0.1}, "pose": [0.52, 0.0, 0.0], "sigma": [0.003, 0.003, 0.0]}], "goal": "can"})
    world = build_world(z1, scene)
    m = world.model
    for link in ("gripperStator", "gripperMover"):
        geoms = [g for g in range(m.ngeom) if m.body(m.geom_bodyid[g]).name == link]
        assert sorted(m.geom(g).name for g in geoms) == [f"{link}_piece0", f"{link}_piece1"]
    assert world.n_arm == 6
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = z1.full_q(z1.random_arm_q(rng), 0.07)
        set_configuration(world, q, z1)
        assert np.linalg.norm(tool_pose(world)[:3, 3] - z1.tool_pose(q).translation) < 1e-6
    res = planner.plan(scene, seed=0, overrides={"apertures": (0.06,), "time_budget": 60.0})
    assert res.ok, res.message
    doc = simulate_plan(z1, scene, res.to_json(), "can", trials=3, seed=0)
    assert doc["successes"] >= 2, doc["reasons"]
