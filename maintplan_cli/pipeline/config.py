"""Reading and checking a run config before any stage runs.

Every problem a config can have is found here, up front, and reported with its key
path (``run.yaml: data.stages.fuse.options.p_trus: unknown option ...``): a file it
names that does not exist, an option a stage does not have, a target that is not a
component of the assembly. Nothing is written before the config is known to be good.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from maintplan_cli.errors import InputError
from maintplan_cli.pipeline.stages import CHAIN, RunContext, command_params, enabled_stages, option_argv

MESH_SUFFIXES = (".stl", ".obj", ".glb", ".gltf", ".ply", ".off", ".step", ".stp")


def available_commands(app: Any) -> set[str]:
    from maintplan_cli.pipeline.stages import click_group

    return set(click_group(app).list_commands(None))


def component_ids(assembly: Path, text: str | None = None) -> list[str]:
    """Component ids of an assembly model (``text``: its content, when already read), or a mesh folder's stems."""
    if assembly.is_dir():
        return sorted(p.stem for p in assembly.iterdir() if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)
    from maintplan_cli.artifacts.io import display, format_of, load_document, parse_text

    if text is not None and "\ufffd" not in text and text.strip():
        doc = parse_text(text, format_of(assembly, None), display(assembly))
    else:
        doc = load_document(assembly)  # reads again for its own errors (empty, not UTF-8)
    comps = (doc.get("data") or {}).get("components") if isinstance(doc, dict) else None
    if not isinstance(comps, list):
        raise InputError(f"{assembly}: data.components: missing (is this a maintplan.assembly model?)")
    return [str(c.get("id")) for c in comps if isinstance(c, dict)]


def _scene_robot(scene: Path) -> str | None:
    from maintplan_cli.artifacts.io import load_document

    doc = load_document(scene)
    data = doc.get("data") if isinstance(doc, dict) else None
    robot = data.get("robot") if isinstance(data, dict) else None
    return str(robot) if robot else None


def prepare(config_file: Path, outdir: Path, app: Any) -> RunContext:
    """Validate the config and its files; create OUTDIR; return the run context."""
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.runconfig import RunConfig

    cfg = read_artifact(config_file, RunConfig)
    ctx = RunContext(config_file=Path(config_file).resolve(), data=cfg.data, outdir=Path(outdir).resolve())
    where = str(config_file)
    for key in ("assembly", "scene", "kb", "detections"):
        rel = getattr(cfg.data, key)
        if rel is None:
            continue
        p = ctx.src(rel)
        if not p.exists():
            raise InputError(f"{where}: data.{key}: {rel} does not exist (paths are relative to the config file)")
        if key != "assembly" and p.is_dir():
            raise InputError(f"{where}: data.{key}: {rel} is a folder, expected a file")
    ids = component_ids(ctx.src(cfg.data.assembly))
    if cfg.data.target not in ids:
        shown = ", ".join(ids[:12]) + (", ..." if len(ids) > 12 else "")
        raise InputError(f"{where}: data.target: {cfg.data.target!r} is not a component of {cfg.data.assembly} ({shown})")
    if cfg.data.scene:
        ctx.scene_robot = _scene_robot(ctx.src(cfg.data.scene))
    available = available_commands(app)
    ctx.enabled = enabled_stages(cfg.data, available)
    for st in CHAIN:
        sc = cfg.data.stages.get(st.name)
        if sc is None or not sc.options:
            continue
        if st.cmd not in available:
            raise InputError(f"{where}: data.stages.{st.name}: this maintplan has no `{st.cmd}` command")
        option_argv(st.name, sc.options, command_params(app, st.cmd), f"{where}: data")
    if outdir.exists() and not outdir.is_dir():
        raise InputError(f"{outdir}: exists and is not a folder (choose another -o)")
    ctx.outdir.mkdir(parents=True, exist_ok=True)
    return ctx
