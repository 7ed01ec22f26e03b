"""The relational model of a STEP assembly (the STEP route of ``relgraph``).

:func:`load_step` reads the file (``cad.step.read_step``), tessellates every part once
with OCP, and derives the model with the same contact analysis as a mesh folder
(``relgraph.contacts.extract_assembly``), fed with what the B-rep knows exactly: every
sample's normal from its face's surface (plane, cylinder, cone), which triangles lie on
curved faces, which parts are fasteners (by their geometry, ``cad.faces``) and their
threads. A part placed several times is sampled once; instance pairs in the same
relative placement share their features.

Components are the instances (ids from the instance names, made unique); each names
its mesh as ``<file>.step#<id>``, which ``geometry.meshes.load_mesh`` tessellates, so
the one STEP file feeds every later stage (mp-plan's sweeps, voxelize, the report).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError

#: exact normals need no oversampling of curved faces, and fewer samples per part
STEP_FINE_RATIO = 1.5
STEP_MAX_SAMPLES = 6000


def load_step(
    path: Path,
    *,
    unit: str | None = None,
    warn: Callable[[str], None] | None = None,
    rng,
    tol=None,
    clearance: float | None = None,
):
    """A ``relgraph.io.LoadedModel`` from a STEP assembly (module notes)."""
    import trimesh

    from maintplan_cli.cad.faces import curved_triangles, exact_normal_fn, fastener_kind, part_faces
    from maintplan_cli.cad.step import read_step
    from maintplan_cli.geometry.tol import DEFAULT
    from maintplan_cli.geometry.units import check_sizes, check_unit_option, resolve_unit
    from maintplan_cli.relgraph.contacts import REF_SIZE, assembly_scale, extract_assembly
    from maintplan_cli.relgraph.io import LoadedModel
    from maintplan_cli.relgraph.surface import part_size, sample_part

    check_unit_option(unit)
    p = Path(path)
    asm = read_step(p)
    choice = resolve_unit([p], None, unit, lambda: 0.0)
    # OCP hands the shapes over in millimetres whatever the file's unit: read_step's
    # metres are right; the file's unit is what the messages name
    info: dict[str, tuple] = {}
    for key, part in asm.parts.items():
        v, t, face = part.tessellation()
        if len(t) == 0:
            raise InputError(f"{p}: part {part.name} has no faces to tessellate; export it as a solid")
        mesh = trimesh.Trimesh(vertices=v, faces=t, process=False)
        mesh.merge_vertices()
        faces = part_faces(part.shape)
        size = part_size(mesh)
        kind, thread = fastener_kind(faces, size, part.name, vertices=mesh.vertices)
        info[key] = (mesh, face, faces, kind, thread)
    meshes, types, threads, protos = {}, {}, {}, {}
    for inst in asm.instances:
        mesh, face, faces, kind, thread = info[inst.part]
        m = mesh.copy()
        m.apply_transform(inst.matrix)
        meshes[inst.id] = m
        types[inst.id] = kind
        if thread:
            threads[inst.id] = thread

        def sampler(spacing, rng_, fine, mesh=mesh, face=face, faces=faces):
            return sample_part(mesh, spacing, rng_, fine=fine, curved=curved_triangles(faces, face),
                               exact=exact_normal_fn(faces, face), max_samples=STEP_MAX_SAMPLES)

        protos[inst.id] = (inst.part, inst.matrix, sampler)
    warnings = check_sizes({k: float(part_size(m)[0]) for k, m in meshes.items()}, str(p), choice)
    for w in warnings:
        if warn is not None:
            warn(w)
    tol = tol if tol is not None else DEFAULT
    if clearance is None:
        clearance = tol.radial_clearance * assembly_scale(meshes) / REF_SIZE
    model = extract_assembly(
        meshes,
        name=asm.name,
        unit_to_m=1.0,
        mesh_paths={i.id: f"{p.name}#{i.id}" for i in asm.instances},
        rng=rng,
        tol=tol,
        clearance=clearance,
        types=types,
        prototypes=protos,
        threads=threads,
        check_overlap=True,
        fine_ratio=STEP_FINE_RATIO,
        where=str(p),
    )
    model = _exact_axes(model, asm, info)
    model, _widest = _clearance_fits(model, asm, info, threads)
    attrs = {i.id: {"part": asm.parts[i.part].name, "path": "/".join(x for x in i.path if x)} for i in asm.instances}
    comps = [c.model_copy(update={"attributes": {**c.attributes, **attrs[c.id]}}) for c in model.components]
    model = model.model_copy(update={"components": comps})
    loaded = LoadedModel(assembly=model, base_dir=p.parent, from_meshes=True, unit=choice.unit,
                         unit_reason=choice.reason, clearance=clearance, input_files=[p])
    loaded._meshes = meshes
    return loaded


#: a hole coaxial with a fastener whose radius is within this factor of the thread's
#: nominal radius is its clearance hole (ISO 273 coarse: M5 5.8 mm, M12 14.5 mm)
CLEARANCE_FIT = 1.25


def _cylinders(mesh, face, faces):
    """(axis, point, radius, lo, hi) of a part's cylinder faces in its frame, with the
    face's extent along the axis from its triangles."""
    out = []
    v = np.asarray(mesh.vertices)
    tri = np.asarray(mesh.faces)
    for k, f in enumerate(faces):
        if f.kind != "cylinder":
            continue
        sel = tri[face == k].ravel()
        if len(sel) == 0:
            continue
        t = (v[sel] - f.point) @ f.axis
        out.append((f.axis, f.point, f.radius, float(t.min()), float(t.max())))
    return out


