"""Pictures of planned paths among the occupied voxels (paper Fig. 9-10): three rendered views.

Used by ``pathplan --png`` and by the run report (:mod:`maintplan_cli.pipeline.report_figures`).
matplotlib (Agg); deterministic: the same paths and map give the same PNG bytes.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np


def pyplot():
    """matplotlib.pyplot on the Agg backend (imported on first use: matplotlib costs ~0.5 s)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig, dpi: int = 90) -> bytes:
    """The figure as PNG (no software/date metadata, so the bytes repeat), and closed."""
    plt = pyplot()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


#: robot poses drawn along the whole motion (start, evenly between, end)
ROBOT_POSES = 6


def robot_skeletons(robot, joint_paths: list, poses: int = ROBOT_POSES) -> list[np.ndarray]:
    """The robot's links at ``poses`` configurations evenly along the whole motion (the joint
    paths one after another): (n_frames, 3) polylines through its base, every joint frame and
    the TCP (world frame, m). A sphere robot has none."""
    if robot is None or robot.is_point:
        return []
    Qs = [np.asarray(Q, float) for Q in joint_paths if Q is not None and len(Q)]
    if not Qs:
        return []
    Q = np.vstack(Qs)
    idx = np.unique(np.linspace(0, len(Q) - 1, poses).round().astype(int))
    return list(robot.frames(Q[idx])[:, :, :3, 3])


def robot_figure(arms: list[np.ndarray], paths: list[np.ndarray], obstacles: np.ndarray | None):
    """The robot in its cell at poses along the motion (dark, later poses darker), the paths in colour:
    a perspective and a front view over the whole cell."""
    plt = pyplot()
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    stack = np.vstack([*arms, *[np.asarray(p, float) for p in paths if len(p)]])
    lo, hi = stack.min(axis=0), stack.max(axis=0)
    if obstacles is not None and len(obstacles):
        lo, hi = np.minimum(lo, obstacles.min(axis=0)), np.maximum(hi, obstacles.max(axis=0))
        if len(obstacles) > 6000:
            obstacles = obstacles[np.linspace(0, len(obstacles) - 1, 6000).astype(int)]
    pad = 0.03 * float((hi - lo).max())
    lo, hi = lo - pad, hi + pad
    fig = plt.figure(figsize=(12.0, 5.6))
    colours = plt.get_cmap("tab10")
    for k, (elev, azim, title) in enumerate(((22, -55, "robot along the motion"), (0, -90, "front (x-z)"))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        if obstacles is not None and len(obstacles):
            ax.scatter(obstacles[:, 0], obstacles[:, 1], obstacles[:, 2], s=3, c="#b0b0b0", alpha=0.25,
                       depthshade=False)
        shades = np.linspace(0.25, 0.85, len(arms))
        ax.add_collection3d(Line3DCollection(arms, colors=[(0.1, 0.1, 0.1, a) for a in shades], linewidths=4.0))
        for a, arm in zip(shades, arms):
            ax.scatter(arm[:, 0], arm[:, 1], arm[:, 2], s=14, color=(0.1, 0.1, 0.1, a), depthshade=False)
        segs = [np.asarray(p, float) for p in paths if len(p)]
        if segs:
            ax.add_collection3d(Line3DCollection(segs, colors=[colours(i % 10) for i in range(len(segs))],
                                                 linewidths=2.0))
        _dress(ax, lo, hi, elev, azim, title)
    return fig


def _ticks(ax, elev: float) -> None:
    """At most four ticks an axis, two decimals: 3D tick labels ran into each other (0.150.200.25);
    the axis a top or front view sees end-on gets none."""
    from matplotlib.ticker import FormatStrFormatter, MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
        axis.set_major_formatter(FormatStrFormatter("%.2f"))
    ax.tick_params(labelsize=7, pad=1)
    if elev == 90:
        ax.set_zticks([])
        ax.set_zlabel("")
    elif elev == 0:
        ax.set_yticks([])
        ax.set_ylabel("")


def _dress(ax, lo, hi, elev: float, azim: float, title: str) -> None:
    """One view of a 3D figure: the box [lo, hi] at its true aspect (when given), the camera,
    the title, the axis labels and the readable ticks."""
    if lo is not None:
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(float(v) for v in (hi - lo)))
    ax.view_init(elev=elev, azim=azim)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.set_zlabel("z (m)", fontsize=8)
    _ticks(ax, elev)


