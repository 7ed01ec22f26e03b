"""Knowledge base loading and the rule engine of Eq. (4)-(5).

``load_kb(path)`` reads a ``maintplan.kb`` file (or the packaged default), checks that
its transitions cannot loop, and returns a :class:`KnowledgeBase` that answers

* rule (4) ``sdof_k(C) => MP``: :meth:`KnowledgeBase.transition`,
* rule (5) ``C and MP => tau``: :meth:`KnowledgeBase.tool`,
* the symbolic effort of a primitive: :meth:`KnowledgeBase.effort`,
* tool specs and changeover times for fuse and sequence: :meth:`spec`, :meth:`change_time`.
"""

from __future__ import annotations

from fnmatch import fnmatchcase
from functools import lru_cache
from pathlib import Path

from maintplan_cli.artifacts.assembly import Component
from maintplan_cli.artifacts.kb import KB, KBData, ThreadSpec, ToolSpec, Transition
from maintplan_cli.errors import InputError

DEFAULT_KB_PATH = Path(__file__).with_name("default_kb.yaml")


class KnowledgeBase:
    """Rules and tables of one ``maintplan.kb`` (read-only; cheap lookups, cached)."""

    def __init__(self, data: KBData, source: str = "<kb>"):
        self.data = data
        self.source = source
        self._generic = {t.sdof: t for t in data.transitions if t.when_type is None}
        self._typed = [t for t in data.transitions if t.when_type is not None]
        self._tool_cache: dict[tuple, str | None] = {}
        self._transition_cache: dict[tuple[str, str], Transition | None] = {}
        check_no_loops(data, source)

    # ------------------------------------------------------------------ rule (4)
    def transition(self, comp: Component, sdof: str) -> Transition | None:
        """Rule (4): the primitive for ``comp`` in state ``sdof`` (None if the KB has none)."""
        key = (comp.type, sdof)
        try:
            return self._transition_cache[key]
        except KeyError:
            pass
        found = self._generic.get(sdof)
        for t in self._typed:
            if t.sdof == sdof and comp.type in (t.when_type or ()):
                found = t
                break
        self._transition_cache[key] = found
        return found

    def is_blocked_state(self, sdof: str) -> bool:
        """True for sdofs without a primitive by design (``blocked``) and ``free``."""
        return sdof in self.data.blocked

    def is_anchor(self, comp: Component) -> bool:
        a = self.data.anchors
        return comp.type in a.types or comp.id in a.ids

    # ------------------------------------------------------------------ rule (5)
    def tool(self, comp: Component, op: str, thread: str | None = None) -> str | None:
        """Rule (5) ``C and MP => tau``: the first matching tool rule, template filled in."""
        attrs = dict(comp.attributes)
        if thread is not None and "thread" not in attrs:
            attrs["thread"] = thread
        key = (comp.id, comp.type, tuple(sorted((k, str(v)) for k, v in attrs.items())), op)
        if key in self._tool_cache:
            return self._tool_cache[key]
        found = None
        for rule in self.data.tool_rules:
            if rule.op != op:
                continue
            if rule.type is not None and comp.type not in rule.type:
                continue
            if rule.id is not None and not fnmatchcase(comp.id, rule.id):
                continue
            if not all(_attr_matches(attrs, k, v) for k, v in rule.attributes.items()):
                continue
            try:
                found = rule.tool.format(**{k: str(v) for k, v in attrs.items()})
            except (KeyError, IndexError, ValueError):
                continue  # the template names an attribute this component lacks
            break
        self._tool_cache[key] = found
        return found

    # ------------------------------------------------------------------ tables
    def spec(self, tool: str) -> ToolSpec | None:
        """Tool spec by exact name, else the first glob key that matches (file order)."""
        tools = self.data.tools
        if tool in tools:
            return tools[tool]
        for name, spec in tools.items():
            if any(c in name for c in "*?[") and fnmatchcase(tool, name):
                return spec
        return None

    def thread(self, name: str | None) -> ThreadSpec | None:
        return None if name is None else self.data.threads.get(name)

    def effort(self, op: str, tool: str, thread: str | None) -> tuple[float | None, float | None]:
        """Symbolic (force N, torque N m) of a primitive: twist torque from the thread, else the tool."""
        spec = self.spec(tool)
        force = spec.force if spec is not None else None
        torque = None
        if op == "twist":
            th = self.thread(thread)
            torque = th.torque if th is not None else (spec.torque if spec is not None else None)
        return force, torque

    def change_time(self, a: str, b: str) -> float:
        """Tool changeover time a -> b, s (0 for the same tool)."""
        if a == b:
            return 0.0
        tc = self.data.tool_change
        back = None
        for p in tc.pairs:
            if p.a == a and p.b == b:
                return p.time
            if p.a == b and p.b == a:
                back = p.time
        if back is not None:
            return back
        sa, sb = self.spec(a), self.spec(b)
        if sa is not None and sb is not None and sa.family == sb.family:
            return tc.same_family
        return tc.default


def _attr_matches(attrs: dict, key: str, want) -> bool:
    if key not in attrs:
        return False
    return want == "*" or str(attrs[key]) == str(want)


def check_no_loops(data: KBData, source: str) -> None:
    """Raise InputError when the transitions can cycle (Eq. 2 applied forever).

    Notes
    -----
    The transitions form a graph ``sdof -> post``. A primitive with ``effect: none``
    whose post equals its pre changes nothing and would be applied forever; a cycle
    ``rot -> fits -> rot`` undoes itself. Both are found by a depth-first search.
    """
    edges: dict[str, set[str]] = {}
    for i, t in enumerate(data.transitions):
        if t.post == t.sdof and t.effect != "remove":
            raise InputError(
                f"{source}: data.transitions[{i}]: rules loop: {t.sdof} -{t.op}-> {t.post} "
                "leaves the state unchanged (give a different post)"
            )
        if t.effect != "remove":
            edges.setdefault(t.sdof, set()).add(t.post)
    color: dict[str, int] = {}
    path: list[str] = []

    def visit(s: str) -> None:
        color[s] = 1
        path.append(s)
        for nxt in sorted(edges.get(s, ())):
            if color.get(nxt) == 1:
                cyc = path[path.index(nxt):] + [nxt]
                raise InputError(
                    f"{source}: data.transitions: rules loop: {' -> '.join(cyc)} (remove or change one of these rules)"
                )
            if color.get(nxt) is None:
                visit(nxt)
        path.pop()
        color[s] = 2

    for s in sorted(edges):
        if color.get(s) is None:
            visit(s)


@lru_cache(maxsize=1)
def _default() -> KnowledgeBase:
    from maintplan_cli.artifacts.io import read_artifact

    return KnowledgeBase(read_artifact(DEFAULT_KB_PATH, KB).data, source=str(DEFAULT_KB_PATH.name))


def load_kb(path: str | Path | None = None) -> KnowledgeBase:
    """Read a knowledge base file (``None``: the packaged default, read once)."""
    if path is None:
        return _default()
    from maintplan_cli.artifacts.io import display, read_artifact

    return KnowledgeBase(read_artifact(path, KB).data, source=display(path))
