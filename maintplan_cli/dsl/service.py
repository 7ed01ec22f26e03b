"""File-level operations behind ``compile-dsl``: compile, check, reformat, run.

Pure of printing: results are summaries (dicts), problems are exceptions. A program
problem is a :class:`ProgramError` whose ``rendered`` text holds one
``file:line:col: error: message`` line per issue with the source line and a caret;
the command prints it as is.
"""

from __future__ import annotations

import os
from pathlib import Path

from maintplan_cli.errors import InputError

PROGRAM_SUFFIX = ".mpl"


class ProgramError(InputError):
    """Issues in a program file; ``rendered`` is the multi-line report."""

    def __init__(self, rendered: str) -> None:
        super().__init__(rendered.splitlines()[0] if rendered else "invalid program")
        self.rendered = rendered


def _read_program(path: Path) -> str:
    if str(path) == "-":
        import sys

        return sys.stdin.read()
    if not path.exists():
        raise InputError(f"{path}: no such file (check the path)")
    if path.is_dir():
        raise InputError(f"{path}: is a folder, expected a program file")
    return path.read_bytes().decode("utf-8", errors="strict")


def _peek_kind(path: Path) -> str | None:
    from maintplan_cli.artifacts.io import load_document

    try:
        doc = load_document(path)
    except Exception:  # an input that does not parse is simply not one we follow
        return None
    return doc.get("kind") if isinstance(doc, dict) else None


def inputs_by_kind(art_path: Path, art) -> dict[str, Path]:
    """The existing input files recorded in ``art.inputs``, by their kind."""
    from maintplan_cli.artifacts.io import resolve_input

    out: dict[str, Path] = {}
    for ref in getattr(art, "inputs", []) or []:
        if ref.path == "-":
            continue
        p = resolve_input(art_path, ref)
        if p.is_dir():
            out.setdefault("maintplan.assembly", p)
        elif p.is_file():
            kind = _peek_kind(p)
            if kind:
                out.setdefault(kind, p)
    return out


def compile_command(sequence: Path, out: Path, *, paths: Path | None = None, mpset: Path | None = None,
                    beliefs: Path | None = None, scene: Path | None = None, robot: str | None = None,
                    guard: float | None = 0.9, retry: int = 0, seed: int = 0) -> dict:
    """Compile ``sequence`` (+ ``paths``) into the program file ``out`` and check it."""
    from maintplan_cli.artifacts.beliefs import Beliefs
    from maintplan_cli.artifacts.io import atomic_write_text, read_artifact
    from maintplan_cli.artifacts.mpset import MPSet
    from maintplan_cli.artifacts.paths import Paths
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.artifacts.sequence import Sequence
    from maintplan_cli.dsl.compiler import compile_text

    seq = read_artifact(sequence, Sequence)
    found = inputs_by_kind(sequence, seq)
    mpset = mpset or found.get("maintplan.mpset")
    if mpset is None:
        raise InputError(f"{sequence}: its inputs name no mpset (give --mpset mpset.json)")
    mp = read_artifact(mpset, MPSet)
    found_mp = inputs_by_kind(mpset, mp)
    beliefs = beliefs or found.get("maintplan.beliefs")
    bel = read_artifact(beliefs, Beliefs) if beliefs is not None else None
    found_bel = inputs_by_kind(beliefs, bel) if bel is not None else {}
    pa = read_artifact(paths, Paths) if paths is not None else None
    found_pa = inputs_by_kind(paths, pa) if pa is not None else {}
    scene = scene or next((f.get("maintplan.scene") for f in (found, found_mp, found_bel, found_pa)
                           if f.get("maintplan.scene")), None)
    relgraph = found_mp.get("maintplan.relgraph")
    assembly = None
    if relgraph is not None:
        from maintplan_cli.artifacts.relgraph import RelGraph

        assembly = inputs_by_kind(relgraph, read_artifact(relgraph, RelGraph)).get("maintplan.assembly")
    assembly = assembly or found_bel.get("maintplan.assembly")
    sc = read_artifact(scene, Scene) if scene is not None else None
    if robot is None:
        robot = pa.data.robot if pa is not None else (sc.data.robot if sc is not None else None)

    base = Path.cwd() if str(out) == "-" else out.resolve().parent
    files = {}
    for key, p in (("assembly", assembly), ("relgraph", relgraph), ("mpset", mpset), ("beliefs", beliefs),
                   ("paths", paths), ("scene", scene)):
        if p is not None:
            files[key] = Path(os.path.relpath(Path(p).resolve(), base)).as_posix()
    text = compile_text(seq.data, mp.data, paths=pa.data if pa else None, beliefs=bel.data if bel else None,
                        files=files, robot=robot, guard=guard, retry=retry, source=Path(sequence).name,
                        tool_descriptions=tool_descriptions(mp, mpset))
    from maintplan_cli.dsl.checker import check_program, render_issues

    result = check_program(text, base_dir=base)
    if not result.ok:
        shown = str(out) if str(out) != "-" else "<stdout>"
        raise ProgramError(render_issues(result.issues, text, shown) +
                           "\n(the compiled program does not check: its inputs disagree; re-run the upstream stages)")
    forbid = [Path(p) for p in (sequence, mpset, beliefs, paths, scene) if p is not None]
    atomic_write_text(out, text, forbid=forbid)
    from maintplan_cli.dsl.ast import Guard

    guarded = bool(result.program.body) and isinstance(result.program.body[0], Guard)
    return {"program": str(out), "statements": count_statements(result.program), "guarded": guarded,
            "paths": paths is not None, "seed": seed}


