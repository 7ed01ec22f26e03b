"""``maintplan.runconfig``: one hand-written file that drives ``maintplan run``.

It names the inputs of the whole chain (paper Fig. 1: relation graph, primitives,
fusion, sequence, voxel map, ASD, paths, program) and the options of every stage.
Paths are relative to the config file. A stage's ``options`` are the long options of
its own command (``maintplan <stage> --help``), written without the leading dashes
(``p-trust: 0.9`` or ``p_trust: 0.9``); ``true``/``false`` switch a flag on or off and
a list repeats the option.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.envelope import Envelope, Strict

# The chain in pipeline order (command names); ``simulate`` writes the detections
# when the config names none.
STAGES = ("relgraph", "mp-plan", "simulate", "fuse", "sequence", "voxelize", "asd", "pathplan", "compile-dsl")

OptionValue = str | int | float | bool | list[str | int | float]


class StageConfig(Strict):
    enabled: bool = Field(default=True, description="false leaves the stage (and what needs it) out")
    options: dict[str, OptionValue] = Field(
        default_factory=dict, description="long options of the stage's command, without the dashes"
    )


class ReportConfig(Strict):
    html: bool = Field(default=True, description="write report.html")
    glb: bool = Field(default=True, description="write scene.glb")


class StagesConfig(Strict):
    """Per-stage settings, keyed by the stage's command name; an unknown key is an error."""

    relgraph: StageConfig | None = None
    mp_plan: StageConfig | None = Field(default=None, alias="mp-plan")
    simulate: StageConfig | None = None
    fuse: StageConfig | None = None
    sequence: StageConfig | None = None
    voxelize: StageConfig | None = None
    asd: StageConfig | None = None
    pathplan: StageConfig | None = None
    compile_dsl: StageConfig | None = Field(default=None, alias="compile-dsl")

    def get(self, stage: str) -> StageConfig | None:
        """The settings of ``stage`` (command name, e.g. ``mp-plan``), or None."""
        return getattr(self, stage.replace("-", "_"), None)


class RunConfigData(Strict):
    name: str = Field(default="run", description="a label for the run (report title)")
    assembly: str = Field(description="assembly model (YAML/JSON) or a folder of meshes, relative to this file")
    target: str = Field(min_length=1, description="the component to take out, C_da")
    scene: str | None = Field(default=None, description="scene file (robot, workspace, placement, cameras)")
    robot: str | None = Field(default=None, description="overrides the scene's robot: sphere:R, ur5, panda, DH/URDF")
    kb: str | None = Field(default=None, description="knowledge base for mp-plan (default: the packaged one)")
    detections: str | None = Field(default=None, description="detection frames; when absent the simulator makes them")
    seed: int = Field(default=0, ge=0, description="one seed for the whole run (each stage gets it; >= 0, as numpy takes)")
    stages: StagesConfig = Field(default_factory=StagesConfig, description="per-stage options, keyed by command")
    report: ReportConfig = Field(default_factory=ReportConfig)

    @model_validator(mode="after")
    def _detections_or_simulator(self) -> RunConfigData:
        sim = self.stages.get("simulate")
        if self.detections is not None and sim is not None and sim.enabled and sim.options:
            raise ValueError("stages.simulate: options given but detections names a file (use one of the two)")
        return self


class RunConfig(Envelope[RunConfigData]):
    kind: Literal["maintplan.runconfig"] = "maintplan.runconfig"
    schema_version: Literal[1] = 1
