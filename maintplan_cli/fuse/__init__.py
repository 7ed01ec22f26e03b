"""fuse: binary Bayes fusion of CAD with detections; visibility and accessibility (paper §III.B).

Entry points: :func:`fuse_beliefs` (the stage), :func:`run_filter` (the vectorised
filter alone), :func:`simulate_detections` (the seeded detection simulator).
"""

from maintplan_cli.fuse.bayes import FilterOptions, FilterResult, run_filter
from maintplan_cli.fuse.fusion import FuseOptions, FuseResult, fuse_beliefs

__all__ = ["FilterOptions", "FilterResult", "FuseOptions", "FuseResult", "fuse_beliefs", "run_filter"]