def _clearance_fits(model, asm, info, threads):
    """Concentric features between a fastener and the parts its shank passes through.

    bd_warehouse-like simple screws model their threaded length at the minor diameter;
    for the clearance the shank counts at the thread's nominal radius. A hole coaxial
    with one of the fastener's cylinders (exact B-rep axes), no wider than
    ``CLEARANCE_FIT`` x the nominal radius and overlapping it along the axis, holds the
    fastener with a clearance: a ``concentric`` feature, as the paper's valve screws have
    in the valve's holes.

    Returns the model and the widest radial gap of these fits as modelled, m.
    """
    from maintplan_cli.relgraph.surface import unit

    inst = {i.id: i for i in asm.instances}
    cyl = {key: _cylinders(m, face, faces) for key, (m, face, faces, _k, _t) in info.items()}

    def world(cid):
        M = inst[cid].matrix
        return [(M[:3, :3] @ a, M[:3, :3] @ p + M[:3, 3], r, lo, hi) for a, p, r, lo, hi in cyl[inst[cid].part]]

    cons = {frozenset((c.a, c.b)): c for c in model.connections}
    extra = []
    widest = 0.0
    boxes = {c.id: None for c in model.components}
    lo_hi = {}
    for cid in boxes:
        v = np.asarray(info[inst[cid].part][0].vertices) @ inst[cid].matrix[:3, :3].T + inst[cid].matrix[:3, 3]
        lo_hi[cid] = (v.min(axis=0), v.max(axis=0))
    for sid, thread in threads.items():
        nominal = 0.5e-3 * float(thread[1:])
        mine = [c for c in world(sid) if c[2] <= nominal * 1.0001]
        if not mine:
            continue
        for oid in boxes:
            if oid == sid or np.any(lo_hi[oid][0] > lo_hi[sid][1]) or np.any(lo_hi[oid][1] < lo_hi[sid][0]):
                continue
            for a, p, r_mine, lo, hi in mine:
                for b, q, rb, lob, hib in world(oid):
                    if not (nominal * 0.9999 <= rb <= CLEARANCE_FIT * nominal) or abs(abs(float(a @ b)) - 1) > 1e-9:
                        continue
                    off = q - p
                    if np.linalg.norm(off - (off @ a) * a) > 1e-6:
                        continue
                    s0 = float(off @ a)
                    sgn = 1.0 if float(a @ b) > 0 else -1.0
                    blo, bhi = sorted((s0 + sgn * lob, s0 + sgn * hib))
                    top, bot = min(hi, bhi), max(lo, blo)
                    if top <= bot:
                        continue
                    key = frozenset((sid, oid))
                    con = cons.get(key)
                    feats = [] if con is None else con.features
                    if any(f.ssr in ("concentric", "screwed") and _coaxial(f, a, p) for f in feats):
                        continue
                    centre_s = 0.5 * (top + bot)
                    origin = p + a * centre_s
                    away = 0.5 * (lo_hi[sid][0] + lo_hi[sid][1]) - 0.5 * (lo_hi[oid][0] + lo_hi[oid][1])
                    e = unit(a if float(a @ away) >= 0 else -a)
                    feat = {"ssr": "concentric", "fg": "line", "origin": [float(x) for x in origin],
                            "axis": [float(x) for x in e], "radius": float(rb), "extent": float(top - bot),
                            "clearance": float(rb - r_mine)}
                    extra.append((sid, oid, feat))
                    widest = max(widest, float(rb - r_mine))
    if not extra:
        return model, widest
    from maintplan_cli.artifacts.assembly import Connection, Feature

    conns = list(model.connections)
    index = {frozenset((c.a, c.b)): k for k, c in enumerate(conns)}
    for sid, oid, feat in extra:
        k = index.get(frozenset((sid, oid)))
        if k is None:
            conns.append(Connection(a=sid, b=oid, features=[Feature(**feat)]))
            index[frozenset((sid, oid))] = len(conns) - 1
            continue
        con = conns[k]
        if con.a != sid:  # features are written for ``a``: the other end leaves along -e
            feat = {**feat, "axis": [-x for x in feat["axis"]]}
        conns[k] = con.model_copy(update={"features": [*con.features, Feature(**feat)]})
    return model.model_copy(update={"connections": conns}), widest


