"""A real `pushgrasp serve` process and an rclpy client beside it, for the ROS tests."""

import contextlib
import os
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import rclpy
from pushgrasp_msgs.msg import DetectedObjectArray
from pushgrasp_msgs.srv import PlanPushGrasp

from pushgrasp_ros.ros.tools import handshake


@dataclass
class LiveNode:
    node: object  # the test's rclpy node
    client: object
    pub: object  # a DetectedObjectArray publisher on "detections"
    proc: subprocess.Popen
    log_path: Path


@contextlib.contextmanager
def serving(tmp: Path, params: str, domain: str, client_name: str, **env_extra):
    """Start the node with ``params`` (ros__parameters body) in ``domain``; stop it after, failing if it hangs."""
    (tmp / "params.yaml").write_text("pushgrasp:\n  ros__parameters:\n" + params)
    env = dict(os.environ, ROS_DOMAIN_ID=domain, **env_extra)
    log_path = tmp / "node.log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen(
            [sys.executable, "-m", "pushgrasp_ros.cli.main", "serve", "--params", str(tmp / "params.yaml")], stdout=log, stderr=subprocess.STDOUT, env=env
        )
        os.environ["ROS_DOMAIN_ID"] = domain
        rclpy.init()
        node = rclpy.create_node(client_name)
        client = node.create_client(PlanPushGrasp, "plan_push_grasp")
        pub = node.create_publisher(DetectedObjectArray, "detections", 10)
        if not client.wait_for_service(timeout_sec=60.0):
            proc.kill()
            pytest.fail("node did not offer its service within 60 s: " + log_path.read_text()[-2000:])
        if not handshake(node, client, timeout=60.0, retry=5.0):
            proc.kill()
            pytest.fail("node offered its service but answered no request within 60 s: " + log_path.read_text()[-2000:])
        yield LiveNode(node, client, pub, proc, log_path)
        node.destroy_node()
        rclpy.try_shutdown()
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGUSR1)  # the node dumps its threads' stacks
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(timeout=5)
            proc.kill()
            pytest.fail("node did not stop within 20 s of SIGTERM: " + log_path.read_text()[-6000:])


def stop_all(procs, logs=()) -> None:
    """SIGTERM every process, wait up to 20 s each, kill what is left; close the log files."""
    for p in procs:
        p.terminate()
    for p in procs:
        with contextlib.suppress(subprocess.TimeoutExpired):
            p.wait(timeout=20)
        if p.poll() is None:
            p.kill()
    for f in logs:
        f.close()


def call(node, client, timeout=60.0, **kw):
    fut = client.call_async(PlanPushGrasp.Request(**kw))
    rclpy.spin_until_future_complete(node, fut, timeout_sec=timeout)
    assert fut.done(), "no answer within the time bound"
    return fut.result()
