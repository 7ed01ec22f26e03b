"""``maintplan.scene``: robot, workspace, static meshes, the placed assembly, cameras."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.common import Box
from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.geometry.poses import Pose


class SceneMesh(Strict):
    name: str
    mesh: str | None = Field(default=None, description="mesh file relative to the scene file")
    box: list[float] | None = Field(default=None, description="or a box primitive: [sx, sy, sz] m, centred at pose")
    pose: Pose = Field(default_factory=Pose)
    unit_to_m: float = Field(default=1.0, gt=0)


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
