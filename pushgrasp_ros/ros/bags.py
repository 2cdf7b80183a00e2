"""Bag files of detections (rosbags; sqlite3 and mcap storage).

- :func:`record`: subscribe to the detections and joint-state topics of a live
  graph and write what arrives for a duration.
- :func:`play`: publish a bag's messages with their recorded timing.
- :func:`plan_offline`: without a ROS graph, plan for every detection set of a
  bag and write a new bag with the inputs, the requests and the results.
- :func:`write_example`: a small bag of the default scene, made by our code.

Every writer writes into a temporary directory next to ``OUT`` and renames it
at the end, so an interrupted run never leaves a half-written ``OUT``; an
existing ``OUT`` is never overwritten, and the temporary directories of killed
runs are removed by the next run into the same directory.  Messages are stored
as rosbags serializes them (plain CDR, no surplus bytes: rclpy's serializer
appends a few uninitialised ones), with our message definitions in the bag, so
any tool (``ros2 bag``, rosbags' AnyReader, Foxglove) decodes them.  Plan
requests and results are plain topics of the message types
``pushgrasp_msgs/msg/PlanPushGraspRequest`` / ``PlanPushGraspResponse``
(field for field the service's halves): rosbags cannot read Jazzy's service
event types.  MCAP files get their CRCs filled in, and every bag is checked
whole before it is used (:func:`check_bag`).
"""

from __future__ import annotations

import importlib
import os
import re
import shutil
import sqlite3
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from builtin_interfaces.msg import Time
from pushgrasp_msgs.msg import DetectedObjectArray, PlanPushGraspRequest, PlanPushGraspResponse
from pushgrasp_msgs.srv import PlanPushGrasp
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from sensor_msgs.msg import JointState

from pushgrasp_ros.config import DEFAULT_SCENE, SOURCE_ROOT, share_dir
from pushgrasp_ros.ros import mcap_check

DETECTIONS = "pushgrasp_msgs/msg/DetectedObjectArray"
JOINT_STATE = "sensor_msgs/msg/JointState"
REQUEST = "pushgrasp_msgs/msg/PlanPushGraspRequest"
RESPONSE = "pushgrasp_msgs/msg/PlanPushGraspResponse"
PY_TYPES = {DETECTIONS: DetectedObjectArray, JOINT_STATE: JointState, REQUEST: PlanPushGraspRequest, RESPONSE: PlanPushGraspResponse}
# Bags written before the plain message types (read only).
PY_TYPES.update({"pushgrasp_msgs/srv/PlanPushGrasp_Request": PlanPushGrasp.Request, "pushgrasp_msgs/srv/PlanPushGrasp_Response": PlanPushGrasp.Response})
TMP_PREFIX = ".pushgrasp-tmp-"


class BagError(RuntimeError):
    """A bag that cannot be read or written; the message names the file and the problem."""


def typestore():
    """Jazzy's types plus ours, from the .msg files."""
    ts = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for f in sorted((_msg_dir() / "msg").glob("*.msg")):
        types.update(get_types_from_msg(f.read_text(), f"pushgrasp_msgs/msg/{f.stem}"))
    ts.register(types)
    return ts


def clean_cdr(raw: bytes | memoryview, msgtype: str, ts) -> memoryview:
    """``raw`` CDR re-serialized by rosbags: the same message without surplus or uninitialised bytes."""
    msgdef = ts.get_msgdef(msgtype)
    decode = msgdef.deserialize_cdr_le if raw[1] else msgdef.deserialize_cdr_be
    msg, _ = decode(memoryview(raw)[4:], 0, msgdef.cls, ts)
    return ts.serialize_cdr(msg, msgtype)


def _msg_dir() -> Path:
    return share_dir("pushgrasp_msgs", SOURCE_ROOT / "pushgrasp_msgs_py", "srv/PlanPushGrasp.srv")


def _storage(name: str) -> StoragePlugin:
    try:
        return {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}[name]
    except KeyError:
        raise BagError(f"unknown storage {name!r}: mcap or sqlite3") from None


def _remove_stale_temporaries(parent: Path) -> None:
    """Temporary directories of our runs into ``parent`` whose process is gone (killed recordings)."""
    for d in parent.glob(f"{TMP_PREFIX}*"):
        m = re.match(rf"{re.escape(TMP_PREFIX)}(\d+)-", d.name)
        if not (m and d.is_dir()):
            continue
        try:
            os.kill(int(m.group(1)), 0)
        except ProcessLookupError:
            shutil.rmtree(d, ignore_errors=True)
        except PermissionError:
            pass  # alive, another user's


