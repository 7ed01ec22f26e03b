"""``maintplan compile-dsl``: write, check, reformat, run and dry-run manipulation programs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, SeedOpt, emit_summary, info, user_errors

PathOpt = Optional[Path]


def register(app: typer.Typer) -> None:
    @app.command("compile-dsl")
    def compile_dsl_cmd(
        sequence: Annotated[PathOpt, typer.Argument(help="maintplan.sequence to compile (omit with --check/--reformat/--run).",
                                                    show_default=False)] = None,
        paths: Annotated[PathOpt, typer.Option("--paths", help="maintplan.paths: planned legs and primitive motions "
                                               "(without it motions stay symbolic).")] = None,
        output: Annotated[PathOpt, typer.Option("-o", "--output", help="Program file to write (.mpl; '-' for stdout); "
                                                "with --reformat: where to write (default: in place).")] = None,
        mpset: Annotated[PathOpt, typer.Option("--mpset", help="maintplan.mpset (default: from the sequence's inputs).")] = None,
        beliefs: Annotated[PathOpt, typer.Option("--beliefs", help="maintplan.beliefs (default: from the sequence's inputs).")] = None,
        scene: Annotated[PathOpt, typer.Option("--scene", help="maintplan.scene (assembly placement, robot base).")] = None,
        robot: Annotated[Optional[str], typer.Option("--robot", help="Robot spec for the header / the dry run "
                                                     "(default: the paths' or scene's robot).")] = None,
        guard: Annotated[float, typer.Option("--guard", help="Guard the program by belief(target) >= GUARD when beliefs "
                                             "are known; negative disables it.")] = 0.9,
        retry: Annotated[int, typer.Option("--retry", min=0, max=10, help="Wrap every twist in retry N (0 = no retry).")] = 0,
        check: Annotated[PathOpt, typer.Option("--check", help="Parse and validate this program; exit 1 with "
                                               "file:line:col messages on errors.")] = None,
        reformat: Annotated[PathOpt, typer.Option("--reformat", help="Rewrite this program in canonical layout.")] = None,
        run: Annotated[PathOpt, typer.Option("--run", help="Interpret this program into skill primitives (a trace).")] = None,
        trace: Annotated[PathOpt, typer.Option("--trace", help="Where --run/--dry-run writes the maintplan.trace.")] = None,
        dry_run: Annotated[PathOpt, typer.Option("--dry-run", help="maintplan.voxelmap: replay every pose and path "
                                                 "against it and the robot (with --run or --check).")] = None,
        skills: Annotated[PathOpt, typer.Option("--skills", help="Skill library YAML (default: the built-in one).")] = None,
        fmt: Annotated[Optional[str], typer.Option("--format", help="json|yaml for the trace (default: from --trace).",
                                                   show_default=False)] = None,
        seed: SeedOpt = 0,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Compile a sequence (+ paths) into a manipulation program, or check / reformat / run one (paper §IV)."""
        with user_errors(quiet):
            from maintplan_cli.cli.common import check_format
            from maintplan_cli.errors import UsageError

            check_format(fmt)
            modes = [m for m in (sequence, check, reformat, run) if m is not None]
            if len(modes) != 1:
                raise UsageError("give exactly one of SEQUENCE, --check FILE, --reformat FILE or --run FILE")
            from maintplan_cli.dsl import service

            try:
                summary = _dispatch(service, sequence, output, paths, mpset, beliefs, scene, robot, guard, retry,
                                    reformat, check, run, trace, dry_run, skills, fmt, seed, quiet)
            except service.ProgramError as exc:
                # file:line:col lines with the source line and a caret: several lines, not one
                from maintplan_cli.cli.common import err_console

                err_console.print(exc.rendered, markup=False, highlight=False, emoji=False)
                raise typer.Exit(1) from None
            emit_summary(json_, summary, output if sequence is not None else None)


def _dispatch(service, sequence, output, paths, mpset, beliefs, scene, robot, guard, retry, reformat, check, run,
              trace, dry_run, skills, fmt, seed, quiet) -> dict:
    from maintplan_cli.errors import UsageError

    if sequence is not None:
        if output is None:
            raise UsageError("compile-dsl SEQUENCE needs -o program.mpl")
        summary = service.compile_command(sequence, output, paths=paths, mpset=mpset, beliefs=beliefs,
                                          scene=scene, robot=robot, guard=None if guard < 0 else guard,
                                          retry=retry, seed=seed)
        info(f"[green]wrote[/] {output} ({summary['statements']} statements)")
    elif reformat is not None:
        summary = service.reformat_command(reformat, output)
        info(f"[green]{'reformatted' if summary['changed'] else 'unchanged'}[/] {summary['file']}")
    else:
        program = check if check is not None else run
        summary = service.check_command(program, quiet=quiet)
        if run is not None or dry_run is not None:
            summary.update(service.run_command(program, trace_out=trace or output, map_path=dry_run,
                                               robot=robot, skills=skills, fmt=fmt, quiet=quiet))
        else:
            info(f"[green]ok[/] {summary['file']} ({summary['statements']} statements)")
    return summary
