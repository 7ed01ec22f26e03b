"""Adaptive space division (paper §III.D.1, Algorithm 2) and the stepsize lookup.

Public API (used by pathplan)::

    from maintplan_cli.asd.division import divide_octree, divide_grid
    from maintplan_cli.asd.lookup import ASDResult
    res = divide_octree(occupied, origin, resolution, s_max=0.16, rho_limit=0.05, max_depth=3)
    res = ASDResult.load("map.asd.json")      # from an asdmap artifact
    res.step_at(points)                       # (n,) stepsize, m; beyond the map the nearest voxel's
    res.step_grid(), res.step_variant("min")   # the per-voxel field planners read (--step modes)
    res.leaf_at(points), res.leaves, res.s_min, res.s_max, res.rho_global

The stage runner is :func:`maintplan_cli.asd.run.run_asd`. The package itself imports nothing.
"""
