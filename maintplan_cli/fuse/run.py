"""The fuse package's two stages between files: ``simulate-detections`` and ``fuse``.

``run_simulate_detections(request)`` writes seeded camera frames; ``run_fuse(request)``
fuses them with the CAD model into the belief table (paper §III.B). These are what the
commands, ``maintplan run`` and ``maintplan batch`` call.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.beliefs import Beliefs
from maintplan_cli.artifacts.detection_table import make_table
from maintplan_cli.artifacts.detections import Detections, read_detection_columns
from maintplan_cli.artifacts.io import check_inputs, display, read_artifact, refs
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.artifacts.scene import read_scene
from maintplan_cli.errors import InputError, NoSolution, UsageError
from maintplan_cli.fuse.bayes import FilterOptions
from maintplan_cli.fuse.fusion import FuseOptions, fuse_beliefs
from maintplan_cli.fuse.inputs import find_assembly, kind_of, load_geometry, parse_vec, scene_camera, scene_obstacles
from maintplan_cli.fuse.output import write_beliefs
from maintplan_cli.fuse.reach import reach_checker
from maintplan_cli.fuse.request import FuseRequest, SimulateRequest
from maintplan_cli.fuse.simulate import SimOptions, default_camera, look_at, simulate_detections
from maintplan_cli.mp_plan.kb import load_kb
from maintplan_cli.runner import SILENT, Log, StageResult, finish


# --------------------------------------------------------------------------- simulate-detections
def run_simulate_detections(req: SimulateRequest, log: Log = SILENT) -> StageResult:
    """Ray-cast which components the camera sees and write noisy detection frames (seeded)."""
    for name, v in (("--p-hit", req.p_hit), ("--p-miss", req.p_miss)):
        if not 0.0 < v < 1.0:
            raise InputError(f"{name} {v}: must lie in (0, 1)")
    for name, v in (("--miss-rate", req.miss_rate), ("--fp-rate", req.fp_rate)):
        if not 0.0 <= v <= 1.0:
            raise InputError(f"{name} {v}: must lie between 0 and 1")
    for name, v in (("--p-jitter", req.p_jitter), ("--pose-noise", req.pose_noise),
                    ("--angle-noise-deg", req.angle_noise_deg), ("--dt", req.dt)):
        if not (np.isfinite(v) and v >= 0):
            raise InputError(f"{name} {v}: must be a finite number >= 0")
    model, output = req.model, req.output
    model_path = model
    if kind_of(Path(model)) not in (None, "maintplan.assembly"):
        found = find_assembly(model, read_artifact(model).inputs)
        if found is None:
            raise InputError(f"{display(model)}: names no assembly model in its inputs (give the assembly.yaml)")
        model_path = found
    geo = load_geometry(model_path, np.random.default_rng(req.seed))
    ids = geo.ids
    gone = [c.strip() for c in (req.absent or "").split(",") if c.strip()]
    for c in gone:
        if c not in ids:
            raise InputError(f"--absent {c}: not a component of {display(model_path)}")
    moved = {}
    for item in req.displace or []:
        comp, _, vec = item.partition(":")
        if comp not in ids:
            raise InputError(f"--displace {item}: {comp!r} is not a component of {display(model_path)}")
        T = np.eye(4)
        T[:3, 3] = parse_vec(vec, 3, "--displace")
        moved[comp] = T
    occluders = None
    if req.scene is not None:
        scene_data = read_scene(req.scene).data
        cam = _camera(scene_data, req.camera, req.scene)
        occluders = scene_obstacles(scene_data, req.scene)
        if cam is None:
            raise InputError(f"{display(req.scene)}: data.cameras is empty (add a camera or use --eye)")
    elif req.eye is not None:
        target = parse_vec(req.look_at, 3, "--look-at") if req.look_at else _centre(geo.meshes)
        try:
            cam = look_at(parse_vec(req.eye, 3, "--eye"), target, req.fov_deg)
        except ValueError as exc:  # eye on the target: no viewing direction
            raise UsageError(f"--eye {req.eye}: {exc} (give a camera position away from --look-at)") from None
    else:
        cam = default_camera(geo.meshes, req.fov_deg)
    opts = SimOptions(
        frames=req.frames, dt=req.dt, p_hit=req.p_hit, p_jitter=req.p_jitter, miss_rate=req.miss_rate,
        false_positive_rate=req.fp_rate, p_miss=req.p_miss, position_noise=req.pose_noise,
        angle_noise=float(np.radians(req.angle_noise_deg)), absent=frozenset(gone), displaced=moved,
    )
    rng = np.random.default_rng(req.seed)
    data, seen = simulate_detections(geo.meshes, ids, cam, rng, opts, geo.cad_poses, occluders)
    if req.table:
        data = data.model_copy(update={"frames": [], "table": make_table(data.frames)})
    params = {
        "seed": req.seed, "frames": req.frames, "dt": req.dt, "fov_deg": req.fov_deg, "eye": req.eye,
        "look_at": req.look_at, "camera": req.camera, "p_hit": req.p_hit, "p_jitter": req.p_jitter,
        "miss_rate": req.miss_rate, "fp_rate": req.fp_rate, "p_miss": req.p_miss, "pose_noise": req.pose_noise,
        "angle_noise_deg": req.angle_noise_deg, "absent": gone, "displace": list(req.displace or []),
        "table": req.table,
    }
    art = Detections(data=data, inputs=refs(output, model_path, req.scene, roles=["assembly", "scene"]), params=params)
    hidden = [c for c in ids if c not in seen]
    message = (f"{req.frames} frames; camera sees {len(seen)}/{len(ids)} components"
               + (f" (hidden: {', '.join(hidden)})" if hidden else "") + f" -> {display(output)}")
    summary = {"output": display(output), "frames": req.frames, "visible": seen, "hidden": hidden}
    return finish(output, art, summary, fmt=req.fmt, log=log, label="simulated", message=message)


def _centre(meshes):
    b = np.array([m.bounds for m in meshes.values()])
    return 0.5 * (b[:, 0].min(axis=0) + b[:, 1].max(axis=0))


# --------------------------------------------------------------------------- fuse
def run_fuse(req: FuseRequest, log: Log = SILENT) -> StageResult:
    """Fuse CAD with vision detections and keep the primitives the robot can see and reach.

    Raises NoSolution when a primitive stays excluded (unless ``allow_excluded``).
    """
    mpset, detections, output, scene, kb = req.mpset, req.detections, req.output, req.scene, req.kb
    t0 = time.perf_counter()
    mp = read_artifact(mpset, MPSet)
    det, columns = read_detection_columns(detections)
    t_read = time.perf_counter() - t0
    scene_art = read_scene(scene) if scene is not None else None
    if req.assembly is None:
        check_inputs(mpset, mp.inputs)
        assembly_path = find_assembly(mpset, mp.inputs)
        if assembly_path is None and scene_art is not None and scene_art.data.assembly is not None:
            assembly_path = Path(scene).resolve().parent / scene_art.data.assembly.model
        if assembly_path is None:
            raise InputError(f"{display(mpset)}: names no assembly model in its inputs (give --assembly)")
    else:
        assembly_path = req.assembly
    geo = load_geometry(assembly_path, np.random.default_rng(req.seed))
    knowledge = load_kb(kb)
    cam = None
    if scene_art is not None and (req.camera is not None or det.data.camera is None):
        cam = _camera(scene_art.data, req.camera, req.scene)
    reach = None
    placement = None
    obstacles = scene_obstacles(scene_art.data, scene) if scene_art is not None else None
    if scene_art is not None:
        reach = reach_checker(scene_art.data)
        placement = scene_art.data.assembly.pose if scene_art.data.assembly is not None else None
    bounds = None if req.no_clamp else tuple(float(v) for v in parse_vec(req.clamp, 2, "--clamp"))
    opts = FuseOptions(
        filter=FilterOptions(p_trust=req.p_trust, p_reject=req.p_reject, clamp=bounds, latch=req.latch),
        p_miss=req.p_miss, prior=req.prior, min_visible=req.min_visible, pose_tol_position=req.pose_tol,
        pose_tol_angle=math.radians(req.angle_tol_deg), admit_unseen=req.admit_unseen,
    )
    t1 = time.perf_counter()
    res = fuse_beliefs(
        mp.data, det.data, components=geo.ids, cad_poses=geo.cad_poses, meshes=geo.meshes,
        attributes=geo.attributes, camera=cam, kb=knowledge, reach=reach, placement=placement, options=opts,
        columns=columns, obstacles=obstacles,
    )
    t_fuse = time.perf_counter() - t1
    for w in res.warnings:
        log.warn(w)
    if res.unresolved and not req.allow_excluded:
        e = res.unresolved[0]
        more = f" (+{len(res.unresolved) - 1} more)" if len(res.unresolved) > 1 else ""
        who = f" by {', '.join(e.blockers)}" if e.blockers else ""
        raise NoSolution(
            f"{e.primitive}: {e.reason.replace('_', ' ')}{who}: {e.detail}{more}; the plan cannot free "
            f"{mp.data.target} as it stands (fix the scene or plan, or --allow-excluded to write the beliefs)"
        )
    params = {
        "seed": req.seed, "p_trust": req.p_trust, "p_reject": req.p_reject, "clamp": list(bounds) if bounds else None,
        "latch": req.latch, "p_miss": det.data.p_miss if det.data.p_miss is not None else req.p_miss,
        "prior": req.prior, "min_visible": req.min_visible, "pose_tol": req.pose_tol,
        "angle_tol_deg": req.angle_tol_deg, "camera": req.camera, "kb": display(kb) if kb else "default",
        "allow_excluded": req.allow_excluded, "admit_unseen": req.admit_unseen,
    }
    art = Beliefs(
        data=res.data,
        inputs=refs(output, mpset, detections, assembly_path, scene, kb,
                    roles=["mpset", "detections", "assembly", "scene", "kb"]),
        params=params,
        timing={"read_s": t_read, "fuse_s": t_fuse},
    )
    write_beliefs(output, art, fmt=req.fmt)
    d = res.data
    counts = {s: sum(1 for b in d.components if b.state == s) for s in ("accepted", "uncertain", "rejected")}
    log.done("fused", f"{len(d.times)} frames x {len(d.components)} components "
             f"({counts['accepted']} accepted, {counts['uncertain']} uncertain, {counts['rejected']} rejected); "
             f"MP {len(mp.data.primitives)} -> visible {len(d.visible)} -> accessible {len(d.accessible)}, "
             f"{len(d.precedences)} extra precedence(s) -> {display(output)}")
    summary = {
        "output": display(output), "frames": len(d.times), "components": counts,
        "primitives": len(mp.data.primitives), "visible": d.visible, "accessible": d.accessible,
        "precedences": [[p.before, p.after] for p in d.precedences],
        "excluded": [e.primitive for e in d.excluded], "freed": [e.primitive for e in d.freed],
        "unknown_detections": sum(d.unknown_components.values()),
        "unseen": {u.component: u.primitives + u.dependents for u in d.unseen},
    }
    return StageResult(Path(output), art, summary)


def _camera(scene_data, name, scene_path):
    """The scene's camera ``name``; an unknown name is an error naming the scene file."""
    try:
        return scene_camera(scene_data, name)
    except InputError as exc:
        raise InputError(f"{display(scene_path)}: --camera {name}: {exc}") from None
