"""Synthetic assemblies for scale tests and benchmarks: stacked plates with screws and pins.

Layout: a base plate carries rows of square plates (``w`` x ``w`` x ``h``) laid like
bricks: layer 0 has ``gx`` plates per row, odd layers ``gx - 1`` plates shifted by half a
plate, even layers again ``gx``, so every plate above layer 0 rests on one or two
plates below. Rows are ``ROW_GAP`` apart (no contact across rows). Every plate is
held to what is below it by one fastener through it: an M4 screw (head in a flush
counterbore, thread in the plate below) or, with probability ``p_pin``, a pin (blind
hole below, flush on top). A flush fastener touches the plate above it, so plates,
fasteners and the plates covering them depend on each other like in a real stack.

Connections per component approach 3 (a 1,000-component stack has about 3,000).
:func:`generate_assembly` gives the relational model; :func:`generate_assembly_meshes`
also the part meshes in assembled pose (for contact-extraction benchmarks).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData

W, H = 0.04, 0.01  # plate size and thickness, m
ROW_GAP = 0.004
BASE_H = 0.01
SCREW_R, HEAD_R, HEAD_H, CLEAR = 0.002, 0.0035, 0.003, 0.0002
THREAD = 0.006  # engagement depth in the plate below, m


@dataclass
class _Plate:
    id: str
    layer: int
    row: int
    x0: float
    below: list[str] = field(default_factory=list)


def _layout(n_plates: int, rng: np.random.Generator) -> tuple[list[_Plate], int, int]:
    gx = max(2, int(round(n_plates ** (1 / 3))) + 1)
    gy = max(1, int(round(n_plates ** (1 / 3))))
    plates: list[_Plate] = []
    grid: dict[tuple[int, int], list[_Plate]] = {}
    layer = 0
    while len(plates) < n_plates:
        per_row = gx if layer % 2 == 0 else gx - 1
        shift = 0.0 if layer % 2 == 0 else 0.5 * W
        for row in range(gy):
            for i in range(per_row):
                if len(plates) == n_plates:
                    break
                p = _Plate(f"plate_{layer}_{row}_{i}", layer, row, shift + i * W)
                if layer == 0:
                    p.below = ["base"]
                else:
                    p.below = [q.id for q in grid.get((layer - 1, row), []) if abs(q.x0 - p.x0) < W - 1e-9]
                    if not p.below:  # nothing under it (partial layer): it rests on no plate
                        continue
                plates.append(p)
                grid.setdefault((layer, row), []).append(p)
        layer += 1
    return plates, gx, gy


def _plane(o, e) -> dict:
    return {"ssr": "congruent", "fg": "plane", "origin": [float(c) for c in o], "axis": [float(c) for c in e]}


def _axis(ssr, o, r, *, blind=False, thread=None, fg="line") -> dict:
    f = {"ssr": ssr, "fg": fg, "origin": [float(c) for c in o], "axis": [0.0, 0.0, 1.0], "radius": r}
    if blind:
        f["blind"] = True
    if thread:
        f["thread"] = thread
    return f


def _build(n_components: int, rng: np.random.Generator, p_pin: float, row_gap: float = 0.0):
    if n_components < 1:
        raise ValueError("n_components must be >= 1")
    n_plates = (n_components - 1) // 2
    loose = (n_components - 1) % 2  # one plate without fastener when the count is even
    plates, gx, gy = _layout(n_plates + loose, rng)
    y0 = {row: row * (W + row_gap) for row in range(gy)}
    comps = [{"id": "base", "type": "base"}]
    cons: list[dict] = []
    by_id = {p.id: p for p in plates}
    z_top = {p.id: BASE_H + (p.layer + 1) * H for p in plates}
    fasteners = []
    for k, p in enumerate(plates):
        comps.append({"id": p.id, "type": "plate"})
        zb = z_top[p.id] - H
        yc = y0[p.row] + 0.5 * W
        for b in p.below:
            q = by_id.get(b)
            xa = max(p.x0, q.x0) if q else p.x0
            xb = min(p.x0 + W, q.x0 + W) if q else p.x0 + W
            cons.append({"a": p.id, "b": b, "features": [_plane([0.5 * (xa + xb), yc, zb], [0, 0, 1])]})
        if k >= n_plates:
            continue  # the loose plate
        q = by_id.get(p.below[0])
        lo = p.x0 if q is None else max(p.x0, q.x0)
        hi = p.x0 + W if q is None else min(p.x0 + W, q.x0 + W)
        xc = lo + 0.25 * (hi - lo) if hi - lo > 0.5 * W - 1e-9 else 0.5 * (lo + hi)
        kind = "pin" if rng.uniform() < p_pin else "screw"
        fid = f"{kind}_{len(fasteners) + 1}"
        fasteners.append((fid, kind, p, xc, yc))
    # plates in contact side by side within a row and layer, and across touching rows
    rows: dict[tuple[int, int], list[_Plate]] = {}
    for p in plates:
        rows.setdefault((p.layer, p.row), []).append(p)
    if row_gap == 0.0:
        for (layer, row), group in sorted(rows.items()):
            for p in group:
                for q in rows.get((layer, row + 1), []):
                    if abs(q.x0 - p.x0) < 1e-9:
                        zc = z_top[p.id] - 0.5 * H
                        cons.append({"a": q.id, "b": p.id, "features": [_plane([p.x0 + W / 2, y0[q.row], zc], [0, 1, 0])]})
    for group in rows.values():
        group.sort(key=lambda p: p.x0)
        for left, right in zip(group, group[1:]):
            if abs(right.x0 - left.x0 - W) < 1e-9:
                zc = z_top[left.id] - 0.5 * H
                cons.append({"a": right.id, "b": left.id, "features": [_plane([right.x0, y0[left.row] + W / 2, zc], [1, 0, 0])]})
    above: dict[tuple[int, int], list[_Plate]] = rows
    for fid, kind, p, xc, yc in fasteners:
        comps.append({"id": fid, "type": kind, **({"attributes": {"thread": "M4"}} if kind == "screw" else {})})
        zt = z_top[p.id]
        below = p.below[0]
        if kind == "screw":
            cb = zt - HEAD_H
            cons.append({"a": fid, "b": p.id, "features": [_axis("concentric", [xc, yc, zt - H / 2], SCREW_R),
                                                           _plane([xc, yc, cb], [0, 0, 1])]})
            cons.append({"a": fid, "b": below, "features": [_axis("screwed", [xc, yc, zt - H - THREAD / 2], SCREW_R,
                                                                  thread="M4")]})
        else:
            cons.append({"a": fid, "b": p.id, "features": [_axis("concentric", [xc, yc, zt - H / 2], SCREW_R)]})
            cons.append({"a": fid, "b": below, "features": [_axis("concentric", [xc, yc, zt - H - THREAD / 2], SCREW_R,
                                                                  blind=True)]})
        for q in above.get((p.layer + 1, p.row), []):
            if q.x0 - 1e-9 <= xc - HEAD_R and xc + HEAD_R <= q.x0 + W + 1e-9:
                cons.append({"a": fid, "b": q.id, "features": [_plane([xc, yc, zt], [0, 0, -1])]})
    data = AssemblyData.model_validate(
        {"name": f"stack_{n_components}", "components": comps, "connections": cons}
    )
    extent = (gx * W, gy * (W + row_gap))
    return data, plates, fasteners, z_top, y0, extent


def generate_assembly(
    n_components: int, rng: np.random.Generator, *, p_pin: float = 0.3, row_gap: float = 0.0
) -> AssemblyData:
    """A seeded stack of ``n_components`` parts (base, plates, screws, pins); see module notes.

    Parameters
    ----------
    n_components : total parts (base + plates + fasteners), >= 1
    rng : generator (fastener kinds)
    p_pin : probability that a plate's fastener is a pin rather than an M4 screw
    row_gap : gap between rows, m; 0 makes neighbouring rows touch (about 3 connections
        per component), ``ROW_GAP`` separates them (about 2.7)
    """
    return _build(n_components, rng, p_pin, row_gap)[0]


def generate_assembly_meshes(
    n_components: int, rng: np.random.Generator, *, p_pin: float = 0.3, row_gap: float = 0.0
) -> tuple[AssemblyData, dict]:
    """:func:`generate_assembly` plus id -> ``trimesh.Trimesh`` in assembled pose (m)."""
    from maintplan_cli.geometry.meshes import box, cylinder_z, difference, union

    data, plates, fasteners, z_top, y0, (ex, ey) = _build(n_components, rng, p_pin, row_gap)
    cut: dict[str, list] = {p.id: [] for p in plates}
    cut["base"] = []
    meshes = {}
    for fid, kind, p, xc, yc in fasteners:
        zt = z_top[p.id]
        below = p.below[0]
        zb = zt - H
        hole_r = SCREW_R + CLEAR if kind == "screw" else SCREW_R
        cut[p.id].append(cylinder_z(xc, yc, zb - 1e-3, zt + 1e-3, hole_r))
        cut[below].append(cylinder_z(xc, yc, zb - THREAD, zb + 1e-3, hole_r))
        if kind == "screw":
            cut[p.id].append(cylinder_z(xc, yc, zt - HEAD_H, zt + 1e-3, HEAD_R + CLEAR))
            meshes[fid] = union(cylinder_z(xc, yc, zb - THREAD, zt - HEAD_H, SCREW_R),
                                cylinder_z(xc, yc, zt - HEAD_H, zt, HEAD_R))
        else:
            meshes[fid] = cylinder_z(xc, yc, zb - THREAD, zt, SCREW_R)
    for p in plates:
        zt = z_top[p.id]
        blank = box([p.x0, y0[p.row], zt - H], [p.x0 + W, y0[p.row] + W, zt])
        meshes[p.id] = difference(blank, *cut[p.id]) if cut[p.id] else blank
    base = box([-0.01, -0.01, 0.0], [ex + 0.01, ey + 0.01, BASE_H])
    meshes["base"] = difference(base, *cut["base"]) if cut["base"] else base
    return data, meshes


def connection_ratio(data: AssemblyData) -> float:
    """Connections per component (about 3 for large stacks)."""
    return len(data.connections) / max(1, len(data.components))

