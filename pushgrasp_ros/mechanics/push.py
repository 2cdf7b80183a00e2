"""Integrate a straight quasi-static push of the planar hand.

The hand moves along its +x axis; the object's pose is tracked in the hand
frame, ``(x, y, theta)``.  While the object touches nothing it stays put in
the world, i.e. it translates along -x in the hand frame; the integrator skips
such stretches in one step (conservative advancement).  In contact the object
twist comes from :mod:`pushgrasp_ros.mechanics.quasistatic`, with the gap of
each contact in the complementarity conditions so that contacts open and
close within a step without penetration drift.
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass

import numpy as np

from pushgrasp_ros.hand.barrett import PlanarHand, points_in_convex_polygon
from pushgrasp_ros.mechanics.contacts import HandContactModel
from pushgrasp_ros.mechanics.quasistatic import (
    LCPFailure,
    solve_contacts,
    solve_single_contact,
    voting_rotation_sense,
)
from pushgrasp_ros.objects import Footprint

V_HAND = np.array([1.0, 0.0])  # unit hand velocity, hand frame
#: The fewest poses for which :meth:`Pusher.simulate_many` loads the compiled kernel (when not loaded
#: yet): a plain plan pushes one (the goal's mean, for the close), a sweep 24 a call and a
#: pick-and-place's hold every sample (30 at sigma2: 0.1 s a call by the reference).
COMPILED_FROM = 2


@dataclass(frozen=True)
class PushOptions:
    """Options of the pushing simulation.

    mu_c: finger-object friction coefficient (dimensionless).  Capture regions
        use a high bound: more friction keeps the object with the fingertip
        and so needs a longer push (the paper's conservative choice).
    c: limit-surface ratio m_max / f_max (m).  ``None``: the conservative
        value for the footprint, see :func:`conservative_limit_ratio`.
    step: largest motion of the object relative to the hand per integration
        step (m); the hand's travel per step is ``step`` when the object
        slides fast along the hand and up to ``max_step_factor * step`` while
        it moves slowly relative to it.
    """

    mu_c: float = 0.5
    c: float | None = None
    step: float = 0.002
    max_step_factor: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mu_c) and self.mu_c >= 0):
            raise ValueError(f"mu_c must be a finite non-negative friction coefficient, got {self.mu_c!r}")
        if self.c is not None and not (math.isfinite(self.c) and self.c > 0):
            raise ValueError(f"c must be a positive length in metres, got {self.c!r}")
        if not (math.isfinite(self.step) and 0 < self.step <= 0.02):
            raise ValueError(f"step must be in (0, 0.02] m, got {self.step!r}")
        if not (math.isfinite(self.max_step_factor) and 1.0 <= self.max_step_factor <= 20.0):
            raise ValueError(f"max_step_factor must be in [1, 20], got {self.max_step_factor!r}")


def conservative_limit_ratio(footprint: Footprint) -> float:
    """Limit-surface ratio ``c`` with the pressure at the periphery (m).

    The paper assumes the support pressure sits at the object's periphery,
    the most translational (least rotating) case: a push that rolls such an
    object into the hand rolls in any other pressure distribution too.  The
    largest ``c`` any distribution can have is the footprint's largest radius
    (``m_max <= mu_s N r_max``); it is reached by a ring of pressure for a
    disk (``c = radius``) and by support at the four corners of a box.  We
    take that bound.
    """
    return footprint.bounding_radius


class Stop(enum.Enum):
    DISTANCE = "distance"  # pushed the full distance
    STABLE = "stable"  # object moves with the hand: the state no longer changes
    ESCAPED = "escaped"  # no further contact: the hand passes the object
    ROLLED_OUT = "rolled_out"  # voting theorem: rolls out of the hand
    LCP_FAILURE = "lcp_failure"


@dataclass(frozen=True)
class PushTrajectory:
    """Object poses in the hand frame along a push.

    s: [n] hand travel (m) at each sample, starting at 0.
    poses: [n, 3] object pose (x, y, theta) in the hand frame.
    in_contact: [n] whether the object touches the hand after that sample.
    stop: why the integration ended.
    """

    s: np.ndarray
    poses: np.ndarray
    in_contact: np.ndarray
    stop: Stop


class Pusher:
    """Simulates pushes of one object with one planar hand."""

    def __init__(self, hand: PlanarHand, footprint: Footprint, options: PushOptions | None = None):
        self.hand = hand
        self.footprint = footprint
        self.options = options or PushOptions()
        self.c = self.options.c if self.options.c is not None else conservative_limit_ratio(footprint)
        p0, p1, r = hand.segments()
        self.model = HandContactModel(p0, p1, r, footprint)
        self.sides = hand.finger_sides
        self.y_span = float(np.max(np.abs(hand.captured_polygon[:, 1])))
        self._rb = footprint.bounding_radius

    # ------------------------------------------------------------------
    def first_contact(self, pose: np.ndarray, max_travel: float = np.inf) -> float | None:
        """Hand travel until the object first touches the hand, or ``None``.

        Conservative advancement: in the hand frame the free object moves
        along -x at unit speed, so its gap can shrink by at most the travel.
        """
        p = np.array(pose, dtype=float)
        travel = 0.0
        x_end = self.model.x_min - self._rb
        for _ in range(400):
            gap = self.model.min_gap(p)
            if gap < 1e-6:
                return travel
            travel += gap
            p[0] -= gap
            if travel > max_travel or p[0] < x_end:
                return None
        return None

    def step(self, pose: np.ndarray, ds: float) -> tuple[np.ndarray, int, bool, bool]:
        """One integration step: (twist, number of pushing contacts, rolls out, the palm pushes)."""
        cts = self.model.contacts(pose, margin=1.5 * ds)
        k = len(cts)
        if k == 0:
            return np.zeros(3), 0, False, False
        r = cts.points - pose[:2]
        rate = cts.gaps / ds
        if k == 1:
            sol = solve_single_contact(r[0], cts.normals[0], self.c, self.options.mu_c, V_HAND, float(rate[0]))
        else:
            sol = solve_contacts(r, cts.normals, self.c, self.options.mu_c, V_HAND, rate)
        rolls_out = False
        active = sol.normal_force > 1e-12
        if k == 1 and active[0]:
            side = int(self.sides[cts.parts[0]])
            if side != 0 and side * pose[1] > self.y_span:
                sense = voting_rotation_sense(r[0], cts.normals[0], self.options.mu_c, V_HAND)
                rolls_out = sense * side > 0
        palm = bool(np.any(active & (self.sides[cts.parts] == 0)))
        return sol.twist, int(active.sum()), rolls_out, palm

    def simulate(
        self,
        pose0: np.ndarray,
        distance: float,
        *,
        stop_when_stable: bool = True,
        reject_rolling_out: bool = False,
        settled_in: np.ndarray | None = None,
    ) -> PushTrajectory:
        """Push ``distance`` metres from object pose ``pose0`` (hand frame).

        ``reject_rolling_out`` ends the push as soon as the voting theorem says
        the object, touching a finger from outside the hand, rolls away.
        ``stop_when_stable`` ends it once the object moves with the hand.
        ``settled_in``: a convex polygon (hand frame) inside the hand; the push
        ends as STABLE once the palm pushes the object with its centre in it:
        from there the fingers bound it sideways and the palm's push only
        brings it closer, so it stays in (the rest of the push is not needed
        to decide capture).
        """
        step = self.options.step
        ds = step
        pose = np.array(pose0, dtype=float)
        s = 0.0
        ss, poses, contact = [0.0], [pose.copy()], [False]
        stop = Stop.DISTANCE
        while s < distance - 1e-12:
            h = min(ds, distance - s)
            try:
                twist, k, rolls_out, palm = self.step(pose, ds)
            except LCPFailure:
                stop = Stop.LCP_FAILURE
                break
            if k == 0:
                travel = self.first_contact(pose, max_travel=distance - s)
                if travel is None:
                    # Free for the rest of the push: straight relative motion.
                    pose[0] -= distance - s
                    s = distance
                    ss.append(s), poses.append(pose.copy()), contact.append(False)
                    stop = Stop.ESCAPED
                    break
                if travel > 0:
                    pose[0] -= travel
                    s += travel
                    ss.append(s), poses.append(pose.copy()), contact.append(False)
                    continue
                # Touching but not pushed this step (gap closes later): move freely.
                twist = np.zeros(3)
            if reject_rolling_out and rolls_out:
                stop = Stop.ROLLED_OUT
                break
            if settled_in is not None and palm and points_in_convex_polygon(pose[None, :2], settled_in)[0]:
                ss.append(distance), poses.append(pose.copy()), contact.append(True)
                stop = Stop.STABLE
                break
            rel = np.array([twist[0] - 1.0, twist[1], twist[2]])
            if stop_when_stable and k > 0 and (abs(rel[0]) + abs(rel[1]) + abs(rel[2]) * self._rb) < 1e-7:
                ss.append(distance), poses.append(pose.copy()), contact.append(True)
                stop = Stop.STABLE
                break
            pose = pose + h * rel
            s += h
            ss.append(s), poses.append(pose.copy()), contact.append(k > 0)
            # Next hand step: the object's motion relative to the hand stays
            # within one `step` per integration step.
            speed = math.hypot(rel[0], rel[1]) + abs(rel[2]) * self._rb
            ds = min(self.options.max_step_factor * step, max(step, step / max(speed, 1e-9)))
        return PushTrajectory(np.array(ss), np.array(poses), np.array(contact), stop)

    def simulate_many(
        self, poses0: np.ndarray, distance: float, *, stop_when_stable: bool = True, reject_rolling_out: bool = False, compiled: bool | None = None,
    ) -> list[PushTrajectory]:  # fmt: skip
        """:meth:`simulate` of every pose of ``poses0`` [n, 3] (without ``settled_in``), compiled
        (:func:`pushgrasp_ros.mechanics.kernel.push_paths`): the same paths up to the order of
        floating-point operations, about 150 times faster.  A push whose path outgrows the
        kernel's buffer is pushed again by :meth:`simulate`.  Fewer than :data:`COMPILED_FROM`
        poses, in a process that has not loaded the kernel yet, are pushed by :meth:`simulate`:
        without its ahead-of-time module (:mod:`pushgrasp_ros.compiled`), loading it from numba's cache takes about 0.4 s, one push by the reference 0.2-12 ms
        (a plain plan's one push of the goal's mean, ``pushgrasp plan``'s start-up).
        ``compiled``: ``True`` the kernel always (a caller that pushes again and again, as the
        rearrangement's sweeps), ``False`` the reference always, ``None`` the rule above."""
        poses0 = np.ascontiguousarray(np.atleast_2d(np.asarray(poses0, dtype=float)))
        n, step = len(poses0), self.options.step
        from pushgrasp_ros.compiled import PUSH, ready
        from pushgrasp_ros.compiled import kernel as compiled_kernel

        if compiled is False or (compiled is None and n < COMPILED_FROM and not ready(PUSH, "push_paths")):
            return [self.simulate(p, distance, stop_when_stable=stop_when_stable, reject_rolling_out=reject_rolling_out) for p in poses0]
        kernel = compiled_kernel(PUSH)  # ahead of time where built, else numba's: loaded where pushes are simulated, not at import

        size = 2 * math.ceil(max(distance, 0.0) / step) + 8
        out_s, out_poses = np.empty((n, size)), np.empty((n, size, 3))
        out_contact, out_len, out_stop = np.empty((n, size), dtype=np.bool_), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
        a = self._kernel_arrays
        kernel.push_paths(
            poses0, float(distance), float(self.options.mu_c), float(self.c), float(step), float(self.options.max_step_factor),
            a["cap"], a["sides"], a["verts"], a["radius_disk"], a["ux"], a["uy"], a["elen"], self.y_span, self._rb, a["x_end"],
            stop_when_stable, reject_rolling_out, out_s, out_poses, out_contact, out_len, out_stop,
        )  # fmt: skip
        stops = list(Stop)
        out = []
        for i in range(n):
            if out_stop[i] < 0:  # the kernel's OVERFLOW (its only negative stop code)
                out.append(self.simulate(poses0[i], distance, stop_when_stable=stop_when_stable, reject_rolling_out=reject_rolling_out))
                continue
            k = int(out_len[i])
            out.append(PushTrajectory(out_s[i, :k].copy(), out_poses[i, :k].copy(), out_contact[i, :k].copy(), stops[int(out_stop[i])]))
        return out

    @functools.cached_property
    def _kernel_arrays(self) -> dict:
        """The hand and footprint as the compiled kernel reads them (plain contiguous arrays)."""
        p0, p1, r = self.hand.segments()
        fp = self.footprint
        if fp.is_round:
            verts, ux, uy, elen, radius_disk = np.zeros((1, 2)), np.zeros(1), np.zeros(1), np.zeros(1), float(fp.radius)
        else:
            verts = np.ascontiguousarray(fp.vertex_array, dtype=float)
            ed = np.roll(verts, -1, axis=0) - verts
            elen = np.hypot(ed[:, 0], ed[:, 1])
            ux, uy, radius_disk = np.ascontiguousarray(ed[:, 0] / elen), np.ascontiguousarray(ed[:, 1] / elen), 0.0
        return {
            "cap": np.ascontiguousarray(np.column_stack([p0, p1, r]), dtype=float), "sides": np.asarray(self.sides, dtype=np.int64),
            "verts": verts, "ux": ux, "uy": uy, "elen": np.ascontiguousarray(elen), "radius_disk": radius_disk, "x_end": float(self.model.x_min - self._rb),
        }  # fmt: skip
