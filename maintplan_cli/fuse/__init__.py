"""fuse: binary Bayes fusion of CAD with detections; visibility and accessibility (paper §III.B).

Entry points: :func:`fuse_beliefs` (the stage), :func:`run_filter` (the vectorised
filter alone), :func:`simulate_detections` (the seeded detection simulator).
"""

from maintplan_cli.fuse.bayes import FilterOptions, FilterResult, run_filter
from maintplan_cli.fuse.fusion import FuseOptions, FuseResult, fuse_beliefs
from maintplan_cli.fuse.simulate import SimOptions, simulate_detections

__all__ = [
    "FilterOptions", "FilterResult", "FuseOptions", "FuseResult", "SimOptions",
    "fuse_beliefs", "run_filter", "simulate_detections",
]
