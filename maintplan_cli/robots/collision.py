"""Two-stage collision checking for other stages (dry runs) and for the tests.

``CollisionChecker(pmap, robot).check(qs) -> (n,) bool`` runs the same compiled
checks the planners use: stage 1, each sphere against the Euclidean distance field
(free iff ``edt[voxel(c)] - 0.5 res > r``); stage 2, for links stage 1 could not
clear, the link's oriented box against the occupied voxels (exact separating axes);
then joint limits and self-collision (links two or more apart).
``pmap``: a :class:`maintplan_cli.pathplan.world.PlanningMap` (or any object with its
``clear``, ``occ_u8``, ``origin``, ``resolution`` and ``step`` fields).
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.robots.pack import JOINT, env_tuple, robot_model


class CollisionChecker:
    """Batched validity of configurations (arms) or centres (point robot)."""

    def __init__(self, pmap, robot, *, stage2: bool = True, self_collision: bool = True):
        self.map, self.robot = pmap, robot
        self.M = robot_model(robot, JOINT, stage2=stage2, self_collision=self_collision)
        self.E = env_tuple(pmap)

    def check(self, qs) -> np.ndarray:
        """(n, dof) -> (n,) bool, True where collision-free."""
        from maintplan_cli.robots.kernels_robot import valid_batch

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        return valid_batch(Q, self.M, self.E)

    def check_motion(self, qs, spacing: float | None = None) -> bool:
        """Is the polyline through the (n, dof) configurations collision-free, sampled so
        that no robot point moves more than ``spacing`` (default half a voxel)?"""
        from maintplan_cli.robots.kernels_robot import edge_ok

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        if not self.check(Q[:1])[0]:
            return False
        sp = 0.5 * self.map.resolution if spacing is None else spacing
        n = self.M[0].shape[0]
        F, P, C = np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4)), np.empty((self.M[7].shape[0], 3))
        return all(edge_ok(Q[i], Q[i + 1], self.M, self.E, F, P, C, sp) for i in range(len(Q) - 1))

    def clearance(self, qs) -> np.ndarray:
        """(n,) smallest sphere clearance beyond its radius (m); negative in collision."""
        from maintplan_cli.robots.kernels_robot import margin

        Q = np.atleast_2d(np.asarray(qs, float))
        n = self.M[0].shape[0]
        F, P, C = np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4)), np.empty((self.M[7].shape[0], 3))
        return np.array([margin(np.ascontiguousarray(q), self.M, self.E, F, P, C) for q in Q])
