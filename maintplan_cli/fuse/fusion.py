"""``fuse_beliefs``: CAD + detections -> beliefs, MP_vis and MP_acc (paper §III.B, Eq. 6-7, Fig. 4).

Steps: (1) the binary Bayes filter per component over all frames (:mod:`.bayes`);
(2) pose fusion for accepted components whose detections disagree with CAD
(:mod:`.posefusion`); (3) per primitive, in requires order, at its disassembly state
(:mod:`.states`): accepted? visible from the camera (:mod:`.visibility`)? approach
reachable (:mod:`.reach`)? tool envelope free (:mod:`.accessibility`)? A primitive
hidden or blocked by components that other primitives remove gets extra precedences
and is judged again in the later state; what the plan cannot fix stays excluded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.beliefs import BeliefsData, ComponentBelief, Exclusion, Precedence, UnseenPart
from maintplan_cli.artifacts.common import Pose
from maintplan_cli.artifacts.detections import DetectionsData
from maintplan_cli.artifacts.mpset import MPSetData
from maintplan_cli.errors import InputError
from maintplan_cli.fuse.bayes import FilterOptions, classify, first_crossing, latched_states, run_filter
from maintplan_cli.fuse.frames import dense_frames
from maintplan_cli.fuse.posefusion import fuse_pose, moved_symbolic_pose
from maintplan_cli.fuse.states import PlanStates
from maintplan_cli.fuse.visibility import SAMPLES, CameraModel, visibility_table


@dataclass(frozen=True)
class FuseOptions:
    """Parameters of :func:`fuse_beliefs` (probabilities, m, rad)."""

    filter: FilterOptions = field(default_factory=FilterOptions)
    #: P(C_i | z_t) of a visible component without a detection: weak evidence of absence
    #: (logit -0.85), so three misses undo one confident detection (p = 0.93).
    p_miss: float = 0.3
    prior: float = 0.5
    #: fused poses replace CAD beyond 2 mm or 2 deg: above the simulator's default noise
    #: averaged over tens of frames, below a misplaced screw's offset.
    pose_tol_position: float = 2e-3
    pose_tol_angle: float = math.radians(2.0)
    #: a component counts as visible when 10 % of its camera-facing samples are unhidden.
    min_visible: float = 0.1
    samples: int = SAMPLES
    #: judge a component no frame saw on its CAD pose (the behaviour before the paper's
    #: visibility test was applied to it); default: excluded as unseen
    admit_unseen: bool = False


@dataclass
class FuseResult:
    data: BeliefsData
    warnings: list[str]
    unresolved: list[Exclusion]


def _quat(T: np.ndarray) -> np.ndarray:
    """[x, y, z, w] (w >= 0) of the rotation part of (4, 4) ``T`` (Bar-Itzhack's eigenvector method, numpy)."""
    R = np.asarray(T, dtype=float)[:3, :3]
    K = np.array([
        [R[0, 0] - R[1, 1] - R[2, 2], R[1, 0] + R[0, 1], R[2, 0] + R[0, 2], R[2, 1] - R[1, 2]],
        [R[1, 0] + R[0, 1], R[1, 1] - R[0, 0] - R[2, 2], R[2, 1] + R[1, 2], R[0, 2] - R[2, 0]],
        [R[2, 0] + R[0, 2], R[2, 1] + R[1, 2], R[2, 2] - R[0, 0] - R[1, 1], R[1, 0] - R[0, 1]],
        [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1], R[0, 0] + R[1, 1] + R[2, 2]],
    ]) / 3.0
    _, vecs = np.linalg.eigh(K)
    q = vecs[:, -1]
    q = -q if q[3] < 0 else q
    return np.where(np.abs(q) < 1e-15, 0.0, q) + 0.0  # no -0.0: equal poses serialise identically


def _pose(T: np.ndarray) -> Pose:
    """Pose of a (4, 4) transform without scipy (see :mod:`.posefusion` on import cost)."""
    return Pose(position=[float(x) for x in np.asarray(T)[:3, 3]], quaternion=[float(x) for x in _quat(T)])


def _probability(v, what: str) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{what}: {v!r} is not a probability") from None
    if not (math.isfinite(v) and 0.0 < v < 1.0):
        raise InputError(f"{what}: {v} is outside (0, 1)")
    return v


