"""MP_vis and MP_acc per primitive at its disassembly state, with the extra precedences (Fig. 4).

For each primitive, in requires order: (1) its component must be accepted by the
filter; (2) visible from the camera in the state where it runs; (3) its approach
reachable; (4) the tool envelope free of the components still present. A primitive
hidden (2) or blocked (4) by components that other primitives of the plan take away
gets those primitives as extra predecessors and is judged again in the later state;
greedy for visibility (the blockers hiding most points first, until enough of the
component shows), all colliding components for the tool.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.beliefs import Exclusion
from maintplan_cli.fuse.accessibility import CollisionWorld, part_extent, tool_model
from maintplan_cli.fuse.states import PlanStates
from maintplan_cli.geometry.poses import to_world


@dataclass
class Verdict:
    visible: list[str] = field(default_factory=list)
    accessible: list[str] = field(default_factory=list)
    excluded: list[Exclusion] = field(default_factory=list)
    freed: list[Exclusion] = field(default_factory=list)
    precedences: list[tuple[str, str, str]] = field(default_factory=list)


def topo_order(plan: PlanStates) -> list[str]:
    """Primitives in an order that respects ``requires`` (file order among equals)."""
    done: list[str] = []
    placed: set[str] = set()
    pending = list(plan.order)
    while pending:
        progress = False
        for pid in list(pending):
            if plan.edges[pid] <= placed:
                done.append(pid)
                placed.add(pid)
                pending.remove(pid)
                progress = True
        if not progress:  # a cycle in requires: keep file order for the rest (sequence reports it)
            done.extend(pending)
            break
    return done


def own_travel(plan: PlanStates, pid: str, poses) -> np.ndarray:
    """(3,) m the component of ``pid`` has moved by its own earlier primitives (a twist lifts a screw).

    Every primitive before ``pid`` on the same component that does not remove it has
    carried it from its approach to its target.
    """
    p = plan.prims[pid]
    shift = np.zeros(3)
    for q in plan.closure(pid):
        prim = plan.prims[q]
        if prim.component == p.component and plan.mover.get(p.component) != q:
            qp = poses.get(q, prim.pose)
            shift += np.asarray(qp.target, dtype=float) - np.asarray(qp.approach, dtype=float)
    return shift


def _try_fix(plan: PlanStates, pid: str, blockers: list[str], why: str) -> list[tuple[str, str, str]] | None:
    """Edges that take every blocker away before ``pid``, or None when one cannot be moved."""
    fixes = []
    for b in blockers:
        edge = plan.fix_for(pid, b)
        if edge is None:
            return None
        fixes.append((edge[0], edge[1], f"{b} {why} {plan.prims[pid].component}"))
    return fixes


def judge_all(mpset, plan: PlanStates, *, states, final, table, meshes, kb, reach, placement, absent, components,
              poses, opts, checks, obstacles=None, observed=None) -> Verdict:
    """Judge every primitive; see the module notes. ``poses``: primitive id -> moved SymbolicPose.

    ``obstacles``: static scene meshes (always present, never removed by the plan);
    ``observed``: component -> number of frames that updated its belief. A component
    that no frame has seen (hidden by others, out of view) is excluded as ``unseen``
    (the paper's visibility test: only what vision confirmed is manipulated); with
    ``opts.admit_unseen`` it is judged on its CAD pose instead and listed in ``freed``
    with that note. One seen but still uncertain, or rejected, is excluded.
    """
    obstacles = obstacles or {}
    world = CollisionWorld({**obstacles, **meshes}) if meshes else None
    fixed = set(obstacles)
    shrink = float(kb.data.motion.fcl_shrink) if kb is not None else 1e-4
    checks["accessibility"] = (
        "tool envelopes from the knowledge base, python-fcl against the present components" if world
        else "not checked (no meshes)"
    )
    checks["reach"] = reach.describe if reach is not None and hasattr(reach, "describe") else (
        "custom" if reach is not None else "not checked (no scene given)")
    collide_cache: dict[str, list[str]] = {}
    out = Verdict()
    added: dict[str, list[Exclusion]] = {}  # primitive -> exclusions its extra edges resolved
    for pid in topo_order(plan):
        p = plan.prims[pid]
        pose = poses.get(pid, p.pose)
        own = {p.component, *(p.members or [])}
        state = states.get(p.component, "uncertain")
        unseen = state == "uncertain" and not (observed or {}).get(p.component, 0)
        if state != "accepted" and not unseen:
            out.excluded.append(Exclusion(
                primitive=pid, reason="not_accepted",
                detail=f"{p.component} is {state} (belief {final.get(p.component, 0.5):.3f}); "
                + ("vision says it is not where CAD puts it: re-plan" if state == "rejected" else "needs more frames"),
            ))
            continue
        if unseen and not getattr(opts, "admit_unseen", False):
            out.excluded.append(Exclusion(
                primitive=pid, reason="unseen",
                detail=f"{p.component} was never in view (belief stays at its prior "
                f"{final.get(p.component, 0.5):.3f}); show it to the camera, or --admit-unseen to judge it on its "
                "CAD pose",
            ))
            continue
        if unseen:  # admitted: the CAD model stands until the camera sees it
            added.setdefault(pid, []).append(Exclusion(
                primitive=pid, reason="unseen", resolved=True,
                detail=f"{p.component} was never in view (belief stays at its prior); its CAD pose is used, "
                "confirm it with the camera once the parts before it are removed",
            ))
        # (2) visibility at the disassembly state
        if table is not None and p.component in table.counted:
            present = plan.present(pid, components, absent) | fixed
            ok, frac, blockers = table.judge(p.component, present, opts.min_visible)
            if not ok:
                removed = sorted(plan.moved_before(pid))
                fixes, chosen = [], []
                for b in blockers:  # greedy: most hiding first, until enough of it shows
                    edge = _try_fix(plan, pid, [b], "hides")
                    if edge is None:
                        continue
                    fixes += edge
                    chosen.append(b)
                    if table.judge(p.component, present - set(chosen), opts.min_visible)[0]:
                        break
                resolved = bool(chosen) and table.judge(p.component, present - set(chosen), opts.min_visible)[0]
                exc = Exclusion(
                    primitive=pid, reason="occluded", blockers=blockers, removed=removed, resolved=resolved,
                    detail=(f"{frac:.0%} of {p.component} visible from the camera (needs {opts.min_visible:.0%})"
                            if table.counted[p.component].any() else f"{p.component} is out of the camera's view"),
                )
                if not resolved:
                    unmovable = [b for b in blockers if plan.fix_for(pid, b) is None]
                    if unmovable:
                        exc = exc.model_copy(update={"detail": exc.detail + "; not removed by the plan: " + ", ".join(unmovable)})
                    out.excluded.append(exc)
                    continue
                for b, a, r in fixes:
                    plan.add_edge(b, a)
                    out.precedences.append((b, a, r))
                added.setdefault(pid, []).append(exc)
        out.visible.append(pid)
        # (3) reachability of the approach pose
        if reach is not None:
            pw, dw = to_world(placement, pose.approach, pose.direction)
            ok, detail = reach(pw, dw)
            if not ok:
                out.excluded.append(Exclusion(primitive=pid, reason="unreachable", detail=detail))
                continue
        # (4) the tool envelope against the components present in this state
        if world is not None:
            if pid not in collide_cache:
                tool = tool_model(p.tool, kb)
                # the pose already starts where the earlier primitives left the part (mp-plan
                # chains them); its CAD mesh is carried there by the same travel
                shift = own_travel(plan, pid, poses)
                approach = np.asarray(pose.approach, dtype=float)
                verts = [np.asarray(meshes[c].vertices) + shift for c in own if c in meshes]
                ext = part_extent(np.vstack(verts) if verts else np.zeros((0, 3)), approach, pose.direction)
                collide_cache[pid] = world.colliding(tool, approach, pose.direction, pose.distance,
                                                     shrink=shrink, ignore=own, extent=ext)
            present = plan.present(pid, components, absent) | fixed
            hits = [c for c in collide_cache[pid] if c in present]
            if hits:
                fixes = _try_fix(plan, pid, hits, "blocks the tool at")
                tool = tool_model(p.tool, kb)
                exc = Exclusion(
                    primitive=pid, reason="tool_collision", blockers=hits, removed=sorted(plan.moved_before(pid)),
                    resolved=fixes is not None,
                    detail=f"{tool.name} envelope r={tool.radius:g} m x {tool.length:g} m ({tool.source}) collides",
                )
                if fixes is None:
                    unmovable = [b for b in hits if plan.fix_for(pid, b) is None]
                    out.excluded.append(exc.model_copy(update={
                        "detail": exc.detail + "; not removed by the plan: " + ", ".join(unmovable)}))
                    continue
                for b, a, r in fixes:
                    plan.add_edge(b, a)
                    out.precedences.append((b, a, r))
                added.setdefault(pid, []).append(exc)
        out.accessible.append(pid)
    still_out = {e.primitive for e in out.excluded}
    for pid in plan.order:  # what was resolved, for the primitives that made it
        if pid not in still_out:
            out.freed.extend(added.get(pid, []))
    order = {pid: k for k, pid in enumerate(plan.order)}
    out.visible.sort(key=order.get)
    out.accessible.sort(key=order.get)
    out.excluded.sort(key=lambda e: order.get(e.primitive, 0))
    out.precedences = sorted(set(out.precedences), key=lambda e: (order.get(e[1], 0), order.get(e[0], 0)))
    return out
