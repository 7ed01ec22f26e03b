"""``--plot DIR``: one PNG per component: the part with its allowed directions, beside the
sphere and its disassembly space (paper Fig. 2-3).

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


#: faces of a part mesh drawn at most (decimated by face subsampling beyond; a picture, not a model)
MAX_FACES = 4000
AXIS_VEC = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}


def _screw_axes(data: RelGraphData, cid: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """(origin, unit axis) of every screwed feature of the component (its twist axis)."""
    out = []
    for c in data.assembly.connections:
        if cid in (c.a, c.b):
            for f in c.features:
                if f.ssr == "screwed":
                    a = np.asarray(f.axis, float)
                    out.append((np.asarray(f.origin, float), a / np.linalg.norm(a)))
    return out


def _part_panel(ax, data: RelGraphData, k: int, mesh, dirs: np.ndarray) -> None:
    """The part (its mesh, or its contact features' origins) with arrows for its allowed
    directions: extreme rays (red), free axes (black), screw axes (purple, both senses)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    comp = data.components[k]
    if mesh is not None:
        tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)]
        if len(tri) > MAX_FACES:
            tri = tri[np.linspace(0, len(tri) - 1, MAX_FACES).astype(int)]
        ax.add_collection3d(Poly3DCollection(tri, facecolor="#c9d6e3", edgecolor="#7a8a99", linewidths=0.15,
                                             alpha=0.85))
        lo, hi = np.asarray(mesh.bounds[0], float), np.asarray(mesh.bounds[1], float)
    else:
        pts = [f.origin for c in data.assembly.connections if comp.id in (c.a, c.b) for f in c.features]
        pts = np.asarray(pts or [[0.0, 0.0, 0.0]], float)
        ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=12, c="#7a8a99", depthshade=False)
        lo, hi = pts.min(axis=0) - 0.01, pts.max(axis=0) + 0.01
    centre = 0.5 * (lo + hi)
    size = float(max(hi - lo)) or 0.02
    L = 0.9 * size
    ext = 0.5 * (hi - lo)

    def out_of(d):  # an arrow from where the direction leaves the part's box, so the mesh does not hide it
        d = np.asarray(d, float)
        t = np.min(np.where(np.abs(d) > 1e-9, ext / np.maximum(np.abs(d), 1e-9), np.inf))
        return centre + t * d

    for r in comp.space.extreme_rays:
        ax.quiver(*out_of(r), *(L * np.asarray(r, float)), color="tab:red", linewidth=2.5, arrow_length_ratio=0.2)
    for name in comp.free_axes:
        ax.quiver(*out_of(AXIS_VEC[name]), *(L * np.asarray(AXIS_VEC[name], float)), color="k", linewidth=1.2,
                  arrow_length_ratio=0.15)
    for origin, axis in _screw_axes(data, comp.id):
        for sense in (1, -1):
            ax.quiver(*origin, *(sense * L * axis), color="tab:purple", linewidth=2, arrow_length_ratio=0.2)
    half = 0.5 * size + L
    for setlim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setlim(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.tick_params(labelsize=6)
    ax.set_title("part: red allowed rays, black free axes, purple screw axis", fontsize=8)


def plot_component(data: RelGraphData, k: int, dirs: np.ndarray | None = None, mesh=None) -> bytes:
    """PNG bytes of component ``k``: the part with its allowed directions (its mesh when
    given) beside the sphere of its disassembly space."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if dirs is None:
        dirs = data.directions.to_numpy()
    comp = data.components[k]
    idx = comp.space.indices.to_numpy()
    samples = dirs[: data.n_samples]
    allowed = idx[idx < data.n_samples]
    fig = plt.figure(figsize=(8.6, 4.4), dpi=100)
    _part_panel(fig.add_subplot(1, 2, 1, projection="3d"), data, k, mesh, dirs)
    ax = fig.add_subplot(1, 2, 2, projection="3d")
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
    for name in comp.free_axes:
        ax.quiver(0, 0, 0, *[1.25 * v for v in AXIS_VEC[name]], color="k", linewidth=1, arrow_length_ratio=0.1)
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_zlim(-1.2, 1.2)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"disassembly space (dim {comp.space.summary.dimension})", fontsize=8)
    fig.suptitle(f"{comp.id}: {comp.sdof}", fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _fan(data: RelGraphData, k: int) -> np.ndarray | None:
    """Directions of a planar fan (dimension 2), which random samples cannot show: the
    great circle through its exact rays, kept where the component's Eq. (1) allows it."""
    from maintplan_cli.relgraph.constraints import component_constraints, membership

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
    cons = component_constraints(data.assembly)[data.components[k].id]
    return circle[membership(cons, circle, DEFAULT)]


def plot_spaces(data: RelGraphData, out_dir: str | Path, meshes: dict | None = None) -> list[Path]:
    """Write ``<out_dir>/<component>.png`` for every component (``meshes``: component id -> its
    trimesh, drawn with its allowed directions); returns the paths."""
    from maintplan_cli.artifacts.io import atomic_write_bytes

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: --plot needs a folder, this is a file")
    out.mkdir(parents=True, exist_ok=True)
    dirs = data.directions.to_numpy()
    written = []
    for k, comp in enumerate(data.components):
        path = out / f"{_safe(comp.id)}.png"
        atomic_write_bytes(path, plot_component(data, k, dirs, (meshes or {}).get(comp.id)))
        written.append(path)
    return written
