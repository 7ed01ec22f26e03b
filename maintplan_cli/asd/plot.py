"""PNGs of an adaptive space division, like the paper's Fig. 7-8.

Per axis one slice through the map where the division is finest: occupied voxels in
black, every leaf the slice cuts drawn as a rectangle filled with the colour of its
stepsize (Fig. 7); and a 3-D view of the refined leaves' edges over the obstacles (Fig. 8).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

_AXES = "xyz"


def slice_figure(result, occupied: np.ndarray, axis: int, index: int):
    """A matplotlib Figure of the slice ``index`` (voxels) normal to ``axis`` (0, 1, 2)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle

    u, v = [a for a in range(3) if a != axis]
    cut = (result.index_min[:, axis] <= index) & (index < result.index_max[:, axis])
    lo, hi = result.leaf_min[cut], result.leaf_max[cut]
    steps = result.step[cut]
    fig, ax = plt.subplots(figsize=(7.0, 5.6), dpi=110)
    norm = LogNorm(vmin=result.s_min, vmax=result.s_max) if result.max_depth > 0 else None
    cmap = plt.get_cmap("viridis")
    rects = [Rectangle((a[u], a[v]), b[u] - a[u], b[v] - a[v]) for a, b in zip(lo, hi)]
    pc = PatchCollection(rects, cmap=cmap, norm=norm, alpha=0.55, edgecolor="k", linewidth=0.4)
    pc.set_array(steps)
    ax.add_collection(pc)
    sl = np.take(occupied, index, axis=axis)
    gmin, gmax = result.origin, result.origin + np.asarray(result.shape) * result.resolution
    ext = [gmin[u], gmax[u], gmin[v], gmax[v]]
    ax.imshow(np.ma.masked_where(~sl.T, sl.T), origin="lower", extent=ext, cmap="gray_r", vmin=0, vmax=1,
              interpolation="nearest")
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_aspect("equal")
    ax.set_xlabel(f"{_AXES[u]} [m]")
    ax.set_ylabel(f"{_AXES[v]} [m]")
    pos = result.origin[axis] + (index + 0.5) * result.resolution
    ax.set_title(f"ASD slice {_AXES[axis]} = {pos:.3f} m: {int(cut.sum())} leaves "
                 f"(rho_limit {result.rho_limit:.3g}, depth <= {result.max_depth})", fontsize=9)
    cb = fig.colorbar(pc, ax=ax, fraction=0.046, pad=0.04)
    cb.set_label("stepsize s [m]")
    fig.tight_layout()
    return fig


def busiest_slice(result, axis: int) -> int:
    """The voxel index along ``axis`` where the division is finest (leaves cut, weighted 4^depth);
    ties go to the slice nearest the middle."""
    n = result.shape[axis]
    diff = np.zeros(n + 1, dtype=np.float64)
    w = 4.0 ** result.depth
    np.add.at(diff, result.index_min[:, axis], w)
    np.add.at(diff, result.index_max[:, axis], -w)
    score = np.cumsum(diff)[:n]
    best = np.flatnonzero(score >= score.max() - 1e-9)
    return int(best[np.argmin(np.abs(best - (n - 1) / 2))])


def leaves_figure(result, occupied: np.ndarray, max_points: int = 6000):
    """3-D view like Fig. 8 (left): the edges of the refined leaves coloured by stepsize,
    occupied voxels as grey dots (a deterministic subsample)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    fig = plt.figure(figsize=(7.0, 6.0), dpi=110)
    ax = fig.add_subplot(projection="3d")
    occ = np.argwhere(occupied)
    if len(occ):
        occ = occ[:: max(1, len(occ) // max_points)]
        c = result.origin + (occ + 0.5) * result.resolution
        ax.scatter(c[:, 0], c[:, 1], c[:, 2], s=1, c="0.45", alpha=0.35, depthshade=False)
    # the 12 edges of each leaf deeper than the root (the root's box is the map's frame)
    sel = np.flatnonzero(result.depth > 0)
    lo, hi = result.leaf_min[sel], result.leaf_max[sel]
    corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if np.abs(corners[a] - corners[b]).sum() == 1]
    segs = []
    for a, b in edges:
        pa = lo + corners[a] * (hi - lo)
        pb = lo + corners[b] * (hi - lo)
        segs.append(np.stack([pa, pb], axis=1))
    if segs:
        segs = np.concatenate(segs)
        norm = LogNorm(vmin=result.s_min, vmax=result.s_max) if result.max_depth > 0 else None
        lc = Line3DCollection(segs, cmap="viridis", norm=norm, linewidths=0.4, alpha=0.6)
        lc.set_array(np.tile(result.step[sel], len(edges)))
        ax.add_collection3d(lc)
        fig.colorbar(lc, ax=ax, fraction=0.03, pad=0.08).set_label("stepsize s [m]")
    gmax = result.origin + np.asarray(result.shape) * result.resolution
    ax.set_xlim(result.origin[0], gmax[0])
    ax.set_ylim(result.origin[1], gmax[1])
    ax.set_zlim(result.origin[2], gmax[2])
    ax.set_box_aspect(gmax - result.origin)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    per_depth = np.bincount(result.depth, minlength=result.max_depth + 1).tolist()
    ax.set_title(f"ASD: {result.n_leaves} leaves, per depth {per_depth}, rho_global {result.rho_global:.3f}",
                 fontsize=9)
    return fig


def _png(fig) -> bytes:
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def plot_division(result, occupied: np.ndarray, out_dir: str | Path) -> list[Path]:
    """Write ``asd_slice_{x,y,z}.png`` and ``asd_leaves_3d.png`` into ``out_dir`` (created)."""
    from maintplan_cli.artifacts.io import atomic_write_bytes

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for axis in range(3):
        f = out / f"asd_slice_{_AXES[axis]}.png"
        atomic_write_bytes(f, _png(slice_figure(result, occupied, axis, busiest_slice(result, axis))))
        files.append(f)
    f = out / "asd_leaves_3d.png"
    atomic_write_bytes(f, _png(leaves_figure(result, occupied)))
    files.append(f)
    return files
