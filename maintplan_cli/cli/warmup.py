"""``maintplan warmup``: compile the numba kernels once, in parallel (a fresh install, a CI job)."""

from __future__ import annotations

from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import info, progress, user_errors


def register(app: typer.Typer) -> None:
    @app.command("warmup")
    def warmup_cmd(
        jobs: Annotated[Optional[list[str]], typer.Argument(
            help="Kernel families: robot, stages, lattice, birrt, rrt (default: all).")] = None,
        workers: Annotated[Optional[int], typer.Option("--workers", "-j", min=1,
                                                       help="Processes at a time (default: the CPU count).")] = None,
        quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No messages.")] = False,
    ) -> None:
        """Compile (or, when cached, load) every kernel once, one family per process.

        The first run after an install or an upgrade otherwise compiles the kernels it
        needs (the demo's path planning: about a minute); afterwards they load from
        ~/.cache/maintplan in well under a second. Run it in an image build or before a
        batch of parallel jobs, which would each compile the same kernels.
        """
        with user_errors(quiet):
            from maintplan_cli.warmup import JOBS, warm

            total = len(jobs or JOBS)
            with progress(quiet) as bar:
                task = bar.add_task("compiling kernels", total=total)

                def ended(name: str, seconds: float) -> None:
                    bar.advance(task)
                    info(f"  {name:8} {seconds:6.1f} s")

                done = warm(jobs, workers, ended)
            info(f"{len(done)} kernel families ready")
