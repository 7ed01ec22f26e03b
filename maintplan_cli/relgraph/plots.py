"""``--plot DIR``: one PNG per component, the sphere and its disassembly space (paper Fig. 2-3).

Grey dots are the Marsaglia samples S, blue dots the allowed samples W_D,i, an orange
arc the allowed part of a planar fan (dimension 2, which no random sample can hit),
red arrows the exact extreme rays (an axis or the edges of a cone), black arrows the
free coordinate axes.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.relgraph import RelGraphData
from maintplan_cli.errors import InputError
from maintplan_cli.geometry.tol import DEFAULT

#: grey background samples drawn per plot (enough to read the sphere, light files)
BACKGROUND = 1500


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def plot_component(data: RelGraphData, k: int, dirs: np.ndarray | None = None) -> bytes:
    """PNG bytes of component ``k``'s disassembly space."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if dirs is None:
        dirs = data.directions.to_numpy()
    comp = data.components[k]
    idx = comp.space.indices.to_numpy()
    samples = dirs[: data.n_samples]
    allowed = idx[idx < data.n_samples]
    fig = plt.figure(figsize=(4.2, 4.2), dpi=100)
    ax = fig.add_subplot(projection="3d")
    bg = samples[:: max(1, len(samples) // BACKGROUND)]
    ax.scatter(bg[:, 0], bg[:, 1], bg[:, 2], s=1, c="0.8", depthshade=False)
    if len(allowed):
        a = samples[allowed][:: max(1, len(allowed) // BACKGROUND)]
        ax.scatter(a[:, 0], a[:, 1], a[:, 2], s=3, c="tab:blue", depthshade=False)
    fan = _fan(data, k) if comp.space.summary.dimension == 2 else None
    if fan is not None and len(fan):
        ax.plot(fan[:, 0], fan[:, 1], fan[:, 2], ".", ms=2, color="tab:orange")
    for r in comp.space.extreme_rays:
        ax.quiver(0, 0, 0, *r, color="tab:red", linewidth=2, arrow_length_ratio=0.15)
    axis_vec = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}
    for name in comp.free_axes:
        ax.quiver(0, 0, 0, *[1.25 * v for v in axis_vec[name]], color="k", linewidth=1, arrow_length_ratio=0.1)
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_zlim(-1.2, 1.2)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"{comp.id}: {comp.sdof} (dim {comp.space.summary.dimension})", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _fan(data: RelGraphData, k: int) -> np.ndarray | None:
    """Directions of a planar fan (dimension 2), which random samples cannot show: the
    great circle through its exact rays, kept where the component's Eq. (1) allows it."""
    from maintplan_cli.relgraph.constraints import _constraints, membership

    idx = data.components[k].space.indices.to_numpy()
    exact = data.directions.to_numpy()[idx[idx >= data.n_samples]]
    rays = np.concatenate([np.array(data.components[k].space.extreme_rays).reshape(-1, 3), exact])
    normal = None
    for i in range(len(rays)):
        for j in range(i + 1, len(rays)):
            c = np.cross(rays[i], rays[j])
            if np.linalg.norm(c) > 1e-6:
                normal = c / np.linalg.norm(c)
                break
        if normal is not None:
            break
    if normal is None:
        return None
    u = rays[0] / np.linalg.norm(rays[0])
    v = np.cross(normal, u)
    t = np.linspace(0.0, 2 * np.pi, 721)
    circle = np.outer(np.cos(t), u) + np.outer(np.sin(t), v)
    cons = _constraints(data.assembly)[data.components[k].id]
    return circle[membership(cons, circle, DEFAULT)]


def plot_spaces(data: RelGraphData, out_dir: str | Path) -> list[Path]:
    """Write ``<out_dir>/<component>.png`` for every component; returns the paths."""
    from maintplan_cli.artifacts.io import atomic_write_bytes

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: --plot needs a folder, this is a file")
    out.mkdir(parents=True, exist_ok=True)
    dirs = data.directions.to_numpy()
    written = []
    for k, comp in enumerate(data.components):
        path = out / f"{_safe(comp.id)}.png"
        atomic_write_bytes(path, plot_component(data, k, dirs))
        written.append(path)
    return written
