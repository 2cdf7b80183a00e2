"""The IK seed library: collision-free (table only) IK solutions on a grid of push poses, cached on disk.

IK for a push start tries the nearest entries first, which avoids elbow-down
solutions through the table.  Building it takes about 2-15 s (160 seeded IK
problems), so it is cached beside the capture regions, keyed by everything it
depends on (URDF, mounting, table, push height, home, hand aperture, grid, IK
options), and loaded in milliseconds.
"""

from __future__ import annotations

import hashlib
import logging
import threading
from dataclasses import asdict
from pathlib import Path

import numpy as np

from pushgrasp_ros.capture.cache import atomic_savez, cache_key, default_cache_dir, load_matching
from pushgrasp_ros.compiled import source_sha256
from pushgrasp_ros.robot.collision import CollisionScene
from pushgrasp_ros.robot.ik import IKOptions, solve_ik, warm_up
from pushgrasp_ros.robot.model import RobotModel, push_tool_pose

log = logging.getLogger(__name__)
#: Version of the library's construction here (bump when :meth:`SeedLibrary._build` changes); the IK
#: it calls is keyed by its own source (:func:`ik_source_sha256`).
SEED_LIBRARY_VERSION = 1
#: The modules whose source decides every IK solution: the driver and the compiled kernel.
IK_MODULES = ("pushgrasp_ros.robot.ik", "pushgrasp_ros.robot.ik_kernel")


def ik_source_sha256(modules=IK_MODULES) -> str:
    """SHA-256 of the IK's source files, read without importing them (the kernel would load numba):
    any change to the IK gives the seed library a new key, whoever built the old one."""
    return source_sha256(modules)


class SeedLibrary:
    """IK seeds of one robot set-up; built or loaded on first use (:meth:`load`)."""

    def __init__(self, robot: RobotModel, aperture: float, cache_dir=None):
        """``aperture``: the hand's opening (m) while the seeds are solved (the middle of the search's)."""
        self.robot = robot
        self.aperture = aperture
        self.cache_dir = cache_dir
        self._seeds: tuple[np.ndarray, np.ndarray] | None = None
        self._lock = threading.Lock()

    def load(self) -> tuple[np.ndarray, np.ndarray]:
        """(poses [k, 3] (x, y, yaw), joints [k, n_arm]); the first call also loads the compiled IK
        (compiling it once per install, about 7 s)."""
        with self._lock:
            if self._seeds is None:
                warm_up(self.robot)  # the compiled IK: loaded (or compiled, once) now, not inside a plan's budget
                meta = self._meta()
                path = Path(self.cache_dir or default_cache_dir()) / f"ik-seeds-{cache_key(meta)}.npz"
                try:
                    z = load_matching(path, meta)
                    self._seeds = (z["poses"].reshape(-1, 3), z["joints"].reshape(-1, self.robot.n_arm))
                except FileNotFoundError:
                    pass
                except Exception as exc:  # noqa: BLE001 - an unreadable entry is rebuilt
                    log.warning("rebuilding the IK seed library: %s unusable (%s)", path, exc)
                if self._seeds is None:
                    self._seeds = self._build()
                    try:
                        atomic_savez(path, meta, poses=self._seeds[0], joints=self._seeds[1])
                    except OSError as exc:
                        log.warning("IK seed library not cached: %s", exc)
            return self._seeds

    def nearest(self, x: float, y: float, yaw: float, k: int = 4) -> list[np.ndarray]:
        """The ``k`` entries nearest the push pose (x, y, yaw): position plus 0.15 m per radian of yaw."""
        poses, joints = self.load()
        if len(poses) == 0:
            return []
        dyaw = np.abs((poses[:, 2] - yaw + np.pi) % (2 * np.pi) - np.pi)
        d = np.hypot(poses[:, 0] - x, poses[:, 1] - y) + 0.15 * dyaw
        return [joints[i] for i in np.argsort(d)[:k]]

    def _grid(self):
        t = self.robot.config.table
        xs = np.linspace(t.center[0] - t.size[0] / 2 + 0.4, t.center[0] + 0.15, 4)
        return xs, np.linspace(-0.3, 0.3, 5), np.radians(np.arange(0, 360, 45))

    def _meta(self) -> dict:
        robot = self.robot
        c = robot.config
        xs, ys, yaws = self._grid()
        return {
            "version": SEED_LIBRARY_VERSION,
            "ik_source_sha256": ik_source_sha256(),
            "urdf_sha256": hashlib.sha256(Path(c.urdf).read_bytes()).hexdigest(),
            "base": [float(v) for v in c.base],
            "table": {"height": c.table.height, "size": list(c.table.size), "center": list(c.table.center), "thickness": c.table.thickness},
            "push_height": c.push_height,
            "home": [float(v) for v in c.home_joints],
            "hand_q": [float(v) for v in robot.hand_q(self.aperture)],
            "grid": [xs.tolist(), ys.tolist(), yaws.tolist()],
            "ik": {**asdict(IKOptions(restarts=15)), "rng": 12345},
        }

    def _build(self) -> tuple[np.ndarray, np.ndarray]:
        robot = self.robot
        table_only = CollisionScene(robot)
        z = robot.config.table.height + robot.config.push_height
        rng = np.random.default_rng(12345)
        home = np.array(robot.config.home_joints)
        hq = robot.hand_q(self.aperture)
        poses, joints = [], []
        xs, ys, yaws = self._grid()
        for x in xs:
            for y in ys:
                for yaw in yaws:
                    res = solve_ik(robot, push_tool_pose(x, y, yaw, z), home, hand_q=hq, rng=rng, accept=lambda q: not table_only.in_collision(robot.full_q(q, hq)), options=IKOptions(restarts=15))
                    if res.reached:
                        poses.append((x, y, yaw))
                        joints.append(res.arm_q)
        return np.array(poses).reshape(-1, 3), np.array(joints).reshape(-1, robot.n_arm)
