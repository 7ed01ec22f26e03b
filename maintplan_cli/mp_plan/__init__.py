"""mp-plan: the hybrid manipulation planner's processor (paper §III.A.1, Eq. 2-5, Table I).

Entry points
------------
* :func:`maintplan_cli.mp_plan.build.plan_primitives` ``(relgraph, target, kb=None, *,
  meshes=None, reassemble=False, base=None, query=None) -> MPSetData``: the primitives
  that free ``target``. ``base`` holds one more component fixed (``--base``); without it a
  mesh-derived model with no KB anchor gets its largest part as base (``anchor.py``).
  ``data.anchors`` lists every component held fixed. ``query``: a
  ``query.RelationQuery`` of the same relation graph to reuse when planning several
  targets (its caches depend on the model only).
* :func:`maintplan_cli.mp_plan.kb.load_kb` ``(path=None) -> KnowledgeBase``: a
  ``maintplan.kb`` file (default: ``default_kb.yaml`` next to this file).

Knowledge base, for the other stages
------------------------------------
``KnowledgeBase.spec(tool) -> ToolSpec | None``: ``family``, ``force`` (N), ``torque``
(N m), ``envelope.radius``/``envelope.length`` (m; the cylinder behind the tool centre
point along the approach axis, for fuse's accessibility check), ``opening`` (m).
``KnowledgeBase.change_time(a, b) -> float``: tool changeover a -> b in s (0 for the same
tool; ``pairs`` first, symmetric unless both ways are listed; else ``same_family`` or
``default``). ``KnowledgeBase.data.motion``: ``margin``, ``fcl_shrink`` (m) and the
direction preferences. An mpset carries the same for the tools it uses:
``data.tools`` (name -> ToolSpec) and ``data.tool_change`` (from -> to -> s), so sequence
and fuse can work from the mpset alone.

Modules
-------
kb (rules 4-5, tables, loop check), cells (each component's getSubSpace cells compiled
once, as int bitsets over its candidate rays), rank (Eq. 1's rank and the sdof rule on
plain floats), query (the re-query of the relation analysis: bitset ANDs keyed by the
component's removed neighbours), anchor (the base), blockers
(minimal blocker sets, sub-assembly spaces, explanations),
rewrite (effects of pull/twist on the model), planner (search, sub-assemblies,
explanations), poses (directions, distances, fcl sweep), build (precedences,
reassembly, the MPSetData).
"""
