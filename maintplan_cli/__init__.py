"""maintplan: task and path planning for robot maintenance (Friedrich et al.)."""

__version__ = "0.1.0"
TOOL_NAME = "maintplan"
