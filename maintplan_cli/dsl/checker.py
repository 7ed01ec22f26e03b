"""``compile-dsl --check``: syntax and meaning of a program, as ``file:line:col: message``.

Syntax errors come from the collecting ANTLR listener (:mod:`maintplan_cli.dsl.parse`).
A program without them is checked against itself and against the artifacts its header
names: unknown tool, undefined pose or path, a component not in the assembly, a
transition that contradicts the relation graph (Eq. 2: the sdof before a primitive
must be the component's current state, starting from G_sdof), a guard on a belief the
beliefs artifact does not hold, and any referenced file that is missing or invalid,
reported at the string that names it.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.context import KIND_OF, Context, describe_load_error, load_reference
from maintplan_cli.dsl.parse import MAX_ERRORS, Issue, parse_program
from maintplan_cli.dsl.report import render_issues  # noqa: F401 - re-exported: part of the checker's API
from maintplan_cli.dsl.units import DIMENSION_OF, Units
from maintplan_cli.errors import MaintplanError

#: the bound on ``retry N``: a robot should not hammer at a stuck screw forever
MAX_RETRY = 10
#: deepest allowed nesting of if/retry blocks
MAX_DEPTH = 32
FRAMES = ("assembly", "world")
#: angle (rad) by which a motion may leave the disassembly cone or a twist its axis:
#: 1 mrad absorbs the compiler's rounding of directions to 1e-6 (and float noise)
ANGLE_TOL = 1e-3


@dataclass
class CheckResult:
    program: ast.Program | None
    issues: list[Issue]
    context: Context | None = None
    mode: str = "SLL"
    units: Units = field(default_factory=Units)

    @property
    def ok(self) -> bool:
        return not self.issues


def _hint(word: str, known) -> str:
    close = difflib.get_close_matches(word, sorted(known), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


class _Checker:
    def __init__(self, program: ast.Program, base_dir: Path, load_files: bool) -> None:
        self.p = program
        self.ctx = Context(base_dir=base_dir)
        self.issues: list[Issue] = []
        self.load_files = load_files
        self.units = Units()
        self.tools, self.poses, self.path_refs = program.tools(), program.poses(), program.path_refs()

    def err(self, loc: ast.Loc, msg: str, length: int = 1) -> None:
        if len(self.issues) < MAX_ERRORS:
            self.issues.append(Issue(loc.line, loc.col, msg, length))

    # ------------------------------------------------------------------ header
    def header(self) -> None:
        seen: dict[str, ast.HeaderItem] = {}
        for item in self.p.header.items:
            if item.key in seen:
                prev = seen[item.key].loc
                self.err(item.loc, f"duplicate header item '{item.key}' (first given at {prev}; keep one)", len(item.key))
                continue
            seen[item.key] = item
            if item.key in KIND_OF:
                self.reference(item)
            elif item.key == "units":
                self.units_item(item)
            elif item.key == "robot":
                self.robot_item(item)
        target = self.p.header.get("target")
        if target is not None:
            self.component(target.values[0], "target")

    def reference(self, item: ast.HeaderItem) -> None:
        val = item.values[0]
        path = (self.ctx.base_dir / val.text) if not Path(val.text).is_absolute() else Path(val.text)
        self.ctx.files[item.key] = path
        if not self.load_files:
            return
        try:
            self.ctx.absorb(item.key, load_reference(path, item.key))
        except MaintplanError as exc:
            why = describe_load_error(exc, str(path))
            self.err(val.loc, f"{item.key} file {val.text!r}: {why}", len(val.text) + 2)

    def robot_item(self, item: ast.HeaderItem) -> None:
        """A robot given by a file (DH table or URDF) must exist, relative to the program."""
        val = item.values[0]
        if val.text.lower().endswith((".yaml", ".yml", ".urdf")):
            path = self.ctx.base_dir / val.text
            self.ctx.files["robot"] = path
            if self.load_files and not path.is_file():
                self.err(val.loc, f"robot file {val.text!r}: no such file", len(val.text) + 2)

    def units_item(self, item: ast.HeaderItem) -> None:
        dims: dict[str, ast.Name] = {}
        for v in item.values:
            dim = DIMENSION_OF.get(v.text)
            if dim is None:
                self.err(v.loc, f"unknown unit {v.text!r}{_hint(v.text, DIMENSION_OF)} (known: {', '.join(DIMENSION_OF)})",
                         len(v.text))
            elif dim in dims:
                self.err(v.loc, f"second {dim} unit {v.text!r} (already {dims[dim].text!r})", len(v.text))
            else:
                dims[dim] = v
                self.units = self.units.with_unit(v.text)

    # ------------------------------------------------------------------ declarations
    def declarations(self) -> None:
        seen: dict[tuple[str, str], ast.Name] = {}
        for d in self.p.declarations:
            kind = type(d).__name__.replace("Decl", "").lower()
            key = (kind, d.name.text)
            if key in seen:
                self.err(d.name.loc, f"{kind} {d.name.text!r} declared twice (first at {seen[key].loc})", len(d.name.text))
            seen.setdefault(key, d.name)
            if isinstance(d, ast.PoseDecl):
                self.pose_decl(d)
            elif isinstance(d, ast.PathDecl):
                self.path_decl(d)

    def finite(self, values, loc: ast.Loc, what: str) -> bool:
        if all(math.isfinite(v) for v in values):
            return True
        self.err(loc, f"{what}: number out of range (write a finite value)")
        return False

    def pose_decl(self, d: ast.PoseDecl) -> None:
        self.finite(d.position.values, d.position.loc, f"pose {d.name.text!r}")
        if d.quaternion is not None and not self.finite(d.quaternion.values, d.quaternion.loc, f"pose {d.name.text!r}"):
            return
        if len(d.position.values) != 3:
            self.err(d.position.loc, f"pose {d.name.text!r}: position needs 3 numbers [x, y, z], got {len(d.position.values)}")
        q = d.quaternion
        if q is not None:
            if len(q.values) != 4:
                self.err(q.loc, f"pose {d.name.text!r}: quat needs 4 numbers [x, y, z, w], got {len(q.values)}")
            elif abs(math.sqrt(sum(v * v for v in q.values)) - 1.0) > 1e-3:
                self.err(q.loc, f"pose {d.name.text!r}: quaternion is not unit length (normalise it)")
        if d.frame is not None and d.frame.text not in FRAMES:
            self.err(d.frame.loc, f"unknown frame {d.frame.text!r} (use assembly or world)", len(d.frame.text))

    def path_decl(self, d: ast.PathDecl) -> None:
        if self.ctx.paths is None:
            if self.load_files and "paths" not in self.ctx.files:
                self.err(d.ref.loc, f"path {d.name.text!r} refers into a paths artifact, but the header names none "
                         '(add paths "paths.json";)', len(d.ref.text) + 2)
            return
        if d.ref.text not in self.ctx.paths:
            shown = self.p.header.value("paths")
            self.err(d.ref.loc, f"no path {d.ref.text!r} in {shown}{_hint(d.ref.text, self.ctx.paths)}", len(d.ref.text) + 2)

    # ------------------------------------------------------------------ statements
    def component(self, n: ast.Name, what: str = "component") -> None:
        comps = self.ctx.components
        if comps is not None and n.text not in comps:
            self.err(n.loc, f"{what} {n.text!r} is not in the assembly{_hint(n.text, comps)}", len(n.text))

    def statements(self, body: list, state: dict[str, str], depth: int) -> dict[str, str]:
        for st in body:
            if isinstance(st, ast.Primitive):
                self.primitive(st, state)
            elif isinstance(st, ast.Guard):
                state = self.guard(st, state, depth)
            elif isinstance(st, ast.Retry):
                if depth >= MAX_DEPTH:
                    self.err(st.loc, f"blocks nested deeper than {MAX_DEPTH}")
                    continue
                if st.count < 1 or st.count > MAX_RETRY:
                    self.err(st.count_loc, f"retry count must be a whole number from 1 to {MAX_RETRY}")
                state = self.statements(st.body, state, depth + 1)
        return state

    def guard(self, g: ast.Guard, state: dict[str, str], depth: int) -> dict[str, str]:
        if depth >= MAX_DEPTH:
            self.err(g.loc, f"blocks nested deeper than {MAX_DEPTH}")
            return state
        name = g.component
        if self.ctx.beliefs is None:
            if self.load_files and "beliefs" not in self.ctx.files:  # (a beliefs file that failed is reported)
                self.err(name.loc, f"guard on belief({name.text}) but the header names no beliefs file "
                         '(add beliefs "beliefs.json";)', len(name.text))
        elif name.text not in self.ctx.beliefs:
            self.err(name.loc, f"no belief for {name.text!r} in {self.p.header.value('beliefs')}"
                     f"{_hint(name.text, self.ctx.beliefs)}", len(name.text))
        if not 0.0 <= g.threshold <= 1.0:  # also rejects NaN and infinity
            self.err(g.threshold_loc, f"belief threshold {g.threshold:g} is not a probability in [0, 1]")
        after = self.statements(g.then, dict(state), depth + 1)
        if g.orelse is not None:
            self.statements(g.orelse, dict(state), depth + 1)
        return after

    def primitive(self, p: ast.Primitive, state: dict[str, str]) -> None:
        manip = p.op != "move"
        where = p.loc
        if manip:
            for attr, what in (("component", "a component"), ("tool", "a tool (with TOOL)"),
                               ("from_", "a start pose (from POSE)"), ("transition", "a transition (: pre(C) -> post(C))")):
                if getattr(p, attr) is None:
                    self.err(where, f"{p.op} needs {what}", len(p.op))
            if p.to is None and p.via is None:
                self.err(where, f"{p.op} needs a goal pose (to POSE) or a path (via PATH)", len(p.op))
        elif p.to is None and p.via is None:
            self.err(where, "move needs a goal pose (to POSE) or a path (via PATH)", 4)
        if p.component is not None:
            self.component(p.component)
        for m in p.members:
            self.component(m, "carried component")
        if p.tool is not None and p.tool.text not in self.tools:
            self.err(p.tool.loc, f"unknown tool {p.tool.text!r}{_hint(p.tool.text, self.tools)} "
                     f"(declare it: tool {p.tool.text};)", len(p.tool.text))
        poses = self.poses
        for n in (p.from_, p.to):
            if n is not None and n.text not in poses:
                self.err(n.loc, f"undefined pose {n.text!r}{_hint(n.text, poses)}", len(n.text))
        if p.via is not None and p.via.text not in self.path_refs:
            self.err(p.via.loc, f"undefined path {p.via.text!r}{_hint(p.via.text, self.path_refs)}", len(p.via.text))
        for key in ("force", "torque", "rotate"):
            v = getattr(p, key)
            if v is not None and not math.isfinite(v):
                self.err(p.params[key], f"{key}: number out of range (write a finite value)")
            elif v is not None and v < 0 and key != "rotate":
                self.err(p.params[key], f"{key} must be >= 0 (a magnitude; the direction is the motion's)")
        if p.along is not None and not self.finite(p.along.values, p.along.loc, "along"):
            pass
        elif p.along is not None and (len(p.along.values) != 3 or not any(abs(v) > 0 for v in p.along.values)):
            self.err(p.along.loc, "along needs a non-zero direction [x, y, z]")
        if p.transition is not None:
            self.transition(p, state)

    def transition(self, p: ast.Primitive, state: dict[str, str]) -> None:
        t = p.transition
        ok = True
        for s in (t.pre, t.post):
            if s.text not in ast.SDOFS:
                self.err(s.loc, f"unknown sdof {s.text!r}{_hint(s.text, ast.SDOFS)} (one of {', '.join(ast.SDOFS)})",
                         len(s.text))
                ok = False
        comp = p.component.text if p.component is not None else None
        for c in (t.pre_component, t.post_component):
            if comp is not None and c.text != comp:
                self.err(c.loc, f"the transition names {c.text!r} but the {p.op} acts on {comp!r}", len(c.text))
                ok = False
                break
            elif comp is None:
                self.component(c)
        comp = comp or t.pre_component.text
        if not ok:
            state[comp] = t.post.text if t.post.text in ast.SDOFS else None  # do not cascade
            return
        if t.pre.text == t.post.text:
            self.err(t.pre.loc, f"transition {t.pre.text} -> {t.post.text} changes nothing", len(t.pre.text))
        if t.pre.text == "fix":
            self.err(t.pre.loc, f"{comp!r} is fix: no primitive can move it (free what holds it first)", 3)
        # The relation graph gives sdof_0(C) in the full assembly; once a neighbour in G_sdof
        # has been manipulated, C's sdof is re-derived by the planner (unknown here) until
        # a primitive of C itself states it.
        current = state[comp] if comp in state else self.ctx.sdof.get(comp)
        if current is not None and current != t.pre.text:
            source = "the relation graph says" if comp not in state else "after the previous primitive it is"
            self.err(t.pre.loc, f"transition {t.pre.text}({comp}) -> {t.post.text}({comp}) contradicts the relation "
                     f"graph: {source} {current}({comp})", len(t.pre.text))
        if comp not in state and p.along is not None and len(p.along.values) == 3:
            self.direction(p, comp)
        moved = [comp] + [m.text for m in p.members]
        for c in moved:
            state[c] = t.post.text
        for c in moved:
            for nb in self.ctx.neighbours.get(c, ()):
                if nb not in moved and state.get(nb) != "free":
                    state[nb] = None  # unknown until nb's own primitive states it

    def direction(self, p: ast.Primitive, comp: str) -> None:
        """The motion must lie in the disassembly space W_D of the relation graph (Eq. 1);
        a twist must turn about the component's rotation axis."""
        mean, half, axis = self.ctx.spaces.get(comp, (None, None, None))
        d = p.along.values
        n = math.sqrt(sum(v * v for v in d))
        if not n or not all(math.isfinite(v) for v in d):
            return
        d = [v / n for v in d]

        def angle(u) -> float:
            c = sum(a * b for a, b in zip(d, u)) / max(math.sqrt(sum(v * v for v in u)), 1e-300)
            return math.acos(max(-1.0, min(1.0, c)))

        shown = "[" + ", ".join(f"{v:.3g}" for v in p.along.values) + "]"
        if p.op == "twist":
            if axis is not None and min(angle(axis), math.pi - angle(axis)) > ANGLE_TOL:
                self.err(p.along.loc, f"twist axis {shown} is not the rotation axis {list(axis)} of {comp!r} in the "
                         "relation graph")
        elif mean is not None and half is not None and angle(mean) > half + ANGLE_TOL:
            self.err(p.along.loc, f"{p.op} direction {shown} leaves the disassembly space of {comp!r} (the relation "
                     f"graph allows {math.degrees(half):.3g} deg about {[round(v, 3) for v in mean]})")

    def run(self) -> None:
        self.header()
        self.declarations()
        self.statements(self.p.body, {}, 0)