def paths_figure(paths: list[np.ndarray], obstacles: np.ndarray | None, raw: list[np.ndarray] | None = None):
    """A large perspective view above top and front views of ``paths`` ((k, 3) arrays, m) among
    ``obstacles`` ((n, 3) voxel centres); ``raw`` paths, if given, are drawn thin and dashed
    beneath (the robot is drawn by :func:`robot_figure`).

    The views are zoomed to the paths' bounding box plus a margin, so motions of
    a few centimetres stay visible in a metre-sized cell; only obstacles inside it are drawn.
    """
    plt = pyplot()
    pts_all = [np.asarray(q, dtype=float) for q in paths if len(q)]
    raw_all = [np.asarray(q, dtype=float) for q in (raw or []) if len(q)]
    lo = hi = None
    if pts_all:
        stack = np.vstack(pts_all + raw_all)
        lo, hi = stack.min(axis=0), stack.max(axis=0)
        margin = max(0.05, 0.15 * float((hi - lo).max()))
        lo, hi = lo - margin, hi + margin
        if obstacles is not None and len(obstacles):
            inside = np.all((obstacles >= lo) & (obstacles <= hi), axis=1)
            obstacles = obstacles[inside]
    if obstacles is not None and len(obstacles) > 4000:  # evenly thinned: a picture, not a point cloud
        obstacles = obstacles[np.linspace(0, len(obstacles) - 1, 4000).astype(int)]
    fig = plt.figure(figsize=(12.0, 11.0))
    grid = fig.add_gridspec(2, 2, height_ratios=(1.35, 1.0))
    views = ((grid[0, :], 24, -58, "perspective"), (grid[1, 0], 90, -90, "top (x-y)"),
             (grid[1, 1], 0, -90, "front (x-z)"))
    colours = plt.get_cmap("tab10")
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    for where, elev, azim, title in views:
        ax = fig.add_subplot(where, projection="3d")
        if obstacles is not None and len(obstacles):
            ax.scatter(obstacles[:, 0], obstacles[:, 1], obstacles[:, 2], s=6, c="#9a9a9a", alpha=0.35,
                       depthshade=False)
        if pts_all:  # one collection per kind of mark: a 3D artist per segment costs ~10 ms to draw
            cs = [colours(i % 10) for i in range(len(pts_all))]
            if raw_all:
                ax.add_collection3d(Line3DCollection(raw_all, colors=[colours(i % 10) for i in range(len(raw_all))],
                                                     linewidths=0.7, alpha=0.45, linestyles="dashed"))
            ax.add_collection3d(Line3DCollection(pts_all, colors=cs, linewidths=2.0))
            first = np.array([q[0] for q in pts_all])
            last = np.array([q[-1] for q in pts_all])
            ax.scatter(first[:, 0], first[:, 1], first[:, 2], c=cs, s=22, marker="o", depthshade=False)
            ax.scatter(last[:, 0], last[:, 1], last[:, 2], c=cs, s=30, marker="^", depthshade=False)
        _dress(ax, lo, hi, elev, azim, title)
    if pts_all and len(pts_all) <= 12:
        handles = [plt.Line2D([], [], color=colours(i % 10), lw=2, label=f"path {i + 1}") for i in range(len(pts_all))]
        fig.legend(handles=handles, loc="lower center", ncol=min(7, len(handles)), fontsize=8, frameon=False)
    return fig


def write_paths_png(path: str | Path, pm, paths: list[dict], *, forbid: list[Path] | None = None) -> None:
    """``pathplan --png``: the smoothed paths (raw ones dashed) among the map's occupied voxels."""
    from maintplan_cli.artifacts.io import atomic_write_bytes

    occ = np.argwhere(pm.occupied)
    obstacles = pm.origin + (occ + 0.5) * pm.resolution
    fig = paths_figure([np.asarray(p["smoothed"]) for p in paths], obstacles, raw=[np.asarray(p["raw"]) for p in paths])
    n = len(paths)
    fig.suptitle(f"{n} path{'s' * (n != 1)}, {sum(p['metrics']['length'] for p in paths):.3f} m in all "
                 f"(solid: smoothed, dashed: raw; o start, ^ goal)", fontsize=9)
    atomic_write_bytes(path, png_bytes(fig), forbid=forbid)
