"""A seeded fuzzer against a live node: bad and odd requests and detection sets, every one answered on time.

1,000 requests, each after its own detection set (some valid, most broken in
one or more ways); every answer must come within ``budget + 10 s`` of the
call (a stage that ignores its deadline shows) and 99 % of them within
``budget + 1 s``, the node must be alive at the end, and its resident memory
must grow by less than 100 MB over the run (after a warm-up).

How far past its budget an answer comes is a speed figure, measured by
``pushgrasp bench service`` against its targets; here, on a shared and loaded
machine, a scheduler's pause of a second now and then is not a failure (CI's
2 cores gave one answer in 1,000 at 1.07 s past a 0.05 s budget, an
INVALID_INPUT answer that plans nothing).
"""

import math
import os
import time

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseWithCovariance
from live_node import serving
from pushgrasp_msgs.msg import DetectedObject, DetectedObjectArray
from pushgrasp_msgs.srv import PlanPushGrasp
from sensor_msgs.msg import JointState

R = PlanPushGrasp.Response
DOMAIN = str(40 + (os.getpid() + 113) % 150)
N_REQUESTS = 1000
#: An answer this far past its budget (s) is late; at most LATE_SHARE of them may be, and none past BOUND.
LATE, LATE_SHARE, BOUND = 1.0, 0.01, 10.0
ARM = [f"wam_j{i}" for i in range(1, 8)]


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024


def weird_text(rng) -> str:
    pool = ["world", "map", "", " ", "bottle", "ĳ€😀", "\x00", "a" * 300, "\n\t", "../etc", "ÿþ"]
    if rng.random() < 0.5:
        return str(rng.choice(pool))
    return "".join(chr(int(c)) for c in rng.integers(32, 0x2FFF, rng.integers(1, 12)) if not 0xD800 <= c <= 0xDFFF)


def number(rng, good: float, bad: float = 0.3) -> float:
    if rng.random() >= bad:
        return good
    return float(rng.choice([math.nan, math.inf, -math.inf, -1.0, 0.0, 1e-9, 1e6, 1e100, -1e-3]))


def detection(rng, oid: str, bad: float) -> DetectedObject:
    o = DetectedObject(id=oid)
    cyl = rng.random() < 0.5
    o.shape = DetectedObject.SHAPE_CYLINDER if cyl else DetectedObject.SHAPE_BOX
    if rng.random() < bad / 6:
        o.shape = int(rng.integers(2, 256))
    dims = [0.034, 0.15] if cyl else [0.06, 0.08, 0.12]
    dims = [number(rng, d * rng.uniform(0.8, 1.25), bad) for d in dims]
    if rng.random() < bad / 6:
        dims = dims[: int(rng.integers(0, len(dims)))] if rng.random() < 0.5 else dims + [0.1]
    o.dimensions = dims
    pose = PoseWithCovariance()
    pose.pose.position.x = number(rng, rng.uniform(0.45, 0.75), bad)
    pose.pose.position.y = number(rng, rng.uniform(-0.3, 0.3), bad)
    yaw = rng.uniform(-math.pi, math.pi)
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    if rng.random() < bad / 6:
        pose.pose.orientation.z = pose.pose.orientation.w = 0.0
    cov = np.zeros((6, 6))
    s = rng.uniform(0.0, 0.02)
    cov[0, 0] = cov[1, 1] = number(rng, s * s, bad)
    cov[5, 5] = number(rng, rng.uniform(0, 0.1), bad)
    if rng.random() < bad / 6:
        cov[0, 1] = 1.0  # not symmetric
    pose.covariance = cov.ravel().tolist()
    o.pose = pose
    return o


def detection_set(rng, k: int, node) -> tuple[DetectedObjectArray, str]:
    n = int(rng.choice([0, 1, 1, 2, 3, 3, 70, 200], p=[0.03, 0.3, 0.2, 0.2, 0.1, 0.1, 0.04, 0.03]))
    ids = [f"f{k}_{i}" for i in range(n)]
    if n > 1 and rng.random() < 0.1:
        ids[1] = ids[0]  # duplicate id
    msg = DetectedObjectArray()
    msg.header.frame_id = "world" if rng.random() < 0.9 else weird_text(rng)
    msg.header.stamp = node.get_clock().now().to_msg()
    if rng.random() < 0.05:
        msg.header.stamp.sec = max(0, msg.header.stamp.sec - int(rng.choice([60, 3600, 86400])))
    bad = 0.0 if rng.random() < 0.4 else 0.3  # 40 % of the sets are clean
    msg.objects = [detection(rng, oid, bad) for oid in ids]
    goal = ids[0] if ids and rng.random() < 0.9 else (f"f{k}_unknown" if rng.random() < 0.5 else weird_text(rng))
    return msg, goal


