"""Where the queries come from: --start/--goal, a file, or a sequence and its MP set.

A sequence gives, in its order: a *leg* from the robot start (the sequence's
``start``, else the first approach) to each primitive's approach pose, the
primitive's own straight motion approach -> target (a Cartesian line: IK along it and
collision checks, no search), then the next leg from that target.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError


@dataclass
class Query:
    name: str
    start: list[float]
    goal: list[float]
    kind: str = "query"  # leg | primitive | query
    primitive: str | None = None
    direction: list[float] | None = None  # primitives: the motion's unit direction (world)


def parse_vector(text: str, where: str) -> list[float]:
    try:
        v = [float(x) for x in str(text).replace(" ", "").split(",") if x != ""]
    except ValueError:
        raise InputError(f"{where} {text!r}: expected comma-separated numbers, e.g. 0.35,-0.2,0.3") from None
    if not v:
        raise InputError(f"{where}: empty")
    if not all(math.isfinite(x) for x in v):
        raise InputError(f"{where} {text}: every coordinate must be a finite number")
    return v


def from_file(path: str | Path) -> list[Query]:
    """A JSON/YAML list of ``{name, start, goal}`` (or ``{"queries": [...]}``)."""
    from maintplan_cli.artifacts.io import load_document

    doc = load_document(path)
    items = doc.get("queries", doc.get("data", {}).get("queries")) if isinstance(doc, dict) else doc
    if not isinstance(items, list) or not items:
        raise InputError(f"{path}: expected a list of queries {{name, start, goal}} (or a 'queries' list)")
    out = []
    for i, q in enumerate(items):
        if not isinstance(q, dict) or "start" not in q or "goal" not in q:
            raise InputError(f"{path}: queries[{i}] needs 'start' and 'goal' (lists of numbers)")
        try:
            out.append(Query(str(q.get("name", f"query_{i}")), [float(v) for v in q["start"]],
                             [float(v) for v in q["goal"]]))
        except (TypeError, ValueError):
            raise InputError(f"{path}: queries[{i}]: start and goal must be lists of numbers") from None
    return out


def primitive_poses(mpset, placement=None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """id -> (approach, target) in the world frame (through geometry.poses.to_world)."""
    from maintplan_cli.geometry.poses import to_world

    out = {}
    for p in mpset.data.primitives:
        a, d = to_world(placement, p.pose.approach, p.pose.direction)
        t, _ = to_world(placement, p.pose.target)
        out[p.id] = (a, t, d)
    return out


def from_sequence(sequence, mpset, placement=None) -> list[Query]:
    poses = primitive_poses(mpset, placement)
    missing = [i for i in sequence.data.order if i not in poses]
    if missing:
        raise InputError(f"sequence: primitive {missing[0]!r} is not in the MP set (was it planned from another one?)")
    order = sequence.data.order
    if not order:
        raise InputError("sequence: the order is empty, nothing to plan")
    cur = np.asarray(sequence.data.start, float) if sequence.data.start is not None else poses[order[0]][0]
    cur_name = "start"
    out = []
    for pid in order:
        a, t, d = poses[pid]
        if np.linalg.norm(a - cur) > 1e-9:
            out.append(Query(f"leg:{cur_name}->{pid}", cur.tolist(), a.tolist(), "leg", pid, d.tolist()))
        out.append(Query(f"{pid}", a.tolist(), t.tolist(), "primitive", pid, d.tolist()))
        cur, cur_name = t, pid
    return out


def pairwise_ends(mpset, placement=None, start=None) -> tuple[list[str], list[np.ndarray]]:
    """Labels 'start' + primitive ids and their approach positions (the cost matrix's nodes)."""
    poses = primitive_poses(mpset, placement)
    ids = list(poses)
    pts = [poses[i][0] for i in ids]
    s = np.asarray(start, float) if start is not None else pts[0]
    return ["start", *ids], [s, *pts]
