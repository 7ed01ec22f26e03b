"""`make bench`: run every tests/bench/bench_*.py and print its figures.

Each module defines ``run(quick: bool = False) -> dict`` that prints its own table(s)
(medians over several runs, ratios against peers measured in the same run) and returns
the figures; they are saved together in bench_out/bench.json.
Run one with ``python -m tests.bench.run relgraph``.
"""

from __future__ import annotations

import importlib
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    names = [a for a in argv if not a.startswith("-")]
    modules = sorted(p.stem for p in HERE.glob("bench_*.py"))
    if names:
        modules = [m for m in modules if any(m == f"bench_{n}" or m == n for n in names)]
    out_dir = Path("bench_out")
    out_dir.mkdir(exist_ok=True)
    results = {}
    for name in modules:
        print(f"\n=== {name} ===", flush=True)
        t0 = time.perf_counter()
        mod = importlib.import_module(f"tests.bench.{name}")
        results[name] = mod.run(quick=quick)
        print(f"({name}: {time.perf_counter() - t0:.1f} s)", flush=True)
    (out_dir / "bench.json").write_text(json.dumps(results, indent=2, default=str) + "\n")
    print(f"\nfigures saved in {out_dir / 'bench.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
