"""Run a checked program: each statement -> skill primitives, written as a trace (paper §IV).

The interpreter walks the statements in order. A primitive is mapped to the skills of
the skill library with its parameters bound and converted to SI in the world frame
(the assembly placement of the scene, through ``geometry.poses.to_world``); a guard
reads bel(C) from the beliefs and takes a branch; ``retry N`` runs its body and, when
a dry run fails inside it, tries again up to N times; ``abort`` ends the run. With a
:class:`~maintplan_cli.dsl.dryrun.Replayer`, every motion is replayed against the map
and the robot, and the first collision or unreachable pose fails the run at its line.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.formatter import primitive_text
from maintplan_cli.geometry.poses import to_world


class _Stop(Exception):
    def __init__(self, outcome: str, message: str, line: int | None) -> None:
        super().__init__(message)
        self.outcome, self.message, self.line = outcome, message, line


def _cmp(a: float, op: str, b: float) -> bool:
    return {">=": a >= b, ">": a > b, "<=": a <= b, "<": a < b}[op]


class Interpreter:
    def __init__(self, program: ast.Program, ctx, units, skills, replayer=None) -> None:
        self.p, self.ctx, self.units, self.skills, self.replayer = program, ctx, units, skills, replayer
        self.poses = program.poses()
        self.path_refs = program.path_refs()
        self.steps: list[dict] = []
        self.tcp: np.ndarray | None = None  # last commanded TCP position (world, m)
        self._contacts: np.ndarray | None = None

    def contacts(self) -> np.ndarray:
        """World positions of every pose a twist/pull/put starts or ends at (contact poses)."""
        if self._contacts is None:
            pts = [self.world(n.text) for st in ast.walk(self.p.body)
                   if isinstance(st, ast.Primitive) and st.op != "move" for n in (st.from_, st.to) if n is not None]
            self._contacts = np.asarray(pts, dtype=float).reshape(-1, 3)
        return self._contacts

    # ------------------------------------------------------------------ values
    def world(self, pose_name: str) -> list[float]:
        d = self.poses[pose_name]
        p = np.asarray(d.position.values, dtype=float) * self.units.factor("length")
        if d.frame is None or d.frame.text == "assembly":
            p, _ = to_world(self.ctx.placement, p)
        return [round(float(v), 9) for v in p]

    def direction(self, v: ast.Vector) -> list[float]:
        d = np.asarray(v.values, dtype=float)
        d = d / np.linalg.norm(d)
        _, dw = to_world(self.ctx.placement, np.zeros(3), d)
        return [round(float(x), 9) for x in dw]

    def path_points(self, local: str) -> np.ndarray:
        ref = self.path_refs[local].ref.text
        planned = self.ctx.paths[ref]
        return np.asarray(planned.smoothed or planned.raw, dtype=float).reshape(-1, 3)

    def bind(self, st: ast.Primitive, value):
        if not (isinstance(value, str) and value.startswith("$")):
            return value  # a constant, e.g. the control mode
        field = value[1:]
        if field in ("from", "to"):
            n = st.from_ if field == "from" else st.to
            return self.world(n.text) if n is not None else None
        if field == "via":
            if st.via is None:
                return None
            pts = self.path_points(st.via.text)
            length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))) if len(pts) > 1 else 0.0
            return {"name": self.path_refs[st.via.text].ref.text, "points": len(pts), "length": round(length, 9)}
        if field == "along":
            return self.direction(st.along) if st.along is not None else None
        if field == "force":
            return None if st.force is None else st.force * self.units.factor("force")
        if field == "torque":
            return None if st.torque is None else st.torque * self.units.factor("torque")
        if field == "rotate":
            return None if st.rotate is None else st.rotate * self.units.factor("angle")
        if field in ("tool", "component"):
            n = getattr(st, field)
            return n.text if n is not None else None
        if field == "members":
            return [m.text for m in st.members] or None
        raise ValueError(f"unknown skill binding {value!r}")  # load_skills rejects these

    # ------------------------------------------------------------------ motions
    def motion_points(self, st: ast.Primitive) -> np.ndarray:
        pts = []
        if st.from_ is not None:
            pts.append(self.world(st.from_.text))
        elif self.tcp is not None:
            pts.append(list(self.tcp))
        if st.via is not None:
            pts.extend(self.path_points(st.via.text).tolist())
        if st.to is not None:
            pts.append(self.world(st.to.text))
        return np.asarray(pts, dtype=float).reshape(-1, 3)

    # ------------------------------------------------------------------ statements
    def add(self, **step) -> dict:
        step["index"] = len(self.steps)
        self.steps.append(step)
        return step

    def primitive(self, st: ast.Primitive) -> None:
        calls = []
        for skill in self.skills.for_op(st.op):
            params = {k: v for k, v in ((k, self.bind(st, f)) for k, f in skill.params) if v is not None}
            calls.append({"skill": skill.name, "params": params})
        step = self.add(line=st.loc.line, kind="move" if st.op == "move" else "primitive",
                        statement=primitive_text(st), primitive=st.primitive_id, skills=calls)
        pts = self.motion_points(st)
        if self.replayer is not None and len(pts):
            verdict = self.replayer.check(pts, contact=st.op != "move", contact_points=self.contacts())
            step["checked_points"] = verdict.checked
            if verdict.status != "ok":
                step["status"], step["detail"] = verdict.status, verdict.detail
                what = st.primitive_id or ("move to " + st.to.text if st.to is not None else "move")
                raise _Stop("failed", f"line {st.loc.line}: {what}: {verdict.status}: {verdict.detail}", st.loc.line)
        if len(pts):
            self.tcp = pts[-1]

    def guard(self, g: ast.Guard) -> None:
        bel = float(self.ctx.beliefs[g.component.text])
        taken = _cmp(bel, g.comparator, g.threshold)
        branch = "then" if taken else ("else" if g.orelse is not None else "none")
        self.add(line=g.loc.line, kind="guard", statement=f"if belief({g.component.text}) {g.comparator} {g.threshold:g}",
                 branch=branch, belief=bel, detail=f"bel({g.component.text}) = {bel:.4f}")
        if taken:
            self.block(g.then)
        elif g.orelse is not None:
            self.block(g.orelse)

    def retry(self, r: ast.Retry) -> None:
        step = self.add(line=r.loc.line, kind="retry", statement=f"retry {r.count}", attempts=0)
        mark = len(self.steps)
        for attempt in range(1, r.count + 1):
            step["attempts"] = attempt
            try:
                self.block(r.body)
                return
            except _Stop as stop:
                if stop.outcome != "failed" or attempt == r.count:
                    step["status"] = "failed" if stop.outcome == "failed" else "ok"
                    raise
                del self.steps[mark:]  # a dry run is deterministic; the trace keeps the last attempt only

    def block(self, body: list) -> None:
        for st in body:
            if isinstance(st, ast.Primitive):
                self.primitive(st)
            elif isinstance(st, ast.Guard):
                self.guard(st)
            elif isinstance(st, ast.Retry):
                self.retry(st)
            else:
                self.add(line=st.loc.line, kind="abort", statement=f"abort {st.message!r}", status="aborted",
                         detail=st.message)
                raise _Stop("aborted", f"line {st.loc.line}: abort: {st.message}", st.loc.line)

    def run(self) -> dict:
        outcome, message, line = "completed", "", None
        try:
            self.block(self.p.body)
        except _Stop as stop:
            outcome, message, line = stop.outcome, stop.message, stop.line
        return {"outcome": outcome, "message": message, "failed_line": line if outcome == "failed" else None,
                "steps": self.steps}


def interpret(program: ast.Program, ctx, units, skills, *, replayer=None) -> dict:
    """Execute ``program`` symbolically (or as a dry run with ``replayer``).

    Returns
    -------
    dict
        ``outcome`` (completed | aborted | failed), ``message``, ``failed_line`` and
        ``steps`` (fields of :class:`maintplan_cli.artifacts.trace.TraceStep`).
    """
    return Interpreter(program, ctx, units, skills, replayer).run()
