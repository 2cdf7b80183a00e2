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
        assert attempts[0]["plan"] == "SUCCESS" and attempts[0]["execution"] == "SUCCESSFUL"  # planned and executed, then failed
        assert run.returncode == 0 and doc["success"] and attempts[-1]["outcome"] == "outcome: success", detail
        assert all(p.poll() is None for p in procs)
    finally:
        stop_all(procs, logs)
