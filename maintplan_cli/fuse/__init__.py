"""fuse: binary Bayes fusion of CAD with detections; visibility and accessibility (paper §III.B).

Entry points: :func:`maintplan_cli.fuse.fusion.fuse_beliefs` (the stage's library call),
:func:`maintplan_cli.fuse.bayes.run_filter` (the vectorised filter alone),
:func:`maintplan_cli.fuse.simulate.simulate_detections` (the seeded detection simulator),
and the stage runners in :mod:`maintplan_cli.fuse.run`. The package itself imports
nothing, so its light request models load without the geometry stack.
"""