def tool_descriptions(mp, mpset_path: Path) -> dict[str, str]:
    """Descriptions of the mpset's tools from the knowledge base it was planned with."""
    from maintplan_cli.errors import MaintplanError

    spec = (mp.params or {}).get("kb", "default")
    try:
        from maintplan_cli.mp_plan.kb import load_kb

        path = None
        if spec not in (None, "default"):
            path = Path(str(spec))
            if not path.is_absolute() and not path.exists():
                path = Path(mpset_path).resolve().parent / path
        kb = load_kb(path)
    except (MaintplanError, ImportError, OSError):
        return {}  # descriptions are a courtesy: a program without them is as valid
    out = {}
    for p in mp.data.primitives:
        ts = kb.spec(p.tool)
        if ts is not None and getattr(ts, "description", None):
            out[p.tool] = ts.description
    return out


def count_statements(program) -> int:
    from maintplan_cli.dsl.ast import walk

    return sum(1 for _ in walk(program.body))


def check_command(path: Path, *, quiet: bool = False) -> dict:
    """Check a program file; raises :class:`ProgramError` with every issue."""
    from maintplan_cli.dsl.checker import check_program, render_issues

    text = _decode(path)
    base = Path.cwd() if str(path) == "-" else path.resolve().parent
    result = check_program(text, base_dir=base)
    if not result.ok:
        raise ProgramError(render_issues(result.issues, text, _shown(path)))
    return {"file": _shown(path), "ok": True, "statements": count_statements(result.program), "parse_mode": result.mode}


def _shown(path: Path) -> str:
    return "<stdin>" if str(path) == "-" else str(path)


def _decode(path: Path) -> str:
    try:
        return _read_program(path)
    except UnicodeDecodeError as exc:
        raw = path.read_bytes()
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ProgramError(f"{_shown(path)}:{line}:{col}: error: not UTF-8 text (byte {exc.start}); "
                           "is this a program file?") from None


