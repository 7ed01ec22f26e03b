"""Light triangle meshes for fuse: numpy arrays, an STL reader, and all ray hits (Embree or trimesh).

fuse only needs vertices, faces and ray casts. Importing trimesh costs about a second
of CPU (it pulls in scipy.sparse, scipy.optimize and networkx), half the end-to-end
budget of ``maintplan fuse``; so STL files (the sample assemblies' format) are read
here with numpy, rays go straight to Embree (``embreex``, what trimesh uses when it is
installed), and trimesh is imported only for other mesh formats or without Embree.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError

#: how far (m) a ray restarts past a hit when collecting every hit with Embree.
_STEP = 1e-6
#: at most this many surfaces are crossed per ray (an assembly seen through 32 walls is not visible anyway).
_MAX_HITS = 32


@dataclass(frozen=True)
class TriMesh:
    """``vertices`` (n, 3) float m, ``faces`` (m, 3) int."""

    vertices: np.ndarray
    faces: np.ndarray

    @classmethod
    def of(cls, mesh) -> TriMesh:
        """From anything with ``vertices`` and ``faces`` (a trimesh.Trimesh)."""
        if isinstance(mesh, TriMesh):
            return mesh
        return cls(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64))

    @property
    def triangles(self) -> np.ndarray:
        """(m, 3, 3) float corner coordinates."""
        return self.vertices[self.faces]

    @property
    def face_cross(self) -> np.ndarray:
        tri = self.triangles
        return np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])

    @property
    def area_faces(self) -> np.ndarray:
        return 0.5 * np.linalg.norm(self.face_cross, axis=1)

    @property
    def face_normals(self) -> np.ndarray:
        c = self.face_cross
        return c / np.maximum(np.linalg.norm(c, axis=1), 1e-300)[:, None]

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float lower and upper corner."""
        return np.array([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    def transformed(self, T: np.ndarray) -> TriMesh:
        """A copy moved by the (4, 4) transform ``T``."""
        T = np.asarray(T, dtype=float)
        return TriMesh(self.vertices @ T[:3, :3].T + T[:3, 3], self.faces)


def box(extents, T: np.ndarray | None = None) -> TriMesh:
    """A box of ``extents`` (3,) m centred at the origin (then moved by ``T``), outward faces."""
    e = 0.5 * np.asarray(extents, dtype=float)
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float) * e
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    m = TriMesh(v, f)
    return m if T is None else m.transformed(T)


def concatenate(meshes: list[TriMesh]) -> tuple[TriMesh, np.ndarray]:
    """One mesh of all, and (faces,) int index of the mesh each face came from."""
    verts, faces, owner, n = [], [], [], 0
    for k, m in enumerate(meshes):
        verts.append(m.vertices)
        faces.append(m.faces + n)
        owner.append(np.full(len(m.faces), k))
        n += len(m.vertices)
    return TriMesh(np.vstack(verts), np.vstack(faces)), np.concatenate(owner)


def read_stl(path: Path, scale: float = 1.0) -> TriMesh:
    """Binary or ASCII STL -> TriMesh (one vertex triple per facet), scaled to metres."""
    raw = Path(path).read_bytes()
    if len(raw) >= 84:
        n = int(np.frombuffer(raw, dtype="<u4", count=1, offset=80)[0])
        if len(raw) == 84 + 50 * n:
            rec = np.frombuffer(raw, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=n, offset=84)
            tri = rec["v"].astype(float)
            return TriMesh(tri.reshape(-1, 3) * scale, np.arange(3 * n).reshape(-1, 3))
    text = raw.decode("ascii", errors="replace")
    vals = [line.split()[1:4] for line in text.splitlines() if line.strip().startswith("vertex")]
    if not vals or len(vals) % 3:
        raise InputError(f"{path}: not a readable STL (no facets); export the part again")
    tri = np.asarray(vals, dtype=float)
    return TriMesh(tri * scale, np.arange(len(tri)).reshape(-1, 3))


def load(path: str | Path, scale: float = 1.0, where: str | None = None) -> TriMesh:
    """A mesh file in metres: STL here, other formats through the geometry loader (trimesh)."""
    p = Path(path)
    if p.suffix.lower() == ".stl" and p.is_file():
        m = read_stl(p, scale)
        if len(m.faces) and np.all(np.isfinite(m.vertices)):
            return m
    from maintplan_cli.geometry.meshes import load_mesh

    return TriMesh.of(load_mesh(p, scale=scale, where=where))


def ray_hits(mesh: TriMesh, origins: np.ndarray, directions: np.ndarray, max_dist: np.ndarray):
    """Every hit of every ray before ``max_dist``: (ray index (h,), face index (h,), distance (h,)).

    ``directions`` must be unit vectors. Embree when ``embreex`` is installed (first hits,
    restarted just past each hit), else trimesh's ray module.
    """
    try:
        from embreex import rtcore_scene as rtcs
        from embreex.mesh_construction import TriangleMesh
    except ImportError:
        return _ray_hits_trimesh(mesh, origins, directions, max_dist)
    scene = rtcs.EmbreeScene()
    TriangleMesh(scene=scene, vertices=mesh.triangles.astype(np.float32))
    rays = np.arange(len(origins))
    travelled = np.zeros(len(origins))
    cur = origins.astype(float).copy()
    out_r, out_f, out_d = [], [], []
    for _ in range(_MAX_HITS):
        if rays.size == 0:
            break
        res = scene.run(cur.astype(np.float32), directions[rays].astype(np.float32), output=1)
        prim = np.asarray(res["primID"], dtype=np.int64)
        tfar = np.asarray(res["tfar"], dtype=float)
        hit = prim >= 0
        dist = travelled + np.where(hit, tfar, np.inf)
        keep = hit & (dist < max_dist[rays])
        out_r.append(rays[keep])
        out_f.append(prim[keep])
        out_d.append(dist[keep])
        step = np.where(keep, tfar + _STEP, 0.0)
        cur = cur + directions[rays] * step[:, None]
        travelled = travelled + step
        rays, cur, travelled = rays[keep], cur[keep], travelled[keep]
    if not out_r:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(out_r), np.concatenate(out_f), np.concatenate(out_d)


def _ray_hits_trimesh(mesh: TriMesh, origins, directions, max_dist):
    import trimesh

    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    locs, ray_idx, tri_idx = tm.ray.intersects_location(origins, directions, multiple_hits=True)
    d = np.linalg.norm(locs - origins[ray_idx], axis=1) if len(locs) else np.zeros(0)
    keep = d < max_dist[ray_idx]
    return ray_idx[keep], tri_idx[keep], d[keep]
