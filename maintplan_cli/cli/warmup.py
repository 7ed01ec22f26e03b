"""``maintplan warmup``: compile the numba kernels once, in parallel (a fresh install, a CI job)."""

from __future__ import annotations

from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import emit_summary, info, progress, user_errors


def register(app: typer.Typer) -> None:
    @app.command("warmup")
    def warmup_cmd(
        jobs: Annotated[Optional[list[str]], typer.Argument(
            help="Kernel families: robot, stages, lattice, birrt, rrt, exact (default: all).")] = None,
        workers: Annotated[Optional[int], typer.Option("--workers", "-j", min=1,
                                                       help="Processes at a time (default: the CPU count).")] = None,
        quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No messages.")] = False,
        force: Annotated[bool, typer.Option("--force", help="Run every job, also those done for these kernel sources.")] = False,
        json_: Annotated[bool, typer.Option("--json", help="Print a machine-readable summary on stdout.")] = False,
    ) -> None:
        """Compile (or, when cached, load) every kernel once, one family per process.

        The first run after an install or an upgrade otherwise compiles the kernels it
        needs (the demo's path planning: about a minute); afterwards they load from
        ~/.cache/maintplan in well under a second. Run it in an image build or before a
        batch of parallel jobs, which would each compile the same kernels. Jobs already done
        for the current kernel sources are skipped (unless --force): `make install` runs it,
        and `make demo` and `make test` again, at no cost when nothing changed.
        """
        with user_errors(quiet):
            from maintplan_cli.jit import kernel_jobs
            from maintplan_cli.warmup import pending, warm

            todo = (list(jobs) if jobs else kernel_jobs()) if force else pending(jobs)
            if not todo:
                info("kernels already compiled for these sources (--force to run again)")
                emit_summary(json_, {"compiled": [], "seconds": {}})
                return
            with progress(quiet) as bar:
                task = bar.add_task("compiling kernels", total=len(todo))

                took: dict[str, float] = {}

                def ended(name: str, seconds: float) -> None:
                    bar.advance(task)
                    took[name] = round(seconds, 3)
                    info(f"  {name:8} {seconds:6.1f} s")

                done = warm(todo, workers, ended)
            info(f"{len(done)} kernel families ready")
            emit_summary(json_, {"compiled": sorted(done), "seconds": took})
