"""The compile-dsl stage: compile a sequence (+ paths) into a program, or check / reformat / run one.

``run_compile_dsl(request)`` is what ``maintplan compile-dsl`` and ``maintplan run``
call; the work is in :mod:`maintplan_cli.dsl.service`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.dsl import service
from maintplan_cli.errors import UsageError
from maintplan_cli.runner import SILENT, Log, StageRequest, StageResult


class CompileDslRequest(StageRequest):
    """Options of ``maintplan compile-dsl`` (paper §IV). Exactly one of sequence, check, reformat, run."""

    positional = ("sequence",)

    sequence: Optional[Path] = Field(None, description="maintplan.sequence to compile")
    paths: Optional[Path] = Field(None, description="maintplan.paths: planned legs and primitive motions")
    output: Optional[Path] = Field(None, description="program file to write (.mpl; '-' for stdout)")
    mpset: Optional[Path] = Field(None, description="maintplan.mpset (default: from the sequence's inputs)")
    beliefs: Optional[Path] = Field(None, description="maintplan.beliefs (default: from the sequence's inputs)")
    scene: Optional[Path] = Field(None, description="maintplan.scene (assembly placement, robot base)")
    robot: Optional[str] = Field(None, description="robot spec for the header / the dry run")
    guard: float = Field(0.9, description="guard by belief(target) >= guard; negative disables it")
    retry: int = Field(0, ge=0, le=10, description="wrap every twist in retry N")
    check: Optional[Path] = Field(None, description="parse and validate this program")
    reformat: Optional[Path] = Field(None, description="rewrite this program in canonical layout")
    run: Optional[Path] = Field(None, description="interpret this program into skill primitives")
    trace: Optional[Path] = Field(None, description="where run/dry_run writes the maintplan.trace")
    dry_run: Optional[Path] = Field(None, description="maintplan.voxelmap to replay every pose and path against")
    skills: Optional[Path] = Field(None, description="skill library YAML (default: the built-in one)")
    fmt: Optional[str] = Field(None, description="json|yaml for the trace")
    seed: int = 0


def run_compile_dsl(req: CompileDslRequest, log: Log = SILENT) -> StageResult:
    """Do the one mode the request names; raises :class:`service.ProgramError` with file:line:col issues."""
    modes = [m for m in (req.sequence, req.check, req.reformat, req.run) if m is not None]
    if len(modes) != 1:
        raise UsageError("give exactly one of SEQUENCE, --check FILE, --reformat FILE or --run FILE")
    out = req.output
    if req.sequence is not None:
        if out is None:
            raise UsageError("compile-dsl SEQUENCE needs -o program.mpl")
        summary = service.compile_command(req.sequence, out, paths=req.paths, mpset=req.mpset, beliefs=req.beliefs,
                                          scene=req.scene, robot=req.robot, guard=None if req.guard < 0 else req.guard,
                                          retry=req.retry, seed=req.seed)
        log.done("wrote", f"{out} ({summary['statements']} statements)")
        return StageResult(Path(out), None, summary)
    if req.reformat is not None:
        summary = service.reformat_command(req.reformat, out)
        log.done("reformatted" if summary["changed"] else "unchanged", str(summary["file"]))
        return StageResult(None, None, summary)
    program = req.check if req.check is not None else req.run
    summary = service.check_command(program)
    if req.run is not None or req.dry_run is not None:
        summary.update(service.run_command(program, trace_out=req.trace or out, map_path=req.dry_run,
                                           robot=req.robot, skills=req.skills, fmt=req.fmt))
    else:
        log.done("ok", f"{summary['file']} ({summary['statements']} statements)")
    return StageResult(None, None, summary)
