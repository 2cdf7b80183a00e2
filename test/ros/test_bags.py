"""Bag round trip: record from a live publisher, play back, plan offline; decoded messages equal what was sent."""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from pushgrasp_msgs.msg import DetectedObjectArray
from pushgrasp_msgs.srv import PlanPushGrasp

from pushgrasp_ros.ros import bags
from pushgrasp_ros.ros.tools import scene_to_detections
from pushgrasp_ros.scene import load_scene

DOMAIN = str(40 + (os.getpid() + 77) % 150)
CLI = [sys.executable, "-m", "pushgrasp_ros.cli.main"]


def same_detections(a: DetectedObjectArray, b: DetectedObjectArray) -> bool:
    if a.header.frame_id != b.header.frame_id or len(a.objects) != len(b.objects):
        return False
    for x, y in zip(a.objects, b.objects, strict=True):
        if x.id != y.id or x.shape != y.shape or list(x.dimensions) != list(y.dimensions):
            return False
        if not np.array_equal(np.array(x.pose.covariance), np.array(y.pose.covariance)):
            return False
        if (x.pose.pose.position.x, x.pose.pose.position.y, x.pose.pose.orientation.z) != (y.pose.pose.position.x, y.pose.pose.position.y, y.pose.pose.orientation.z):
            return False
    return True


