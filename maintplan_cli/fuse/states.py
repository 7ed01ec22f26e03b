"""Disassembly states of a primitive set and the extra precedences that free blocked primitives.

A primitive runs in "the actual disassembly state" (paper Fig. 4-5): in disassembly
mode every component removed by a primitive it requires (transitively) is gone; in
reassembly mode only the components placed by the primitives it requires are there
(besides those the plan never moves). A primitive *removes* (or *places*) its
component, and the members of its sub-assembly, when its post sdof is ``free``
(reassembly: when its pre sdof is ``free``).

If a component ``b`` hides or blocks primitive ``p`` and the plan moves ``b`` by a
primitive ``r``, ordering ``r`` before ``p`` (disassembly) or ``p`` before ``r``
(reassembly) frees ``p``, unless that ordering would close a cycle.
"""

from __future__ import annotations

from maintplan_cli.artifacts.mpset import MPSetData, Primitive


class PlanStates:
    """Requires-closure and removed components of every primitive, with extra edges added on the way."""

    def __init__(self, mpset: MPSetData):
        self.mode = mpset.mode
        self.prims: dict[str, Primitive] = {p.id: p for p in mpset.primitives}
        self.order = [p.id for p in mpset.primitives]
        self.edges: dict[str, set[str]] = {p.id: {r for r in p.requires if r in self.prims} for p in mpset.primitives}
        self.mover: dict[str, str] = {}  # component -> primitive that removes (or places) it
        for p in mpset.primitives:
            moves = p.post == "free" if self.mode == "disassemble" else p.pre == "free"
            if moves:
                for c in [p.component, *(p.members or [])]:
                    self.mover.setdefault(c, p.id)
        self._closure: dict[str, frozenset[str]] = {}

    def closure(self, pid: str) -> frozenset[str]:
        """Every primitive that must run before ``pid`` (transitively, extra edges included)."""
        if pid not in self._closure:
            seen: set[str] = set()
            stack = list(self.edges[pid])
            while stack:
                q = stack.pop()
                if q not in seen:
                    seen.add(q)
                    stack.extend(self.edges[q])
            self._closure[pid] = frozenset(seen)
        return self._closure[pid]

    def moved_before(self, pid: str) -> set[str]:
        """Components moved (removed, or placed in reassembly) by the primitives before ``pid``."""
        done = self.closure(pid)
        return {c for c, r in self.mover.items() if r in done}

    def present(self, pid: str, components: set[str], absent: set[str]) -> set[str]:
        """Components in the assembly when ``pid`` runs, without ``absent`` ones and its own part."""
        p = self.prims[pid]
        own = {p.component, *(p.members or [])}
        moved = self.moved_before(pid)
        if self.mode == "disassemble":
            there = components - moved
        else:
            there = (components - set(self.mover)) | moved
        return there - absent - own

    def fix_for(self, pid: str, blocker: str) -> tuple[str, str] | None:
        """The extra edge (before, after) that takes ``blocker`` out of ``pid``'s state, or None."""
        r = self.mover.get(blocker)
        if r is None or r == pid:
            return None
        before, after = (r, pid) if self.mode == "disassemble" else (pid, r)
        if after in self.closure(before) or before == after:
            return None  # would close a cycle
        return before, after

    def add_edge(self, before: str, after: str) -> None:
        """``before`` must run before ``after``: an extra precedence."""
        self.edges[after].add(before)
        self._closure.clear()
