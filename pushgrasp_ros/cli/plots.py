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
