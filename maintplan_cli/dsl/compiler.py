"""Sequence + primitives (+ paths) -> a manipulation program (paper §IV).

Each primitive MP_k[tau_j, sdof_k(C_i)] of the sequenced set becomes one statement
(rule 3 read left to right), preceded by a ``move`` to its approach pose p_i; with a
paths artifact the move follows the planned leg and the primitive its planned path,
without one the motions stay symbolic (poses only). When the beliefs of the fused
scene are known, the program is guarded by the target's belief bel(C_da) (Eq. 6), every
primitive whose component's belief is still below its P_trust (a part no frame saw, admitted
on its CAD pose) by that component's belief, and screw twists may be wrapped in a bounded
``retry``.
"""

from __future__ import annotations

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.formatter import format_program
from maintplan_cli.errors import InputError

#: positions are written to the micrometre, directions to 1e-6: below every tolerance
#: of geometry/tol.py, and short enough to read
POSITION_DIGITS = 6


def _n(text: str) -> ast.Name:
    return ast.Name(text)


def _r(values) -> list[float]:
    return [round(float(v), POSITION_DIGITS) + 0.0 for v in values]


def _s(value: float | None) -> float | None:
    return None if value is None else round(float(value), POSITION_DIGITS) + 0.0


def _pose_names(prim) -> tuple[str, str]:
    base = f"{prim.component}.{prim.op}"
    return f"{base}.approach", f"{base}.target"


def _paths_by_primitive(paths) -> tuple[dict[str, str], dict[str, str], list[str]]:
    """(leg into primitive -> path name, primitive -> its own path name, legs to no primitive)."""
    legs, own, tail = {}, {}, []
    if paths is None:
        return legs, own, tail
    for p in paths.paths:
        if not p.metrics.success:
            continue
        if p.kind == "leg":
            if p.primitive:
                legs.setdefault(p.primitive, p.name)
            else:
                tail.append(p.name)
        elif p.kind == "primitive" and p.primitive:
            own.setdefault(p.primitive, p.name)
    return legs, own, tail


