"""Cost models of Eq. (8): travel time t_path between primitives plus tool-change time t_tau.

Node 0 is the robot's start, nodes 1..m the primitives in MP-set order. The arc i -> j costs

    c[i, j] = travel(i, j) + tool_change(tool_i, tool_j)

where ``travel`` is either the straight-line distance from where primitive i leaves the tool
(its ``pose.target``) to primitive j's ``pose.approach`` divided by a speed (the default
estimate, before paths exist), or an entry of a ``maintplan.costmatrix`` written by pathplan
(``None`` there = no path). Tool-change times come from the knowledge base (``--kb``) or, by
default, from the MP set's own ``tool_change`` table (filled by mp-plan from its knowledge
base); the robot starts with ``start_tool`` (none = the first tool is free).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import InputError, UsageError
from maintplan_cli.sequence.problem import Problem, open_path_problem

DEFAULT_SPEED = 0.25  # m/s: a cautious Cartesian speed for a collaborative arm near parts


@dataclass
class CostModel:
    """The pieces of the cost matrix, kept apart for the per-step report."""

    ids: list[str]
    travel: np.ndarray  # (m+1, m+1) s, inf = no path
    tool: np.ndarray  # (m+1, m+1) s
    excluded: list[str]


def _tool_time(mpset, kb, a: str | None, b: str, where: str) -> float:
    if a is None or a == b:
        return 0.0
    if kb is not None:
        return float(kb.change_time(a, b))
    table = mpset.tool_change
    if a in table and b in table[a]:
        return float(table[a][b])
    if b in table and a in table[b]:
        return float(table[b][a])
    raise InputError(
        f"{where}: data.tool_change has no time from tool {a!r} to {b!r} (add it, or pass --kb with a tool_change table)"
    )


def build_cost_model(
    mpset,
    *,
    beliefs=None,
    costmatrix=None,
    start: list[float] | None = None,
    speed: float = DEFAULT_SPEED,
    kb=None,
    start_tool: str | None = None,
    placement=None,
    where: str = "mpset",
    costs_where: str = "costs",
) -> tuple[CostModel, np.ndarray]:
    """Travel and tool-change matrices and the precedences of an MP set.

    Parameters
    ----------
    mpset : MPSetData
    beliefs : BeliefsData, optional
        Its ``excluded`` primitives are dropped (and those that require them, transitively);
        its ``precedences`` are added to the primitives' ``requires``.
    costmatrix : CostMatrixData, optional
        Travel times (unit ``s``) or lengths (unit ``m``, divided by ``speed``).
    start : [x, y, z], optional
        Robot start TCP position, m, world frame; None = no travel to the first primitive.
    placement : Pose, optional
        The assembly's pose in the world (the scene's); the primitives' poses are mapped
        through ``geometry.poses.to_world`` (None: the assembly frame is the world frame).
    speed : float
        m/s for the distance estimate.
    kb : KnowledgeBase, optional
        Tool-change times (else the MP set's ``tool_change`` table, else the default KB).

    Returns
    -------
    model : CostModel
    before : (m+1, m+1) bool, ``before[i, j]``: node i must precede node j
    """
    if speed <= 0:
        raise UsageError(f"--speed {speed:g} must be positive (m/s)")
    prims = list(mpset.primitives)
    ids = [p.id for p in prims]
    if len(set(ids)) != len(ids):
        dup = next(i for i in ids if ids.count(i) > 1)
        raise InputError(f"{where}: primitive id {dup!r} appears twice (ids must be unique)")
    known = set(ids)
    req = {p.id: set(p.requires) for p in prims}
    for p in prims:
        for r in p.requires:
            if r not in known:
                raise InputError(f"{where}: primitive {p.id!r} requires unknown primitive {r!r}")
    excluded: list[str] = []
    if beliefs is not None:
        for pr in beliefs.precedences:
            for side in (pr.before, pr.after):
                if side not in known:
                    raise InputError(f"beliefs: precedence names unknown primitive {side!r} (not in {where})")
            req[pr.after].add(pr.before)
        drop = {e.primitive for e in beliefs.excluded if e.primitive in known}
        changed = True
        while changed:
            changed = False
            for pid in ids:
                if pid not in drop and req[pid] & drop:
                    drop.add(pid)
                    changed = True
        excluded = [pid for pid in ids if pid in drop]
        prims = [p for p in prims if p.id not in drop]
        ids = [p.id for p in prims]
    m = len(prims)
    if kb is None and not mpset.tool_change and len({p.tool for p in prims}) > 1:
        from maintplan_cli.mp_plan.kb import load_kb

        kb = load_kb(None)
    travel = np.zeros((m + 1, m + 1))
    if costmatrix is not None:
        travel = _from_costmatrix(costmatrix, ids, speed, costs_where)
    else:
        from maintplan_cli.geometry.poses import to_world

        world = [(to_world(placement, p.pose.target)[0], to_world(placement, p.pose.approach)[0]) for p in prims]
        leave = np.array([start if start is not None else [np.nan] * 3] + [w[0] for w in world], float)
        arrive = np.array([[np.nan] * 3] + [w[1] for w in world], float)
        d = np.linalg.norm(leave[:, None, :] - arrive[None, :, :], axis=2) / speed
        travel = np.where(np.isnan(d), 0.0, d)
    tools = [start_tool] + [p.tool for p in prims]
    tool = np.zeros((m + 1, m + 1))
    for i in range(m + 1):
        for j in range(1, m + 1):
            if i != j:
                tool[i, j] = _tool_time(mpset, kb, tools[i], tools[j], where)
    np.fill_diagonal(travel, 0.0)
    before = np.zeros((m + 1, m + 1), dtype=bool)
    index = {pid: k + 1 for k, pid in enumerate(ids)}
    for pid in ids:
        for r in req[pid]:
            if r in index:
                before[index[r], index[pid]] = True
    return CostModel(["start"] + ids, travel, tool, excluded), before


def _from_costmatrix(cm, ids: list[str], speed: float, where: str) -> np.ndarray:
    pos = {lab: k for k, lab in enumerate(cm.ids)}
    n = len(cm.ids)
    if len(cm.costs) != n or any(len(row) != n for row in cm.costs):
        raise InputError(f"{where}: data.costs must be {n}x{n} like data.ids")
    if "start" not in pos:
        raise InputError(f"{where}: data.ids has no 'start' row (the robot's start pose comes first)")
    for pid in ids:
        if pid not in pos:
            raise InputError(f"{where}: data.ids has no row for primitive {pid!r} (rerun pathplan for this MP set)")
    order = [pos["start"]] + [pos[pid] for pid in ids]
    out = np.zeros((len(order), len(order)))
    scale = 1.0 / speed if cm.unit == "m" else 1.0
    for a, ra in enumerate(order):
        for b, rb in enumerate(order):
            if a == b or b == 0:
                continue
            v = cm.costs[ra][rb]
            if v is None:
                out[a, b] = np.inf
                continue
            if v < 0:
                raise InputError(f"{where}: data.costs[{ra}][{rb}] = {v:g} from {cm.ids[ra]!r} to {cm.ids[rb]!r} is negative")
            out[a, b] = v * scale
    return out


def model_problem(model: CostModel, before: np.ndarray) -> Problem:
    """The canonical open-path :class:`Problem` of a cost model (dummy end appended)."""
    return open_path_problem(model.travel + model.tool, before, model.ids)
