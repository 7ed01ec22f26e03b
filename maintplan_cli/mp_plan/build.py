"""``plan_primitives``: relation graph + target + knowledge base -> ``MPSetData``.

Runs the planner, then makes every primitive concrete (poses, efforts), derives the
``requires`` precedences and, on request, the reverse plan for reassembly.

Precedences
-----------
A primitive on X requires the previous primitive on X and the removal of every
neighbour Y of X that went before it in the plan, unless X's relation analysis with
Y put back gives the same sdof and still allows the chosen direction (then Y never
stood in the way). Every order that respects ``requires`` therefore meets each part in
the relational state the planner checked, or a freer one.
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.artifacts.mpset import MPSetData, Primitive, SymbolicPose
from maintplan_cli.artifacts.relgraph import RelGraphData
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.mp_plan.anchor import anchors_of
from maintplan_cli.mp_plan.blockers import side_allows
from maintplan_cli.mp_plan.kb import KnowledgeBase, load_kb
from maintplan_cli.mp_plan.planner import Planner, Step
from maintplan_cli.mp_plan.poses import Geometry, choose_motion
from maintplan_cli.mp_plan.query import RelationQuery, State


def notation(post: str, op: str, tool: str, pre: str, component: str) -> str:
    """The paper's line ``post(C) <= op[tool, pre(C)]`` (Table I, ASCII arrow)."""
    return f"{post}({component}) <= {op}[{tool}, {pre}({component})]"


def _vec(v) -> list[float]:
    return [float(round(x, 12)) + 0.0 for x in v]


def _pose(step: Step, q: RelationQuery, geom: Geometry, kb: KnowledgeBase,
          moved: dict[str, np.ndarray] | None = None) -> tuple[SymbolicPose, str]:
    """The primitive's pose, starting where the earlier primitives left its parts.

    ``moved``: component -> (3,) m its earlier primitives have carried it from its CAD
    pose (a twist lifts a screw by the engaged thread length, so the pull after it
    starts at the twisted-out pose); the clearance and the fcl sweep start there too.
    """
    cids = step.members or [step.component]
    moved = moved or {}
    present = [c for c in q.comps if c not in step.removed_before]
    shift = np.mean([moved.get(c, np.zeros(3)) for c in cids], axis=0)
    approach = np.mean([geom.center(c) for c in cids], axis=0) + shift
    motion = kb.data.motion
    if step.op == "twist":
        ans = step.answer
        axis = ans.rotation_axis if ans.rotation_axis is not None else np.array([0.0, 0.0, 1.0])
        axis = np.asarray(axis, dtype=float)
        engaged = [f.extent for s in q.sides[step.component] for f in s.features if f.ssr == "screwed" and f.extent]
        lo, hi = geom.box(step.component)
        length = float(max(engaged)) if engaged else float(np.abs(hi - lo) @ np.abs(axis)) / 2
        th = kb.thread(step.thread)
        pitch = th.pitch if th is not None else motion.default_pitch
        pose = SymbolicPose(approach=_vec(approach), direction=_vec(axis), distance=length,
                            target=_vec(approach + length * axis), rotation=2 * math.pi * length / pitch)
        return pose, "axis"
    d, dist, check = choose_motion(geom, q, cids, step.answer, present,
                                   prefer_axis=motion.prefer_axis_aligned, margin=motion.margin, shift=shift)
    pose = SymbolicPose(approach=_vec(approach), direction=_vec(d), distance=float(dist),
                        target=_vec(approach + dist * np.asarray(d)))
    return pose, check


def chain_poses(steps: list[Step], q: RelationQuery, geom: Geometry, kb: KnowledgeBase
                ) -> tuple[list[SymbolicPose], list[str]]:
    """Poses of the steps in plan order, each starting where the previous ones left its parts
    (p_{i+1} of one primitive is p_i of the next on the same component)."""
    moved: dict[str, np.ndarray] = {}
    poses, checks = [], []
    for st in steps:
        pose, check = _pose(st, q, geom, kb, moved)
        travel = np.asarray(pose.target, dtype=float) - np.asarray(pose.approach, dtype=float)
        for c in st.members or [st.component]:
            moved[c] = moved.get(c, np.zeros(3)) + travel
        poses.append(pose)
        checks.append(check)
    return poses, checks


def _requires(steps: list[Step], poses: list[SymbolicPose], q: RelationQuery, isolated: set[str]) -> list[list[str]]:
    removal: dict[str, int] = {}
    last: dict[str, int] = {}
    out = []
    for i, st in enumerate(steps):
        cids = st.members or [st.component]
        req: list[str] = []
        for c in cids:
            if c in last:
                req.append(steps[last[c]].id)
        for c in cids:
            for y in q.neighbours[c]:
                j = removal.get(y)
                if j is None or y in cids:
                    continue
                if st.members is None and y not in isolated:
                    back = State(set(st.removed_before) - {y}, set(st.unscrewed_before))
                    again = q.query(c, back)
                    d = np.asarray(poses[i].direction)
                    keeps = again.sdof == st.pre and (
                        st.op == "twist" or side_allows(q, c, y, set(st.unscrewed_before), d)
                    )
                    if keeps:
                        continue
                req.append(steps[j].id)
        out.append(sorted(dict.fromkeys(req)))
        for c in cids:
            last[c] = i
            if st.effect == "remove":
                removal[c] = i
    return out