def reformat_command(path: Path, out: Path | None = None) -> dict:
    """Rewrite ``path`` (or write ``out``) in canonical layout; syntax errors raise ProgramError."""
    from maintplan_cli.artifacts.io import atomic_write_text
    from maintplan_cli.dsl.checker import render_issues
    from maintplan_cli.dsl.formatter import format_program
    from maintplan_cli.dsl.parse import parse_program

    text = _decode(path)
    parsed = parse_program(text)
    if parsed.issues:
        raise ProgramError(render_issues(parsed.issues, text, _shown(path)))
    new = format_program(parsed.program)
    target = out if out is not None else path
    if str(target) == "-" or new != text or target != path:
        atomic_write_text(target, new)
    return {"file": _shown(target), "changed": new != text}


def run_command(path: Path, *, trace_out: Path | None = None, map_path: Path | None = None, robot: str | None = None,
                skills: Path | None = None, fmt: str | None = None, quiet: bool = False) -> dict:
    """Interpret a (checked) program, optionally as a dry run; writes the trace when asked."""
    from maintplan_cli.artifacts.io import refs, write_artifact
    from maintplan_cli.artifacts.trace import Trace
    from maintplan_cli.dsl.checker import check_program
    from maintplan_cli.dsl.interpreter import interpret
    from maintplan_cli.dsl.skills import load_skills

    text = _decode(path)
    base = Path.cwd() if str(path) == "-" else path.resolve().parent
    result = check_program(text, base_dir=base)
    if not result.ok:
        from maintplan_cli.dsl.checker import render_issues

        raise ProgramError(render_issues(result.issues, text, _shown(path)))
    lib = load_skills(skills)
    if robot is None:
        robot = result.program.header.value("robot")
        if "robot" in result.context.files:  # a robot file named in the header: relative to the program
            robot = str(result.context.files["robot"])
        elif robot is None and result.context.artifacts.get("scene") is not None:
            robot = result.context.artifacts["scene"].data.robot
    replayer = None
    if map_path is not None:
        if robot is None:
            raise InputError(f"{_shown(path)}: a dry run needs a robot (add robot \"ur5\"; to the header or give --robot)")
        from maintplan_cli.dsl.dryrun import make_replayer

        sc = result.context.artifacts.get("scene")
        base_T = sc.data.base.matrix() if sc is not None else None
        replayer = make_replayer(map_path, robot, base_T)
    run = interpret(result.program, result.context, result.units, lib, replayer=replayer)
    out_base = Path.cwd() if trace_out is None or str(trace_out) == "-" else trace_out.resolve().parent
    data = {
        "program": Path(os.path.relpath(path.resolve(), out_base)).as_posix() if str(path) != "-" else "-",
        "skills": lib.source if skills is None else Path(os.path.relpath(Path(skills).resolve(), out_base)).as_posix(),
        "dry_run": map_path is not None,
        "map": Path(os.path.relpath(Path(map_path).resolve(), out_base)).as_posix() if map_path else None,
        "robot": robot, **run,
    }
    if trace_out is not None:
        roles = ["program"] + (["map"] if map_path else []) + (["skills"] if skills else [])
        inputs = refs(trace_out, path, map_path, skills, roles=roles)
        art = Trace(data=data, inputs=inputs, params={"dry_run": map_path is not None, "robot": robot,
                                                      "skills": data["skills"]})
        write_artifact(trace_out, art, fmt=fmt)
    summary = {"outcome": run["outcome"], "steps": len(run["steps"]), "dry_run": map_path is not None,
               "trace": str(trace_out) if trace_out else None}
    if run["outcome"] == "failed":
        from maintplan_cli.dsl.checker import render_issues
        from maintplan_cli.dsl.parse import Issue

        line = run["failed_line"] or 1
        lines = text.split("\n")
        col = (len(lines[line - 1]) - len(lines[line - 1].lstrip()) + 1) if line <= len(lines) else 1
        msg = run["message"].split(": ", 1)[1] if ": " in run["message"] else run["message"]
        raise ProgramError(render_issues([Issue(line, col, f"dry run: {msg}", 1)], text, _shown(path)))
    return summary
