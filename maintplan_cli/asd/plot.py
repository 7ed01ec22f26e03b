"""PNGs of an adaptive space division, like the paper's Fig. 7-8.

Per axis one slice through the map: occupied voxels in black, every leaf the slice cuts
drawn as a rectangle filled with the colour of its stepsize (larger steps lighter).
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


def plot_division(result, occupied: np.ndarray, out_dir: str | Path) -> list[Path]:
    """Write ``asd_slice_{x,y,z}.png`` into ``out_dir`` (created); returns the files."""
    import matplotlib.pyplot as plt

    from maintplan_cli.artifacts.io import atomic_write_bytes

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for axis in range(3):
        fig = slice_figure(result, occupied, axis, busiest_slice(result, axis))
        import io

        buf = io.BytesIO()
        fig.savefig(buf, format="png", metadata={"Software": None})
        plt.close(fig)
        f = out / f"asd_slice_{_AXES[axis]}.png"
        atomic_write_bytes(f, buf.getvalue())
        files.append(f)
    return files
