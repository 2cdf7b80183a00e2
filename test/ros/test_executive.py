"""The executive closes the loop: a grasp that fails because the goal moved after it was planned is re-planned."""

import json
import os
import subprocess
import sys

from live_node import stop_all

DOMAIN = str(100 + (os.getpid() + 41) % 90)
CLI = [sys.executable, "-m", "pushgrasp_ros.cli.main"]


def test_the_executive_replans_after_the_goal_is_moved_between_plan_and_execution(tmp_path):
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN)
    (tmp_path / "params.yaml").write_text("pushgrasp:\n  ros__parameters:\n    warm_catalog: false\n    time_budget: 20.0\n")
    logs = [open(tmp_path / n, "w") for n in ("sim.log", "node.log")]  # noqa: SIM115 - closed below
    # The simulator moves the goal 10 cm sideways at the start of the first execution, after it was
    # detected and planned for; the world is kept, and detected where it now stands.
    sim = [*CLI, "sim", "--controller-only", "--keep-world", "--disturb", "0.1", "--exact-detections"]
    procs = [
        subprocess.Popen(sim, stdout=logs[0], stderr=subprocess.STDOUT, env=env),
        subprocess.Popen([*CLI, "serve", "--params", str(tmp_path / "params.yaml")], stdout=logs[1], stderr=subprocess.STDOUT, env=env),
    ]
    try:
        run = subprocess.run([*CLI, "run", "--goal", "bottle", "--max-attempts", "3", "--wait", "120", "--json"], env=env, capture_output=True, text=True, timeout=900)
        doc = json.loads(run.stdout)
        attempts = doc["attempts"]
        detail = run.stderr[-3000:] + (tmp_path / "sim.log").read_text()[-3000:]
        assert "disturbed" in (tmp_path / "sim.log").read_text(), detail
        assert len(attempts) >= 2 and not attempts[0]["success"], detail
        assert attempts[0]["plan"] == "SUCCESS" and attempts[0]["execution"] == "SUCCESSFUL", detail  # planned and executed, then failed
        assert attempts[0]["retreat"] == "SUCCESSFUL", detail  # backed out along the way it came before looking again
        assert "closes no fingers" in (tmp_path / "sim.log").read_text()  # the way back is a motion, not a grasp
        assert run.returncode == 0 and doc["success"] and attempts[-1]["outcome"] == "outcome: success", detail
        assert all(p.poll() is None for p in procs)
    finally:
        stop_all(procs, logs)


def test_the_executive_fuses_the_looks_taken_while_the_arm_stood_still():
    from pushgrasp_ros.looks import LookFusion
    from pushgrasp_ros.ros.executive import _fused
    from pushgrasp_ros.ros.tools import scene_to_detections
    from pushgrasp_ros.scene import load_scene

    scene = load_scene("config/scenes/default.yaml")
    looks, lines = LookFusion(), []
    first = scene_to_detections(scene)
    assert _fused(looks, first, "bottle", lines.append) is None  # one look: the node's own set will do
    second = scene_to_detections(scene)
    second.objects[0].pose.pose.position.x += 0.01
    second.objects[0].pose.pose.position.z = 0.9  # kept as detected
    out = _fused(looks, second, "bottle", lines.append)
    o, before = out.objects[0], first.objects[0]
    assert o.id == "bottle"
    assert abs(o.pose.pose.position.x - (before.pose.pose.position.x + 0.005)) < 1e-9
    assert o.pose.pose.position.z == 0.9
    for k in (0, 7, 35):
        assert abs(o.pose.covariance[k] - before.pose.covariance[k] / 2) < 1e-12
    assert "2 fused looks of 'bottle'" in lines[-1]
    assert second.objects[0].pose.pose.position.x == first.objects[0].pose.pose.position.x + 0.01  # the input is untouched
    looks.reset()
    assert _fused(looks, second, "bottle", lines.append) is None


def test_the_way_back_reverses_the_points_and_times_from_where_the_arm_stopped():
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from pushgrasp_ros.ros.tools import reversed_trajectory

    traj = JointTrajectory(joint_names=["a", "b"])
    for i, t in enumerate((0.0, 0.5, 1.25, 2.0)):
        p = JointTrajectoryPoint(positions=[0.1 * i, -0.1 * i], velocities=[0.2, -0.2])
        p.time_from_start.sec, p.time_from_start.nanosec = int(t), int(round((t % 1) * 1e9))
        traj.points.append(p)
    back = reversed_trajectory(traj)
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in back.points]
    assert times == [0.0, 0.75, 1.5, 2.0]
    assert [p.positions[0] for p in back.points] == [0.1 * i for i in (3, 2, 1, 0)]
    assert all(list(p.velocities) == [-0.2, 0.2] for p in back.points)
    stopped = reversed_trajectory(traj, current=[0.11, -0.1])  # the arm stopped near the second point
    assert [p.positions[0] for p in stopped.points] == [0.1, 0.0]
    assert stopped.points[-1].time_from_start.sec == 0 and stopped.points[-1].time_from_start.nanosec == 500_000_000
    assert reversed_trajectory(traj, current=[0.0, 0.0]) is None  # it never left the start
