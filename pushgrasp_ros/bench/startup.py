"""``pushgrasp bench startup``: from the shell to a plan, and to a node that answers.

- ``plan``: wall time of ``pushgrasp plan`` on the built-in default scene, a
  fresh process each run, caches warm (one untimed run first fills them).
  Target: 1 s.
- ``node``: wall time from starting ``pushgrasp serve`` until its service
  answers a request (an empty goal, answered at once).  Target: 3 s.
- ``node plan``: wall time from starting ``pushgrasp serve`` until it answers
  its first real plan request (the default scene, its objects in the request)
  with a plan.  Target: 1 s.

Medians over ``runs`` fresh processes each; the load is whatever the machine
carries (say which when you quote them).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pushgrasp_ros.config import DEFAULT_SCENE

PLAN_TARGET_S = 1.0
NODE_TARGET_S = 3.0
NODE_PLAN_TARGET_S = 1.0
CLI = [sys.executable, "-m", "pushgrasp_ros.cli.main"]


def time_plan(out: Path) -> float:
    t = time.perf_counter()
    p = subprocess.run([*CLI, "plan", "--scene", str(DEFAULT_SCENE), "--json", str(out)], capture_output=True, text=True, timeout=300)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        raise RuntimeError(f"pushgrasp plan failed (exit {p.returncode}): {p.stderr.strip()[-500:]}")
    return wall


def time_node(params: Path, domain: str) -> tuple[float, float]:
    """Seconds from ``Popen`` of the node until a request is answered, and until its first plan (the default scene)."""
    import rclpy
    from pushgrasp_msgs.srv import PlanPushGrasp

    from pushgrasp_ros.ros.tools import handshake, scene_to_detections, wait_for_server
    from pushgrasp_ros.scene import load_scene

    scene = load_scene(DEFAULT_SCENE)
    request = PlanPushGrasp.Request(goal_id=scene.goal, detections=scene_to_detections(scene))

    env = dict(os.environ, ROS_DOMAIN_ID=domain)
    os.environ["ROS_DOMAIN_ID"] = domain
    rclpy.init()
    node = rclpy.create_node("pushgrasp_bench_startup")
    client = node.create_client(PlanPushGrasp, "plan_push_grasp")
    try:
        t = time.perf_counter()
        proc = subprocess.Popen([*CLI, "serve", "--params", str(params)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        try:
            # The graph looked at every 5 ms (rclpy's own wait looks every 0.25 s, the node's start-up
            # then measured to the next look), and a handshake request lost to matching sent again
            # after 0.1 s (an answer takes milliseconds).
            if not wait_for_server(client, 120.0, alive=lambda: proc.poll() is None):
                raise RuntimeError("the node never offered its service" + (f" (it exited with {proc.returncode})" if proc.poll() is not None else ""))
            if not handshake(node, client, timeout=60.0, retry=0.1):  # the first answer: ready
                raise RuntimeError("the node never answered")
            answered = time.perf_counter() - t
            fut = client.call_async(request)
            rclpy.spin_until_future_complete(node, fut, timeout_sec=120)
            if not fut.done() or fut.result().status != PlanPushGrasp.Response.SUCCESS:
                raise RuntimeError(f"the node's first plan of the default scene failed: {fut.result().message if fut.done() else 'no answer'}")
            return answered, time.perf_counter() - t
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def run_startup_bench(runs: int = 3) -> dict:
    """Print the figures; returns them with ``"met"``: both targets met."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        time_plan(tmp / "warm.json")  # fills the region and IK-seed caches if they are cold
        plans = [time_plan(tmp / f"plan{k}.json") for k in range(runs)]
        params = tmp / "params.yaml"
        params.write_text("pushgrasp:\n  ros__parameters:\n    warm_catalog: false\n")
        domain = str(150 + os.getpid() % 80)
        both = [time_node(params, domain) for _ in range(runs)]
    nodes, node_plans = [a for a, _ in both], [b for _, b in both]
    plan_s, node_s, node_plan_s = statistics.median(plans), statistics.median(nodes), statistics.median(node_plans)
    met = plan_s <= PLAN_TARGET_S and node_s <= NODE_TARGET_S and node_plan_s <= NODE_PLAN_TARGET_S
    load = os.getloadavg()[0]
    lines = [
        f"Start-up, warm caches, median of {runs} fresh processes (load average {load:.2f} on {os.cpu_count()} cores):",
        "",
        "| what | median (s) | runs (s) | target (s) | |",
        "|---|---|---|---|---|",
        f"| `pushgrasp plan` (default scene), shell to JSON | {plan_s:.2f} | {', '.join(f'{v:.2f}' for v in plans)} | {PLAN_TARGET_S} | {'met' if plan_s <= PLAN_TARGET_S else 'MISSED'} |",
        f"| `pushgrasp serve`, start to first answer | {node_s:.2f} | {', '.join(f'{v:.2f}' for v in nodes)} | {NODE_TARGET_S} | {'met' if node_s <= NODE_TARGET_S else 'MISSED'} |",
        f"| `pushgrasp serve`, start to first plan (default scene) | {node_plan_s:.2f} | {', '.join(f'{v:.2f}' for v in node_plans)} | {NODE_PLAN_TARGET_S} | "
        f"{'met' if node_plan_s <= NODE_PLAN_TARGET_S else 'MISSED'} |",
    ]
    print("\n".join(lines))
    return {"plan_s": plans, "node_s": nodes, "node_plan_s": node_plans, "met": met}
