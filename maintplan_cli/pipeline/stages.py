"""The chain of ``maintplan run``: which command each stage calls, on which files.

Each stage is one ``maintplan`` subcommand run in-process through the typer app, so a
stage behaves exactly as on the command line (same options, messages and exit codes)
and ``--print-commands`` can show the equivalent shell lines. Outputs have stable
names in OUTDIR (the ``output`` column below), which the Makefile's file targets use.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from maintplan_cli.errors import InputError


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
    argv: Callable[[RunContext], list[str]]  # everything but -o, --seed and user options
    needs: tuple[str, ...] = ()  # stages whose outputs it reads
    optional: tuple[str, ...] = ()  # stages it reads when they are enabled
    needs_scene: bool = False
    seeded: bool = False
    summary: str = ""  # the stage's role, for the progress line and the report
    command: str | None = None  # the maintplan subcommand when it differs from the stage's name

    @property
    def cmd(self) -> str:
        return self.command or self.name


def _s(p: Path | None) -> str:
    return str(p)


def _relgraph(c: RunContext) -> list[str]:
    return [_s(c.src(c.data.assembly))]


def _mp_plan(c: RunContext) -> list[str]:
    return [_s(c.out("relgraph")), "--target", c.data.target, *_kb(c)]


def _kb(c: RunContext) -> list[str]:
    return ["--kb", _s(c.src(c.data.kb))] if c.data.kb else []


def _simulate(c: RunContext) -> list[str]:
    return [_s(c.out("mp-plan")), "--scene", _s(c.src(c.data.scene))]


def _fuse(c: RunContext) -> list[str]:
    argv = [_s(c.out("mp-plan")), _s(c.detections())]
    if c.data.scene:
        argv += ["--scene", _s(c.src(c.data.scene))]
    return argv + _kb(c)


def _sequence(c: RunContext) -> list[str]:
    argv = [_s(c.out("mp-plan"))]
    if "fuse" in c.enabled:
        argv += ["--beliefs", _s(c.out("fuse"))]
    return argv + _kb(c)


def _voxelize(c: RunContext) -> list[str]:
    return ["--scene", _s(c.src(c.data.scene))]


def _asd(c: RunContext) -> list[str]:
    return [_s(c.out("voxelize"))]


def _pathplan(c: RunContext) -> list[str]:
    argv = [_s(c.out("asd")), "--sequence", _s(c.out("sequence")), "--scene", _s(c.src(c.data.scene))]
    if c.robot:
        argv += ["--robot", c.robot]
    return argv


def _compile_dsl(c: RunContext) -> list[str]:
    argv = [_s(c.out("sequence"))]
    if "pathplan" in c.enabled:
        argv += ["--paths", _s(c.out("pathplan"))]
    if c.data.scene:
        argv += ["--scene", _s(c.src(c.data.scene))]
    return argv


CHAIN: tuple[Stage, ...] = (
    Stage("relgraph", "relgraph.json", _relgraph, seeded=True, summary="relation graph and disassembly spaces"),
    Stage("mp-plan", "mpset.json", _mp_plan, needs=("relgraph",), summary="manipulation primitives"),
    Stage("simulate", "detections.json", _simulate, needs=("mp-plan",), needs_scene=True, seeded=True,
          summary="simulated camera detections", command="simulate-detections"),
    Stage("fuse", "beliefs.json", _fuse, needs=("mp-plan",), optional=("simulate",), seeded=True,
          summary="belief table, visible and accessible primitives"),
    Stage("sequence", "sequence.json", _sequence, needs=("mp-plan",), optional=("fuse",), seeded=True,
          summary="order of the primitives"),
    Stage("voxelize", "voxelmap.json", _voxelize, needs_scene=True, seeded=True, summary="probabilistic voxel map"),
    Stage("asd", "asdmap.json", _asd, needs=("voxelize",), summary="adaptive space division"),
    Stage("pathplan", "paths.json", _pathplan, needs=("asd", "sequence"), needs_scene=True, seeded=True,
          summary="paths of the legs and primitives"),
    Stage("compile-dsl", "program.mpl", _compile_dsl, needs=("sequence",), optional=("pathplan",),
          summary="checked robot program"),
)
STAGE_BY_NAME = {s.name: s for s in CHAIN}


def enabled_stages(data: Any, available: set[str]) -> set[str]:
    """Stages that run: enabled in the config, installed, with a scene where needed, upstream enabled.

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
        if st.cmd not in available:
            continue
        if any(n not in on for n in st.needs):
            continue
        if st.name == "fuse" and data.detections is None and "simulate" not in on:
            continue
        on.add(st.name)
    return on


# --------------------------------------------------------------------------- options
_GROUPS: dict[int, Any] = {}


def use_group(app: Any, group: Any) -> None:
    """Reuse the click group typer already built for this invocation (``ctx.find_root().command``)."""
    if hasattr(group, "commands"):
        _GROUPS.setdefault(id(app), group)


def click_group(app: Any) -> Any:
    """The click group of the typer app, built once (building it costs tens of ms)."""
    import typer

    group = _GROUPS.get(id(app))
    if group is None:
        group = _GROUPS[id(app)] = typer.main.get_command(app)
    return group


def command_params(app: Any, name: str) -> dict[str, Any]:
    """Long option name (``--p-trust``) -> click parameter of ``maintplan <name>``."""
    cmd = click_group(app).get_command(None, name)
    if cmd is None:
        return {}
    out = {}
    for p in cmd.params:
        for opt in list(getattr(p, "opts", [])) + list(getattr(p, "secondary_opts", [])):
            if opt.startswith("--"):
                out[opt] = p
    return out


# Options the pipeline sets itself; a config may not override them (the chain would break).
RESERVED = {"--output", "--seed", "--json", "--quiet", "--format", "--target", "--beliefs", "--paths", "--sequence",
            "--scene", "--kb"}


def option_argv(stage: str, options: dict[str, Any], params: dict[str, Any], where: str) -> list[str]:
    """``--key value`` tokens for a stage's config options; unknown ones are input errors naming the key path."""
    argv: list[str] = []
    for key in sorted(options):
        value = options[key]
        flag = "--" + key.replace("_", "-")
        path = f"{where}.stages.{stage}.options.{key}"
        if flag in RESERVED:
            raise InputError(f"{path}: set by maintplan run itself (use the config's own field instead)")
        if isinstance(value, bool):
            name = flag if value else "--no-" + flag[2:]
            p = params.get(flag)
            if p is None:
                raise InputError(f"{path}: unknown option of `maintplan {STAGE_BY_NAME[stage].cmd}` (known: {_known(params)})")
            if getattr(p, "is_flag", False) and name in params:
                argv.append(name)
                continue
            if not getattr(p, "is_flag", False):
                argv += [flag, "true" if value else "false"]
                continue
            raise InputError(f"{path}: `maintplan {STAGE_BY_NAME[stage].cmd}` has no {name} switch (remove the key)")
        if flag not in params:
            raise InputError(f"{path}: unknown option of `maintplan {STAGE_BY_NAME[stage].cmd}` (known: {_known(params)})")
        for v in value if isinstance(value, list) else [value]:
            argv += [flag, str(v)]
    return argv


def _known(params: dict[str, Any]) -> str:
    names = sorted(k[2:] for k in params if k not in RESERVED and k not in ("--help",) and not k.startswith("--no-"))
    return ", ".join(names) or "none"
