"""Exact obstacles for planning: primitives (box, cylinder, sphere) and meshes, with their poses.

``Obstacles.from_scene(static, scene_dir)`` takes a scene's static obstacles
(:class:`~maintplan_cli.artifacts.scene.SceneMesh`: MoveIt's collision objects read by
:mod:`maintplan_cli.pathplan.moveit`, or a scene file's boxes, cylinders, spheres and meshes)
and ``pack()`` gives the tuple the compiled kernels read (:mod:`.kernels_primitives`): one row per
primitive, mesh triangles with a bounding-volume hierarchy. A voxel map is one more, optional,
obstacle source: ``pack(use_map=True)`` makes the validity kernels also run the exact voxel
check on the map passed with them.

``ObstacleChecker(robot, obstacles, pmap=None)`` is the batched API: ``.check(Q) -> (n,) bool``,
``.check_motion(Q)`` (a polyline, continuous), ``.clearance(Q)`` (m).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError, UsageError

LEAF = 8  # triangles per hierarchy leaf


@dataclass
class Obstacles:
    """Primitives in the world frame: ``kind`` (k,) 0 box / 1 cylinder / 2 sphere, ``pose`` (k, 4, 4),
    ``size`` (k, 3) (box half extents; cylinder radius, half length; sphere radius), ``names``;
    mesh triangles ``tri`` (t, 3, 3) with ``tri_owner`` (t,) the index into ``mesh_names``."""

    kind: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    pose: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))
    size: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    names: list[str] = field(default_factory=list)
    tri: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    tri_owner: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    mesh_names: list[str] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.kind) + len(self.mesh_names)

    @classmethod
    def from_scene(cls, static, scene_dir: str | Path | None = None) -> Obstacles:
        """Scene obstacles (``SceneMesh`` list) -> Obstacles; mesh files relative to ``scene_dir``."""
        kinds, poses, sizes, names, tris, owner, mnames = [], [], [], [], [], [], []
        for sm in static:
            T = sm.pose.matrix()
            if sm.box is not None:
                kinds.append(0)
                sizes.append(0.5 * np.asarray(sm.box, float))
            elif sm.cylinder is not None:
                kinds.append(1)
                sizes.append([sm.cylinder[0], 0.5 * sm.cylinder[1], 0.0])
            elif sm.sphere is not None:
                kinds.append(2)
                sizes.append([sm.sphere, 0.0, 0.0])
            else:
                if sm.vertices is not None:
                    mesh = sm.primitive_trimesh()
                else:
                    from maintplan_cli.mapping.scene_map import load_mesh

                    mesh = load_mesh(Path(scene_dir or ".") / sm.mesh, sm.unit_to_m)
                V = np.asarray(mesh.vertices, float) @ T[:3, :3].T + T[:3, 3]
                tris.append(V[np.asarray(mesh.faces, np.int64)])
                owner.append(np.full(len(mesh.faces), len(mnames), np.int64))
                mnames.append(sm.name)
                continue
            poses.append(T)
            names.append(sm.name)
        return cls(kind=np.array(kinds, np.int64), pose=np.array(poses, float).reshape(-1, 4, 4),
                   size=np.array(sizes, float).reshape(-1, 3), names=names,
                   tri=np.concatenate(tris) if tris else np.zeros((0, 3, 3)),
                   tri_owner=np.concatenate(owner) if owner else np.zeros(0, np.int64), mesh_names=mnames)

    def rows(self) -> np.ndarray:
        """(k, 22) kernel rows: kind, world->local rotation, centre, size, world AABB."""
        k = len(self.kind)
        out = np.zeros((k, 22))
        for i in range(k):
            R, t, s = self.pose[i, :3, :3], self.pose[i, :3, 3], self.size[i]
            out[i, 0] = self.kind[i]
            out[i, 1:10] = R.T.reshape(-1)
            out[i, 10:13] = t
            out[i, 13:16] = s
            if self.kind[i] == 0:
                ext = np.abs(R) @ s
            elif self.kind[i] == 1:  # a disc of radius r at each end: |R e_z| h + r sqrt(1 - (R e_z)^2)
                a = R[:, 2]
                ext = np.abs(a) * s[1] + s[0] * np.sqrt(np.clip(1.0 - a * a, 0.0, 1.0))
            else:
                ext = np.full(3, s[0])
            out[i, 16:19], out[i, 19:22] = t - ext, t + ext
        return out

    def bvh(self) -> tuple[np.ndarray, np.ndarray]:
        """(triangles reordered (t, 3, 3), nodes (b, 8)): a median-split AABB tree, LEAF per leaf;
        a node's two children are stored side by side."""
        tri = self.tri
        if len(tri) == 0:
            return np.zeros((0, 3, 3)), np.zeros((0, 8))
        cen = tri.mean(axis=1)
        nodes: list = [None]
        perm: list[np.ndarray] = []
        done = 0
        stack = [(0, np.arange(len(tri)))]
        while stack:
            slot, idx = stack.pop()
            T = tri[idx].reshape(-1, 3)
            box = [*T.min(axis=0), *T.max(axis=0)]
            if len(idx) <= LEAF:
                nodes[slot] = [*box, done, len(idx)]
                perm.append(idx)
                done += len(idx)
                continue
            c = cen[idx]
            ax = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
            srt = idx[np.argsort(c[:, ax], kind="stable")]
            h = len(srt) // 2
            left = len(nodes)
            nodes += [None, None]
            nodes[slot] = [*box, left, 0]
            stack += [(left, srt[:h]), (left + 1, srt[h:])]
        return np.ascontiguousarray(tri[np.concatenate(perm)]), np.ascontiguousarray(np.array(nodes, float))

    def pack(self, *, margin: float = 0.0, use_map: bool = False) -> tuple:
        """The obstacle tuple ``Ob`` of :mod:`.kernels_primitives` (memoised per margin and map use)."""
        key = (float(margin), bool(use_map))
        memo = self.__dict__.setdefault("_packed", {})
        if key not in memo:
            tri, nodes = self.__dict__.get("_bvh") or self.bvh()
            self.__dict__["_bvh"] = (tri, nodes)
            info = np.array([float(margin), 1.0 if use_map else 0.0, 0.0, 0.0])
            memo[key] = (np.ascontiguousarray(self.rows()), np.ascontiguousarray(tri, float),
                         np.ascontiguousarray(nodes, float), info)
        return memo[key]

    def distance(self, points) -> np.ndarray:
        """(n, 3) points -> (n,) signed distance (m) to the nearest obstacle (inf with none)."""
        from maintplan_cli.robots.kernels_primitives import sphere_clear

        P = np.atleast_2d(np.asarray(points, float))
        Ob = self.pack()
        return np.array([sphere_clear(p[0], p[1], p[2], 0.0, Ob, 1e9) for p in P]) if len(self) else np.full(len(P), np.inf)


