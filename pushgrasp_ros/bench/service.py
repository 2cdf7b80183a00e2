"""``pushgrasp bench service``: ROS service overhead over the planning itself.

Starts the node in its own process, publishes a one-object scene without
uncertainty (fast plans), then sends ``requests`` calls back to back and
reports, as medians: client round-trip time, the node's planning time, and
their difference (the service overhead: transport, message conversion,
trajectory and marker messages); plus the throughput in plans per second.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

import rclpy
from pushgrasp_msgs.srv import PlanPushGrasp

from pushgrasp_ros.ros.tools import handshake, publish_detections, scene_to_detections
from pushgrasp_ros.scene import parse_scene

SCENE = {"objects": [{"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.55, 0.0, 0.0]}], "goal": "bottle"}


def run_service_bench(requests: int = 30) -> dict:
    """Print the figures; returns them with ``"met"``: both overhead targets met."""
    import tempfile

    from pushgrasp_msgs.msg import DetectedObjectArray

    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as tmp:
        params = os.path.join(tmp, "params.yaml")
        with open(params, "w") as f:  # the catalog warm-up would share the cores with the requests
            f.write("pushgrasp:\n  ros__parameters:\n    warm_catalog: false\n")
        proc = subprocess.Popen([sys.executable, "-m", "pushgrasp_ros.cli.main", "serve", "--params", params], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        rclpy.init()
        node = rclpy.create_node("pushgrasp_bench_service")
        try:
            client = node.create_client(PlanPushGrasp, "plan_push_grasp")
            if not client.wait_for_service(timeout_sec=60.0) or not handshake(node, client, timeout=60.0):
                raise RuntimeError("the node did not answer on plan_push_grasp within 60 s")
            detections = scene_to_detections(parse_scene(SCENE))
            publish_detections(detections, duration=1.0, node=node)
            pub = node.create_publisher(DetectedObjectArray, "detections", 10)

            last = [time.perf_counter()]

            def once(goal: str, expect: int):
                # Fresh detections every second (a slow perception stream): the set never goes stale,
                # however long the run.  A detection set that arrives together with a request
                # delays the request in the executor (see the README), so not before every one.
                if time.perf_counter() - last[0] > 1.0:
                    detections.header.stamp = node.get_clock().now().to_msg()
                    pub.publish(detections)
                    last[0] = time.perf_counter()
                t = time.perf_counter()
                fut = client.call_async(PlanPushGrasp.Request(goal_id=goal))
                rclpy.spin_until_future_complete(node, fut, timeout_sec=60.0)
                dt = time.perf_counter() - t
                res = fut.result()
                if res is None or res.status != expect:
                    raise RuntimeError(f"request for {goal!r} answered {None if res is None else (res.status, res.message)}")
                return dt, res.planning_time

            once("bottle", PlanPushGrasp.Response.SUCCESS)  # warm-up: loads the capture regions
            rtt, plan = [], []
            t0 = time.perf_counter()
            for _ in range(requests):
                a, b = once("bottle", PlanPushGrasp.Response.SUCCESS)
                rtt.append(a)
                plan.append(b)
            wall = time.perf_counter() - t0
            rejected = [once("teapot", PlanPushGrasp.Response.UNKNOWN_OBJECT)[0] for _ in range(requests)]
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
            proc.terminate()
            proc.wait(timeout=20)
    over = [a - b for a, b in zip(rtt, plan, strict=True)]
    over_ms, rej_ms = 1e3 * statistics.median(over), 1e3 * statistics.median(rejected)
    met = over_ms <= 10.0 and rej_ms <= 3.0
    rows = {
        "round trip (client), median": f"{1e3 * statistics.median(rtt):.1f} ms",
        "planning time (node: the whole request), median": f"{1e3 * statistics.median(plan):.1f} ms",
        "service overhead = round trip - planning, median": f"{over_ms:.1f} ms (target <= 10 ms: {'met' if over_ms <= 10 else 'MISSED'})",
        "service overhead, max": f"{1e3 * max(over):.1f} ms",
        "rejection (unknown id) round trip, median": f"{rej_ms:.1f} ms (target <= 3 ms: {'met' if rej_ms <= 3 else 'MISSED'})",
        "throughput, back-to-back requests": f"{requests / wall:.2f} plans/s",
        "load average (1 min) after": f"{os.getloadavg()[0]:.2f}",
    }
    width = max(map(len, rows))
    print(f"pushgrasp bench service  ({requests} requests, one-object scene without uncertainty, detections refreshed every second)")
    for k, v in rows.items():
        print(f"  {k:<{width}}  {v}")
    return {"overhead_ms": over_ms, "rejection_ms": rej_ms, "throughput": requests / wall, "met": met}
