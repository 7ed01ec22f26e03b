"""``--dry-run MAP``: replay a program's poses and paths against a voxel map and a robot.

The one place where the DSL meets the path planner's models: the map is read with
the mapping stage's :class:`~maintplan_cli.mapping.grid.VoxelGrid`, its clearance
field and the robot's kinematics and validity check come from ``pathplan``
(:func:`~maintplan_cli.robots.load.load_robot` and its IK,
:class:`~maintplan_cli.robots.collision.CollisionChecker`: the planners' exact
sphere/box check). A TCP point is *unreachable* when it lies outside the map or no IK
solution within the joint limits reaches it, in *collision* when the robot (a sphere
of radius R for ``sphere:R``, the arm's spheres and boxes otherwise) overlaps an
occupied (or unknown) voxel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import InputError

#: around a primitive's pose the tool touches the part: 5 cm covers a gripper's or a
#: screwdriver's tip and the voxels of the part itself at the usual 1-2 cm resolutions
CONTACT_RADIUS = 0.05


@dataclass
class Verdict:
    status: str  # ok | collision | unreachable
    index: int = -1  # first failing point
    detail: str = ""
    checked: int = 0


def densify(points: np.ndarray, spacing: float) -> np.ndarray:
    """Insert points so that consecutive ones are at most ``spacing`` apart (m)."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if len(pts) < 2:
        return pts
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:]):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        t = np.linspace(0.0, 1.0, k + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.vstack(out)


class Replayer:
    """Checks TCP point sequences (world frame, m) against one map and one robot."""

    def __init__(self, map_path, robot_spec: str, base: np.ndarray | None = None, unknown: str = "occupied",
                 contact_radius: float = CONTACT_RADIUS) -> None:
        from maintplan_cli.mapping.grid import VoxelGrid
        from maintplan_cli.pathplan.world import build_map
        from maintplan_cli.robots.collision import CollisionChecker
        from maintplan_cli.robots.load import load_robot

        grid = VoxelGrid.load(map_path)
        self.pmap = build_map(grid.occupied(unknown), grid.origin, grid.resolution, source=str(map_path))
        self.robot = load_robot(robot_spec, base=base)
        self.checker = CollisionChecker(self.pmap, self.robot)
        self.spacing = 0.5 * grid.resolution
        self.contact_radius = contact_radius
        self.q = None  # warm start of the arm's IK: the previous configuration

    def check(self, points, *, contact: bool = False, contact_points=None) -> Verdict:
        """Replay ``points`` (densified).

        ``contact`` skips collisions for the whole motion (a primitive: the tool touches
        the part); points closer than :attr:`contact_radius` to one of ``contact_points``
        (the primitives' poses) are only checked for reachability, since in the map the
        part the tool is about to touch is an obstacle like any other.
        """
        pts = densify(points, self.spacing)
        near = np.zeros(len(pts), dtype=bool)
        if contact_points is not None and len(contact_points):
            cp = np.asarray(contact_points, dtype=float).reshape(-1, 3)
            d = np.linalg.norm(pts[:, None, :] - cp[None, :, :], axis=2).min(axis=1)
            near = d <= self.contact_radius
        lo, hi = self.pmap.bounds
        inside = np.all((pts >= lo) & (pts < hi), axis=1)
        if not inside.all():
            i = int(np.argmin(inside))
            return Verdict("unreachable", i, f"TCP {np.round(pts[i], 4).tolist()} is outside the map", i)
        if self.robot.is_point:
            Q = pts
        else:
            Q = []
            for i, p in enumerate(pts):
                T = np.eye(4)
                T[:3, 3] = p
                try:
                    q = self.robot.ik(T, self.q, orientation=False)
                except InputError:
                    return Verdict("unreachable", i, f"no IK solution reaches TCP {np.round(p, 4).tolist()}", i)
                self.q = q
                Q.append(q)
            Q = np.asarray(Q, dtype=float)
        if contact:
            return Verdict("ok", checked=len(pts))
        ok = np.asarray(self.checker.check(Q), dtype=bool) | near
        if not ok.all():
            i = int(np.argmin(ok))
            margin = float(self.checker.clearance(Q[i:i + 1])[0])
            who = "the robot" if self.robot.is_point else "the arm"
            return Verdict("collision", i, f"{who} collides at TCP {np.round(pts[i], 4).tolist()} "
                           f"(clearance {margin:.4f} m)", i)
        return Verdict("ok", checked=len(pts))


def make_replayer(map_path, robot_spec: str, base: np.ndarray | None = None,
                  contact_radius: float = CONTACT_RADIUS) -> Replayer:
    """The dry-run checker for ``map_path`` (a ``maintplan.voxelmap``) and a robot spec."""
    return Replayer(map_path, robot_spec, base, contact_radius=contact_radius)
