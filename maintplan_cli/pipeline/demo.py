"""`make demo`: run the valve example through every stage that exists and say where the results are."""

from __future__ import annotations

import sys
from pathlib import Path

from maintplan_cli.cli.main import app


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else "demo_out").resolve()
    out.mkdir(parents=True, exist_ok=True)
    config = Path(__file__).resolve().parents[2] / "sample_assemblies" / "valve" / "run.yaml"
    if not config.exists():
        print(f"demo config {config} not found", file=sys.stderr)
        return 1
    try:
        app(["run", str(config), "-o", str(out)], standalone_mode=False)
    except SystemExit as exc:  # typer.Exit inside standalone_mode=False surfaces as a code
        if exc.code:
            return int(exc.code)
    print(f"\nresults in {out}\n  report: {out / 'report.html'}\n  program: {out / 'program.mpl'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
