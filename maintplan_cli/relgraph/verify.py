"""``--verify``: an independent python-fcl check of every disassembly space.

The paper computes W_D,i from contacts only and leaves the geometric check out. Here
each component's mesh is moved a short distance ``delta`` along test directions and
checked for collision against all other parts (python-fcl BVH, one broad-phase
manager per component); allowed directions are also swept to "infinity" (past the
assembly's bounding box) to report parts that are relatively free but absolutely
blocked further out (the relative/absolute distinction of §III.A.1).

Notes
-----
* Touching faces would always "collide", so the moving part is eroded by
  ``EROSION`` (vertices moved inward along their normals) before the sweep.
* Threads may or may not be in the meshes: for the comparison a ``screwed`` feature is
  read as ``concentric`` on the same axis (what the geometry alone can show), and the
  directions along a screwed axis are not judged (a modelled thread blocks them, a
  plain cylinder does not).
* Lengths are relative to the parts' size (``REF_SIZE`` as in ``relgraph.contacts``):
  the erosion and the short move scale with it, and the move is long enough that a
  direction ``MARGIN`` off an axis leaves the radial clearance (``clearance``).
* A direction is compared only when the model is clear about it: allowed with the
  strict angular tolerance, or forbidden even with the relaxed ``MARGIN``. Directions
  within ``MARGIN`` of the boundary of the allowed set are skipped (a move of
  ``delta`` there penetrates less than the erosion).
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.common import AXES
from maintplan_cli.artifacts.relgraph import RelGraphData, VerifyComponent
from maintplan_cli.geometry.sphere import AXIS_RAYS
from maintplan_cli.geometry.tol import DEFAULT, Tolerances

#: inward offset of the moving mesh, m: above the 10 µm distance tolerance and the
#: 2 µm chord error of 48-facet cylinders, well below any clearance that matters.
EROSION = 5e-5
#: short move, m: a lateral move at MARGIN off an axis must exceed the 0.2 mm radial
#: clearance of a screw hole plus the erosion: 3 mm * sin(0.15) = 0.45 mm.
DELTA = 3e-3
#: angular margin, rad, of the relaxed "clearly forbidden" test (see module notes).
MARGIN = 0.15
#: random samples tested per component besides the axes and the exact rays.
N_TEST_SAMPLES = 150
#: steps of the sweep to infinity.
FAR_STEPS = 12


def _fcl_model(vertices: np.ndarray, faces: np.ndarray):
    import fcl

    m = fcl.BVHModel()
    m.beginModel(len(vertices), len(faces))
    m.addSubModel(np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64))
    m.endModel()
    return m


def eroded(mesh, eps: float = EROSION) -> np.ndarray:
    """Vertices of ``mesh`` moved inward by ``eps`` along their (area-weighted) normals."""
    return np.asarray(mesh.vertices) - eps * np.asarray(mesh.vertex_normals)


def _geometric_assembly(data: RelGraphData):
    """The model with screwed features read as concentric (threads are not in meshes)."""
    cons = []
    for con in data.assembly.connections:
        feats = [f.model_copy(update={"ssr": "concentric"}) if f.ssr == "screwed" else f for f in con.features]
        cons.append(con.model_copy(update={"features": feats}))
    return data.assembly.model_copy(update={"connections": cons})


def verify_relation_graph(
    data: RelGraphData,
    meshes: dict,
    *,
    delta: float | None = None,
    tol: Tolerances = DEFAULT,
    clearance: float | None = None,
) -> list[VerifyComponent]:
    """Short-translation and far sweeps of every component that has a mesh.

    Parameters
    ----------
    data : the relation graph (its assembly and direction set)
    meshes : id -> trimesh.Trimesh in the assembly frame, m
    delta : short move, m (default: ``DELTA`` scaled to the parts, at least long
        enough to cross ``clearance`` at ``MARGIN`` off an axis)
    clearance : radial clearance of the model's coaxial contacts, m (default: the
        scaled default of ``relgraph.contacts``)

    Returns
    -------
    one VerifyComponent per meshed component: allowed directions that collide within
    ``delta``, clearly forbidden ones that are free, the axes free in the sweep, and
    ``passed`` (no disagreement and the same ``free_axes`` as the relation graph).
    """
    import math

    import fcl

    from maintplan_cli.relgraph.constraints import component_constraints, membership
    from maintplan_cli.relgraph.contacts import REF_SIZE
    from maintplan_cli.relgraph.surface import part_size

    geo = _geometric_assembly(data)
    cons = component_constraints(geo)
    present = [c.id for c in data.assembly.components if c.id in meshes]
    scale = float(np.median([part_size(meshes[c])[0] for c in present])) / REF_SIZE if present else 1.0
    erosion = EROSION * scale
    if clearance is None:
        clearance = tol.radial_clearance * scale
    # per component: the move must cross its widest clearance fit at MARGIN off an axis,
    # and stay under half its thinnest extent (fcl tests surfaces: a thin part moved
    # further than its thickness into a face no longer crosses it)
    fits: dict[str, float] = {}
    for con in data.assembly.connections:
        for f in con.features:
            if f.ssr == "concentric" and f.clearance is not None:
                for end in (con.a, con.b):
                    fits[end] = max(fits.get(end, 0.0), f.clearance)
    need = {cid: 1.5 * (max(clearance, fits.get(cid, 0.0)) + erosion) / math.sin(MARGIN) for cid in present}
    if delta is None:
        move = {cid: max(DELTA * scale, need[cid]) for cid in present}
        cap = {cid: 0.45 * float(part_size(meshes[cid])[2]) for cid in present}
        move = {cid: min(move[cid], cap[cid]) if cap[cid] > 0 else move[cid] for cid in present}
    else:
        move = {cid: delta for cid in present}
    screw_axes: dict[str, list[np.ndarray]] = {}
    for con in data.assembly.connections:
        for f in con.features:
            if f.ssr == "screwed":
                e = np.asarray(f.axis, dtype=float) / np.linalg.norm(f.axis)
                screw_axes.setdefault(con.a, []).append(e)
                screw_axes.setdefault(con.b, []).append(e)
    relaxed = Tolerances(angular=MARGIN, distance=tol.distance)
    dirs_all = data.directions.to_numpy()
    samples = dirs_all[: data.n_samples]
    pick = samples[: min(N_TEST_SAMPLES, len(samples))]
    ids = [c.id for c in data.assembly.components if c.id in meshes]
    models = {cid: _fcl_model(meshes[cid].vertices, meshes[cid].faces) for cid in ids}
    moving = {cid: _fcl_model(eroded(meshes[cid], erosion), meshes[cid].faces) for cid in ids}
    lo = np.min([meshes[c].bounds[0] for c in ids], axis=0) if ids else np.zeros(3)
    hi = np.max([meshes[c].bounds[1] for c in ids], axis=0) if ids else np.zeros(3)
    reach = float(np.linalg.norm(hi - lo)) * 1.2
    req = fcl.CollisionRequest()
    out = []
    for cid in ids:
        manager = fcl.DynamicAABBTreeCollisionManager()
        others = [fcl.CollisionObject(models[o], fcl.Transform()) for o in ids if o != cid]
        manager.registerObjects(others)
        manager.setup()
        obj = fcl.CollisionObject(moving[cid], fcl.Transform())

        def hits(t: np.ndarray, obj=obj, manager=manager) -> bool:
            obj.setTranslation(np.asarray(t, dtype=np.float64))
            cdata = fcl.CollisionData(request=req)
            manager.collide(obj, cdata, fcl.defaultCollisionCallback)
            return bool(cdata.result.is_collision)

        c = cons[cid]
        delta_c = move[cid]
        # shorter than the clearance needs: a forbidden direction may move freely within
        # the play, so only allowed directions are judged
        judge_forbidden = delta_c >= need[cid] * (1 - 1e-9)
        own_rays = [np.array(r) for r in data.components[[x.id for x in data.components].index(cid)].space.extreme_rays]
        test = np.concatenate([AXIS_RAYS, np.array(own_rays).reshape(-1, 3), pick])
        strict = membership(c, test, tol)
        loose = membership(c, test, relaxed)
        judged = strict | ~loose  # clear either way (module notes)
        for e in screw_axes.get(cid, []):
            judged &= np.abs(test @ e) < math.cos(MARGIN)
        start_hit = hits(np.zeros(3))
        allowed_colliding = forbidden_free = blocked_far = n_tested = 0
        free_axes = []
        for k, d in enumerate(test):
            if not judged[k]:
                continue  # too close to the boundary, or along a thread
            n_tested += 1
            collide = start_hit or hits(d * delta_c)
            if k < 6 and not collide:
                free_axes.append(AXES[k])
            if strict[k] and collide:
                allowed_colliding += 1
            elif not strict[k] and not collide and judge_forbidden:
                forbidden_free += 1
            if strict[k] and not collide and k >= 6:
                steps = np.linspace(2 * delta_c, reach, FAR_STEPS)
                if any(hits(d * s) for s in steps):
                    blocked_far += 1
        model_axes = [a for a, m, j in zip(AXES, strict[:6], judged[:6]) if m and j]
        same_axes = model_axes == free_axes if judge_forbidden else set(model_axes) <= set(free_axes)
        ok = allowed_colliding == 0 and forbidden_free == 0 and same_axes
        out.append(
            VerifyComponent(
                id=cid,
                allowed_colliding=allowed_colliding,
                forbidden_free=forbidden_free,
                passed=ok,
                free_axes=free_axes,
                n_tested=n_tested,
                blocked_far=blocked_far,
            )
        )
    return out

