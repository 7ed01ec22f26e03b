"""Reachability of an approach pose by the robot: inverse kinematics, behind one function.

The tool centre point must reach the approach point (world frame) with the tool axis
pointing into the part, i.e. the TCP z axis along ``-direction``; the roll about that
axis is free, so four rolls are tried. Kinematics come from the pathplan stage
(``maintplan_cli.robots.load.load_robot``: DH tables, URDF, built-in UR5/Panda).
A point robot (``sphere:R``) reaches every point of the scene's workspace box.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import InputError

#: roll angles (rad) tried about the tool axis: the primitive does not fix the roll.
ROLLS = (0.0, np.pi / 2, np.pi, 3 * np.pi / 2)


def approach_frame(position, direction, roll: float = 0.0) -> np.ndarray:
    """(4, 4) TCP pose at ``position`` whose z axis points along ``-direction`` (into the part)."""
    from maintplan_cli.fuse.accessibility import frame_along

    R = frame_along(-np.asarray(direction, dtype=float))
    c, s = np.cos(roll), np.sin(roll)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    T = np.eye(4)
    T[:3, :3] = R @ Rz
    T[:3, 3] = position
    return T


@dataclass
class Reach:
    """Callable reachability check; ``describe`` says which model was used (recorded in the beliefs)."""

    robot: object | None
    workspace: tuple[np.ndarray, np.ndarray] | None
    describe: str

    def __call__(self, position_world, direction_world) -> tuple[bool, str]:
        p = np.asarray(position_world, dtype=float)
        if self.workspace is not None:
            lo, hi = self.workspace
            if np.any(p < lo) or np.any(p > hi):
                return False, f"approach {np.round(p, 4).tolist()} lies outside the scene workspace"
        if self.robot is None or getattr(self.robot, "is_point", True):
            return True, ""
        q0 = None
        for roll in ROLLS:
            try:
                q0 = self.robot.ik(approach_frame(p, direction_world, roll), q0)
                return True, ""
            except InputError:
                continue
        return False, f"no IK solution of {self.robot.name} reaches approach {np.round(p, 4).tolist()} with the tool axis along the primitive's direction"


def reach_checker(scene) -> Reach:
    """Reachability for a scene (``SceneData``); None: no check (everything counts as reachable)."""
    if scene is None:
        return Reach(None, None, "not checked (no scene given)")
    ws = (np.asarray(scene.workspace.min, dtype=float), np.asarray(scene.workspace.max, dtype=float))
    from maintplan_cli.robots.load import load_robot

    robot = load_robot(scene.robot, base=scene.base.matrix())
    if getattr(robot, "is_point", False):
        return Reach(robot, ws, f"workspace box only (point robot {scene.robot})")
    return Reach(robot, ws, f"IK of {robot.name} (maintplan_cli.robots), 4 tool rolls, inside the workspace box")
