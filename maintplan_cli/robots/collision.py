"""Exact collision checking of configurations and motions, for planners, dry runs and tests.

``CollisionChecker(pmap, robot, clearance=0.0).check(qs) -> (n,) bool`` runs the compiled
checks the planners use: every body sphere of the robot is free iff its exact distance to
every occupied voxel's box (unknown ones included under ``--unknown occupied``) exceeds its
radius plus ``clearance`` (the distance field decides most states; the exact sphere-box
distances only the states near the threshold; the point robot's centre must lie in the map,
an arm's bodies may leave it: only voxels are obstacles); the spheres of the links the mount carries
ignore the surface the robot stands on; then joint limits and self-collision (sphere pairs
of links two or more apart). ``check_motion`` checks straight motions continuously
(conservative advancement, no sampling step); ``explain`` says which link touches what,
where and how deep.
``pmap``: a :class:`maintplan_cli.pathplan.world.PlanningMap` (or any object with its
``clear``, ``occ_u8``, ``origin``, ``resolution`` and ``step`` fields).
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.robots.pack import JOINT, env_tuple, robot_model


def check_clearance(clearance: float) -> float:
    """--clearance M: a margin in metres, >= 0 (InputError otherwise)."""
    c = float(clearance)
    if not c >= 0.0:
        raise InputError(f"--clearance {clearance:g}: the margin must be >= 0 m (e.g. --clearance 0.005)")
    return c


class CollisionChecker:
    """Batched exact validity of configurations (arms) or centres (point robot)."""

    def __init__(self, pmap, robot, *, clearance: float = 0.0, self_collision: bool = True):
        self.map, self.robot = pmap, robot
        self.clearance_margin = check_clearance(clearance)
        self.M = robot_model(robot, JOINT, self_collision=self_collision)
        self.E = env_tuple(pmap, self.clearance_margin)

    def _scratch(self):
        n = self.M.A.shape[0]
        return np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4)), np.empty((self.M.sph.shape[0], 3))

    def check(self, qs) -> np.ndarray:
        """(n, dof) -> (n,) bool, True where collision-free."""
        from maintplan_cli.robots.kernels_robot import valid_batch

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        return valid_batch(Q, self.M, self.E)

    def check_motion(self, qs) -> bool:
        """Is the polyline through the (n, dof) configurations collision-free along every
        straight piece (continuous check)?"""
        from maintplan_cli.geometry.tol import DEFAULT
        from maintplan_cli.robots.kernels_robot import edge_ok

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        if not self.check(Q[:1])[0]:
            return False
        F, P, C = self._scratch()
        return all(edge_ok(Q[i], Q[i + 1], self.M, self.E, F, P, C, DEFAULT.motion) for i in range(len(Q) - 1))

    def body_clearance(self, q, cap: float = 0.1) -> np.ndarray:
        """(m,) each body sphere's exact distance to the nearest occupied box beyond its
        radius (m; negative inside; exact below ``cap``, a lower bound beyond)."""
        from maintplan_cli.robots.kernels_robot import body_distances

        F, P, C = self._scratch()
        out = np.empty(max(len(self.M.srad), 1))
        body_distances(np.ascontiguousarray(np.asarray(q, float)), self.M, self.E, F, P, C, float(cap), out)
        return out[: len(self.M.srad)]

    def clearance(self, qs, cap: float = 0.1) -> np.ndarray:
        """(n,) the smallest body clearance of each configuration (m); negative in collision."""
        Q = np.atleast_2d(np.asarray(qs, float))
        return np.array([float(np.min(self.body_clearance(q, cap))) for q in Q])

    def explain(self, q) -> str:
        """Why configuration q is not free, in words: the link, how deep, where."""
        q = np.asarray(q, float).reshape(-1)
        r = self.robot
        names = r.link_label
        if not r.is_point:
            for j in range(r.dof):
                lo, hi = r.limits[j]
                if not lo <= q[j] <= hi:
                    jn = r.joint_names[j] if j < len(r.joint_names) else f"joint {j + 1}"
                    return f"joint {jn} at {q[j]:.4f} rad is outside its limits [{lo:.4f}, {hi:.4f}]"
        F = r.frames(q)[0] if not r.is_point else None
        C = _centres(r, q, F)
        lo_map, hi_map = self.map.bounds
        m = self.clearance_margin
        worst = None
        for k, c in enumerate(C):
            if r.is_point and (np.any(c < lo_map) or np.any(c >= hi_map)):
                return f"{names(k)} lies outside the map at {_fmt(c)}"
            d, p = _nearest_box(self.map, c, float(self.M.zcut[k]), float(self.M.srad[k]) + m + 0.05)
            depth = float(self.M.srad[k]) + m - d
            if depth >= 0 and (worst is None or depth > worst[0]):
                worst = (depth, k, d, p)
        if worst is not None:
            depth, k, d, p = worst
            inside = float(self.M.srad[k]) - d
            if inside >= 0:
                what = f"is {inside * 1e3:.1f} mm inside occupied voxels near {_fmt(p)}"
            else:
                what = f"is {-inside * 1e3:.1f} mm from occupied voxels near {_fmt(p)}"
            if m > 0:
                what += f" (needs more than --clearance {m:g} m)"
            return f"{names(k)} {what}"
        pairs = self.M.pairs
        for a, b in pairs:
            g = np.linalg.norm(C[a] - C[b]) - self.M.srad[a] - self.M.srad[b]
            if g <= 0:
                return (f"self-collision: {names(a)} and {names(b)} overlap by {-g * 1e3:.1f} mm near "
                        f"{_fmt(0.5 * (C[a] + C[b]))}")
        return "free"


def _fmt(p) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in np.asarray(p, float)) + ")"


def _centres(robot, q, F) -> np.ndarray:
    """Body sphere centres (m, 3) in the world (numpy: the explanation path only)."""
    if robot.is_point:
        return np.asarray(q, float)[None, :3]
    out = []
    for kind, f, t, x, y, z, _ in robot.spheres:
        f = int(f)
        if kind == 0:
            out.append(F[f][:3, :3] @ [x, y, z] + F[f][:3, 3])
        else:
            out.append((1 - t) * F[f - 1][:3, 3] + t * F[f][:3, 3])
    return np.array(out)


def _nearest_box(pmap, c, zcut: float, reach: float):
    """(distance, closest point) from c to the occupied voxel boxes within ``reach`` (inf
    when none), voxels whose top is at or below ``zcut`` skipped."""
    res, o = pmap.resolution, np.asarray(pmap.origin, float)
    lo = np.maximum(np.floor((c - reach - o) / res).astype(int), 0)
    hi = np.minimum(np.floor((c + reach - o) / res).astype(int) + 1, np.asarray(pmap.shape))
    sub = pmap.occupied[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
    idx = np.argwhere(sub) + lo
    if zcut > -1e299:
        idx = idx[o[2] + (idx[:, 2] + 1) * res > zcut + 1e-9]
    if not len(idx):
        return np.inf, c
    bl = o + idx * res
    p = np.clip(c, bl, bl + res)
    d = np.linalg.norm(p - c, axis=1)
    i = int(np.argmin(d))
    return float(d[i]), p[i]
