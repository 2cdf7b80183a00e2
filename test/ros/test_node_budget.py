"""A node on a cold cache: catalog regions warmed at start, never-seen objects answered within their budget."""

import os
import signal
import subprocess
import sys
import time

import pytest
import rclpy
from live_node import call, serving
from pushgrasp_msgs.srv import PlanPushGrasp

from pushgrasp_ros.ros.tools import scene_to_detections
from pushgrasp_ros.scene import parse_scene

R = PlanPushGrasp.Response
DOMAIN = str(40 + (os.getpid() + 77) % 150)
CATALOG = """objects:
  juice_bottle: {shape: cylinder, dims: {radius: 0.034, height: 0.177}, source: herb}
  poptarts: {shape: box, dims: {x: 0.093, y: 0.097, z: 0.141}, source: herb}
"""


@pytest.fixture(scope="module")
def cold_node(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cold_node")
    (tmp / "objects.yaml").write_text(CATALOG)
    params = f"    detection_timeout: 600.0\n    default_samples: 20\n    time_budget: 5.0\n    catalog: {tmp / 'objects.yaml'}\n"
    with serving(tmp, params, DOMAIN, "pushgrasp_budget_client", PUSHGRASP_CACHE_DIR=str(tmp / "cache")) as live:
        yield live.node, live.client, live.pub, live.proc, live.log_path, tmp

def plan_when_seen(node, client, pub, detections, goal, **kw):
    """Publish until the node knows ``goal`` (before, it answers NO_DETECTIONS or UNKNOWN_OBJECT), then return its answer."""
    end = time.monotonic() + 30
    while time.monotonic() < end:
        while pub.get_subscription_count() == 0 and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        detections.header.stamp = node.get_clock().now().to_msg()
        pub.publish(detections)
        res = call(node, client, goal_id=goal, **kw)
        if res.status not in (R.UNKNOWN_OBJECT, R.NO_DETECTIONS, R.BUSY):  # the set has arrived
            return res
        rclpy.spin_once(node, timeout_sec=0.05)
    pytest.fail(f"the node never saw {goal!r}")


def box(goal, x, y, z=0.12):
    return scene_to_detections(
        parse_scene({"objects": [{"id": goal, "shape": "box", "dims": {"x": x, "y": y, "z": z}, "pose": [0.6, 0.0, 0.3], "sigma": [0.01, 0.01, 0.05]}], "goal": goal})
    )


def wait_for_log(path, text, timeout=180.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in path.read_text():
            return
        time.sleep(0.2)  # polling a file the node writes: the event is the line appearing
    pytest.fail(f"{text!r} not in the node log within {timeout} s: " + path.read_text()[-3000:])


def test_catalog_regions_are_warmed_at_start_with_progress_in_the_log(cold_node):
    *_, log_path, tmp = cold_node
    wait_for_log(log_path, "capture regions: all")
    text = log_path.read_text()
    assert "capture regions 1/" in text and "box:x=0.093,y=0.097,z=0.141 at 0.22 m computed in" in text
    assert len(list((tmp / "cache").glob("capture-*.npz"))) >= 6


def test_budget_too_small_answers_timeout_naming_the_regions(cold_node):
    node, client, pub, proc, *_ = cold_node
    res = plan_when_seen(node, client, pub, box("tiny_budget", 0.0612, 0.0733), "tiny_budget", time_budget=0.05)
    assert res.status == R.TIMEOUT, res.message
    assert "capture regions of box:x=0.0612,y=0.0733,z=0.12 not ready" in res.message
    assert res.planning_time <= 0.05 + 0.5
    assert res.timing.total == pytest.approx(res.planning_time)
    assert proc.poll() is None


def test_a_never_seen_box_is_planned_within_its_budget_its_regions_computed_in_it(cold_node):
    """A lone box the node has never seen: one request computes its regions and plans it inside its budget.

    The budget is one that no loaded 2-core machine spends on one box's regions (about 5 s idle), so
    anything but SUCCESS is a fault; how fast is `pushgrasp bench`'s to judge."""
    node, client, pub, *_ = cold_node
    budget = 50.0
    res = plan_when_seen(node, client, pub, box("new_box", 0.0688, 0.0791), "new_box", time_budget=budget, timeout=budget + 30)
    assert res.status == R.SUCCESS, res.message
    assert res.planning_time <= budget
    parts = res.timing
    assert parts.regions > 0.05, "the regions were computed in this request"
    stages = [f for f in parts.get_fields_and_field_types() if f != "total"]
    assert sum(getattr(parts, f) for f in stages) == pytest.approx(parts.total, abs=0.05), "every stage's time is in its field"
    assert len(res.trajectory.points) > 2 and len(res.actions) == 1 and res.success_estimate > 0


def test_a_jittering_catalog_object_is_answered_on_time_from_the_catalog(cold_node):
    node, client, pub, *_ = cold_node
    for k, (dx, dy) in enumerate([(0.002, -0.0015), (-0.002, 0.001), (0.0005, 0.002)]):
        goal = f"jitter_{k}"
        res = plan_when_seen(node, client, pub, box(goal, 0.093 + dx, 0.097 + dy, 0.141), goal, time_budget=3.0)
        assert res.status == R.SUCCESS, res.message  # a lone box at 1 cm: always planned
        assert "matched catalog entry 'poptarts'" in res.message
        assert res.timing.regions < 0.5
        assert res.planning_time <= 3.0 + 0.5


def test_sigterm_mid_plan_stops_the_node_promptly(tmp_path):
    """A plan in progress is cancelled at its next check point: the node does not wait out the budget."""
    params = tmp_path / "params.yaml"
    params.write_text("pushgrasp:\n  ros__parameters:\n    detection_timeout: 600.0\n    warm_catalog: false\n")
    scene = tmp_path / "scene.yaml"
    # A never-seen box with a wide spread, many samples, a long budget: the plan would take many seconds.
    scene.write_text(
        "objects:\n  - {id: slow, shape: box, dims: {x: 0.0691, y: 0.0913, z: 0.12}, pose: [0.6, 0.0, 0.3], sigma: [0.03, 0.03, 0.3]}\ngoal: slow\n"
    )
    env = dict(os.environ, ROS_DOMAIN_ID=str(int(DOMAIN) + 3), PUSHGRASP_CACHE_DIR=str(tmp_path / "cache"))
    cli = [sys.executable, "-m", "pushgrasp_ros.cli.main"]
    log_path = tmp_path / "node.log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cli + ["serve", "--params", str(params)], stdout=log, stderr=subprocess.STDOUT, env=env)
        caller = publisher = None
        try:
            wait_for_log(log_path, "ready: service", timeout=120)
            # Detections until the plan has started: a fixed few seconds were not always enough for
            # DDS to match the publisher with both cores busy (the node then had none to plan with).
            publisher = subprocess.Popen(cli + ["publish", "--scene", str(scene), "--duration", "0"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            call = cli + ["call", "--goal", "slow", "--samples", "500", "--time-budget", "60", "--timeout", "90"]
            caller = subprocess.Popen(call, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            end, answers = time.monotonic() + 90, []
            while "planning pushgrasp for 'slow'" not in log_path.read_text():
                if caller.poll() is not None:  # answered before the detections arrived (NO_DETECTIONS): ask again
                    answers.append(caller.stdout.read().strip())
                    caller = subprocess.Popen(call, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                assert time.monotonic() < end, f"the plan did not start within 90 s; answers: {answers}; node log: {log_path.read_text()[-2000:]}"
                time.sleep(0.1)
            t = time.monotonic()
            proc.send_signal(signal.SIGTERM)
            rc = proc.wait(timeout=30)
            stopped_in = time.monotonic() - t
        finally:
            if publisher is not None:
                publisher.kill()
            if caller is not None:
                caller.kill()
            if proc.poll() is None:
                proc.kill()
    assert rc == 0, log_path.read_text()[-3000:]
    print(f"node stopped {stopped_in:.2f} s after SIGTERM mid-plan")
    assert stopped_in < 10.0, f"the node took {stopped_in:.1f} s to stop mid-plan"
