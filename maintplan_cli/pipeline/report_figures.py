"""The report's pictures: matplotlib (Agg) figures returned as base64 PNG data URIs.

Rendered views rather than a JavaScript viewer, so the page needs no script, no
network and no WebGL, and looks the same in every browser and in a headless test.
All layouts are seeded or analytic, so the same artifacts give the same pictures.
"""

from __future__ import annotations

import base64
from typing import Any

import numpy as np

from maintplan_cli.pathplan.plot import paths_figure, png_bytes, pyplot

SDOF_COLOURS = {"fix": "#7f7f7f", "lin": "#1f77b4", "rot": "#9467bd", "fits": "#2ca02c", "agpp": "#ff7f0e",
                "free": "#d62728"}


def to_data_uri(fig: Any, dpi: int = 90) -> str:
    return "data:image/png;base64," + base64.b64encode(png_bytes(fig, dpi)).decode("ascii")


def graph_layout(nodes: list[str], edges: list[tuple[str, str]]) -> dict[str, np.ndarray]:
    """Deterministic layout: the most connected part (degree >= 3) in the centre, the rest on a circle.

    Assembly graphs are star-like around a base or housing, so this reads well and needs no
    optimiser (a force layout would import scipy's optimiser for a picture).
    """
    degree = {n: 0 for n in nodes}
    for a, b in edges:
        degree[a] = degree.get(a, 0) + 1
        degree[b] = degree.get(b, 0) + 1
    hub = max(nodes, key=lambda n: (degree[n], -nodes.index(n))) if nodes else None
    ring = [n for n in nodes if n != hub or degree[hub] < 3]
    pos = {}
    for i, n in enumerate(ring):
        a = 2 * np.pi * i / max(1, len(ring)) + np.pi / 2
        pos[n] = np.array([np.cos(a), np.sin(a)])
    if hub is not None and hub not in pos:
        pos[hub] = np.zeros(2)
    return pos


def relation_graph(components: list[Any], connections: list[Any]) -> str:
    """The relation graph G_sdof: nodes coloured by sdof, edges labelled by their SSRs (paper Fig. 3)."""
    plt = pyplot()
    sdof = {c.id: c.sdof for c in components}
    nodes = list(sdof)
    for e in connections:
        for n in (e.a, e.b):
            if n not in nodes:
                nodes.append(n)
    edges = [(e.a, e.b) for e in connections]
    pos = graph_layout(nodes, edges)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for e in connections:
        (x0, y0), (x1, y1) = pos[e.a], pos[e.b]
        ax.plot([x0, x1], [y0, y1], color="#999999", lw=1, zorder=1)
        label = "+".join(sorted({f.ssr[:4] for f in e.features}))
        ax.text((x0 + x1) / 2, (y0 + y1) / 2, label, fontsize=6, ha="center", va="center", color="#555555",
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8}, zorder=2)
    for n in nodes:
        x, y = pos[n]
        ax.scatter([x], [y], s=900, color=SDOF_COLOURS.get(sdof.get(n), "#333333"), alpha=0.9, zorder=3)
        ax.text(x, y, f"{n}\n{sdof.get(n, '?')}", fontsize=6.5, ha="center", va="center", zorder=4)
    ax.set_xlim(-1.35, 1.35)
    ax.set_ylim(-1.35, 1.35)
    ax.set_aspect("equal")
    ax.set_axis_off()
    handles = [plt.Line2D([], [], marker="o", ls="", color=c, label=s) for s, c in SDOF_COLOURS.items()]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.02), fontsize=7, ncol=6, frameon=False)
    return to_data_uri(fig)


