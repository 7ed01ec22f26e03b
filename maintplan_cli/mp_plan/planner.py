"""The processor of the hybrid manipulation planner: the primitives that free C_da.

Symbolic disassembly logic (§III.A.1): the state of a component is its sdof; rule (4)
picks the primitive for it, rule (5) the tool, and after every primitive the relation
analysis is asked again (:mod:`maintplan_cli.mp_plan.query`), which is the transition
``sdof_{k+1}(C) <= MP_k[tau, sdof_k(C)]`` of Eq. (2)-(3).

Search
------
``free(X)`` applies X's rules until X is removed. When X is in a blocked state (``fix``)
the planner reads off the per-neighbour masks the minimal sets of neighbours whose
removal leaves X a direction, frees every member of one set recursively (in id order)
and tries again. Of the alternative sets it keeps the plan with the fewest primitives,
then the fewest tool changes, then the smallest ids, so plans are deterministic;
neighbours that block nothing are never touched. Branch and bound (every member costs
at least one primitive) and a memo of failures keep this fast on deep assemblies.

Beyond the paper's monotone linear plans: when no neighbour set can be cleared, a
connected group containing X whose joint disassembly space is not empty is removed as
one primitive; if X is C_da the planner then goes on inside the group.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from maintplan_cli.artifacts.assembly import Component
from maintplan_cli.errors import InputError, NoSolution
from maintplan_cli.mp_plan.blockers import blocked_directions, blocker_sets, group_query
from maintplan_cli.mp_plan.kb import KnowledgeBase
from maintplan_cli.mp_plan.query import Answer, RelationQuery, State

#: alternative neighbour sets tried per level of the recursion: every set at the top,
#: fewer deeper down, where alternatives rarely change the plan's size but multiply
#: its cost (one set per level keeps a 1,000-part tower linear).
OPTION_CAP = (8, 4, 2, 1)
#: sub-assemblies are tried for C_da and its direct blockers only: deeper down the
#: connected groups of a dense assembly are many and rarely the cheapest way out
GROUP_DEPTH = 1
#: neighbour sets tried at most per level (failures included) before giving up there
MAX_ATTEMPTS = 12


@dataclass
class Step:
    """One planned primitive, before poses and precedences are attached."""

    op: str
    component: str
    tool: str
    pre: str
    post: str
    effect: str
    thread: str | None
    answer: Answer  # relation analysis of the component just before the step
    removed_before: frozenset[str]  # components absent when it runs
    unscrewed_before: frozenset[str]
    members: list[str] | None = None  # a sub-assembly moved as one

    @property
    def id(self) -> str:
        return f"{self.op}:{self.component}"


@dataclass
class Branch:
    state: State
    steps: list[Step] = field(default_factory=list)

    def copy(self) -> Branch:
        return Branch(self.state.copy(), list(self.steps))


def tool_changes(steps: list[Step]) -> int:
    return sum(1 for a, b in zip(steps, steps[1:]) if a.tool != b.tool)


def _score(br: Branch) -> tuple:
    return (len(br.steps), tool_changes(br.steps), tuple(s.id for s in br.steps))


class Planner:
    """Plans the removal of ``target`` in the model behind ``query`` with ``kb``'s rules.

    Parameters
    ----------
    query : the re-query of the relation analysis
    kb : knowledge base (rules 4 and 5)
    target : C_da
    max_group : largest sub-assembly tried when no single part can move
    """

    def __init__(self, query: RelationQuery, kb: KnowledgeBase, target: str, *, max_group: int = 4,
                 anchors: frozenset[str] = frozenset()):
        if target not in query.comps:
            from maintplan_cli.errors import did_you_mean

            names = sorted(query.comps)
            known = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
            raise InputError(f"--target: unknown component {target!r}{did_you_mean(target, names)} "
                             f"(the assembly has {known})")
        self.q = query
        self.kb = kb
        self.target = target
        self.max_group = max_group
        self.anchors = frozenset(anchors)  # ids held fixed beyond the KB's anchors (--base, inferred)
        self._failed: set[tuple] = set()
        self.reasons: dict[str, str] = {}
        self.isolated: list[str] | None = None  # the sub-assembly C_da was taken out with

    # ------------------------------------------------------------------ entry
    def plan(self) -> list[Step]:
        br = self._free(self.target, Branch(State()), (), 0)
        if br is None:
            raise NoSolution(self.reasons.get(self.target) or f"{self.target} cannot be freed")
        if any(st.members for st in br.steps):
            return br.steps
        return self._prune(br.steps)

    # ------------------------------------------------------------------ irredundancy
    def _replay(self, steps: list[Step], drop: set[str]) -> list[Step] | None:
        """The plan without ``drop``'s primitives, each applied as soon as its rule fires
        (in plan order among those ready); None when some primitive never becomes possible.
        Removal only frees, so the greedy order loses nothing."""
        st = State()
        todo = [s for s in steps if s.component not in drop]
        out: list[Step] = []
        waiting: dict[int, tuple] = {}  # id(step) -> state key it was not ready in
        q = self.q
        while todo:
            for i, s in enumerate(todo):
                key = q.state_key(s.component, st)
                if waiting.get(id(s)) == key:
                    continue  # nothing around it changed since: still not ready
                ans = q.query(s.component, st)
                t = self.kb.transition(q.comps[s.component], ans.sdof)
                if t is None or t.op != s.op or t.effect != s.effect:
                    waiting[id(s)] = key
                    continue
                new = Step(s.op, s.component, s.tool, ans.sdof, "free", s.effect, s.thread, ans,
                           frozenset(st.removed), frozenset(st.unscrewed))
                if s.effect == "remove":
                    st.removed.add(s.component)
                else:
                    st.unscrewed.add(s.component)
                    new.post = self.q.query(s.component, st).sdof
                out.append(new)
                del todo[i]
                break
            else:
                return None
        return out

    def _prune(self, steps: list[Step]) -> list[Step]:
        """Drop every removed part the target does not need (latest first), so that no
        component that does not block C_da, directly or through others, is touched."""
        drop: set[str] = set()
        best = steps
        order = list(dict.fromkeys(s.component for s in reversed(steps) if s.component != self.target))
        for c in order:
            trial = self._replay(steps, drop | {c})
            if trial is not None:
                drop.add(c)
                best = trial
        return best

    # ------------------------------------------------------------------ helpers
    def _anchor(self, cid: str) -> bool:
        return cid != self.target and (cid in self.anchors or self.kb.is_anchor(self.q.comps[cid]))

    def _thread(self, comp: Component) -> str | None:
        th = comp.attributes.get("thread")
        if th is not None:
            return str(th)
        for s in self.q.sides[comp.id]:
            for f in s.features:
                if f.ssr == "screwed" and f.thread:
                    return f.thread
        return None

    def _apply(self, x: str, br: Branch, ans: Answer) -> bool:
        """Rule (4) + (5) and the transition; False when x's sdof has no rule."""
        comp = self.q.comps[x]
        t = self.kb.transition(comp, ans.sdof)
        if t is None:
            return False
        thread = self._thread(comp) if (t.op == "twist" or "thread" in comp.attributes) else None
        tool = self.kb.tool(comp, t.op, thread)
        if tool is None:
            raise InputError(
                f"{self.kb.source}: no tool rule for {t.op} on {x} (type {comp.type}, sdof {ans.sdof}); "
                f"add a tool_rules entry with op: {t.op}"
            )
        st = br.state
        step = Step(t.op, x, tool, ans.sdof, t.post, t.effect, thread, ans,
                    frozenset(st.removed), frozenset(st.unscrewed))
        if t.effect == "remove":
            st.removed.add(x)
            step.post = "free"
        else:  # unscrew: the pre-processor query gives the new state
            st.unscrewed.add(x)
            step.post = self.q.query(x, st).sdof
        br.steps.append(step)
        return True

    # ------------------------------------------------------------------ free(X)
    def _free(self, x: str, br: Branch, stack: tuple[str, ...], depth: int) -> Branch | None:
        if x in br.state.removed:
            return br
        key = (x, frozenset(br.state.removed), frozenset(br.state.unscrewed), stack)
        if key in self._failed:
            return None
        br = br.copy()
        seen: set[tuple] = set()
        while x not in br.state.removed:
            ans = self.q.query(x, br.state)
            sig = (ans.sdof, x in br.state.unscrewed, tuple(ans.active))
            if sig in seen:
                raise InputError(
                    f"{self.kb.source}: rules loop: {x} returns to {ans.sdof} after "
                    f"{br.steps[-1].op if br.steps else 'a primitive'} (change the transition for {ans.sdof})"
                )
            seen.add(sig)
            if self._apply(x, br, ans):
                continue
            if not self.kb.is_blocked_state(ans.sdof):
                comp = self.q.comps[x]
                raise InputError(
                    f"{self.kb.source}: no rule for {x} (type {comp.type}) in state {ans.sdof}: "
                    f"add a transition with sdof: {ans.sdof} (or list it under blocked)"
                )
            nxt = self._clear_blockers(x, br, stack, depth)
            if nxt is None and depth <= GROUP_DEPTH:
                nxt = self._remove_group(x, br, stack)
            if nxt is None:
                self._failed.add(key)
                return None
            br = nxt
        return br

    def _clear_blockers(self, x: str, br: Branch, stack: tuple[str, ...], depth: int) -> Branch | None:
        """Remove one minimal set of neighbours that frees a direction of x (best of a few)."""
        sets = blocker_sets(self.q, x, br.state)
        usable, refused = [], []
        for s in sets:
            bad = sorted(y for y in s if self._anchor(y) or y in stack)
            (refused if bad else usable).append((s, bad))
        cap = OPTION_CAP[min(depth, len(OPTION_CAP) - 1)]
        best: Branch | None = None
        best_score = None
        failed_on: list[str] = []
        found = 0
        for s, _ in usable[:MAX_ATTEMPTS]:
            if found >= cap:
                break
            if best_score is not None and len(br.steps) + len(s) + 1 > best_score[0]:
                continue  # every member costs at least one primitive, x one more
            cand: Branch | None = br
            for y in sorted(s):
                cand = self._free(y, cand, stack + (x,), depth + 1)
                if cand is None:
                    failed_on.append(y)
                    break
            if cand is None:
                continue
            found += 1
            sc = _score(cand)
            if best_score is None or sc < best_score:
                best, best_score = cand, sc
        if best is None:
            self.reasons[x] = self._explain(x, br.state, refused, failed_on)
        return best

    # ------------------------------------------------------------------ sub-assemblies
    def _groups(self, x: str, state: State):
        """Connected groups containing x (present, non-anchor parts), by size then ids."""
        frontier = [frozenset([x])]
        seen = set(frontier)
        for _size in range(2, self.max_group + 1):
            grown = []
            for g in frontier:
                for m in sorted(g):
                    for y in self.q.neighbours[m]:
                        if y in g or y in state.removed or self._anchor(y):
                            continue
                        h = g | {y}
                        if h not in seen:
                            seen.add(h)
                            grown.append(h)
            grown.sort(key=lambda g: sorted(g))
            yield from grown
            frontier = grown

    def _remove_group(self, x: str, br: Branch, stack: tuple[str, ...]) -> Branch | None:
        """Remove a movable connected group containing x as one primitive.

        A group that holds C_da is only taken out from C_da's own level (not while
        C_da waits for a blocker), so the plan goes on inside it from C_da."""
        for g in self._groups(x, br.state):
            if self.target in g and x != self.target:
                continue
            members = sorted(g)
            ans = group_query(self.q, members, br.state)
            name = "+".join(members)
            pseudo = Component(id=name, type="subassembly")
            if not ans.active:  # nothing outside holds it: taking it out changes nothing
                continue
            t = self.kb.transition(pseudo, ans.sdof)
            if t is None or t.effect != "remove":
                continue
            tool = self.kb.tool(pseudo, t.op, None)
            if tool is None:
                continue
            nb = br.copy()
            st = nb.state
            nb.steps.append(Step(t.op, name, tool, ans.sdof, "free", "remove", None, ans,
                                 frozenset(st.removed), frozenset(st.unscrewed), members=members))
            if x != self.target:
                st.removed |= g
                return nb
            # C_da came out inside the group: go on with the group alone
            self.isolated = members
            st.removed |= {c for c in self.q.comps if c not in g}
            return nb
        return None

    # ------------------------------------------------------------------ explanations
    def _explain(self, x: str, state: State, refused, failed_on: list[str]) -> str:
        ans = self.q.query(x, state)
        parts = [f"{p} ({blocked_directions(self.q, x, p, state)})" for p in ans.active]
        state = "fixed" if ans.sdof == "fix" else ans.sdof
        text = f"{x} is {state}: " + (" and ".join(parts) if parts else "nothing holds it") + " leave no direction"
        if failed_on:
            y = failed_on[0]
            why = self.reasons.get(y, "")
            text += f"; freeing it needs {y} removed first, which cannot be done" + (f" ({why})" if why else "")
        elif refused:
            s, bad = refused[0]
            kinds = ", ".join(f"{b} ({self._why_fixed(b) if self._anchor(b) else 'waits for ' + x})" for b in bad)
            text += f"; the only ways out need {kinds} to move"
        return text

    def _why_fixed(self, cid: str) -> str:
        if self.kb.is_anchor(self.q.comps[cid]):
            return "anchor type " + self.q.comps[cid].type
        return "anchor: the base (--base or the largest part)"