def compile_program(sequence, mpset, *, paths=None, beliefs=None, files: dict[str, str] | None = None,
                    robot: str | None = None, name: str | None = None, guard: float | None = 0.9,
                    retry: int = 0, retry_ops: tuple[str, ...] = ("twist",), source: str = "sequence",
                    tool_descriptions: dict[str, str] | None = None) -> ast.Program:
    """Build the program of a sequenced primitive set.

    Parameters
    ----------
    sequence : SequenceData
        ``order`` of primitive ids and per-step costs.
    mpset : MPSetData
        The primitives (component, tool, pre/post sdof, symbolic pose, force, torque).
    paths : PathsData, optional
        Planned legs (``kind == "leg"``, ``primitive`` = the primitive it leads to) and
        primitive motions (``kind == "primitive"``); without it motions stay symbolic.
    beliefs : BeliefsData, optional
        When given and the target has a belief, the body is guarded by
        ``if belief(target) >= guard`` (``guard=None`` disables it); each primitive on a
        component whose belief is below its ``p_trust`` is guarded by
        ``if belief(component) >= p_trust``, with an ``abort`` otherwise.
    files : dict
        Header file items, ``key -> path relative to the program file``
        (assembly, relgraph, mpset, beliefs, paths, scene).
    robot : str, optional
        Robot spec for the header (``sphere:R``, ``ur5``, a DH YAML or URDF path).
    retry : int
        Wrap primitives whose op is in ``retry_ops`` in ``retry N { }`` (0 = never).
    tool_descriptions : dict, optional
        Tool name -> description for the tool declarations (from the knowledge base).

    Returns
    -------
    ast.Program
        Emit it with :func:`maintplan_cli.dsl.formatter.format_program` (or use
        :func:`compile_text`).
    """
    by_id = {p.id: p for p in mpset.primitives}
    steps = {s.id: s for s in sequence.steps}
    prims = []
    for i, pid in enumerate(sequence.order):
        if pid not in by_id:
            raise InputError(f"{source}: order[{i}]: primitive {pid!r} is not in the mpset (re-run sequence on this mpset)")
        prims.append(by_id[pid])
    legs, own, tail = _paths_by_primitive(paths)

    header = ast.Header(name=_n(name or mpset.target))
    header.comments = [f"// maintplan program for target {mpset.target}: {len(prims)} manipulation primitives",
                       f"// compiled from {source} (solver {sequence.solver}, cost {sequence.cost:.3f} s)"]
    excluded = list(getattr(sequence, "excluded", None) or [])
    if excluded:
        header.comments.append(f"// left out by the sequence: {', '.join(excluded)}")
    for key in ast.HEADER_FILES:
        if files and files.get(key):
            header.items.append(ast.HeaderItem(key=key, values=[_n(files[key])]))
    if robot:
        header.items.append(ast.HeaderItem(key="robot", values=[_n(robot)]))
    header.items.append(ast.HeaderItem(key="target", values=[_n(mpset.target)]))
    header.items.append(ast.HeaderItem(key="units", values=[_n("m"), _n("N"), _n("Nm"), _n("rad")]))

    decls: list = []
    tools: list[str] = []
    for prim in prims:
        if prim.tool not in tools:
            tools.append(prim.tool)
    descriptions = tool_descriptions or {}
    decls += [ast.ToolDecl(name=_n(t), description=descriptions.get(t)) for t in tools]
    for prim in prims:
        a, b = _pose_names(prim)
        decls.append(ast.PoseDecl(name=_n(a), position=ast.Vector(_r(prim.pose.approach))))
        decls.append(ast.PoseDecl(name=_n(b), position=ast.Vector(_r(prim.pose.target))))
    path_names: dict[str, str] = {}
    for pid in [p.id for p in prims]:
        for suffix, table in (("leg", legs), ("path", own)):
            if pid in table:
                op, _, comp = pid.partition(":")
                local = f"{comp}.{op}.{suffix}"
                path_names[(suffix, pid)] = local
                decls.append(ast.PathDecl(name=_n(local), ref=_n(table[pid])))
    for k, ref in enumerate(tail):
        path_names[("tail", k)] = f"leg.{k + 1}"
        decls.append(ast.PathDecl(name=_n(f"leg.{k + 1}"), ref=_n(ref)))

    known = {c.id: c for c in beliefs.components} if beliefs is not None else {}
    unsure = _unconfirmed(known)
    body: list = []
    for k, prim in enumerate(prims, start=1):
        a, b = _pose_names(prim)
        st = steps.get(prim.id)
        cost = f" (travel {st.travel:.2f} s, tool change {st.tool_change:.2f} s)" if st else ""
        leg = path_names.get(("leg", prim.id))
        move = ast.Primitive(op="move", to=_n(a), via=_n(leg) if leg else None)
        move.comments = [f"// step {k}: {prim.id}{cost}"]
        own_path = path_names.get(("path", prim.id))
        stmt = ast.Primitive(
            op=prim.op, component=_n(prim.component), members=[_n(m) for m in (prim.members or []) if m != prim.component],
            tool=_n(prim.tool), from_=_n(a), to=_n(b), via=_n(own_path) if own_path else None,
            along=ast.Vector(_r(prim.pose.direction)), force=_s(prim.force), torque=_s(prim.torque),
            rotate=_s(prim.pose.rotation),
            transition=ast.Transition(_n(prim.pre), _n(prim.component), _n(prim.post), _n(prim.component)),
        )
        step = [move, ast.Retry(count=int(retry), body=[stmt]) if retry > 0 and prim.op in retry_ops else stmt]
        for c in sorted({prim.component, *(prim.members or [])} & set(unsure)):
            bel, trust = unsure[c]
            g = ast.Guard(component=_n(c), comparator=">=", threshold=trust, then=step, orelse=[ast.Abort(
                message=f"{c} not confirmed by vision before {prim.id} (belief below {trust:g})")])
            g.comments = [f"// {c}: belief {bel:.3f} below P_trust {trust:g} when fused: act only once vision confirms it"]
            step = [g]
        body.extend(step)
    for k in range(len(tail)):
        body.append(ast.Primitive(op="move", via=_n(path_names[("tail", k)])))

    if guard is not None and mpset.target in known:
        g = ast.Guard(component=_n(mpset.target), comparator=">=", threshold=float(guard), then=body,
                      orelse=[ast.Abort(message=f"{mpset.target} not confirmed by vision (belief below {guard:g})")])
        g.comments = [f"// act only if vision confirms {mpset.target}"]
        body = [g]
    return ast.Program(header=header, declarations=decls, body=body)


def _unconfirmed(known: dict) -> dict[str, tuple[float, float]]:
    """component -> (final belief, P_trust) of the components whose belief is below their P_trust."""
    out = {}
    for c, b in known.items():
        bel = float(b.probability[-1]) if b.probability else float(b.prior)
        if bel < float(b.p_trust):
            out[c] = (bel, round(float(b.p_trust), POSITION_DIGITS))
    return out


def compile_text(sequence, mpset, **kwargs) -> str:
    """:func:`compile_program` emitted in canonical layout."""
    return format_program(compile_program(sequence, mpset, **kwargs))