@pytest.fixture(scope="module")
def ros_node():
    os.environ["ROS_DOMAIN_ID"] = DOMAIN
    rclpy.init()
    node = rclpy.create_node("pushgrasp_bag_test")
    yield node
    node.destroy_node()
    rclpy.try_shutdown()


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_record_play_plan_round_trip(ros_node, tmp_path, storage):
    node = ros_node
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN)
    sent = scene_to_detections(load_scene("config/scenes/default.yaml"))
    out = tmp_path / "rec"
    rec = subprocess.Popen(CLI + ["bag", "record", str(out), "--duration", "6", "--storage", storage], env=env, stderr=subprocess.PIPE, text=True)
    pub = node.create_publisher(DetectedObjectArray, "/detections", 10)
    # Publish once the recorder has subscribed (an event, not a guess at its start-up time);
    # its 6 s of recording start just before it subscribes.
    deadline = time.monotonic() + 60
    while pub.get_subscription_count() == 0 and rec.poll() is None and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    assert pub.get_subscription_count() > 0, "the recorder never subscribed"
    for _ in range(8):
        pub.publish(sent)
        rclpy.spin_once(node, timeout_sec=0.2)
    _, err = rec.communicate(timeout=30)
    assert rec.returncode == 0, err
    got = [m for t, _, _, m in bags.read_messages(out) if t == "/detections"]
    assert len(got) >= 3
    assert all(same_detections(sent, m) for m in got)

    # Play it back into the graph and receive what was recorded.
    received = []
    sub = node.create_subscription(DetectedObjectArray, "/detections", received.append, 50)
    # The player publishes once it sees our subscription (up to 60 s: discovery is slow on a busy machine).
    play = subprocess.Popen(CLI + ["bag", "play", str(out), "--rate", "4", "--wait", "60"], env=env, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 90
    while play.poll() is None and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    for _ in range(20):
        rclpy.spin_once(node, timeout_sec=0.05)
    assert play.returncode == 0, play.stderr.read()
    node.destroy_subscription(sub)
    node.destroy_publisher(pub)
    assert len(received) >= len(got) - 1 and all(same_detections(sent, m) for m in received)

    # Plan offline: requests and results land next to the inputs.
    planned = tmp_path / "planned"
    counts = bags.plan_offline(out, planned, goal="bottle", storage=storage)
    assert counts["plans"] == len(got)
    msgs = bags.read_messages(planned)
    res = [m for t, _, _, m in msgs if t == "/pushgrasp/plan_response"]
    req = [m for t, _, _, m in msgs if t == "/pushgrasp/plan_request"]
    assert len(res) == len(req) == len(got)
    assert all(r.goal_id == "bottle" for r in req)
    assert sum(r.status == PlanPushGrasp.Response.SUCCESS for r in res) == counts["success"] >= 1
    assert all(same_detections(sent, m) for t, _, _, m in msgs if t == "/detections")


def test_example_bag_and_bad_bags(tmp_path):
    ex = tmp_path / "example"
    assert bags.write_example(ex) > 0
    with pytest.raises(bags.BagError, match="exists: refusing to overwrite"):
        bags.write_example(ex)
    # A truncated bag is reported, and no output appears.
    (mcap,) = ex.glob("*.mcap")
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "metadata.yaml").write_text((ex / "metadata.yaml").read_text())
    (broken / mcap.name).write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    with pytest.raises(bags.BagError, match="truncated or corrupt"):
        bags.plan_offline(broken, tmp_path / "never")
    assert not (tmp_path / "never").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".never")]
    with pytest.raises(bags.BagError, match="not found"):
        bags.read_messages(tmp_path / "missing")
    # The CLI names the problem and exits 2.
    p = subprocess.run(CLI + ["bag", "plan", str(broken), str(tmp_path / "x")], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "truncated or corrupt" in p.stderr


def test_plan_messages_are_declared_types_of_the_service_layout():
    from pushgrasp_msgs.msg import PlanPushGraspRequest, PlanPushGraspResponse

    for msg, half in ((PlanPushGraspRequest, PlanPushGrasp.Request), (PlanPushGraspResponse, PlanPushGrasp.Response)):
        assert msg.get_fields_and_field_types() == half.get_fields_and_field_types()
        consts = {k: getattr(half, k) for k in dir(half) if k.isupper()}
        assert consts and consts == {k: getattr(msg, k) for k in dir(msg) if k.isupper()}


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """The example bag and its offline plans, in both storages."""
    root = tmp_path_factory.mktemp("planned")
    out = {}
    for storage in ("mcap", "sqlite3"):
        ex = root / f"example-{storage}"
        bags.write_example(ex, storage=storage)
        bags.plan_offline(ex, root / f"plans-{storage}", storage=storage)
        out[storage] = (ex, root / f"plans-{storage}")
    return out


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_bags_open_with_anyreader_and_strict_cdr(planned, storage):
    from rosbags.highlevel import AnyReader

    for path in planned[storage]:
        with AnyReader([path]) as reader:  # the bag's own type definitions, no typestore given
            types = {c.topic: c.msgtype for c in reader.connections}
            n = 0
            for conn, _, raw in reader.messages():
                msg = reader.typestore.deserialize_cdr(raw, conn.msgtype)  # strict: no surplus bytes
                assert bytes(reader.typestore.serialize_cdr(msg, conn.msgtype)) == bytes(raw)
                n += 1
            assert n == sum(c.msgcount for c in reader.connections) > 0
    assert types["/pushgrasp/plan_request"] == "pushgrasp_msgs/msg/PlanPushGraspRequest"
    assert types["/pushgrasp/plan_response"] == "pushgrasp_msgs/msg/PlanPushGraspResponse"


def _damaged_copy(src, dst, edit):
    shutil.copytree(src, dst)
    (f,) = [p for p in dst.iterdir() if p.suffix in (".mcap", ".db3")]
    f.write_bytes(edit(bytearray(f.read_bytes())))
    return dst


def _overwrite(at_fraction, n, seed):
    def edit(b):
        rng = np.random.default_rng(seed)
        at = int(len(b) * at_fraction)
        b[at : at + n] = rng.bytes(n)
        return bytes(b)

    return edit


def _no_index(b):
    """The file cut at its data end, closed by a footer without a summary (what a killed writer leaves)."""
    import struct

    (summary_start,) = struct.unpack_from("<Q", b, len(b) - 8 - 20)
    footer = bytes([0x02]) + struct.pack("<QQQI", 20, 0, 0, 0)
    return bytes(b[:summary_start]) + footer + bytes(b[:8])


@pytest.mark.parametrize(
    "storage, damage, edit",
    [
        *[("mcap", f"400 random bytes at {f:.2f} (seed {s})", _overwrite(f, 400, s)) for f, s in ((1 / 3, 0), (1 / 3, 1), (0.1, 2), (0.6, 3), (0.9, 4))],
        ("mcap", "one byte changed", lambda b: bytes(b[:1000]) + bytes([b[1000] ^ 1]) + bytes(b[1001:])),
        ("mcap", "index missing", _no_index),
        ("mcap", "truncated", lambda b: bytes(b[: len(b) * 2 // 3])),
        ("sqlite3", "truncated", lambda b: bytes(b[: len(b) // 2])),
        ("sqlite3", "header overwritten", _overwrite(0.0, 100, 5)),
    ],
)
def test_damaged_bags_are_refused_naming_the_file(planned, tmp_path, storage, damage, edit):
    for src in planned[storage]:
        bad = _damaged_copy(src, tmp_path / f"bad-{src.name}", edit)
        with pytest.raises(bags.BagError, match=f"bag {bad}.*(damaged|truncated or corrupt)"):
            bags.read_messages(bad)
        with pytest.raises(bags.BagError):
            bags.plan_offline(bad, tmp_path / "never", storage=storage)
        assert not (tmp_path / "never").exists()
    p = subprocess.run(CLI + ["bag", "plan", str(bad), str(tmp_path / "x")], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and str(bad) in p.stderr and "Traceback" not in p.stderr, (damage, p.stderr)
    assert not (tmp_path / "x").exists()
    assert not [q for q in tmp_path.iterdir() if q.name.startswith(bags.TMP_PREFIX)]


def test_a_killed_recording_leaves_no_output_and_the_next_run_cleans_up(tmp_path):
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN)
    out = tmp_path / "rec"
    rec = subprocess.Popen(CLI + ["bag", "record", str(out), "--duration", "600"], env=env, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(f"{bags.TMP_PREFIX}*/rec/metadata.yaml")) and not list(tmp_path.glob(f"{bags.TMP_PREFIX}*/rec/*.mcap")):
        assert rec.poll() is None and time.monotonic() < deadline, "the recorder never opened its bag"
        time.sleep(0.05)
    rec.kill()
    rec.wait(timeout=30)
    assert not out.exists()
    assert list(tmp_path.glob(f"{bags.TMP_PREFIX}*"))
    bags.write_example(tmp_path / "next")
    assert not list(tmp_path.glob(f"{bags.TMP_PREFIX}*"))
    assert (tmp_path / "next").is_dir() and not out.exists()


#: ``PlanTiming`` as bags before the planner's stages wrote it (commit 68f449a): no push_path,
#: push_sweep, close and lift.
OLD_PLAN_TIMING = "float64 regions\nfloat64 sampling\nfloat64 search\nfloat64 ik\nfloat64 approach\nfloat64 timing\nfloat64 risk\nfloat64 total\n"


def test_a_bag_written_before_plan_timing_grew_still_reads(planned, tmp_path):
    """A bag keeps its own message definitions: one with the old PlanTiming decodes with that one."""
    import dataclasses

    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    ours = bags.typestore()
    old = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for f in sorted((bags._msg_dir() / "msg").glob("*.msg")):
        text = OLD_PLAN_TIMING if f.stem == "PlanTiming" else f.read_text()
        types.update(get_types_from_msg(text, f"pushgrasp_msgs/msg/{f.stem}"))
    old.register(types)
    Timing = old.types["pushgrasp_msgs/msg/PlanTiming"]
    src, dst = planned["mcap"][1], tmp_path / "old-bag"
    with Reader(src) as reader, bags.atomic_bag(dst, "mcap") as w:
        conns = {c.id: w.add_connection(c.topic, c.msgtype, typestore=old if c.msgtype == bags.RESPONSE else ours) for c in reader.connections}
        for conn, stamp, raw in reader.messages():
            if conn.msgtype == bags.RESPONSE:
                msg = ours.deserialize_cdr(raw, conn.msgtype)
                timing = Timing(**{k: getattr(msg.timing, k) for k in ("regions", "sampling", "search", "ik", "approach", "timing", "risk", "total")})
                raw = old.serialize_cdr(dataclasses.replace(msg, timing=timing), conn.msgtype)
            w.write(conns[conn.id], stamp, raw)
    new = [m for t, _, _, m in bags.read_messages(src) if t == "/pushgrasp/plan_response"]
    back = [m for t, _, _, m in bags.read_messages(dst) if t == "/pushgrasp/plan_response"]
    assert new and len(back) == len(new)
    for a, b in zip(new, back, strict=True):
        assert (b.status, b.message, b.planning_time) == (a.status, a.message, a.planning_time)
        assert b.timing.ik == a.timing.ik and b.timing.total == a.timing.total and b.timing.push_path == 0.0
        assert [list(p.positions) for p in b.trajectory.points] == [list(p.positions) for p in a.trajectory.points]
        assert b.push_grasp.hand_start.pose.position.x == a.push_grasp.hand_start.pose.position.x