@contextmanager
def atomic_bag(out: str | Path, storage: str):
    """A rosbags Writer on a temporary path, moved to ``out`` only on success."""
    out = Path(out)
    if out.exists():
        raise BagError(f"{out} exists: refusing to overwrite a bag")
    out.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_temporaries(out.parent)
    tmpdir = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{os.getpid()}-", dir=out.parent))
    path = tmpdir / out.name
    try:
        with Writer(path, version=9, storage_plugin=_storage(storage)) as w:
            yield w
        for f in path.glob("*.mcap"):
            mcap_check.seal(f)
        path.rename(out)
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)


def _connections(writer, topics: dict[str, str], ts) -> dict[str, object]:
    return {topic: writer.add_connection(topic, msgtype, typestore=ts) for topic, msgtype in topics.items()}


def check_bag(path: str | Path) -> None:
    """Raise BagError naming the file and the damage unless every storage file of the bag is intact.

    MCAP: every record walked and every CRC checked (:mod:`mcap_check`); a file
    without its summary (index) is damaged.  SQLite: ``PRAGMA integrity_check``
    (SQLite keeps no checksums of the messages' bytes, so a byte changed inside
    a message is found only when it breaks the message's structure).
    """
    path = Path(path)
    for f in sorted(path.glob("*.mcap")):
        try:
            mcap_check.check(f)
        except mcap_check.McapDamage as exc:
            raise BagError(f"bag {path} is damaged: {exc}") from None
    for f in sorted(path.glob("*.db3")):
        try:
            with sqlite3.connect(f"file:{f}?mode=ro", uri=True) as db:
                problems = [r[0] for r in db.execute("PRAGMA integrity_check")]
        except sqlite3.DatabaseError as exc:
            raise BagError(f"bag {path} is damaged: {f}: {exc}") from None
        if problems != ["ok"]:
            raise BagError(f"bag {path} is damaged: {f}: {'; '.join(problems[:3])}")


def read_messages(path: str | Path):
    """(topic, msgtype, timestamp ns, rclpy message) for every message of a bag, in time order.

    The bag is checked whole first (:func:`check_bag`); every message must
    decode and each topic hold as many messages as the bag's metadata says.
    Raw CDR from rosbags' reader, decoded by rclpy where the bag's message
    definition is ours, else with the bag's own definition (a bag written
    before a message gained fields) and carried over field by field
    (:func:`_decoders`).
    """
    path = Path(path)
    if not path.exists():
        raise BagError(f"bag {path} not found")
    try:
        with Reader(path) as reader:
            check_bag(path)
            out = []
            counts = {c.id: 0 for c in reader.connections}
            decoders = _decoders(reader.connections)
            for conn, stamp, raw in reader.messages():
                counts[conn.id] += 1
                decode = decoders.get(conn.id)
                if decode is None:
                    continue
                try:
                    msg = decode(raw)
                except Exception as exc:  # noqa: BLE001 - rclpy raises RuntimeError, TypeError, ...
                    raise BagError(f"bag {path} is damaged: message {counts[conn.id]} on {conn.topic} ({conn.msgtype}) does not decode: {exc}") from None
                out.append((conn.topic, conn.msgtype, stamp, msg))
            for conn in reader.connections:
                if conn.msgcount != (n := counts[conn.id]):
                    raise BagError(f"bag {path} is damaged: its metadata counts {conn.msgcount} messages on {conn.topic}, the storage holds {n}")
    except BagError:
        raise
    except Exception as exc:  # noqa: BLE001 - rosbags raises many types for damaged files
        raise BagError(f"bag {path} is truncated or corrupt: {exc}") from None
    out.sort(key=lambda m: m[2])
    return out


def _decoders(connections) -> dict:
    """Per connection of a type we read: raw CDR -> our rclpy message.

    Where the bag's definition of the type is the one we build
    (:func:`typestore`), rclpy decodes it.  Otherwise (a bag written before,
    say, ``PlanTiming`` gained its push_path, push_sweep, close and lift
    fields) rosbags decodes it with the definition stored in the bag, and
    every field both definitions have is carried over; the others keep their
    defaults.
    """
    ours = typestore()
    out = {}
    for conn in connections:
        cls = PY_TYPES.get(conn.msgtype)
        if cls is None:
            continue
        data = getattr(conn.msgdef, "data", "") or ""
        theirs = None
        if data and conn.msgtype.startswith("pushgrasp_msgs/"):
            try:
                theirs = get_typestore(Stores.EMPTY)
                theirs.register(get_types_from_msg(data, conn.msgtype))
                if theirs.hash_rihs01(conn.msgtype) == ours.hash_rihs01(conn.msgtype):
                    theirs = None
            except Exception as exc:  # noqa: BLE001 - rosbags raises many types for a bad definition
                raise BagError(f"the definition of {conn.msgtype} on {conn.topic} does not parse: {exc}") from None
        if theirs is None:
            out[conn.id] = lambda raw, cls=cls: deserialize_message(bytes(raw), cls)
        else:
            out[conn.id] = lambda raw, cls=cls, ts=theirs, t=conn.msgtype: _to_rclpy(ts.deserialize_cdr(bytes(raw), t), cls)
    return out