def _priors_and_trust(ids, components, det: DetectionsData, opts: FuseOptions, warnings):
    clamp = opts.filter.clamp
    prior = np.full(len(ids), opts.prior)
    trust = np.full(len(ids), opts.filter.p_trust)
    index = {c: i for i, c in enumerate(ids)}
    for i, c in enumerate(ids):
        attr = (components.get(c) or {}).get("prior") if components else None
        if attr is not None:
            prior[i] = _probability(attr, f"assembly component {c}: attributes.prior")
    for name, table, arr in (("priors", det.priors, prior), ("p_trust", det.p_trust, trust)):
        for c, v in table.items():
            if c not in index:
                warnings.append(f"detections data.{name}.{c}: component not in the assembly (ignored)")
                continue
            arr[index[c]] = v
    if clamp is not None:
        lo, hi = clamp
        for i, c in enumerate(ids):
            if not lo <= prior[i] <= hi:
                raise InputError(f"component {c}: prior {prior[i]:g} lies outside the clamping bounds {lo:.4g}..{hi:.4g}")
            if trust[i] > hi:
                raise InputError(
                    f"component {c}: p_trust {trust[i]:g} is above the clamping maximum {hi:.4g} (it could never be accepted)"
                )
    return prior, trust


def unseen_parts(mpset: MPSetData, plan: PlanStates, ids, states, updates, final, admitted: bool) -> list[UnseenPart]:
    """Components no frame saw (belief at its prior, state uncertain) that primitives of the plan
    act on: the primitives on each and, transitively, those that require them."""
    out = []
    for i, c in enumerate(ids):
        if states[i] != "uncertain" or updates[i]:
            continue
        own = [p.id for p in mpset.primitives if p.component == c or c in (p.members or [])]
        if not own:
            continue
        need = set(own)
        changed = True
        while changed:
            changed = False
            for p in mpset.primitives:
                if p.id not in need and plan.edges[p.id] & need:
                    need.add(p.id)
                    changed = True
        dependents = [p.id for p in mpset.primitives if p.id in need and p.id not in own]
        out.append(UnseenPart(component=c, belief=float(final[i]), primitives=own, dependents=dependents,
                              admitted=admitted))
    return out