def reverse_plan(prims: list[Primitive], kb: KnowledgeBase) -> list[Primitive]:
    """Reassembly: the primitives backwards, ops by ``kb.reassembly``, same tools.

    Each reverse primitive swaps pre and post, travels from the old target pose back to
    the approach pose (``direction`` negated; a twist turns the other way), and the
    precedences flip: if A required B, the reverse of B requires the reverse of A.
    """
    rid = {p.id: f"{kb.data.reassembly.get(p.op, p.op)}:{p.component}" for p in prims}
    after: dict[str, list[str]] = {p.id: [] for p in prims}
    for p in prims:
        for r in p.requires:
            after[r].append(rid[p.id])
    out = []
    for p in reversed(prims):
        op = kb.data.reassembly.get(p.op, p.op)
        pose = SymbolicPose(approach=p.pose.target, direction=[-x + 0.0 for x in p.pose.direction],
                            distance=p.pose.distance, target=p.pose.approach,
                            rotation=None if p.pose.rotation is None else -p.pose.rotation)
        out.append(p.model_copy(update={
            "id": rid[p.id], "op": op, "pre": p.post, "post": p.pre, "pose": pose,
            "requires": sorted(after[p.id]), "text": notation(p.pre, op, p.tool, p.post, p.component),
        }))
    return out


def plan_primitives(
    relgraph: RelGraphData,
    target: str,
    kb: KnowledgeBase | None = None,
    *,
    meshes: dict | None = None,
    reassemble: bool = False,
    tol: Tolerances = DEFAULT,
    directions: np.ndarray | None = None,
    base: str | None = None,
    query: RelationQuery | None = None,
) -> MPSetData:
    """The set {MP} that frees ``target`` (Eq. 2-5), concrete and with precedences.

    Parameters
    ----------
    relgraph : the relation graph G_sdof with its model and direction set
    target : C_da, a component id
    kb : knowledge base (default: the packaged one)
    meshes : id -> trimesh in the assembly frame, m, for the fcl sweep (optional)
    reassemble : return the reverse plan (put the new part back) instead
    directions : ``relgraph.directions`` already decoded (saves decoding it per call)
    base : a component held fixed besides the knowledge base's anchors (``--base``);
        default: none when some component is an anchor, else the largest meshed part
        (``anchor.infer_base``), so plans from CAD do not lift the base plate
    query : a :class:`RelationQuery` of this relation graph to reuse (its caches are
        pure functions of the model, so plans for several targets can share one)

    Raises
    ------
    InputError : unknown target, a reached state or tool without a rule, looping rules
    NoSolution : nothing can free the target (the message says what blocks it)
    """
    kb = kb or load_kb()
    if query is None:
        dirs = relgraph.directions.to_numpy() if directions is None else directions
        query = RelationQuery(relgraph.assembly, dirs, relgraph.n_samples, tol)
    q = query
    geom = Geometry(q, meshes, default_size=kb.data.motion.default_size, shrink=kb.data.motion.fcl_shrink)
    fixed, extra = anchors_of(relgraph.assembly, kb, geom.box, base=base, meshes=meshes)
    planner = Planner(q, kb, target, anchors=frozenset([extra]) if extra else frozenset())
    steps = planner.plan()
    poses, checks = chain_poses(steps, q, geom, kb)
    isolated = set(q.comps) - set(planner.isolated) if planner.isolated else set()
    reqs = _requires(steps, list(poses), q, isolated)
    prims = []
    for st, pose, check, req in zip(steps, poses, checks, reqs):
        force, torque = kb.effort(st.op, st.tool, st.thread)
        prims.append(Primitive(
            id=st.id, op=st.op, component=st.component, tool=st.tool, pre=st.pre, post=st.post,
            pose=pose, force=force, torque=torque, requires=req, members=st.members, thread=st.thread,
            check=check, text=notation(st.post, st.op, st.tool, st.pre, st.component),
        ))
    if reassemble:
        prims = reverse_plan(prims, kb)
    used = sorted({p.tool for p in prims})
    tools = {t: kb.spec(t) for t in used if kb.spec(t) is not None}
    change = {a: {b: kb.change_time(a, b) for b in used if b != a} for a in used}
    return MPSetData(target=target, mode="reassemble" if reassemble else "disassemble", primitives=prims,
                     kb=kb.data.name, tools=tools, tool_change=change, isolated=planner.isolated,
                     anchors=fixed)
