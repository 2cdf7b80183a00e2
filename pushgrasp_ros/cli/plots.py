"""Figures for the command line (matplotlib, headless).  Not imported by the core."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from pushgrasp_ros.capture.region import CaptureRegion  # noqa: E402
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
    """Hand frame (x push, y left) -> screen (push up, left on the left)."""
    xy = np.atleast_2d(xy)
    return np.stack([-xy[:, 1], xy[:, 0]], axis=1)


def draw_hand(ax, hand: PlanarHand, *, color: str = "0.25", alpha: float = 0.9) -> None:
    for cap in hand.capsules:
        ax.add_patch(Polygon(_screen(capsule_outline(cap.p0, cap.p1, cap.radius)), closed=True, fc=color, ec="k", lw=0.5, alpha=alpha))
    poly = _screen(hand.captured_polygon)
    ax.add_patch(Polygon(poly, closed=True, fill=False, ec="tab:green", ls="--", lw=1.0))


def plot_capture_region(region: CaptureRegion, path: str, thetas_deg: tuple[float, ...] = (0.0, 30.0, 60.0)) -> None:
    """Capture region figure like the paper's Fig. 3(b)/(c): hand, boundary, contours of d."""
    round_obj = region.thetas.size == 1
    thetas = [0.0] if round_obj else [math.radians(t) for t in thetas_deg]
    xs = np.arange(-0.06, region.dmax + 0.15, 0.0025)
    fig, axes = plt.subplots(1, len(thetas), figsize=(4.2 * len(thetas), 6.4), squeeze=False)
    levels = np.linspace(0.0, region.dmax, 11)
    hand = region.planar_hand
    for ax, th in zip(axes[0], thetas, strict=True):
        d = region.dense(xs, th)  # [ny, nx]
        X, Y = np.meshgrid(xs, region.ys)
        SX, SY = -Y, X
        cf = ax.contourf(SX, SY, d, levels=levels, cmap="viridis_r", extend="neither")
        ax.contour(SX, SY, d, levels=levels[1:-1], colors="w", linewidths=0.4)
        ax.contour(SX, SY, np.isfinite(d).astype(float), levels=[0.5], colors="k", linewidths=1.6)
        draw_hand(ax, hand)
        ax.set_aspect("equal")
        ax.set_xlim(-0.25, 0.25)
        ax.set_ylim(-0.08, region.dmax + 0.12)
        ax.set_xlabel("lateral position, left <- y -> right (m)")
        ax.set_ylabel("position along the push x (m)")
        title = f"{region.object.spec_string()}\naperture {region.aperture:.3f} m, mu_c {region.mu_c:g}, D_max {region.dmax:g} m"
        if not round_obj:
            title += f"\nobject yaw {math.degrees(th):.0f} deg"
        ax.set_title(title, fontsize=9)
    fig.colorbar(cf, ax=axes[0].tolist(), shrink=0.7, label="minimum push distance d (m)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_validation(region: CaptureRegion, poses: np.ndarray, predicted: np.ndarray, captured: np.ndarray, path: str, title: str) -> None:
    """Fig. 5(a) style: region boundary, MuJoCo successes (o) and failures (x)."""
    fig, ax = plt.subplots(figsize=(5.5, 6.5))
    xs = np.arange(-0.06, poses[:, 0].max() + 0.1, 0.0025)
    d = region.dense(xs, 0.0)
    X, Y = np.meshgrid(xs, region.ys)
    ax.contour(-Y, X, np.isfinite(d).astype(float), levels=[0.5], colors="k", linewidths=1.6)
    draw_hand(ax, region.planar_hand)
    s = _screen(poses[:, :2])
    ax.scatter(s[captured, 0], s[captured, 1], facecolors="none", edgecolors="tab:green", s=22, label="captured in MuJoCo")
    ax.scatter(s[~captured, 0], s[~captured, 1], c="tab:red", marker="x", s=22, label="not captured in MuJoCo")
    ax.scatter(s[predicted, 0], s[predicted, 1], c="k", s=4, label="predicted capturable")
    fp = predicted & ~captured
    if fp.any():
        ax.scatter(s[fp, 0], s[fp, 1], facecolors="none", edgecolors="m", s=90, lw=1.5, label="false positive")
    ax.set_aspect("equal")
    ax.set_xlim(-0.3, 0.3)
    ax.set_ylim(-0.08, poses[:, 0].max() + 0.08)
    ax.legend(loc="upper right", fontsize=7)
    if region.thetas.size > 1:
        title += "\nboundary drawn at yaw 0; samples have random yaw"
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("lateral position (m)")
    ax.set_ylabel("position along the push (m)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_plan(scene, result, path: str, hand: PlanarHand | None = None, goal: str | None = None) -> None:
    """Top view like the paper's Fig. 7: table, objects and samples, hand at start and end, swept area."""
    from matplotlib.patches import Circle, Rectangle

    fig, ax = plt.subplots(figsize=(7.5, 6))
    t = scene.table
    ax.add_patch(Rectangle((t.center[0] - t.size[0] / 2, t.center[1] - t.size[1] / 2), t.size[0], t.size[1], fc="0.93", ec="0.6"))

    def footprint(o, pose):
        x, y, yaw = pose
        if o.shape == "cylinder":
            return Circle((x, y), o.dims["radius"])
        c, s = math.cos(yaw), math.sin(yaw)
        hx, hy = o.dims["x"] / 2, o.dims["y"] / 2
        corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]) @ np.array([[c, s], [-s, c]]) + [x, y]
        return Polygon(corners, closed=True)

    for o in scene.objects:
        color = "tab:orange" if o.id == (goal or scene.goal) else "tab:blue"
        for p in result.samples.get(o.id, [])[:60] if result is not None else []:
            patch = footprint(o, p)
            patch.set(fc="none", ec=color, alpha=0.18, lw=0.6)
            ax.add_patch(patch)
        patch = footprint(o, o.pose)
        patch.set(fc=color, ec="k", alpha=0.6, lw=1.0)
        ax.add_patch(patch)
        ax.annotate(o.id, o.pose[:2], textcoords="offset points", xytext=(6, 6), fontsize=8)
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
            from scipy.spatial import ConvexHull

            hv = hull[ConvexHull(hull).vertices]
            ax.add_patch(Polygon(hv, closed=True, fc="tab:green", ec="none", alpha=0.15))
            ax.add_patch(Polygon(w0, closed=True, fc="0.3", ec="k", lw=0.5))
            ax.add_patch(Polygon(w1, closed=True, fc="none", ec="k", lw=0.8, ls="--"))
        ax.annotate("", xy=h1, xytext=h0, arrowprops={"arrowstyle": "->", "color": "tab:green"})
    ax.set_aspect("equal")
    ax.set_xlim(t.center[0] - t.size[0] / 2 - 0.3, t.center[0] + t.size[0] / 2 + 0.05)
    ax.set_ylim(t.center[1] - t.size[1] / 2 - 0.05, t.center[1] + t.size[1] / 2 + 0.05)
    ax.set_xlabel("x (m, world)")
    ax.set_ylabel("y (m, world)")
    if result is not None:
        title = f"{result.planner.value}: {result.outcome.value} ({result.planning_time:.2f} s)"
        if result.push is not None:
            title += f"\npush {result.push.distance:.3f} m, aperture {result.push.aperture:.2f} m, capture estimate {result.capture_estimate:.2f}"
            if result.collision_estimate is not None:
                title += f", collision estimate {result.collision_estimate:.3f}"
        else:
            title += "\n" + result.message[:110]
        ax.set_title(title, fontsize=9)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
