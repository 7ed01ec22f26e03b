"""`make demo`: run the valve example through every stage that exists and say where the results are."""

from __future__ import annotations

import sys
from pathlib import Path

from maintplan_cli.errors import MaintplanError
from maintplan_cli.pipeline.run import StageResult, run_pipeline


def _line(res: StageResult) -> None:
    """One line per stage on stderr, as ``maintplan run`` prints it."""
    if res.status in ("failed", "crashed"):
        print(f"{res.stage} failed (exit {res.exit_code}): {res.message}", file=sys.stderr)
        return
    counts = ", ".join(f"{k}={v}" for k, v in list(res.counts.items())[:4])
    took = f"{res.time:6.2f} s" if res.status == "ok" else "       "
    print(f"  {res.status:8s} {res.stage:12s} {took}  {res.output or ''}  {counts}", file=sys.stderr, flush=True)


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else "demo_out").resolve()
    out.mkdir(parents=True, exist_ok=True)
    config = Path(__file__).resolve().parents[2] / "sample_assemblies" / "valve" / "run.yaml"
    if not config.exists():
        print(f"demo config {config} not found", file=sys.stderr)
        return 1
    try:
        summary = run_pipeline(config, out, on_start=lambda name: None, on_done=_line)
    except MaintplanError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code
    if summary.exit_code:
        return summary.exit_code
    done = sum(1 for s in summary.stages if s.status == "ok")
    current = sum(1 for s in summary.stages if s.status == "cached")
    print(f"{done} ran, {current} current in {summary.time:.2f} s -> {out}", file=sys.stderr)
    print(f"\nresults in {out}\n  report: {out / 'report.html'}\n  program: {out / 'program.mpl'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
