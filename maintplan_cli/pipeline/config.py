"""Reading and checking a run config before any stage runs.

Every problem a config can have is found here, up front, and reported with its key
path (``run.yaml: data.stages.fuse.options.p_trus: unknown option ...``): a file it
names that does not exist, an option a stage does not have, a target that is not a
component of the assembly. Nothing is written before the config is known to be good.
"""

from __future__ import annotations

from pathlib import Path

from maintplan_cli.artifacts.io import display, format_of, load_document, parse_text, read_artifact
from maintplan_cli.artifacts.runconfig import RunConfig
from maintplan_cli.errors import InputError
from maintplan_cli.pipeline.stages import CHAIN, RunContext, enabled_stages, option_fields, stage_request

MESH_SUFFIXES = (".stl", ".obj", ".glb", ".gltf", ".ply", ".off", ".step", ".stp")


def component_ids(assembly: Path, text: str | None = None) -> list[str]:
    """Component ids of an assembly model (``text``: its content, when already read), or a mesh folder's stems."""
    if assembly.is_dir():
        return sorted(p.stem for p in assembly.iterdir() if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)
    if text is not None and "\ufffd" not in text and text.strip():
        doc = parse_text(text, format_of(assembly, None), display(assembly))
    else:
        doc = load_document(assembly)  # reads again for its own errors (empty, not UTF-8)
    comps = (doc.get("data") or {}).get("components") if isinstance(doc, dict) else None
    if not isinstance(comps, list):
        raise InputError(f"{assembly}: data.components: missing (is this a maintplan.assembly model?)")
    return [str(c.get("id")) for c in comps if isinstance(c, dict)]


def _scene_robot(scene: Path) -> str | None:
    doc = load_document(scene)
    data = doc.get("data") if isinstance(doc, dict) else None
    robot = data.get("robot") if isinstance(data, dict) else None
    return str(robot) if robot else None


def prepare(config_file: Path, outdir: Path, *, create: bool = True) -> RunContext:
    """Validate the config, its files and every stage's request; create OUTDIR (unless not ``create``)."""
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
        from maintplan_cli.errors import did_you_mean

        raise InputError(f"{where}: data.target: {cfg.data.target!r} is not a component of {cfg.data.assembly}"
                         f"{did_you_mean(cfg.data.target, ids)} ({shown})")
    if cfg.data.scene:
        ctx.scene_robot = _scene_robot(ctx.src(cfg.data.scene))
    ctx.enabled = enabled_stages(cfg.data)
    for st in CHAIN:
        sc = cfg.data.stages.get(st.name)
        if sc is None or not sc.options:
            continue
        if st.name in ctx.enabled:
            stage_request(ctx, st.name, f"{where}: data")  # the same validation the command line gets
        else:
            option_fields(st.name, sc.options, f"{where}: data")
    if outdir.exists() and not outdir.is_dir():
        raise InputError(f"{outdir}: exists and is not a folder (choose another -o)")
    if create:
        try:
            ctx.outdir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{outdir}: cannot make this folder ({exc.strerror}; choose another -o)") from None
    return ctx
