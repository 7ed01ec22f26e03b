"""``maintplan compile-dsl``: write, check, reformat, run and dry-run manipulation programs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    JsonOpt,
    QuietOpt,
    SeedOpt,
    check_format,
    cli_log,
    emit_summary,
    err_console,
    user_errors,
)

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
        opts = dict(locals())
        with user_errors(quiet):
            from maintplan_cli.dsl.run import CompileDslRequest, run_compile_dsl
            from maintplan_cli.dsl.service import ProgramError
            from maintplan_cli.runner import make_request

            check_format(fmt)
            req = make_request(CompileDslRequest, {k: v for k, v in opts.items() if k not in ("quiet", "json_")})
            req.check_paths()
            try:
                res = run_compile_dsl(req, log=cli_log())
            except ProgramError as exc:
                # file:line:col lines with the source line and a caret: several lines, not one
                err_console.print(exc.rendered, markup=False, highlight=False, emoji=False)
                raise typer.Exit(1) from None
            emit_summary(json_, res.summary, res.output)