def check_program(text: str, *, base_dir: str | Path = ".", load_files: bool = True) -> CheckResult:
    """Parse and validate program ``text``; header paths resolve against ``base_dir``.

    Parameters
    ----------
    text : str
        The program.
    base_dir : path
        The program file's folder (header paths are relative to it).
    load_files : bool
        Read the referenced artifacts (False checks only the program itself).

    Returns
    -------
    CheckResult
        ``.ok``, ``.issues`` (1-based positions, sorted), the AST and the loaded context.
    """
    parsed = parse_program(text)
    if parsed.issues:
        return CheckResult(None, parsed.issues, None, parsed.mode)
    checker = _Checker(parsed.program, Path(base_dir), load_files)
    checker.run()
    issues = sorted(checker.issues, key=lambda i: (i.line, i.col))
    return CheckResult(parsed.program, issues, checker.ctx, parsed.mode, checker.units)


def check_file(path: str | Path, *, load_files: bool = True) -> CheckResult:
    """:func:`check_program` on a file (a file that cannot be read is one issue at 1:1)."""
    p = Path(path)
    raw = p.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        return CheckResult(None, [Issue(line, col, f"not UTF-8 text (byte {exc.start}); is this a program file?")])
    return check_program(text, base_dir=p.resolve().parent, load_files=load_files)
