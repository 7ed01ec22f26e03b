"""Canonical layout of a program: the compiler's output and ``compile-dsl --reformat``.

One statement per line, four spaces per block level, header items in a fixed order,
declarations grouped (tools, poses, paths) and every comment kept where the parser
attached it (:mod:`maintplan_cli.dsl.build`). ``format_program(parse(format_program(p)))``
equals ``format_program(p)``: the layout is a function of the tree only, and numbers are
written in Python's shortest round-trip form.
"""

from __future__ import annotations

import re

from maintplan_cli.dsl import ast
from maintplan_cli.dsl.generated.ManipulationProgramLexer import ManipulationProgramLexer

INDENT = "    "
_ID = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:[.-][A-Za-z0-9_]+)*\Z")
KEYWORDS = frozenset(n.strip("'") for n in ManipulationProgramLexer.literalNames if n.startswith("'") and n[1:2].isalpha())


def quote(text: str) -> str:
    """A STRING token for ``text``."""
    body = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    body = body.replace("\r", "")
    return f'"{body}"'


def name(n: ast.Name | str) -> str:
    """An identifier when it lexes as one and is not a keyword, else a quoted name."""
    text = n.text if isinstance(n, ast.Name) else n
    return text if _ID.match(text) and text not in KEYWORDS else quote(text)


def number(x: float) -> str:
    """Shortest text that reads back as the same float (``10`` for 10.0, never ``-0``)."""
    x = float(x)
    if x == 0:
        return "0"
    if x != x or x in (float("inf"), float("-inf")):  # only from literals like 1e999 (the checker rejects them)
        return "1e999" if x > 0 else "-1e999" if x < 0 else "0"
    text = repr(x)
    return text[:-2] if text.endswith(".0") else text


def vector(v: ast.Vector | list[float]) -> str:
    vals = v.values if isinstance(v, ast.Vector) else v
    return "[" + ", ".join(number(x) for x in vals) + "]"


def _trail(comments: list[str]) -> str:
    return (" " + " ".join(comments)) if comments else ""


class _Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def comments(self, comments: list[str], depth: int) -> None:
        for c in comments:
            self.lines.append(INDENT * depth + c)

    def line(self, text: str, depth: int, trailing: list[str] = ()) -> None:
        self.lines.append(INDENT * depth + text + _trail(list(trailing)))

    def blank(self) -> None:
        if self.lines and self.lines[-1] != "":
            self.lines.append("")


def primitive_text(p: ast.Primitive) -> str:
    """One primitive or move statement, without comments or indentation."""
    parts = [p.op]
    if p.component is not None:
        parts.append(name(p.component))
    if p.members:
        parts.append("carrying " + ", ".join(name(m) for m in p.members))
    if p.tool is not None:
        parts.append("with " + name(p.tool))
    for key, val in (("from", p.from_), ("to", p.to), ("via", p.via)):
        if val is not None:
            parts.append(f"{key} {name(val)}")
    if p.along is not None:
        parts.append("along " + vector(p.along))
    for key in ("force", "torque", "rotate"):
        val = getattr(p, key)
        if val is not None:
            parts.append(f"{key} {number(val)}")
    text = " ".join(parts)
    t = p.transition
    if t is not None:
        text += f" : {name(t.pre)}({name(t.pre_component)}) -> {name(t.post)}({name(t.post_component)})"
    return text + ";"


def _guard_head(g: ast.Guard) -> str:
    return f"if belief({name(g.component)}) {g.comparator} {number(g.threshold)} {{"


def _statements(w: _Writer, body: list, depth: int) -> None:
    for i, st in enumerate(body):
        if st.comments and i > 0:
            w.blank()
        w.comments(st.comments, depth)
        _statement(w, st, depth)


def _statement(w: _Writer, st, depth: int) -> None:
    if isinstance(st, ast.Primitive):
        w.line(primitive_text(st), depth, st.trailing)
    elif isinstance(st, ast.Abort):
        w.line(f"abort {quote(st.message)};", depth, st.trailing)
    elif isinstance(st, ast.Retry):
        w.line(f"retry {st.count} {{", depth, st.trailing)
        _statements(w, st.body, depth + 1)
        w.comments(st.end_comments, depth + 1)
        w.line("}", depth, st.end_trailing)
    else:
        _guard(w, st, depth, head=_guard_head(st), head_trailing=st.trailing)


def _guard(w: _Writer, g: ast.Guard, depth: int, head: str, head_trailing: list[str]) -> None:
    w.line(head, depth, head_trailing)
    _statements(w, g.then, depth + 1)
    w.comments(g.then_end_comments, depth + 1)
    if g.orelse is None:
        w.line("}", depth, g.then_end_trailing)
        return
    if g.else_if:
        inner = g.orelse[0]
        # comments between `}` and `else if` have no place on the `} else if` line: keep them in the block
        w.comments(g.else_comments + inner.comments, depth + 1)
        _guard(w, inner, depth, head="} else " + _guard_head(inner),
               head_trailing=g.then_end_trailing + g.else_trailing + inner.trailing)
        return
    w.comments(g.else_comments, depth + 1)
    w.line("} else {", depth, g.then_end_trailing + g.else_trailing)
    _statements(w, g.orelse, depth + 1)
    w.comments(g.else_end_comments, depth + 1)
    w.line("}", depth, g.else_end_trailing)


def _header_key(item: ast.HeaderItem) -> int:
    order = (*ast.HEADER_FILES, "robot", "target", "units")
    return order.index(item.key) if item.key in order else len(order)


def format_program(program: ast.Program) -> str:
    """The canonical text of ``program`` (ends with one newline)."""
    w = _Writer()
    h = program.header
    w.comments(h.comments, 0)
    w.line(f"program {name(h.name)};", 0, h.trailing)
    for item in sorted(h.items, key=_header_key):
        w.comments(item.comments, 0)
        if item.key == "units":
            text = "units " + ", ".join(name(v) for v in item.values) + ";"
        elif item.key == "target":
            text = f"target {name(item.values[0])};"
        else:
            text = f"{item.key} {quote(item.values[0].text)};"
        w.line(text, 0, item.trailing)
    for kind in (ast.ToolDecl, ast.PoseDecl, ast.PathDecl):
        group = [d for d in program.declarations if isinstance(d, kind)]
        if group:
            w.blank()
        for d in group:
            w.comments(d.comments, 0)
            w.line(_declaration(d), 0, d.trailing)
    if program.body:
        w.blank()
        _statements(w, program.body, 0)
    if program.end_comments:
        w.blank()
        w.comments(program.end_comments, 0)
    return "\n".join(w.lines) + "\n"


def _declaration(d) -> str:
    if isinstance(d, ast.ToolDecl):
        desc = f" {quote(d.description)}" if d.description is not None else ""
        return f"tool {name(d.name)}{desc};"
    if isinstance(d, ast.PoseDecl):
        text = f"pose {name(d.name)} = {vector(d.position)}"
        if d.quaternion is not None:
            text += f" quat {vector(d.quaternion)}"
        if d.frame is not None:
            text += f" in {d.frame.text}"
        return text + ";"
    return f"path {name(d.name)} = {quote(d.ref.text)};"
