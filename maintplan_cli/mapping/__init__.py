"""Probabilistic voxel maps (paper §III.D.1): grid, sensor model, CAD voxelisation, ray-cast fusion, formats.

Public API (used by asd and pathplan)::

    from maintplan_cli.mapping.grid import VoxelGrid, Sensor
    g = VoxelGrid.load("map.json")                        # a maintplan.voxelmap artifact
    g = VoxelGrid.from_npy("grid.npy", origin, resolution)  # 0 free, else occupied; all known
    g.occupied(unknown="occupied")                        # (nx, ny, nz) bool
    g.origin, g.resolution, g.shape, g.log_odds, g.known, g.index_of(points), g.centers(idx)
"""
