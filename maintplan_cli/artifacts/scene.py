"""``maintplan.scene``: robot, workspace, static meshes, the placed assembly, cameras."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from maintplan_cli.artifacts.common import Box, Pose
from maintplan_cli.artifacts.envelope import Envelope, Strict


class SceneMesh(Strict):
    """One static obstacle: a mesh file or a primitive (box, cylinder, sphere), placed by ``pose``.

    Primitives follow MoveIt's ``shape_msgs/SolidPrimitive``: centred at the pose, a cylinder's
    axis along the pose's z. ``pathplan`` plans against primitives exactly (no voxels); a mesh
    given inline (``vertices`` + ``triangles``, as a MoveIt collision object carries it) or as a
    file is checked as triangles."""

    name: str
    mesh: str | None = Field(default=None, description="mesh file relative to the scene file")
    box: list[float] | None = Field(default=None, description="or a box primitive: [sx, sy, sz] m, centred at pose")
    cylinder: list[float] | None = Field(default=None, description="or a cylinder: [radius, length] m, axis along "
                                         "the pose's z, centred at pose")
    sphere: float | None = Field(default=None, gt=0, description="or a sphere: radius m, centred at pose")
    vertices: list[list[float]] | None = Field(default=None, description="or an inline mesh: vertices [x, y, z] "
                                               "(m, in the pose's frame) with ``triangles``")
    triangles: list[list[int]] | None = Field(default=None, description="vertex indices, three per triangle")
    pose: Pose = Field(default_factory=Pose)
    unit_to_m: float = Field(default=1.0, gt=0)

    @model_validator(mode="after")
    def _one_shape(self) -> SceneMesh:
        given = [k for k in ("mesh", "box", "cylinder", "sphere", "vertices") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of mesh, box, cylinder, sphere or vertices+triangles "
                             f"(got {', '.join(given) or 'none'})")
        if self.box is not None and (len(self.box) != 3 or min(self.box) <= 0):
            raise ValueError("box: needs 3 positive sizes [sx, sy, sz] m")
        if self.cylinder is not None and (len(self.cylinder) != 2 or min(self.cylinder) <= 0):
            raise ValueError("cylinder: needs [radius, length], both positive, m")
        if (self.vertices is None) != (self.triangles is None):
            raise ValueError("an inline mesh needs both vertices and triangles")
        if self.vertices is not None:
            if any(len(v) != 3 for v in self.vertices) or any(len(t) != 3 for t in self.triangles):
                raise ValueError("vertices are [x, y, z] and triangles three vertex indices each")
            n = len(self.vertices)
            if not self.triangles or any(not 0 <= i < n for t in self.triangles for i in t):
                raise ValueError(f"triangles: need at least one, with vertex indices in 0..{n - 1}")
        return self

    def primitive_trimesh(self):
        """The obstacle as a trimesh in its own frame (a polyhedron that contains a cylinder or
        sphere), or None for a mesh file (read it with the scene's folder)."""
        import trimesh

        if self.box is not None:
            return trimesh.creation.box(extents=[float(v) for v in self.box])
        if self.cylinder is not None:
            n = 32  # circumscribed: the 32-gon's faces touch the cylinder from outside
            r, h = self.cylinder
            return trimesh.creation.cylinder(radius=r / np.cos(np.pi / n), height=h, sections=n)
        if self.sphere is not None:
            m = trimesh.creation.icosphere(subdivisions=2)
            inner = float(np.min(np.abs(np.einsum("ij,ij->i", m.face_normals, m.triangles[:, 0]))))
            return m.apply_scale(self.sphere / inner)
        if self.vertices is not None:
            return trimesh.Trimesh(np.asarray(self.vertices, float) * self.unit_to_m, np.asarray(self.triangles),
                                   process=False)
        return None


class AssemblyPlacement(Strict):
    model: str = Field(description="assembly model or mesh folder, relative to the scene file")
    pose: Pose = Field(default_factory=Pose, description="assembly frame in the world (robot base) frame")


class Camera(Strict):
    name: str = "camera"
    pose: Pose = Field(description="camera pose in the world frame; looks along its +z, image x right, y down")
    fov_deg: float = Field(default=60.0, gt=0, lt=180, description="horizontal field of view")
    width: int = Field(default=640, gt=0)
    height: int = Field(default=480, gt=0)
    max_range: float = Field(default=3.0, gt=0, description="m")


class Query(Strict):
    name: str = "query"
    start: list[float] = Field(description="TCP position [x, y, z] m or a joint vector (rad)")
    goal: list[float]
    space: Literal["tcp", "joint"] = "tcp"


class SceneData(Strict):
    name: str = "scene"
    robot: str = Field(default="sphere:0.03", description="sphere:R, ur5, panda, a DH YAML or a URDF path")
    base: Pose = Field(default_factory=Pose, description="robot base in the world frame")
    home: list[float] | None = Field(default=None, description="robot start: joint vector or TCP position")
    workspace: Box
    resolution: float = Field(gt=0, description="voxel edge, m")
    static: list[SceneMesh] = Field(default_factory=list)
    assembly: AssemblyPlacement | None = None
    cameras: list[Camera] = Field(default_factory=list)
    queries: list[Query] = Field(default_factory=list, description="path-planning problems in this scene")


class Scene(Envelope[SceneData]):
    kind: Literal["maintplan.scene"] = "maintplan.scene"
    schema_version: Literal[1] = 1


def read_scene(path) -> Scene:
    """Read a scene and check that the files it names (assembly model, static meshes) exist beside it."""
    from pathlib import Path

    from maintplan_cli.artifacts.io import display, read_artifact
    from maintplan_cli.errors import ArtifactError

    sc = read_artifact(path, Scene)
    base = Path.cwd() if str(path) == "-" else Path(path).resolve().parent
    named = [("data.assembly.model", sc.data.assembly.model)] if sc.data.assembly is not None else []
    named += [(f"data.static[{i}].mesh", m.mesh) for i, m in enumerate(sc.data.static) if m.mesh is not None]
    for field, rel in named:
        if not rel.strip() or not (base / rel).exists():  # "" would name the scene's own folder
            raise ArtifactError(f"{display(path)}: {field}: {rel} does not exist (paths are relative to the scene file)")
    return sc