def request(rng, goal: str) -> PlanPushGrasp.Request:
    req = PlanPushGrasp.Request(goal_id=goal)
    req.planner = str(rng.choice(["", "pushgrasp", "tsr", "rrt", "PUSHGRASP"], p=[0.5, 0.2, 0.2, 0.05, 0.05]))
    req.samples = int(rng.choice([0, 1, 5, 10, 501, 100000, 2**32 - 1], p=[0.4, 0.15, 0.2, 0.15, 0.04, 0.03, 0.03]))
    req.time_budget = float(rng.choice([0.0, 1e-6, 0.05, 0.2, 0.5, 601.0, -1.0, math.nan], p=[0.05, 0.05, 0.3, 0.35, 0.15, 0.04, 0.03, 0.03]))
    r = rng.random()
    if r < 0.1:
        req.start_state = JointState(name=ARM, position=[0.0] * 7)  # valid but maybe outside the limits
    elif r < 0.15:
        req.start_state = JointState(name=ARM[:3] + ["wam_j2"] + ARM[3:], position=[0.1] * 8)
    elif r < 0.2:
        req.start_state = JointState(name=[weird_text(rng)], position=[float(rng.normal())] * int(rng.integers(0, 3)))
    return req


@pytest.fixture(scope="module")
def fuzz_node(tmp_path_factory):
    params = "    detection_timeout: 30.0\n    warm_catalog: false\n    time_budget: 0.5\n"
    with serving(tmp_path_factory.mktemp("fuzz"), params, DOMAIN, "pushgrasp_fuzzer") as live:
        deadline = time.monotonic() + 30
        while live.pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            rclpy.spin_once(live.node, timeout_sec=0.05)
        yield live.node, live.client, live.pub, live.proc, live.log_path

def test_fuzzed_requests_are_all_answered_on_time(fuzz_node):
    node, client, pub, proc, log_path = fuzz_node
    rng = np.random.default_rng(20261213)
    late, statuses = [], {}
    worst = 0.0
    rss0 = None
    for k in range(N_REQUESTS):
        if k == 50:
            rss0 = rss_mb(proc.pid)  # after a warm-up: regions of the shapes seen so far, the seed library
        msg, goal = detection_set(rng, k, node)
        pub.publish(msg)
        # The set must arrive before the request that names it: spin until the node's
        # subscription has had a moment (DDS delivers in order on one publisher).
        rclpy.spin_once(node, timeout_sec=0.0)
        req = request(rng, goal)
        budget = req.time_budget if math.isfinite(req.time_budget) and 0 < req.time_budget <= 600 else 0.5
        t = time.monotonic()
        fut = client.call_async(req)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=budget + BOUND)
        dt = time.monotonic() - t
        assert fut.done(), f"request {k} not answered within {budget + BOUND} s: {req}"
        res = fut.result()
        statuses[res.status] = statuses.get(res.status, 0) + 1
        worst = max(worst, dt - budget)
        if dt > budget + LATE:
            late.append((k, round(dt, 2), budget, res.status, res.message[:120]))
        assert res.message or res.status == R.SUCCESS, f"request {k}: status {res.status} without a message"
        assert res.status != R.INTERNAL_ERROR, f"request {k}: {res.message}"
        assert proc.poll() is None, "the node died: " + log_path.read_text()[-3000:]
    growth = rss_mb(proc.pid) - rss0
    names = {getattr(R, n): n for n in dir(R) if n.isupper() and isinstance(getattr(R, n), int)}
    print(f"fuzz: {N_REQUESTS} requests, statuses {{{', '.join(f'{names.get(k, k)}: {v}' for k, v in sorted(statuses.items()))}}}, RSS growth {growth:.1f} MB, worst answer {worst:.2f} s past its budget")
    assert len(late) <= LATE_SHARE * N_REQUESTS, f"{len(late)} answers later than budget + {LATE} s: {late[:5]}"
    assert growth < 100, f"resident memory grew by {growth:.0f} MB over {N_REQUESTS - 50} requests"
    assert statuses.get(R.INVALID_INPUT, 0) > 100 and statuses.get(R.SUCCESS, 0) + statuses.get(R.NO_PLAN, 0) + statuses.get(R.TIMEOUT, 0) > 50, statuses


def test_the_service_bench_measures_how_far_past_its_budget_each_answer_comes(fuzz_node):
    """`pushgrasp bench service`'s budget figures on this live node: one rearrangement at each budget,
    each answered (TIMEOUT here), the client's figure never below the node's (its round trip holds the plan)."""
    from pushgrasp_ros.bench.service import BUDGETS, budget_overruns

    node, client, _, proc, log_path = fuzz_node
    out = budget_overruns(node, client, len(BUDGETS))
    assert [b for b, _, _ in out] == list(BUDGETS)
    for budget, in_node, at_client in out:
        assert math.isfinite(in_node) and math.isfinite(at_client) and at_client >= in_node - 1e-3, (budget, in_node, at_client)
    assert proc.poll() is None, log_path.read_text()[-3000:]
