"""Figures for the command line (matplotlib, headless).  Not imported by the core."""

from __future__ import annotations

import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon, Rectangle  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

from pushgrasp_ros.capture.region import CaptureRegion  # noqa: E402
from pushgrasp_ros.hand import metres  # noqa: E402
from pushgrasp_ros.hand.barrett import PlanarHand  # noqa: E402


def capsule_outline(p0, p1, radius: float, n: int = 24) -> np.ndarray:
    """Outline of a planar capsule as a closed polygon [m, 2]."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    ang = math.atan2(d[1], d[0]) if np.hypot(*d) > 1e-12 else 0.0
    a1 = np.linspace(ang - math.pi / 2, ang + math.pi / 2, n)
    a0 = np.linspace(ang + math.pi / 2, ang + 3 * math.pi / 2, n)
    cap1 = p1 + radius * np.stack([np.cos(a1), np.sin(a1)], 1)
    cap0 = p0 + radius * np.stack([np.cos(a0), np.sin(a0)], 1)
    return np.concatenate([cap1, cap0])


def _screen(xy: np.ndarray) -> np.ndarray:
    """Hand frame (x push, y left) -> plot coordinates (y, x); :func:`_hand_axes` inverts the
    horizontal axis, so the push points up, left is on the left, and the ticks read y itself."""
    xy = np.atleast_2d(xy)
    return np.stack([xy[:, 1], xy[:, 0]], axis=1)


HAND_X_LABEL = "y, lateral position in the hand frame (m): + = left of the push (left finger, F3)"
HAND_Y_LABEL = "x, position along the push (m): 0 = palm"


def _hand_axes(ax) -> None:
    ax.set_aspect("equal")
    if not ax.xaxis_inverted():
        ax.invert_xaxis()
    ax.set_xlabel(HAND_X_LABEL, fontsize=8)
    ax.set_ylabel(HAND_Y_LABEL, fontsize=8)


def _hand_legend_handles():

    return [
        Patch(fc="0.25", ec="k", alpha=0.9, label="hand (palm, fingers) at this aperture"),
        Line2D([], [], color="tab:green", ls="--", label="'captured' polygon (object centre inside: in the hand)"),
    ]


def worst_case_text(region: CaptureRegion) -> str:
    b = region.bounds
    mus = ", ".join(f"{m:g}" for m in b.mu_values)
    cs = ", ".join(f"{f:g}" for f in b.c_fractions)
    return f"worst case over finger friction mu_c in {{{mus}}} and pressure c/c_max in {{{cs}}}"


def draw_hand(ax, hand: PlanarHand, *, color: str = "0.25", alpha: float = 0.9) -> None:
    """The hand's parts: their true sections where the hand has them (a parallel gripper), else its capsules."""
    if hand.outlines:
        for ring in hand.outlines:
            ax.add_patch(Polygon(_screen(ring), closed=True, fc=color, ec="k", lw=0.5, alpha=alpha))
    else:
        for cap in hand.capsules:
            ax.add_patch(Polygon(_screen(capsule_outline(cap.p0, cap.p1, cap.radius)), closed=True, fc=color, ec="k", lw=0.5, alpha=alpha))
    poly = _screen(hand.captured_polygon)
    ax.add_patch(Polygon(poly, closed=True, fill=False, ec="tab:green", ls="--", lw=1.0))


