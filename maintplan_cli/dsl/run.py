"""The compile-dsl stage: compile a sequence (+ paths) into a program, or check / reformat / run one.

``run_compile_dsl(request)`` is what ``maintplan compile-dsl`` and ``maintplan run``
call; the work is in :mod:`maintplan_cli.dsl.service`.
"""

from __future__ import annotations

from pathlib import Path

from maintplan_cli.dsl import service
from maintplan_cli.dsl.request import CompileDslRequest
from maintplan_cli.errors import UsageError
from maintplan_cli.runner import SILENT, Log, StageResult


def run_compile_dsl(req: CompileDslRequest, log: Log = SILENT) -> StageResult:
    """Do the one mode the request names; raises :class:`service.ProgramError` with file:line:col issues."""
    modes = [m for m in (req.sequence, req.check, req.reformat, req.run) if m is not None]
    if len(modes) != 1:
        raise UsageError("give exactly one of SEQUENCE, --check FILE, --reformat FILE or --run FILE")
    if req.robot is not None:  # written into the header as given: a typo must not reach the program
        from maintplan_cli.robots.load import check_robot_spec, load_robot

        check_robot_spec(req.robot)
        load_robot(req.robot)  # the radius / the file itself (exit 1)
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
