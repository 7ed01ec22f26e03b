"""maintplan: task and path planning for robot maintenance (Friedrich et al.)."""

from maintplan_cli.jit import configure_cache as _configure_cache

__version__ = "0.1.0"
TOOL_NAME = "maintplan"

_configure_cache()  # before any module imports numba: see maintplan_cli.jit
