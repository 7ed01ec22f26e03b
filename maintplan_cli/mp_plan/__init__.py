"""mp-plan: the hybrid manipulation planner's processor (paper §III.A.1, Eq. 2-5, Table I).

Entry points
------------
* :func:`maintplan_cli.mp_plan.build.plan_primitives` ``(relgraph, target, kb=None, *,
  meshes=None, reassemble=False) -> MPSetData``: the primitives that free ``target``.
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
kb (rules 4-5, tables, loop check), query (the re-query of the relation analysis), blockers
(minimal blocker sets, sub-assembly spaces, explanations),
rewrite (effects of pull/twist on the model), planner (search, sub-assemblies,
explanations), poses (directions, distances, fcl sweep), build (precedences,
reassembly, the MPSetData).
"""
