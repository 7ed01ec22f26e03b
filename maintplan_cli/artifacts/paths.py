"""``maintplan.paths``: planned, smoothed and time-parameterised motions with the paper's metrics."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.envelope import Envelope, Strict


class Duration(Strict):
    """ROS 2 ``builtin_interfaces/Duration``."""

    sec: int = Field(ge=0)
    nanosec: int = Field(ge=0, lt=1_000_000_000)


class TrajectoryPoint(Strict):
    """ROS ``trajectory_msgs/JointTrajectoryPoint`` (rad, rad/s, rad/s^2; m for a sphere robot's x, y, z)."""

    positions: list[float]
    velocities: list[float] = Field(default_factory=list)
    accelerations: list[float] = Field(default_factory=list)
    effort: list[float] = Field(default_factory=list)
    time_from_start: Duration


class Trajectory(Strict):
    """ROS ``trajectory_msgs/JointTrajectory`` without its header: sampled at the rate in the
    artifact's ``params.trajectory_rate_hz`` (and the end), see pathplan/trajectory.py."""

    joint_names: list[str]
    points: list[TrajectoryPoint]

    @model_validator(mode="after")
    def _consistent(self) -> Trajectory:
        n = len(self.joint_names)
        last = -1
        for i, pt in enumerate(self.points):
            for name in ("positions", "velocities", "accelerations", "effort"):
                row = getattr(pt, name)
                if (row or name == "positions") and len(row) != n:
                    raise ValueError(f"points[{i}].{name}: {len(row)} values for {n} joints")
            t = pt.time_from_start.sec * 1_000_000_000 + pt.time_from_start.nanosec
            if t < last:
                raise ValueError(f"points[{i}].time_from_start: earlier than the point before (time never decreases)")
            last = t
        return self


class PathMetrics(Strict):
    length: float | None = Field(ge=0, description="|p| of the smoothed path, m")
    deviation: float | None = Field(ge=0, description="|dp*| = length / straight-line distance")
    smoothness: float | None = Field(ge=0, description="kappa: total turning angle of the smoothed path, rad")
    raw_length: float | None = Field(default=None, description="|p| of the planner's raw path (before smoothing), m")
    raw_deviation: float | None = Field(default=None, description="|dp*| of the raw path")
    raw_smoothness: float | None = Field(default=None, description="kappa of the raw path, rad")
    vertices: int = Field(ge=0, description="|V|: expanded nodes (Greedy/A*) or tree nodes (RRTs)")
    success: bool
    joint_length: float | None = Field(default=None, description="joint-space length of the smoothed path: the "
                                       "sum of its segments' Euclidean lengths, rad (arms)")
    checks: int = Field(default=0, description="state checks made (validity tests and advancement steps); "
                        "t_p, t_c, t_smooth and t_pre are in the artifact's timing as '<name>.t_p' etc.")


class PlannedPath(Strict):
    name: str = Field(description="query name, e.g. 'leg:start->twist:screw_1' or 'pull:connector'")
    kind: Literal["leg", "primitive", "query", "problem"] = "query"
    primitive: str | None = None
    planner: str
    step: str = Field(description="min | max | adaptive | a fixed step")
    space: Literal["cartesian", "joint"] = "cartesian"
    start: list[float]
    goal: list[float]
    raw: list[list[float]] = Field(description="TCP positions [x, y, z], m, world frame")
    smoothed: list[list[float]]
    raw_joints: list[list[float]] | None = None
    smoothed_joints: list[list[float]] | None = None
    trajectory: Trajectory | None = None
    metrics: PathMetrics
    scene: str | None = Field(default=None, description="a problem set's problem: its scene file, relative to "
                              "this artifact")
    reason: str | None = Field(default=None, description="why there is no path (metrics.success false): the "
                               "problem's bad input or the planner's no-solution message")

    @model_validator(mode="after")
    def _points(self) -> PlannedPath:
        for name in ("raw", "smoothed"):
            for i, pt in enumerate(getattr(self, name)):
                if len(pt) != 3:
                    raise ValueError(f"{self.name}: {name}[{i}]: a TCP position needs 3 numbers")
        if self.kind == "primitive" and not self.primitive:
            raise ValueError(f"{self.name}: a primitive motion names no primitive")
        return self


class PathsData(Strict):
    robot: str
    map: str = Field(description="the map planned in, path relative to this artifact")
    paths: list[PlannedPath]

    @model_validator(mode="after")
    def _unique(self) -> PathsData:
        seen: set[str] = set()
        for p in self.paths:
            if p.name in seen:
                raise ValueError(f"paths: {p.name!r} listed twice")
            seen.add(p.name)
        return self


class Paths(Envelope[PathsData]):
    kind: Literal["maintplan.paths"] = "maintplan.paths"
    schema_version: Literal[1] = 1