def robot_groups(M) -> tuple:
    """The robot half of the checker tuple (entries 4-10 of :mod:`.kernels_primitives`' ``Ob``):
    spheres grouped by their link column, the self-collision pairs ``M.pairs`` ordered by link pair."""
    link = M.sph[:, 6].astype(np.int64)
    m = len(link)
    gidx = np.argsort(link, kind="stable").astype(np.int64)
    ids, counts = np.unique(link, return_counts=True)
    gstart = np.concatenate(([0], np.cumsum(counts))).astype(np.int64)
    gof = np.searchsorted(ids, link)
    pairs = np.asarray(M.pairs, np.int64).reshape(-1, 2)
    ga, gb = gof[pairs[:, 0]], gof[pairs[:, 1]]
    lo, hi = np.minimum(ga, gb), np.maximum(ga, gb)
    order = np.lexsort((hi, lo))
    sp = np.ascontiguousarray(pairs[order])
    key = np.stack((lo[order], hi[order]), axis=1)
    if len(key):
        first = np.concatenate(([True], np.any(key[1:] != key[:-1], axis=1)))
        gpair = np.ascontiguousarray(key[first])
        gpst = np.concatenate((np.flatnonzero(first), [len(key)])).astype(np.int64)
    else:
        gpair, gpst = np.zeros((0, 2), np.int64), np.zeros(1, np.int64)
    return (gidx, gstart, gpair, gpst, sp, np.zeros((len(ids), 6)), np.zeros(m))


def empty_env():
    """An EnvGrid with no voxel map (the kernels' signature needs one; nothing reads it)."""
    from maintplan_cli.robots.pack import EnvGrid

    z = np.zeros((1, 1, 1), np.float32)
    return EnvGrid(z, np.zeros((1, 1, 1), np.uint8), np.zeros(3), np.array([1.0]), z.copy(), np.zeros(4, np.int64),
                   np.zeros(1))


class ObstacleChecker:
    """Batched validity of arm configurations against exact obstacles (and an optional voxel map).

    ``margin``: the clearance a sphere must keep, m. ``pmap``: a PlanningMap whose voxels are
    obstacles too (camera data), checked by the exact voxel rule."""

    def __init__(self, robot, obstacles: Obstacles, pmap=None, *, margin: float = 0.0, self_collision: bool = True):
        from maintplan_cli.robots.pack import JOINT, env_tuple, robot_model

        if robot.is_point:
            raise InputError("exact obstacles are checked for arms; a sphere robot plans on a voxel map (--map)")
        if margin < 0:
            raise UsageError(f"--clearance {margin}: give a margin >= 0 m")
        self.robot, self.obstacles, self.map = robot, obstacles, pmap
        self.M = robot_model(robot, JOINT, self_collision=self_collision)
        self.Ob = obstacles.pack(margin=margin, use_map=pmap is not None) + robot_groups(self.M)
        self.E = env_tuple(pmap, margin) if pmap is not None else empty_env()
        n = self.M.A.shape[0]
        self._F, self._P = np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4))
        self._C, self._L = np.empty((self.M.sph.shape[0], 3)), np.empty(self.M.sph.shape[0])
        self.spacing = 0.001  # eps of the motion check: no sphere passes within it of an obstacle unchecked

    def check(self, qs) -> np.ndarray:
        from maintplan_cli.robots.kernels_primitives import valid_prim_batch

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        return valid_prim_batch(Q, self.M, self.Ob, self.E)

    def check_motion(self, qs) -> bool:
        from maintplan_cli.robots.kernels_primitives import edge_prim

        Q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, float)))
        if not self.check(Q[:1])[0]:
            return False
        return all(edge_prim(Q[i], Q[i + 1], self.M, self.Ob, self.E, self._F, self._P, self._C, self._L, self.spacing)
                   for i in range(len(Q) - 1))

    def clearance(self, qs) -> np.ndarray:
        from maintplan_cli.robots.kernels_primitives import clearance_prim

        Q = np.atleast_2d(np.asarray(qs, float))
        return np.array([clearance_prim(np.ascontiguousarray(q), self.M, self.Ob, self._F, self._P, self._C, 1e3)
                         for q in Q])