def _to_rclpy(obj, cls):
    """A rosbags message as the rclpy message ``cls``: the fields both have, recursively."""
    msg = cls()
    for name, typ in cls.get_fields_and_field_types().items():
        if not hasattr(obj, name):
            continue
        value = getattr(obj, name)
        current = getattr(msg, name)
        if hasattr(current, "get_fields_and_field_types"):
            setattr(msg, name, _to_rclpy(value, type(current)))
        elif "/" in typ:  # a sequence or array of messages
            elem = re.sub(r"^sequence<(.*?)(, ?\d+)?>$|\[\d*\]$", r"\1", typ)
            pkg, _, kind = elem.partition("/")
            elem_cls = getattr(importlib.import_module(f"{pkg}.msg"), kind)
            setattr(msg, name, [_to_rclpy(v, elem_cls) for v in value])
        else:
            setattr(msg, name, value.tolist() if hasattr(value, "tolist") else value)
    return msg


# ---------------------------------------------------------------------------
def write_example(out: str | Path, *, storage: str = "mcap", seconds: float = 2.0, rate: float = 2.0) -> int:
    """The default scene's detections at ``rate`` Hz and the home joint state: a bag without a live graph."""
    # The scene and the robot (pinocchio, coal) are imported by the commands that need them, not by `bag play`.
    from pushgrasp_ros.robot.config import load_robot_config
    from pushgrasp_ros.ros.tools import scene_to_detections
    from pushgrasp_ros.scene import load_scene

    scene = load_scene(DEFAULT_SCENE)
    robot = load_robot_config()
    home = robot.home_joints
    ts = typestore()
    t0 = int(time.time() * 1e9)
    n = 0
    with atomic_bag(out, storage) as w:
        conns = _connections(w, {"/detections": DETECTIONS, "/joint_states": JOINT_STATE}, ts)
        for k in range(max(1, int(seconds * rate))):
            t = t0 + int(k * 1e9 / rate)
            stamp = Time(sec=t // 1_000_000_000, nanosec=t % 1_000_000_000)
            det = scene_to_detections(scene, stamp=stamp)
            w.write(conns["/detections"], t, clean_cdr(serialize_message(det), DETECTIONS, ts))
            js = JointState(name=list(robot.arm_joints), position=list(home))
            js.header.stamp = stamp
            w.write(conns["/joint_states"], t + 1000, clean_cdr(serialize_message(js), JOINT_STATE, ts))
            n += 2
    return n


def record(out: str | Path, duration: float, *, storage: str = "mcap", detections_topic: str = "/detections", joint_states_topic: str = "/joint_states") -> int:
    """Record the detections and joint states of a live graph for ``duration`` seconds."""
    import rclpy

    if Path(out).exists():
        raise BagError(f"{out} exists: refusing to overwrite a bag")
    ts = typestore()
    rclpy.init()
    node = rclpy.create_node("pushgrasp_bag_record")
    n = 0
    try:
        with atomic_bag(out, storage) as w:
            topics = {detections_topic: DETECTIONS, joint_states_topic: JOINT_STATE}
            conns = _connections(w, topics, ts)

            def writer(topic):
                def cb(raw):
                    nonlocal n
                    w.write(conns[topic], time.time_ns(), clean_cdr(raw, topics[topic], ts))
                    n += 1

                return cb

            node.create_subscription(DetectedObjectArray, detections_topic, writer(detections_topic), 50, raw=True)
            node.create_subscription(JointState, joint_states_topic, writer(joint_states_topic), 50, raw=True)
            end = time.monotonic() + duration
            while time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=min(0.05, max(0.0, end - time.monotonic())))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return n


