"""Contacts between the planar hand (capsules) and an object footprint.

All geometry is in the planar hand frame (metres).  A contact is a point on
the object's boundary, the unit normal pointing from the hand into the
object, the signed gap (negative: penetration) and the index of the hand
part.  Flat faces in contact give one contact per end of the touching
interval, so a box flush on the palm is held by two contacts, not one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.objects import Footprint


@dataclass(frozen=True)
class Contacts:
    points: np.ndarray  # [k, 2] on the object boundary
    normals: np.ndarray  # [k, 2] hand -> object
    gaps: np.ndarray  # [k]
    parts: np.ndarray  # [k] hand part index

    def __len__(self) -> int:
        return int(self.gaps.shape[0])


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest points on segments a-b to points p (broadcasting): (q, t)."""
    e = b - a
    ee = np.maximum((e * e).sum(-1), 1e-300)
    t = np.clip(((p - a) * e).sum(-1) / ee, 0.0, 1.0)
    return a + t[..., None] * e, t


def pose_matrix(pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation [2, 2] and translation [2] of an object pose (x, y, theta)."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.array([[c, -s], [s, c]]), np.asarray(pose[:2], dtype=float)


class HandContactModel:
    """Contact queries of one planar hand against one footprint."""

    def __init__(self, p0: np.ndarray, p1: np.ndarray, radius: np.ndarray, footprint: Footprint):
        self.p0 = np.asarray(p0, dtype=float)  # [k, 2]
        self.p1 = np.asarray(p1, dtype=float)  # [k, 2]
        self.radius = np.asarray(radius, dtype=float)  # [k]
        self.footprint = footprint
        self.k = self.p0.shape[0]
        # Capsule end points with their part index and radius, for end-cap vs edge.
        self.ends = np.concatenate([self.p0, self.p1])  # [2k, 2]
        self.end_part = np.concatenate([np.arange(self.k), np.arange(self.k)])
        self.end_radius = self.radius[self.end_part]
        self.x_min = float(np.min(np.minimum(self.p0[:, 0], self.p1[:, 0]) - self.radius))
        self.x_max = float(np.max(np.maximum(self.p0[:, 0], self.p1[:, 0]) + self.radius))
        # Flat per-component copies for the hot loop.
        self._ax, self._ay = self.p0[:, 0].copy(), self.p0[:, 1].copy()
        e = self.p1 - self.p0
        self._ex, self._ey = e[:, 0].copy(), e[:, 1].copy()
        self._iee = 1.0 / np.maximum(self._ex**2 + self._ey**2, 1e-300)
        if not footprint.is_round:
            v = footprint.vertex_array
            ed = np.roll(v, -1, axis=0) - v
            length = np.hypot(ed[:, 0], ed[:, 1])
            self._poly = {
                "vx": v[:, 0].copy(),
                "vy": v[:, 1].copy(),
                "ux": ed[:, 0] / length,
                "uy": ed[:, 1] / length,
                "len": length,
            }

    # ------------------------------------------------------------------
    def contacts(self, pose: np.ndarray, margin: float) -> Contacts:
        """Contacts with gap below ``margin`` at an object pose (x, y, theta)."""
        if self.footprint.is_round:
            return self._disk_contacts(pose, margin)
        return self._polygon_contacts(pose, margin)

    def min_gap(self, pose: np.ndarray) -> float:
        """Smallest signed gap between the object and any hand part (m)."""
        if self.footprint.is_round:
            c = np.asarray(pose[:2], dtype=float)
            q, _ = _point_segment(c[None, :], self.p0, self.p1)
            return float(np.min(np.hypot(*(c - q).T) - self.footprint.radius - self.radius))
        R, o = pose_matrix(pose)
        v = self.footprint.vertex_array @ R.T + o  # [m, 2]
        q, _ = _point_segment(v[:, None, :], self.p0[None], self.p1[None])  # [m, k, 2]
        d_vert = np.linalg.norm(v[:, None, :] - q, axis=-1) - self.radius[None, :]
        gap = float(d_vert.min())
        a, b = v, np.roll(v, -1, axis=0)
        q2, _ = _point_segment(self.ends[:, None, :], a[None], b[None])  # [2k, m, 2]
        d_end = np.linalg.norm(self.ends[:, None, :] - q2, axis=-1) - self.end_radius[:, None]
        inside = self.footprint_contains_world(self.ends, R, o)
        if np.any(inside):
            return -1.0
        return min(gap, float(d_end.min()))

    def min_gaps(self, poses: np.ndarray) -> np.ndarray:
        """:meth:`min_gap` of each object pose [n, 3] at once (the same terms, as arrays: a plan's
        1000 fresh samples of a box in 1 ms where the loop took 100)."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        if self.footprint.is_round:
            c = poses[:, None, :2]
            q, _ = _point_segment(c, self.p0[None], self.p1[None])  # [n, k, 2]
            return np.min(np.hypot(*(c - q).transpose(2, 0, 1)) - self.footprint.radius - self.radius[None], axis=1)
        cs, sn, o = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None], poses[:, None, :2]
        V = self.footprint.vertex_array
        v = np.stack([V[None, :, 0] * cs - V[None, :, 1] * sn, V[None, :, 0] * sn + V[None, :, 1] * cs], axis=-1) + o  # [n, m, 2]
        q, _ = _point_segment(v[:, :, None, :], self.p0[None, None], self.p1[None, None])  # [n, m, k, 2]
        gap = np.min(np.linalg.norm(v[:, :, None, :] - q, axis=-1) - self.radius, axis=(1, 2))
        a, b = v, np.roll(v, -1, axis=1)
        q2, _ = _point_segment(self.ends[None, :, None, :], a[:, None], b[:, None])  # [n, 2k, m, 2]
        d_end = np.min(np.linalg.norm(self.ends[None, :, None, :] - q2, axis=-1) - self.end_radius[None, :, None], axis=(1, 2))
        d = self.ends[None] - o  # [n, 2k, 2]: the capsules' ends in each pose's object frame
        local = np.stack([d[..., 0] * cs + d[..., 1] * sn, -d[..., 0] * sn + d[..., 1] * cs], axis=-1)
        inside = self.footprint.contains(local.reshape(-1, 2)).reshape(len(poses), -1).any(axis=1)
        return np.where(inside, -1.0, np.minimum(gap, d_end))

    def footprint_contains_world(self, pts: np.ndarray, R: np.ndarray, o: np.ndarray) -> np.ndarray:
        return self.footprint.contains((pts - o) @ R)

    # ------------------------------------------------------------------
    def _disk_contacts(self, pose: np.ndarray, margin: float) -> Contacts:
        c = np.asarray(pose[:2], dtype=float)
        q, _ = _point_segment(c[None, :], self.p0, self.p1)  # [k, 2]
        d = c - q
        dist = np.hypot(d[:, 0], d[:, 1])
        gap = dist - self.footprint.radius - self.radius
        idx = np.flatnonzero(gap < margin)
        n = d[idx] / np.maximum(dist[idx], 1e-12)[:, None]
        pts = c - self.footprint.radius * n
        return _dedupe(Contacts(pts, n, gap[idx], idx))

    def _polygon_contacts(self, pose: np.ndarray, margin: float) -> Contacts:
        fp = self._poly
        c, s_ = float(np.cos(pose[2])), float(np.sin(pose[2]))
        ox, oy = float(pose[0]), float(pose[1])
        # Object vertices and edge frames in the hand frame, [m].
        vx = c * fp["vx"] - s_ * fp["vy"] + ox
        vy = s_ * fp["vx"] + c * fp["vy"] + oy
        ux = c * fp["ux"] - s_ * fp["uy"]
        uy = s_ * fp["ux"] + c * fp["uy"]
        # A: object vertices against capsule segments, [m, k].
        dx = vx[:, None] - self._ax[None, :]
        dy = vy[:, None] - self._ay[None, :]
        t = np.clip((dx * self._ex + dy * self._ey) * self._iee, 0.0, 1.0)
        rx = dx - t * self._ex
        ry = dy - t * self._ey
        dist = np.sqrt(rx * rx + ry * ry)
        gap = dist - self.radius[None, :]
        iv, ik = np.nonzero(gap < margin)
        inv = 1.0 / np.maximum(dist[iv, ik], 1e-12)
        n_a = np.stack([rx[iv, ik] * inv, ry[iv, ik] * inv], axis=1)
        pts_a = np.stack([vx[iv], vy[iv]], axis=1)
        # B: capsule end caps against the interior of object edges, [2k, m].
        qx = self.ends[:, 0:1] - vx[None, :]
        qy = self.ends[:, 1:2] - vy[None, :]
        along = qx * ux[None, :] + qy * uy[None, :]
        h = qx * uy[None, :] - qy * ux[None, :]  # outward normal of a CCW edge = (uy, -ux)
        gap_b = h - self.end_radius[:, None]
        ok = (along > 1e-9) & (along < fp["len"][None, :] - 1e-9) & (gap_b < margin) & (h > -self.end_radius[:, None])
        ie, ied = np.nonzero(ok)
        pts_b = np.stack([vx[ied] + along[ie, ied] * ux[ied], vy[ied] + along[ie, ied] * uy[ied]], axis=1)
        n_b = np.stack([-uy[ied], ux[ied]], axis=1)
        contacts = Contacts(
            np.concatenate([pts_a, pts_b]),
            np.concatenate([n_a, n_b]),
            np.concatenate([gap[iv, ik], gap_b[ie, ied]]),
            np.concatenate([ik, self.end_part[ie]]),
        )
        return _dedupe(contacts)


def _dedupe(c: Contacts) -> Contacts:
    """Drop repeated contacts (same point and normal, e.g. at a knuckle)."""
    k = len(c)
    if k < 2:
        return c
    keep = np.ones(k, dtype=bool)
    order = np.argsort(c.gaps)
    for ii, i in enumerate(order):
        if not keep[i]:
            continue
        for j in order[ii + 1 :]:
            if (
                keep[j]
                and np.hypot(*(c.points[i] - c.points[j])) < 1e-5
                and float(c.normals[i] @ c.normals[j]) > 0.999
            ):
                keep[j] = False
    return Contacts(c.points[keep], c.normals[keep], c.gaps[keep], c.parts[keep])


