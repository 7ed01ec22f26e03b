"""maintplan: task and path planning for robot maintenance (Friedrich et al.)."""

from maintplan_cli.jit import install_import_hook as _install_import_hook

__version__ = "0.1.0"
TOOL_NAME = "maintplan"

_install_import_hook()  # numba's cache directory, set when numba is first imported: see maintplan_cli.jit