def _exact_axes(model, asm, info):
    """Concentric and screwed features moved onto the exact axis of a B-rep cylinder or
    cone of either part that they fit (within 1 deg and 5 % of the radius): the samples'
    fit carries the tessellation's error, the B-rep does not."""
    inst = {i.id: i for i in asm.instances}
    axes = {}
    for cid, i in inst.items():
        M = i.matrix
        axes[cid] = [(M[:3, :3] @ f.axis, M[:3, :3] @ f.point + M[:3, 3], f.radius)
                     for f in info[i.part][2] if f.kind in ("cylinder", "cone")]
    cos_t = math.cos(math.radians(1.0))
    conns = []
    for con in model.connections:
        feats = []
        for f in con.features:
            if f.ssr in ("concentric", "screwed"):
                e = np.asarray(f.axis) / np.linalg.norm(f.axis)
                o = np.asarray(f.origin)
                r = f.radius or 0.0
                best = None
                for a, p, ra in axes[con.a] + axes[con.b]:
                    c = float(a @ e)
                    if abs(c) < cos_t:
                        continue
                    off = o - p
                    d = float(np.linalg.norm(off - (off @ a) * a))
                    if d <= 0.05 * max(r, ra, 1e-9) and (best is None or d < best[0]):
                        best = (d, a if c > 0 else -a, p)
                if best is not None:
                    _, a, p = best
                    o2 = p + a * float((o - p) @ a)
                    f = f.model_copy(update={"axis": [float(x) for x in a], "origin": [float(x) for x in o2]})
            feats.append(f)
        conns.append(con.model_copy(update={"features": feats}))
    return model.model_copy(update={"connections": conns})


def _coaxial(f, a, p) -> bool:
    e = np.asarray(f.axis) / np.linalg.norm(f.axis)
    off = np.asarray(f.origin) - p
    return abs(abs(float(e @ a)) - 1) < 1e-6 and np.linalg.norm(off - (off @ a) * a) < 1e-5


_CACHE: dict = {}


def step_instance_mesh(path: Path, instance: str):
    """The tessellated mesh of one instance of a STEP file, m, assembly frame (cached per file)."""
    from maintplan_cli.cad.step import read_step

    p = Path(path).resolve()
    stamp = (str(p), p.stat().st_mtime_ns)
    asm = _CACHE.get(stamp)
    if asm is None:
        asm = _CACHE[stamp] = read_step(p)
    for inst in asm.instances:
        if inst.id == instance:
            return asm.mesh(inst)
    names = ", ".join(i.id for i in asm.instances[:5])
    raise InputError(f"{p}: no instance {instance!r} in the STEP file (it has {names}, ...)")


def is_step(path) -> bool:
    return Path(str(path).split("#", 1)[0]).suffix.lower() in (".step", ".stp")