def plot_capture_region(region: CaptureRegion, path: str, thetas_deg: tuple[float, ...] = (0.0, 30.0, 60.0)) -> None:
    """Capture region figure like the paper's Fig. 3(b)/(c): hand, boundary, contours of d."""

    round_obj = region.thetas.size == 1
    thetas = [0.0] if round_obj else [math.radians(t) for t in thetas_deg]
    xs = np.arange(-0.06, region.dmax + 0.15, 0.0025)
    fig, axes = plt.subplots(1, len(thetas), figsize=(4.2 * len(thetas) + 1.6, 8.6), squeeze=False)
    fig.subplots_adjust(bottom=0.2, top=0.85, wspace=0.3)
    levels = np.linspace(0.0, region.dmax, 11)
    hand = region.planar_hand
    for ax, th in zip(axes[0], thetas, strict=True):
        d = region.dense(xs, th)  # [ny, nx]
        X, Y = np.meshgrid(xs, region.ys)
        cf = ax.contourf(Y, X, d, levels=levels, cmap="viridis_r", extend="neither")
        ax.contour(Y, X, d, levels=levels[1:-1], colors="w", linewidths=0.4)
        ax.contour(Y, X, np.isfinite(d).astype(float), levels=[0.5], colors="k", linewidths=1.6)
        draw_hand(ax, hand)
        ax.set_xlim(-0.25, 0.25)
        ax.set_ylim(-0.08, region.dmax + 0.12)
        _hand_axes(ax)
        ax.set_xlabel("y, lateral (m): + = left of the push (left finger, F3)", fontsize=8)
        ax.set_title("round object: any yaw" if round_obj else f"object yaw {math.degrees(th):.0f} deg (hand frame)", fontsize=9)
    handles = [*_hand_legend_handles(), Line2D([], [], color="k", lw=1.6, label="region boundary: captured by some push <= D_max"),
               Line2D([], [], color="0.6", lw=1, label="contours of d, every D_max / 10 (white lines)")]  # fmt: skip
    fig.legend(handles=handles, loc="lower center", fontsize=7, ncol=2 if len(thetas) > 1 else 1)
    head = f"capture region of {region.object.spec_string()}, aperture {region.aperture:.3f} m, pushes up to D_max {region.dmax:g} m"
    note = worst_case_text(region) + " (a pose counts only if every combination captures it)"
    width = 55 + 45 * (len(thetas) - 1)
    fig.suptitle(textwrap.fill(head, width) + "\n" + textwrap.fill(note, width), fontsize=8.5)
    fig.colorbar(cf, ax=axes[0].tolist(), shrink=0.7, label="minimum push distance d (m) that captures an object centred there")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_hand_comparison(panels: list[tuple[str, CaptureRegion]], path: str) -> None:
    """One object's capture regions for several hands side by side, same scale: (label, region) per panel, yaw 0."""

    dmax = max(r.dmax for _, r in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels) + 1.2, 7.6), squeeze=False, sharey=True)
    fig.subplots_adjust(bottom=0.2, top=0.86, wspace=0.15)
    levels = np.linspace(0.0, dmax, 11)
    cf = None
    for ax, (label, region) in zip(axes[0], panels, strict=True):
        xs = np.arange(-0.06, region.dmax + 0.15, 0.0025)
        d = region.dense(xs, 0.0)
        X, Y = np.meshgrid(xs, region.ys)
        cf = ax.contourf(Y, X, d, levels=levels, cmap="viridis_r")
        ax.contour(Y, X, np.isfinite(d).astype(float), levels=[0.5], colors="k", linewidths=1.6)
        draw_hand(ax, region.planar_hand)
        ok = np.isfinite(d)
        width = float(np.ptp(Y[ok])) if ok.any() else 0.0
        ax.set_xlim(-0.25, 0.25)
        ax.set_ylim(-0.1, dmax + 0.05)
        _hand_axes(ax)
        ax.set_xlabel("y, lateral (m): + = left of the push", fontsize=8)
        what = f"region {width * 100:.1f} cm wide" if ok.any() else "captures it nowhere"
        ax.set_title(f"{label}\naperture {metres(region.aperture)} m; {what}", fontsize=9)
    handles = [*_hand_legend_handles(), Line2D([], [], color="k", lw=1.6, label="region boundary: captured by some push <= D_max")]
    fig.legend(handles=handles, loc="lower center", fontsize=7, ncol=1)
    obj = panels[0][1].object.spec_string()
    fig.suptitle(
        textwrap.fill(
            f"capture regions of {obj}, each hand at its widest search aperture that captures it (a hand that captures it at none: its "
            f"narrowest), pushes up to D_max {dmax:g} m; " + worst_case_text(panels[0][1]), 110
        ),
        fontsize=8.5,
    )
    fig.colorbar(cf, ax=axes[0].tolist(), shrink=0.7, label="minimum push distance d (m)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_validation(region: CaptureRegion, poses: np.ndarray, predicted: np.ndarray, captured: np.ndarray, path: str, title: str) -> None:
    """Fig. 5(a) style: region boundary, MuJoCo successes (o) and failures (x)."""

    fig, ax = plt.subplots(figsize=(6.0, 7.0))
    xs = np.arange(-0.06, poses[:, 0].max() + 0.1, 0.0025)
    d = region.dense(xs, 0.0)
    X, Y = np.meshgrid(xs, region.ys)
    ax.contour(Y, X, np.isfinite(d).astype(float), levels=[0.5], colors="k", linewidths=1.6)
    draw_hand(ax, region.planar_hand)
    s = _screen(poses[:, :2])
    ax.scatter(s[captured, 0], s[captured, 1], facecolors="none", edgecolors="tab:green", s=22, label="captured in MuJoCo")
    ax.scatter(s[~captured, 0], s[~captured, 1], c="tab:red", marker="x", s=22, label="not captured in MuJoCo")
    ax.scatter(s[predicted, 0], s[predicted, 1], c="k", s=4, label="predicted capturable (inside the region)")
    fp = predicted & ~captured
    if fp.any():
        ax.scatter(s[fp, 0], s[fp, 1], facecolors="none", edgecolors="m", s=90, lw=1.5, label="false positive")
    ax.set_xlim(-0.3, 0.3)
    ax.set_ylim(-0.08, poses[:, 0].max() + 0.08)
    _hand_axes(ax)
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=[*handles, Line2D([], [], color="k", lw=1.6, label="region boundary (yaw 0)"), *_hand_legend_handles()], loc="upper right", fontsize=6)
    if region.thetas.size > 1:
        title += "\nboundary drawn at yaw 0; samples have random yaw"

    ax.set_title(title + "\n" + textwrap.fill(worst_case_text(region), 80), fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_plan(scene, result, path: str, hand: PlanarHand | None = None, goal: str | None = None, base=None) -> None:
    """Top view like the paper's Fig. 7: table, robot base, objects and their pose samples, hand at
    the start and the end of the push, the swept area, and the plan's estimates.

    ``base``: the robot's mounting (x, y, yaw) in the world, drawn when given.
    """

    fig, ax = plt.subplots(figsize=(8.5, 7.2))
    t = scene.table
    ax.add_patch(Rectangle((t.center[0] - t.size[0] / 2, t.center[1] - t.size[1] / 2), t.size[0], t.size[1], fc="0.93", ec="0.6"))
    handles = [Patch(fc="0.93", ec="0.6", label="table (top view)")]
    if base is not None:
        bx, by, byaw = base
        c, s_ = math.cos(byaw), math.sin(byaw)
        sq = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]) @ np.array([[c, s_], [-s_, c]]) + [bx, by]
        ax.add_patch(Polygon(sq, closed=True, fc="0.55", ec="k", lw=1.0))
        ax.annotate("", xy=(bx + 0.14 * c, by + 0.14 * s_), xytext=(bx, by), arrowprops={"arrowstyle": "->", "color": "k"})
        handles.append(Patch(fc="0.55", ec="k", label="robot base (arrow: its x axis)"))

    def footprint(o, pose):
        return Polygon(o.solid.outline(pose), closed=True)

    goal = goal or getattr(result, "goal", None) or scene.goal
    samples = result.samples if result is not None else {}
    for o in scene.objects:
        color = "tab:orange" if o.id == goal else "tab:blue"
        for p in samples.get(o.id, []):
            patch = footprint(o, p)
            patch.set(fc="none", ec=color, alpha=0.15, lw=0.6)
            ax.add_patch(patch)
        patch = footprint(o, o.pose)
        patch.set(fc=color, ec="k", alpha=0.6, lw=1.0)
        ax.add_patch(patch)
        ax.annotate(o.id, o.pose[:2], textcoords="offset points", xytext=(6, 6), fontsize=8)
    handles += [Patch(fc="tab:orange", ec="k", alpha=0.6, label=f"goal ({goal}) at its mean pose"), Patch(fc="tab:blue", ec="k", alpha=0.6, label="other objects at their mean poses")]
    if any(len(v) for v in samples.values()):
        n = max(len(v) for v in samples.values())
        handles.append(Line2D([], [], color="tab:blue", alpha=0.4, lw=0.8, label=f"pose samples (outlines, {n} per object)"))
    if result is not None and result.push is not None and hand is not None:
        p = result.push
        v = np.array(p.direction)
        ph = np.array([-v[1], v[0]])
        h0 = np.array(p.hand_start[:2])
        h1 = np.array(p.hand_end[:2])

        def to_world(xy, origin):
            xy = np.atleast_2d(xy)
            return origin + xy[:, :1] * v + xy[:, 1:2] * ph

        for cap in hand.capsules:
            o0 = capsule_outline(cap.p0, cap.p1, cap.radius)
            w0, w1 = to_world(o0, h0), to_world(o0, h1)
            hull = np.concatenate([w0, w1])
            hv = hull[ConvexHull(hull).vertices]
            ax.add_patch(Polygon(hv, closed=True, fc="tab:green", ec="none", alpha=0.15))
            ax.add_patch(Polygon(w0, closed=True, fc="0.3", ec="k", lw=0.5))
            ax.add_patch(Polygon(w1, closed=True, fc="none", ec="k", lw=0.8, ls="--"))
        ax.annotate("", xy=h1, xytext=h0, arrowprops={"arrowstyle": "->", "color": "tab:green"})
        handles += [
            Patch(fc="0.3", ec="k", label="hand at the push start"),
            Patch(fc="none", ec="k", ls="--", label="hand at the push end"),
            Patch(fc="tab:green", alpha=0.15, label="area the hand sweeps"),
            Line2D([], [], color="tab:green", marker=">", label=f"push: {p.distance:.3f} m"),
        ]
    ax.set_aspect("equal")
    lo_x = min(t.center[0] - t.size[0] / 2, base[0] - 0.15 if base is not None else np.inf) - 0.05
    ax.set_xlim(lo_x, t.center[0] + t.size[0] / 2 + 0.05)
    ax.set_ylim(t.center[1] - t.size[1] / 2 - 0.05, t.center[1] + t.size[1] / 2 + 0.05)
    ax.set_xlabel("x, world (m)")
    ax.set_ylabel("y, world (m): + = left, seen from the robot")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7.5)
    if result is not None:
        title = f"{result.planner.value}: {result.outcome.value} in {result.planning_time:.2f} s"
        if result.push is not None:
            title += f"\npush {result.push.distance:.3f} m at aperture {metres(result.push.aperture)} m"
            if result.capture_estimate is not None:
                title += f"\ncapture estimate {result.capture_estimate:.2f}: the fraction of 1000 fresh goal poses this push ends in the hand"
            if result.collision_estimate is not None:
                title += f"\ncollision estimate {result.collision_estimate:.3f}: the fraction of 1000 fresh draws of the other objects the trajectory touches"
        else:
            title += "\n" + textwrap.fill(result.message[:300], 100)
        ax.set_title(title, fontsize=8.5)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def filmstrip(robot, scene, plan: dict, goal: str, path, seed: int = 0, trial: int = 0) -> str:
    """A PNG of one 3-D execution (trial ``trial`` of ``simulate_plan`` with ``seed``) at the end of each stage;
    returns what was written, or why nothing was."""
    from pushgrasp_ros.validation.mujoco_arm import NoRenderer, render_stages

    try:
        frames, e = render_stages(robot, scene, plan, goal, seed, trial=trial)
    except NoRenderer as exc:
        return f"no filmstrip: {exc}"
    fig, axes = plt.subplots(1, len(frames), figsize=(2.6 * len(frames), 2.4))
    for ax, (name, t, img) in zip(np.atleast_1d(axes), frames, strict=True):
        ax.imshow(img)
        ax.set_title(f"{name}: t = {t:.1f} s", fontsize=8)
        ax.axis("off")
    fig.suptitle(f"one 3-D execution (seed {seed}, trial {trial}): {e.reason}; goal rose {e.goal_rise * 100:.1f} cm", fontsize=9)
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return f"wrote {path} ({len(frames)} frames: {e.reason})"
