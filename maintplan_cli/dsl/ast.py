"""The syntax tree of a manipulation program (paper §IV), independent of ANTLR.

The parser (:mod:`maintplan_cli.dsl.parse`) turns ANTLR's parse tree into these plain
dataclasses; the checker, formatter, compiler and interpreter work only on them.
Every node remembers the 1-based line and column of the token that names it, so a
message can point at it, and the comments written around it, so ``--reformat`` keeps
them. Values are in the program's declared units; :mod:`maintplan_cli.dsl.units`
converts them to SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: the four manipulation primitives of the paper, rule (3)
OPS = ("twist", "pull", "put", "move")
#: the symbolic degrees of freedom sdof of the relation graph
SDOFS = ("fix", "lin", "rot", "fits", "agpp", "free")
#: canonical order of the header items (formatter)
HEADER_FILES = ("assembly", "relgraph", "mpset", "beliefs", "paths", "scene")
COMPARATORS = (">=", ">", "<=", "<")


@dataclass(frozen=True)
class Loc:
    """1-based line and column of a token (columns count code points)."""

    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.line}:{self.col}"


NOWHERE = Loc(1, 1)


@dataclass(frozen=True)
class Name:
    """An identifier or a quoted name with the place it was written."""

    text: str
    loc: Loc = NOWHERE


@dataclass
class Node:
    loc: Loc = NOWHERE
    comments: list[str] = field(default_factory=list)  # full-line comments written before the node
    trailing: list[str] = field(default_factory=list)  # comments on the node's last line


@dataclass
class HeaderItem(Node):
    """``assembly "a.json";``, ``robot "ur5";``, ``target valve;`` or ``units m, N;``."""

    key: str = ""
    values: list[Name] = field(default_factory=list)


@dataclass
class Header(Node):
    name: Name = Name("program")
    items: list[HeaderItem] = field(default_factory=list)

    def get(self, key: str) -> HeaderItem | None:
        for item in self.items:
            if item.key == key:
                return item
        return None

    def value(self, key: str) -> str | None:
        item = self.get(key)
        return item.values[0].text if item and item.values else None


@dataclass
class ToolDecl(Node):
    name: Name = Name("")
    description: str | None = None


@dataclass
class Vector:
    values: list[float]
    loc: Loc = NOWHERE


@dataclass
class PoseDecl(Node):
    """``pose p = [x, y, z] quat [x, y, z, w] in assembly;`` (position in length units)."""

    name: Name = Name("")
    position: Vector = field(default_factory=lambda: Vector([0.0, 0.0, 0.0]))
    quaternion: Vector | None = None
    frame: Name | None = None


@dataclass
class PathDecl(Node):
    """``path leg_1 = "leg:start->twist:screw_1";`` names a path of the paths artifact."""

    name: Name = Name("")
    ref: Name = Name("")


@dataclass
class Transition:
    """``pre(C) -> post(C)``: the sdof change of Eq. (2)."""

    pre: Name
    pre_component: Name
    post: Name
    post_component: Name


@dataclass
class Primitive(Node):
    """One manipulation primitive MP_k[tau_j, sdof_k(C_i)] (rule 3) or a plain move."""

    op: str = "move"
    component: Name | None = None
    members: list[Name] = field(default_factory=list)
    tool: Name | None = None
    from_: Name | None = None
    to: Name | None = None
    via: Name | None = None
    along: Vector | None = None
    force: float | None = None
    torque: float | None = None
    rotate: float | None = None
    params: dict[str, Loc] = field(default_factory=dict)  # where each parameter was written
    transition: Transition | None = None

    @property
    def primitive_id(self) -> str | None:
        """``op:component`` as in the mpset, or None for a plain move."""
        return f"{self.op}:{self.component.text}" if self.component else None


@dataclass
class Abort(Node):
    message: str = ""


@dataclass
class Retry(Node):
    count: int = 1
    count_loc: Loc = NOWHERE
    body: list[Statement] = field(default_factory=list)
    end_comments: list[str] = field(default_factory=list)
    end_trailing: list[str] = field(default_factory=list)


@dataclass
class Guard(Node):
    """``if belief(C) >= p { ... } else { ... }`` on the fused belief bel(C) (Eq. 6)."""

    component: Name = Name("")
    comparator: str = ">="
    threshold: float = 0.0
    threshold_loc: Loc = NOWHERE
    then: list[Statement] = field(default_factory=list)
    then_end_comments: list[str] = field(default_factory=list)
    orelse: list[Statement] | None = None
    else_comments: list[str] = field(default_factory=list)
    else_trailing: list[str] = field(default_factory=list)
    else_end_comments: list[str] = field(default_factory=list)
    else_end_trailing: list[str] = field(default_factory=list)
    then_end_trailing: list[str] = field(default_factory=list)
    else_if: bool = False  # the else branch is one guard written `else if ...`


Statement = Primitive | Guard | Retry | Abort


@dataclass
class Program(Node):
    header: Header = field(default_factory=Header)
    declarations: list[ToolDecl | PoseDecl | PathDecl] = field(default_factory=list)
    body: list[Statement] = field(default_factory=list)
    end_comments: list[str] = field(default_factory=list)

    def tools(self) -> dict[str, ToolDecl]:
        return {d.name.text: d for d in self.declarations if isinstance(d, ToolDecl)}

    def poses(self) -> dict[str, PoseDecl]:
        return {d.name.text: d for d in self.declarations if isinstance(d, PoseDecl)}

    def path_refs(self) -> dict[str, PathDecl]:
        return {d.name.text: d for d in self.declarations if isinstance(d, PathDecl)}


def walk(statements: list[Statement]):
    """Every statement in textual order, nested blocks included."""
    for st in statements:
        yield st
        if isinstance(st, Guard):
            yield from walk(st.then)
            if st.orelse is not None:
                yield from walk(st.orelse)
        elif isinstance(st, Retry):
            yield from walk(st.body)
