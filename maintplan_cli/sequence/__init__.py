"""Task sequencing (paper §III.C, Eq. 8): the fastest precedence-respecting order of primitives.

Modules (one per algorithm; numba kernels in ``kernels_*``):

* ``problem``  canonical SOP instance (start node 0, end node n-1, precedences, big-M arcs)
* ``tsplib``   TSPLIB ``.sop`` / ``.atsp`` reader (drops SOP's repeated DIMENSION token)
* ``costs``    travel time from approach poses or a ``maintplan.costmatrix`` + tool changes
* ``local_search``  nearest neighbour and the iterated SOP-3-exchange local search
* ``astar``    the paper's Dijkstra / A*-NN / A*-MST over (visited set, last node) states
* ``dp``       bounded bitmask DP over precedence-feasible states (exact, 20-30 nodes)
* ``bounds``   assignment relaxation and its duals (additive bounding)
* ``solve``    ``solve_sequence(problem, solver, rng=...)`` and the ``auto`` strategy
* ``order``    stage entry points ``order_primitives`` and ``order_tsplib``
"""
