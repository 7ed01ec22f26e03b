"""relgraph: the relation graph G_sdof (paper §III.A.1, Algorithm 1, Eq. 1, Table I).

Public entry points (pure library functions, no IO or printing):

* ``relgraph.sda.build_relation_graph(assembly, *, n_samples=10000, rng, tol)`` -> ``RelGraphData``
* ``relgraph.sda.analyze_components(assembly, directions, ids=None, *, n_samples=None, tol)``
  -> ``{id: ComponentDoF}``: the re-query over a stored direction set
  (``relgraph.sda.directions_of(relgraph_data)`` gives a ready ``DirectionIndex``)
* ``relgraph.subspace.get_sub_space`` / ``halfspaces_mask`` / ``axis_mask``: the cells of Eq. (1)
* ``relgraph.classify.dimension`` / ``classify``: sdof from the dimension of the allowed set
* ``relgraph.contacts.extract_assembly(meshes, ...)`` -> ``AssemblyData`` from part meshes
* ``relgraph.verify.verify_relation_graph(data, meshes)``: the python-fcl sweep
* ``relgraph.generator.generate_assembly(n_components, rng)`` (and ``_meshes``): seeded stacks
* ``relgraph.plots.plot_spaces(data, out_dir)``: one PNG per component

Feature convention: a connection's features are written for component ``a``; the axis
or normal ``e`` points away from ``b`` (a direction ``a`` may leave in); ``b`` uses ``-e``.
"""
