"""An independent reference for the exact validity rule: shares no code with the planner.

Occupied voxels are boxes; the distance from a point to their union is found with a
k-d tree of the box centres (scipy) and exact point-box distances to every candidate box
(numpy), so nothing here goes through maintplan's distance field or kernels.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

SQ3H = np.sqrt(3.0) / 2.0


def densify(P, step: float) -> np.ndarray:
    """The polyline through P sampled so consecutive samples are at most ``step`` apart."""
    P = np.atleast_2d(np.asarray(P, float))
    out = [P[:1]]
    for a, b in zip(P[:-1], P[1:]):
        k = max(int(np.ceil(np.linalg.norm(b - a) / step)), 1)
        out.append(a + np.linspace(0.0, 1.0, k + 1)[1:, None] * (b - a))
    return np.concatenate(out)


class VoxelBoxes:
    """The occupied voxels of a grid as boxes; ``clearance(P)`` the exact distance to them."""

    def __init__(self, occ, origin, res, zcut: float | None = None):
        self.origin, self.res = np.asarray(origin, float), float(res)
        self.shape = np.asarray(occ.shape)
        idx = np.argwhere(np.asarray(occ, bool))
        if zcut is not None:  # the allowed mounting surface: boxes whose top is at or below zcut
            idx = idx[self.origin[2] + (idx[:, 2] + 1) * self.res > zcut + 1e-9]
        self.lo = self.origin + idx * self.res
        self.tree = cKDTree(self.lo + 0.5 * self.res) if len(idx) else None

    def inside(self, P) -> np.ndarray:
        P = np.atleast_2d(P)
        return np.all((P >= self.origin) & (P < self.origin + self.shape * self.res), axis=1)

    def clearance(self, P, cap: float = 0.2, bounded: bool = True) -> np.ndarray:
        """(n,) exact distance from each point to the nearest occupied box (capped at ``cap``;
        ``bounded``: -1 for points outside the map, the point robot's rule; an arm's bodies may
        leave it)."""
        P = np.atleast_2d(np.asarray(P, float))
        out = np.full(len(P), cap)
        if self.tree is None:
            if bounded:
                out[~self.inside(P)] = -1.0
            return out
        dc, _ = self.tree.query(P, distance_upper_bound=cap + self.res)
        near = np.nonzero(np.isfinite(dc))[0]
        if len(near):
            # the nearest box lies within (nearest centre's box distance) + √3/2 res of its centre
            cand = self.tree.query_ball_point(P[near], dc[near] + SQ3H * self.res + 1e-12)
            lens = np.array([len(c) for c in cand])
            idx = np.concatenate([np.asarray(c, np.int64) for c in cand])
            owner = np.repeat(near, lens)
            lo = self.lo[idx]
            c = np.clip(P[owner], lo, lo + self.res)
            d = np.sqrt(((c - P[owner]) ** 2).sum(axis=1))
            starts = np.concatenate(([0], np.cumsum(lens)[:-1]))
            out[near] = np.minimum(cap, np.minimum.reduceat(d, starts))
        if bounded:
            out[~self.inside(P)] = -1.0
        return out