def fuse_beliefs(
    mpset: MPSetData,
    detections: DetectionsData,
    *,
    components: list[str],
    cad_poses: dict[str, np.ndarray] | None = None,
    meshes: dict[str, object] | None = None,
    attributes: dict[str, dict] | None = None,
    camera: CameraModel | None = None,
    kb=None,
    reach=None,
    placement: Pose | None = None,
    options: FuseOptions | None = None,
    columns=None,
    obstacles: dict[str, object] | None = None,
) -> FuseResult:
    """Fuse CAD with vision detections and judge visibility and accessibility per primitive.

    Parameters
    ----------
    mpset : the manipulation primitives
    detections : the frames (checked by ``read_detections``)
    components : component ids of the assembly (filter column order)
    cad_poses : id -> (4, 4) CAD pose in the assembly frame (identity when absent)
    meshes : id -> mesh (``fuse.meshes.TriMesh`` or trimesh.Trimesh) in the assembly
        frame at the CAD pose (as ``relgraph.io.load_model(...).meshes`` gives them); a fused component's mesh is
        moved by T_fused inv(T_cad). Components without a mesh neither hide nor block and
        are judged by belief alone
    attributes : id -> component attributes (``prior`` is read from them)
    camera : the camera in the assembly frame; None = the detections' camera, else no ray casts
    kb : ``KnowledgeBase`` for the tool envelopes (None: family defaults)
    reach : callable (position_world, direction_world) -> (ok, detail); None = not checked
    placement : assembly pose in the world frame (for ``reach``)
    options : thresholds
    obstacles : name -> mesh, static scene meshes in the assembly frame that
        hide components and block tools but are never removed (``scene:<name>``)
    columns : the frames as ``FrameColumns`` (from ``read_detection_columns``); then
        ``detections.frames`` is not read (large files skip building a model per detection)

    Returns
    -------
    FuseResult with the BeliefsData, warnings and the unresolved exclusions.
    """
    from maintplan_cli.fuse import judge

    opts = options or FuseOptions()
    opts.filter.check()
    _probability(opts.p_miss, "--p-miss")
    warnings: list[str] = []
    ids = list(components)
    p_miss = detections.p_miss if detections.p_miss is not None else opts.p_miss
    prior, trust = _priors_and_trust(ids, attributes, detections, opts, warnings)
    frames = dense_frames(columns if columns is not None else detections, ids, p_miss)
    if frames.unknown:
        n = sum(frames.unknown.values())
        warnings.append(
            f"{n} detection(s) of {len(frames.unknown)} component(s) not in the assembly ignored: "
            + ", ".join(list(frames.unknown)[:5])
        )
    res = run_filter(frames.P, prior, clamp=opts.filter.clamp)
    prob, logodds = res.probability(), res.log_odds()
    final = res.final_probability()
    if opts.filter.latch:
        states = latched_states(prob, prior, trust, opts.filter.p_reject)
    else:
        states = classify(final, trust, opts.filter.p_reject)
    first = first_crossing(prob, trust[None, :]) if len(ids) else []
    updates = np.sum(~np.isnan(frames.P), axis=0)

    cad = {c: np.asarray((cad_poses or {}).get(c, np.eye(4)), dtype=float) for c in ids}
    down = dict(cad)
    beliefs, primitive_poses = [], {}
    for i, c in enumerate(ids):
        source, offset = "cad", None
        if states[i] == "accepted" and i in frames.poses:
            fused = fuse_pose(cad[c], frames.poses[i])
            if fused is not None:
                offset = [float(fused.offset[0]), float(fused.offset[1])]
                if fused.differs(opts.pose_tol_position, opts.pose_tol_angle):
                    source, down[c] = "fused", fused.matrix
        beliefs.append(
            ComponentBelief(
                id=c, probability=prob[:, i].tolist(), log_odds=logodds[:, i].tolist(), state=states[i],
                p_trust=float(trust[i]), pose_source=source, pose=_pose(down[c]), prior=float(prior[i]),
                updates=int(updates[i]), first_accepted=int(first[i]) if first[i] >= 0 else None, pose_offset=offset,
            )
        )
    for p in mpset.primitives:
        if p.component not in down:
            raise InputError(f"mpset primitive {p.id}: component {p.component!r} is not in the assembly")
        if down[p.component] is not cad[p.component]:
            delta = down[p.component] @ np.linalg.inv(cad[p.component])
            primitive_poses[p.id] = moved_symbolic_pose(p.pose, delta)

    from maintplan_cli.fuse.meshes import TriMesh

    placed = {}
    for c, m in (meshes or {}).items():
        if c in down:
            placed[c] = TriMesh.of(m)
            if down[c] is not cad[c]:
                placed[c] = placed[c].transformed(down[c] @ np.linalg.inv(cad[c]))
    if camera is None and detections.camera is not None:
        camera = CameraModel(detections.camera.matrix(), detections.fov_deg, detections.max_range)
    checks = {"filter": f"clamp={opts.filter.clamp}, p_trust={opts.filter.p_trust}, p_reject={opts.filter.p_reject}"}
    table = None
    if camera is not None and placed:
        table = visibility_table(placed, camera, opts.samples, occluders=obstacles)
        checks["visibility"] = f"ray casts from the camera, {opts.samples} samples per component, min fraction {opts.min_visible}"
    else:
        checks["visibility"] = "belief only (no camera)" if camera is None else "belief only (no meshes)"
        if camera is None:
            warnings.append("no camera pose (detections data.camera or a scene camera): occlusion not checked")
    absent = {c for c, s in zip(ids, states) if s == "rejected"}
    plan = PlanStates(mpset)
    verdict = judge.judge_all(
        mpset, plan, states=dict(zip(ids, states)), final=dict(zip(ids, final.tolist())), table=table,
        meshes=placed, kb=kb, reach=reach, placement=placement, absent=absent, components=set(ids),
        obstacles=obstacles or {}, observed=dict(zip(ids, updates.tolist())),
        poses=primitive_poses, opts=opts, checks=checks,
    )
    data = BeliefsData(
        components=beliefs, visible=verdict.visible, accessible=verdict.accessible, excluded=verdict.excluded,
        freed=verdict.freed, unseen=unseen_parts(mpset, plan, ids, states, updates, final, opts.admit_unseen),
        precedences=[Precedence(before=b, after=a, reason=r) for b, a, r in verdict.precedences],
        times=frames.times.tolist(), unknown_components=frames.unknown, primitive_poses=primitive_poses, checks=checks,
    )
    return FuseResult(data, warnings, list(verdict.excluded))
