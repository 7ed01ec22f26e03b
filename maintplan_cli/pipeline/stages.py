"""The chain of ``maintplan run``: which runner each stage calls, on which files.

Each stage is one library call, ``run_<stage>(request)``, the same call its command
makes: the pipeline builds the stage's request from the config (the files of the
chain, the seed, the stage's ``options``), so a stage behaves exactly as on the
command line, and ``--print-commands`` can show the equivalent shell lines. Outputs
have stable names in OUTDIR (the ``output`` column below), which the Makefile's file
targets use. Requests and runners are named as ``module:attribute`` and imported when
a stage needs them: a run whose stages are all current loads no stage library.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from maintplan_cli.errors import InputError
from maintplan_cli.runner import StageRequest, make_request


@dataclass
class RunContext:
    """Resolved paths and settings of one run."""

    config_file: Path
    data: Any  # RunConfigData
    outdir: Path
    enabled: set[str] = field(default_factory=set)
    scene_robot: str | None = None

    def src(self, rel: str | None) -> Path | None:
        """A path of the config, resolved relative to the config file."""
        if rel is None:
            return None
        p = Path(rel)
        return p if p.is_absolute() else (self.config_file.parent / p).resolve()

    def out(self, stage: str) -> Path:
        return self.outdir / STAGE_BY_NAME[stage].output

    def detections(self) -> Path:
        if self.data.detections is not None:
            return self.src(self.data.detections)
        return self.out("simulate")

    @property
    def robot(self) -> str | None:
        return self.data.robot or self.scene_robot


@dataclass(frozen=True)
class Stage:
    name: str  # the stage's name (config key; the subcommand unless ``command`` says otherwise)
    output: str  # stable file name in OUTDIR
    files: Callable[[RunContext], dict[str, Any]]  # request fields the chain sets: inputs of the stage
    request: str  # "module:Class" of the stage's StageRequest
    runner: str  # "module:function" of its run_<stage>
    needs: tuple[str, ...] = ()  # stages whose outputs it reads
    optional: tuple[str, ...] = ()  # stages it reads when they are enabled
    needs_scene: bool = False
    seeded: bool = False
    summary: str = ""  # the stage's role, for the progress line and the report
    command: str | None = None  # the maintplan subcommand when it differs from the stage's name

    @property
    def cmd(self) -> str:
        return self.command or self.name


def _relgraph(c: RunContext) -> dict[str, Any]:
    return {"model": c.src(c.data.assembly)}


def _mp_plan(c: RunContext) -> dict[str, Any]:
    return {"relgraph": c.out("relgraph"), "target": c.data.target, "kb": c.src(c.data.kb)}


def _simulate(c: RunContext) -> dict[str, Any]:
    return {"model": c.out("mp-plan"), "scene": c.src(c.data.scene)}


def _fuse(c: RunContext) -> dict[str, Any]:
    return {"mpset": c.out("mp-plan"), "detections": c.detections(), "scene": c.src(c.data.scene),
            "kb": c.src(c.data.kb)}


def _sequence(c: RunContext) -> dict[str, Any]:
    return {"mpset": c.out("mp-plan"), "beliefs": c.out("fuse") if "fuse" in c.enabled else None,
            "kb": c.src(c.data.kb)}


def _voxelize(c: RunContext) -> dict[str, Any]:
    return {"scene": c.src(c.data.scene)}


def _asd(c: RunContext) -> dict[str, Any]:
    return {"voxelmap": c.out("voxelize")}


def _pathplan(c: RunContext) -> dict[str, Any]:
    return {"map": c.out("asd"), "sequence": c.out("sequence"), "scene": c.src(c.data.scene), "robot": c.robot}


def _compile_dsl(c: RunContext) -> dict[str, Any]:
    return {"sequence": c.out("sequence"), "paths": c.out("pathplan") if "pathplan" in c.enabled else None,
            "scene": c.src(c.data.scene)}


def _refs(pkg: str, request: str, runner: str) -> dict[str, str]:
    return {"request": f"maintplan_cli.{pkg}.request:{request}", "runner": f"maintplan_cli.{pkg}.run:{runner}"}


CHAIN: tuple[Stage, ...] = (
    Stage("relgraph", "relgraph.json", _relgraph, **_refs("relgraph", "RelgraphRequest", "run_relgraph"), seeded=True, summary="relation graph and disassembly spaces"),
    Stage("mp-plan", "mpset.json", _mp_plan, **_refs("mp_plan", "MpPlanRequest", "run_mp_plan"), needs=("relgraph",), summary="manipulation primitives"),
    Stage("simulate", "detections.json", _simulate, **_refs("fuse", "SimulateRequest", "run_simulate_detections"),
          needs=("mp-plan",), needs_scene=True, seeded=True,
          summary="simulated camera detections", command="simulate-detections"),
    Stage("fuse", "beliefs.json", _fuse, **_refs("fuse", "FuseRequest", "run_fuse"), needs=("mp-plan",), optional=("simulate",), seeded=True,
          summary="belief table, visible and accessible primitives"),
    Stage("sequence", "sequence.json", _sequence, **_refs("sequence", "SequenceRequest", "run_sequence"), needs=("mp-plan",), optional=("fuse",), seeded=True,
          summary="order of the primitives"),
    Stage("voxelize", "voxelmap.json", _voxelize, **_refs("mapping", "VoxelizeRequest", "run_voxelize"), needs_scene=True, seeded=True, summary="probabilistic voxel map"),
    Stage("asd", "asdmap.json", _asd, **_refs("asd", "AsdRequest", "run_asd"), needs=("voxelize",), summary="adaptive space division"),
    Stage("pathplan", "paths.json", _pathplan, **_refs("pathplan", "PathplanRequest", "run_pathplan"), needs=("asd", "sequence"), needs_scene=True, seeded=True,
          summary="paths of the legs and primitives"),
    Stage("compile-dsl", "program.mpl", _compile_dsl, **_refs("dsl", "CompileDslRequest", "run_compile_dsl"),
          needs=("sequence",), optional=("pathplan",),
          summary="checked robot program"),
)
STAGE_BY_NAME = {s.name: s for s in CHAIN}


def enabled_stages(data: Any) -> set[str]:
    """Stages that run: enabled in the config, with a scene where needed, upstream enabled.

    ``simulate`` runs only when the config names no detections file.
    """
    on: set[str] = set()
    for st in CHAIN:
        cfg = data.stages.get(st.name)
        if cfg is not None and not cfg.enabled:
            continue
        if st.name == "simulate" and data.detections is not None:
            continue
        if st.needs_scene and data.scene is None:
            continue
        if any(n not in on for n in st.needs):
            continue
        if st.name == "fuse" and data.detections is None and "simulate" not in on:
            continue
        on.add(st.name)
    return on


# --------------------------------------------------------------------------- requests
def load(ref: str) -> Any:
    """The object a ``module:attribute`` reference names (a stage's request class or runner)."""
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


# Fields the pipeline sets itself; a config may not override them (the chain would break).
RESERVED = {"output", "seed", "fmt", "target", "beliefs", "paths", "sequence", "scene", "kb"}


def option_fields(stage: str, options: dict[str, Any], where: str) -> dict[str, Any]:
    """A stage's config options as request fields; unknown or reserved keys are input errors naming the key path.

    A key is the option's long name without ``--`` (``p_trust`` or ``p-trust`` for
    ``--p-trust``), which is also the field's name.
    """
    st = STAGE_BY_NAME[stage]
    cls: type[StageRequest] = load(st.request)
    out: dict[str, Any] = {}
    for key in sorted(options):
        path = f"{where}.stages.{stage}.options.{key}"
        name = cls.field_of("--" + key.replace("_", "-")) or (key if key in cls.model_fields else None)
        if name in RESERVED:
            raise InputError(f"{path}: set by maintplan run itself (use the config's own field instead)")
        if name is None or name in cls.positional:
            raise InputError(f"{path}: unknown option of `maintplan {st.cmd}` (known: {_known(cls)})")
        out[name] = options[key]
    return out


def _known(cls: type[StageRequest]) -> str:
    names = sorted(n for n in cls.model_fields if n not in RESERVED and n not in cls.positional)
    return ", ".join(names) or "none"


def stage_request(ctx: RunContext, name: str, where: str = "data") -> StageRequest:
    """The request of one stage of the run: the chain's files, -o, the seed and the config's options."""
    st = STAGE_BY_NAME[name]
    cls: type[StageRequest] = load(st.request)
    values = {k: v for k, v in st.files(ctx).items() if v is not None}
    values["output"] = ctx.out(name)
    if st.seeded:
        values["seed"] = ctx.data.seed
    cfg = ctx.data.stages.get(name)
    if cfg is not None and cfg.options:
        values.update(option_fields(name, cfg.options, where))
    return make_request(cls, values, where=f"{where}.stages.{name}.options")