def beliefs(components: list[Any], p_trust: float | None) -> str:
    """Belief bel(C_i) after every frame (Eq. 6-7), one line per component."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.0))
    for c in components:
        ax.plot(range(1, len(c.probability) + 1), c.probability, marker=".", lw=1, label=c.id)
    if p_trust is not None:
        ax.axhline(p_trust, color="k", ls="--", lw=0.8, label="P_trust")
    ax.set_xlabel("frame")
    ax.set_ylabel("belief")
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=6, ncol=4, loc="lower right")
    return to_data_uri(fig)


def asd_leaves(leaves: list[Any]) -> str:
    """The ASD subdivision (Algorithm 2) projected on x-y and x-z, coloured by stepsize (paper Fig. 7-8)."""
    plt = pyplot()
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    steps = np.array([lf.step for lf in leaves])
    norm = plt.Normalize(steps.min(), steps.max() if steps.max() > steps.min() else steps.min() * 1.001)
    cmap = plt.get_cmap("viridis")
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.6))
    for ax, (i, j), name in zip(axes, ((0, 1), (0, 2)), ("x-y", "x-z")):
        # draw coarse cells first so the fine ones stay visible on top
        order = sorted(range(len(leaves)), key=lambda k: -leaves[k].step)
        rects = [Rectangle((leaves[k].min[i], leaves[k].min[j]), leaves[k].max[i] - leaves[k].min[i],
                           leaves[k].max[j] - leaves[k].min[j]) for k in order]
        pc = PatchCollection(rects, facecolor=cmap(norm(steps[order])), edgecolor="k", linewidth=0.3, alpha=0.6)
        ax.add_collection(pc)
        lo = np.min([lf.min for lf in leaves], axis=0)
        hi = np.max([lf.max for lf in leaves], axis=0)
        ax.set_xlim(lo[i], hi[i])
        ax.set_ylim(lo[j], hi[j])
        ax.set_aspect("equal")
        ax.set_title(f"leaves projected on {name}", fontsize=8)
        ax.set_xlabel("xyz"[i] + " (m)")
        ax.set_ylabel("xyz"[j] + " (m)")
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=axes, label="stepsize (m)", shrink=0.8)
    return to_data_uri(fig)


def occupied_points(voxelmap: Any, limit: int | None = None) -> np.ndarray:
    """(k, 3) centres of occupied voxels, evenly subsampled to at most ``limit``, world frame, m."""
    d = voxelmap.data
    lo = d.log_odds.to_numpy()
    occ = np.argwhere(lo > np.log(d.sensor.occupied / (1 - d.sensor.occupied)))
    if limit is not None and len(occ) > limit:
        occ = occ[np.linspace(0, len(occ) - 1, limit).astype(int)]
    return np.asarray(d.origin) + (occ + 0.5) * d.resolution


def paths_3d(paths: list[Any], obstacles: np.ndarray | None) -> str:
    """Three rendered views of the smoothed paths among the occupied voxels (paper Fig. 9-10)."""
    return to_data_uri(paths_figure([np.asarray(p.smoothed if p.smoothed else p.raw, dtype=float) for p in paths],
                                    obstacles), dpi=80)


def robot_along(paths: list[Any], obstacles: np.ndarray | None, robot: Any) -> str | None:
    """The robot's links at poses along the whole motion, in its cell (None for a sphere robot)."""
    from maintplan_cli.pathplan.plot import robot_figure, robot_skeletons

    arms = robot_skeletons(robot, [p.smoothed_joints for p in paths if getattr(p, "smoothed_joints", None)])
    if not arms:
        return None
    return to_data_uri(robot_figure(arms, [np.asarray(p.smoothed, float) for p in paths if p.smoothed], obstacles),
                       dpi=80)


def histogram(values: list[float], xlabel: str, title: str) -> str:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    if values:
        ax.hist(values, bins=min(30, max(5, len(values) // 5)), color="#1f77b4")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("jobs")
    ax.set_title(title, fontsize=9)
    return to_data_uri(fig)


def bars(labels: list[str], values: list[float], ylabel: str, title: str) -> str:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    ax.bar(labels, values, color="#2ca02c")
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, max([1.0, *values]) * 1.05)
    ax.set_title(title, fontsize=9)
    ax.tick_params(axis="x", labelrotation=30, labelsize=7)
    return to_data_uri(fig)
