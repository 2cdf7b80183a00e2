"""``pushgrasp bench service``: ROS service overhead over the planning itself.

Starts the node in its own process, publishes a one-object scene without
uncertainty (fast plans), then sends ``requests`` calls back to back and
reports, as medians: client round-trip time, the node's planning time, and
their difference (the service overhead: transport, message conversion,
trajectory and marker messages); plus the throughput in plans per second.
Then the action: ``cancels`` long rearrangement goals, each cancelled while it
plans, and the time from the client's cancel request to its CANCELED result.
Then the time budget: ``budgets`` requests that cannot finish in it (the
ringed bottle planned by rearrangement at 0.05-0.5 s), and by how much each
answer comes after its budget, in the node and at the client.
Last, ``boxes`` never-seen boxes: each a box of random size (5-9 x 6-12 cm,
1 cm and 0.05 rad uncertain) that no cache holds, alone on the table, its
detections in the request: the whole request, its capture regions computed
in it, in the node (``planning_time``) and at the client.  The node runs on
a cache directory of its own, made for the run, so that every box is new to it.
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
#: A slow goal for the cancel figures: the bottle ringed by cans (config/scenes/blocked.yaml), planned by rearrangement.
CAN = {"shape": "cylinder", "dims": {"radius": 0.033, "height": 0.12}, "sigma": [0.003, 0.003, 0.0]}
BLOCKED = {
    "objects": [
        {"id": "bottle", "shape": "cylinder", "dims": {"radius": 0.034, "height": 0.177}, "pose": [0.72, 0.0, 0.0], "sigma": [0.005, 0.005, 0.0]},
        dict(CAN, id="front", pose=[0.613, 0.0, 0.0]), dict(CAN, id="side0", pose=[0.73, 0.157, 0.0]), dict(CAN, id="side1", pose=[0.73, -0.157, 0.0]),
    ],
    "goal": "bottle",
}  # fmt: skip
#: Target: a cancelled goal is CANCELED this soon (s) after the client's cancel request, every time.
CANCEL_TARGET = 0.1
#: Targets of an answer past its time budget (s), every time: the node's ``planning_time`` (the
#: interface's promise, PlanPushGrasp.srv) and the client's round trip.
OVERRUN_NODE_TARGET, OVERRUN_CLIENT_TARGET = 0.5, 1.0
BUDGETS = (0.05, 0.2, 0.5)
#: Target: a never-seen box is planned this soon (s), its regions computed in the request, every time.
NEVER_SEEN_TARGET = 1.0


def never_seen_boxes(node, client, boxes: int, seed: int = 0) -> list[tuple[str, float, float]]:
    """``(box, node planning_time, client round trip)`` (s) of ``boxes`` requests, each for a box no cache holds."""
    import numpy as np

    rng = np.random.default_rng([seed, 20_261_222])
    out = []
    for k in range(boxes):
        x, y = float(rng.uniform(0.05, 0.09)), float(rng.uniform(0.06, 0.12))
        scene = {"objects": [{"id": "box", "shape": "box", "dims": {"x": round(x, 4), "y": round(y, 4), "z": 0.12}, "pose": [0.6, 0.0, 0.2], "sigma": [0.01, 0.01, 0.05]}], "goal": "box"}
        msg = scene_to_detections(parse_scene(scene))
        msg.header.stamp = node.get_clock().now().to_msg()
        t = time.perf_counter()
        fut = client.call_async(PlanPushGrasp.Request(goal_id="box", detections=msg))
        rclpy.spin_until_future_complete(node, fut, timeout_sec=60.0)
        dt = time.perf_counter() - t
        res = fut.result()
        if res is None or res.status != PlanPushGrasp.Response.SUCCESS:
            raise RuntimeError(f"never-seen box {k} ({x:.4f} x {y:.4f} m) answered {None if res is None else (res.status, res.message)}")
        out.append((f"{x:.4f} x {y:.4f}", res.planning_time, dt))
    return out


def cancel_latencies(node, pub, cancels: int) -> list[float]:
    """Seconds from each cancel request to the CANCELED result, as the client sees them: a long
    rearrangement goal sent, cancelled at its first feedback (then at 0.3-1.5 s into the plan, in turn)."""
    from action_msgs.msg import GoalStatus
    from pushgrasp_msgs.action import PlanPushGrasp as PlanAction
    from rclpy.action import ActionClient

    client = ActionClient(node, PlanAction, "plan_push_grasp")
    if not client.wait_for_server(timeout_sec=30.0):
        raise RuntimeError("no plan_push_grasp action server within 30 s")
    blocked = scene_to_detections(parse_scene(BLOCKED))
    out = []
    for k in range(cancels):
        blocked.header.stamp = node.get_clock().now().to_msg()
        pub.publish(blocked)
        seen = []
        fut = client.send_goal_async(
            PlanAction.Goal(goal_id="bottle", planner="rearrange", samples=200, time_budget=120.0), feedback_callback=lambda _m, seen=seen: seen.append(time.perf_counter())
        )  # fmt: skip
        rclpy.spin_until_future_complete(node, fut, timeout_sec=30.0)
        handle = fut.result()
        if handle is None or not handle.accepted:
            raise RuntimeError("the cancel bench's goal was not accepted")
        wait = (0.0, 0.3, 0.8, 1.5)[k % 4]
        end = time.perf_counter() + 60.0
        while (not seen or time.perf_counter() - seen[0] < wait) and time.perf_counter() < end:
            rclpy.spin_once(node, timeout_sec=0.005)
        t = time.perf_counter()
        handle.cancel_goal_async()
        res = handle.get_result_async()
        rclpy.spin_until_future_complete(node, res, timeout_sec=30.0)
        if res.result() is None or res.result().status != GoalStatus.STATUS_CANCELED:
            raise RuntimeError(f"cancelled goal ended {None if res.result() is None else res.result().status}, not CANCELED")
        out.append(time.perf_counter() - t)
    client.destroy()
    return out


def budget_overruns(node, client, budgets: int) -> list[tuple[float, float, float]]:
    """``(budget, node overrun, client overrun)`` (s) of ``budgets`` requests that run out of time (on
    this machine; negative where one finishes first):
    the ringed bottle planned by rearrangement, its detections in the request, at :data:`BUDGETS` in turn."""
    blocked = scene_to_detections(parse_scene(BLOCKED))
    out = []
    for k in range(budgets):
        budget = BUDGETS[k % len(BUDGETS)]
        blocked.header.stamp = node.get_clock().now().to_msg()
        req = PlanPushGrasp.Request(goal_id="bottle", planner="rearrange", samples=200, time_budget=budget, detections=blocked)
        t = time.perf_counter()
        fut = client.call_async(req)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=budget + 60.0)
        dt = time.perf_counter() - t
        res = fut.result()
        R = PlanPushGrasp.Response
        if res is None or res.status not in (R.TIMEOUT, R.SUCCESS, R.NO_PLAN):  # TIMEOUT here; a faster machine may finish
            raise RuntimeError(f"a rearrangement in {budget} s answered {None if res is None else (res.status, res.message)}")
        out.append((budget, res.planning_time - budget, dt - budget))
    return out


def run_service_bench(requests: int = 30, cancels: int = 12, budgets: int = 30, boxes: int = 4) -> dict:
    """Print the figures; returns them with ``"met"``: every target met."""
    import tempfile

    from pushgrasp_msgs.msg import DetectedObjectArray

    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as tmp:
        # A cache of the node's own: the never-seen boxes are in no cache (the IK seed library is
        # built there at start, before any figure; the bottle's regions at the warm-up request).
        env["PUSHGRASP_CACHE_DIR"] = os.path.join(tmp, "cache")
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
            cancel = cancel_latencies(node, pub, cancels) if cancels else []
            overruns = budget_overruns(node, client, budgets) if budgets else []
            fresh = never_seen_boxes(node, client, boxes) if boxes else []
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
            proc.terminate()
            proc.wait(timeout=20)
    over = [a - b for a, b in zip(rtt, plan, strict=True)]
    over_ms, rej_ms = 1e3 * statistics.median(over), 1e3 * statistics.median(rejected)
    cancel_ok = not cancel or max(cancel) <= CANCEL_TARGET
    node_over = [o[1] for o in overruns]
    client_over = [o[2] for o in overruns]
    budget_ok = not overruns or (max(node_over) <= OVERRUN_NODE_TARGET and max(client_over) <= OVERRUN_CLIENT_TARGET)
    fresh_ok = not fresh or max(max(f[1], f[2]) for f in fresh) <= NEVER_SEEN_TARGET
    met = over_ms <= 10.0 and rej_ms <= 3.0 and cancel_ok and budget_ok and fresh_ok
    rows = {
        "round trip (client), median": f"{1e3 * statistics.median(rtt):.1f} ms",
        "planning time (node: the whole request), median": f"{1e3 * statistics.median(plan):.1f} ms",
        "service overhead = round trip - planning, median": f"{over_ms:.1f} ms (target <= 10 ms: {'met' if over_ms <= 10 else 'MISSED'})",
        "service overhead, max": f"{1e3 * max(over):.1f} ms",
        "rejection (unknown id) round trip, median": f"{rej_ms:.1f} ms (target <= 3 ms: {'met' if rej_ms <= 3 else 'MISSED'})",
        "throughput, back-to-back requests": f"{requests / wall:.2f} plans/s",
        **(
            {f"action cancel to CANCELED ({len(cancel)} goals), median / max": f"{1e3 * statistics.median(cancel):.1f} / {1e3 * max(cancel):.1f} ms (target max <= {1e3 * CANCEL_TARGET:.0f} ms: {'met' if cancel_ok else 'MISSED'})"}
            if cancel else {}
        ),
        **(
            {
                f"past the budget ({len(overruns)} rearrangements at {'/'.join(f'{b:g}' for b in BUDGETS)} s), node, median / max": f"{1e3 * statistics.median(node_over):.0f} / {1e3 * max(node_over):.0f} ms (target max <= {1e3 * OVERRUN_NODE_TARGET:.0f} ms: {'met' if max(node_over) <= OVERRUN_NODE_TARGET else 'MISSED'})",
                "past the budget, client round trip, median / max": f"{1e3 * statistics.median(client_over):.0f} / {1e3 * max(client_over):.0f} ms (target max <= {1e3 * OVERRUN_CLIENT_TARGET:.0f} ms: {'met' if max(client_over) <= OVERRUN_CLIENT_TARGET else 'MISSED'})",
            }
            if overruns else {}
        ),
        **(
            {
                f"never-seen box ({len(fresh)} boxes, regions computed in the request), node, median / max": f"{statistics.median(f[1] for f in fresh):.2f} / {max(f[1] for f in fresh):.2f} s",
                "never-seen box, client round trip, median / max": f"{statistics.median(f[2] for f in fresh):.2f} / {max(f[2] for f in fresh):.2f} s (target max <= {NEVER_SEEN_TARGET:g} s: {'met' if fresh_ok else 'MISSED'})",
            }
            if fresh else {}
        ),
        "load average (1 min) after": f"{os.getloadavg()[0]:.2f}",
    }
    width = max(map(len, rows))
    print(f"pushgrasp bench service  ({requests} requests, one-object scene without uncertainty, detections refreshed every second)")
    for k, v in rows.items():
        print(f"  {k:<{width}}  {v}")
    return {"overhead_ms": over_ms, "rejection_ms": rej_ms, "throughput": requests / wall, "cancel_s": cancel, "overruns": overruns, "never_seen": fresh, "met": met}