def play(path: str | Path, *, rate: float = 1.0, loop: bool = False, max_loops: int | None = None, wait: float = 2.0) -> int:
    """Publish a bag's messages on their topics with the recorded timing (scaled by ``rate``)."""
    import rclpy

    if not rate > 0:
        raise BagError(f"rate must be positive, got {rate}")
    msgs = read_messages(path)
    if not msgs:
        raise BagError(f"bag {path} holds no messages of a known type")
    rclpy.init()
    node = rclpy.create_node("pushgrasp_bag_play")
    pubs = {}
    for topic, msgtype, _, _ in msgs:
        if topic not in pubs:
            pubs[topic] = node.create_publisher(PY_TYPES[msgtype], topic, 50)
    # Give subscribers up to `wait` seconds to discover us (DDS discovery takes a moment).
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline and not all(p.get_subscription_count() > 0 for p in pubs.values()):
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(0.2)
    n = loops = 0
    try:
        while True:
            t_first = msgs[0][2]
            start = time.monotonic()
            for topic, _, stamp, msg in msgs:
                delay = (stamp - t_first) / 1e9 / rate - (time.monotonic() - start)
                if delay > 0:
                    time.sleep(delay)
                pubs[topic].publish(msg)
                n += 1
            loops += 1
            if not loop or (max_loops is not None and loops >= max_loops):
                break
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return n


def plan_offline(path: str | Path, out: str | Path, *, goal: str | None = None, storage: str = "mcap", planner=None, seed: int = 0, progress=None) -> dict:
    """Plan for every detection set in ``path``; write inputs, requests and results to ``out``.

    ``planner``: default the one the config files make (:func:`~pushgrasp_ros.planning.factory.build_planner`), as the node's.
    """
    # The planner (pinocchio, coal, OMPL, numba) and the node: imported by this command alone.
    from pushgrasp_ros.planning.factory import build_planner
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.ros.convert import action_msg, detections_to_scene, push_grasp_msg, trajectory_msg
    from pushgrasp_ros.ros.params import STATUS
    from pushgrasp_ros.scene import SceneError

    # The inputs only: plans already in the bag (a planned bag planned again) are replaced.
    msgs = [m for m in read_messages(path) if m[1] in (DETECTIONS, JOINT_STATE)]
    dets = [m for m in msgs if m[1] == DETECTIONS]
    if not dets:
        raise BagError(f"bag {path} has no {DETECTIONS} messages")
    if goal is not None and not any(o.id == goal for *_, m in dets for o in m.objects):
        ids = sorted({o.id for *_, m in dets for o in m.objects})
        raise BagError(f"goal {goal!r} is in none of the {len(dets)} detection sets of bag {path} (ids: {', '.join(ids) or 'none'})")
    if Path(out).exists():
        raise BagError(f"{out} exists: refusing to overwrite a bag")
    planner = planner or build_planner()
    ts = typestore()
    R = PlanPushGrasp.Response
    counts = {"plans": 0, "success": 0}
    with atomic_bag(out, storage) as w:
        topics = {t: mt for t, mt, _, _ in msgs}
        topics.update({"/pushgrasp/plan_request": REQUEST, "/pushgrasp/plan_response": RESPONSE})
        conns = _connections(w, topics, ts)
        for topic, msgtype, stamp, msg in msgs:
            w.write(conns[topic], stamp, clean_cdr(serialize_message(msg), msgtype, ts))
            if topic not in {t for t, *_ in dets}:
                continue
            gid = goal or (msg.objects[0].id if msg.objects else "")
            req = PlanPushGrasp.Request(goal_id=gid)
            res = PlanPushGrasp.Response()
            try:
                scene = detections_to_scene(list(msg.objects), gid, planner.robot.config.table, None)
                try:
                    # Offline: the regions are computed before the plan (no request waits), as `pushgrasp plan` does.
                    planner.prepare_scene(scene, gid)
                except ValueError as exc:
                    raise SceneError(f"goal {gid!r}: {exc}") from None
                result = planner.plan(scene, gid, kind=PlannerKind.PUSHGRASP, seed=seed)
                res.status, res.message, res.planning_time = STATUS[result.outcome], result.message, float(result.planning_time)
                if result.ok:
                    res.push_grasp = push_grasp_msg(result, msg.header.frame_id, msg.header.stamp)
                    res.trajectory = trajectory_msg(result.trajectory, msg.header.frame_id, msg.header.stamp)
                    res.actions = [action_msg(a, msg.header.frame_id, msg.header.stamp, planner.robot.config.table.height) for a in result.actions]
                    res.success_estimate = float(result.success_estimate or 0.0)
                    counts["success"] += 1
            except SceneError as exc:
                res.status = R.UNKNOWN_OBJECT if "unknown object id" in str(exc) else (R.NO_DETECTIONS if "empty" in str(exc) else R.INVALID_INPUT)
                res.message = str(exc)
            counts["plans"] += 1
            # The service's halves have the message types' layout, field for field.
            w.write(conns["/pushgrasp/plan_request"], stamp + 1, clean_cdr(serialize_message(req), REQUEST, ts))
            w.write(conns["/pushgrasp/plan_response"], stamp + 2, clean_cdr(serialize_message(res), RESPONSE, ts))
            if progress:
                progress(1)
    return counts
