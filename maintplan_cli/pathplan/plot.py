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


def paths_figure(paths: list[np.ndarray], obstacles: np.ndarray | None, raw: list[np.ndarray] | None = None):
    """Perspective, top and front views of ``paths`` ((k, 3) arrays, m) among ``obstacles``
    ((n, 3) voxel centres); ``raw`` paths, if given, are drawn thin and faint beneath.

    The views are zoomed to the paths' bounding box plus a margin, so motions of a few
    centimetres stay visible in a metre-sized cell; only obstacles inside it are drawn.
    """
    plt = pyplot()
    pts_all = [np.asarray(q, dtype=float) for q in paths if len(q)]
    raw_all = [np.asarray(q, dtype=float) for q in (raw or []) if len(q)]
    lo = hi = None
    if pts_all:
        stack = np.vstack(pts_all + raw_all)
        lo, hi = stack.min(axis=0), stack.max(axis=0)
        margin = max(0.05, 0.25 * float((hi - lo).max()))
        lo, hi = lo - margin, hi + margin
        if obstacles is not None and len(obstacles):
            inside = np.all((obstacles >= lo) & (obstacles <= hi), axis=1)
            obstacles = obstacles[inside]
    if obstacles is not None and len(obstacles) > 1500:  # evenly thinned: a picture, not a point cloud
        obstacles = obstacles[np.linspace(0, len(obstacles) - 1, 1500).astype(int)]
    fig = plt.figure(figsize=(11.0, 4.2))
    views = ((28, -60, "perspective"), (90, -90, "top (x-y)"), (0, -90, "front (x-z)"))
    colours = plt.get_cmap("tab10")
    for k, (elev, azim, title) in enumerate(views):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        if obstacles is not None and len(obstacles):
            ax.scatter(obstacles[:, 0], obstacles[:, 1], obstacles[:, 2], s=5, c="#9a9a9a", alpha=0.45,
                       depthshade=False)
        if pts_all:  # one collection per kind of mark: a 3D artist per segment costs ~10 ms to draw
            from mpl_toolkits.mplot3d.art3d import Line3DCollection

            cs = [colours(i % 10) for i in range(len(pts_all))]
            if raw_all:
                ax.add_collection3d(Line3DCollection(raw_all, colors=[colours(i % 10) for i in range(len(raw_all))],
                                                     linewidths=0.6, alpha=0.45, linestyles="dashed"))
            ax.add_collection3d(Line3DCollection(pts_all, colors=cs, linewidths=1.6))
            first = np.array([q[0] for q in pts_all])
            last = np.array([q[-1] for q in pts_all])
            ax.scatter(first[:, 0], first[:, 1], first[:, 2], c=cs, s=12, marker="o", depthshade=False)
            ax.scatter(last[:, 0], last[:, 1], last[:, 2], c=cs, s=16, marker="^", depthshade=False)
        if lo is not None:
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_zlim(lo[2], hi[2])
            ax.set_box_aspect(tuple(float(v) for v in (hi - lo)))
        ax.view_init(elev=elev, azim=azim)
        ax.set_title(title, fontsize=8)
        ax.tick_params(labelsize=6)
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
