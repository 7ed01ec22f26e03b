"""Run the fuzz cases of some stages and print the table (the numbers the issue asks for).

``python -m tests.fuzz.run [--n 200] [--seed 1] [--stage fuse ...] [--log FILE]`` builds the
base job in a temporary folder and runs ``n`` seeded cases per stage, each stage in a
child process (a case that hangs inside compiled code ends its child: the case is
counted as a hang and the child restarts after it). It prints, per stage, the cases run
and the count of each kind of problem; ``--log`` keeps one JSON line per problem case
(stage, mutation label, command, exit code, problems) to reproduce it.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

KINDS = ("traceback", "hang", "bad_exit", "changed", "accepted", "stderr")


def _child(stage: str, n: int, seed: int, corpus: Path, work: Path, start: int, out: Path) -> int:
    from tests.fuzz.harness import run_case
    from tests.fuzz.stages import cases

    if start == 0 or not work.exists():
        if work.exists():
            shutil.rmtree(work)
        shutil.copytree(corpus, work)
    rng = np.random.default_rng([seed, sum(map(ord, stage))])
    todo = cases(stage, rng, n, work)
    with open(out, "a") as fh:
        for i, c in enumerate(todo):
            if i < start:
                continue
            fh.write(json.dumps({"i": i, "start": True, "label": c.label, "argv": c.argv}) + "\n")
            fh.flush()
            o = run_case(c, work)
            fh.write(json.dumps({"i": i, "label": c.label, "argv": c.argv, "exit": o.code, "problems": o.problems,
                                 "expect": c.expect, "s": round(o.seconds, 3)}) + "\n")
            fh.flush()
    return 0


def run_stage(stage: str, n: int, seed: int, corpus: Path, tmp: Path) -> list[dict]:
    """Every case's record; a child that dies on a case (hard hang) is restarted after it."""
    out = tmp / f"{stage}.jsonl"
    out.unlink(missing_ok=True)
    start = 0
    records: dict[int, dict] = {}
    while start < n:
        cmd = [sys.executable, "-m", "tests.fuzz.run", "--child", stage, "--n", str(n), "--seed", str(seed),
               "--corpus", str(corpus), "--work", str(tmp / stage), "--from", str(start), "--out", str(out)]
        with open(tmp / f"{stage}.stderr", "ab") as err:
            rc = subprocess.run(cmd, env=os.environ, stdout=subprocess.DEVNULL, stderr=err).returncode
        if not out.exists():  # the child died before its first case: nothing to restart after
            raise RuntimeError(f"fuzz child for {stage} ended with exit {rc} before any case (see {tmp}/{stage}.stderr)")
        last_start = None
        for line in out.read_text().splitlines():
            r = json.loads(line)
            if r.get("start"):
                last_start = r
            else:
                records[r["i"]] = r
        done = max(records) + 1 if records else 0
        if last_start is not None and last_start["i"] not in records:  # died on this case
            i = last_start["i"]
            records[i] = {**last_start, "start": False, "exit": None, "problems": {"hang": "process ended (watchdog)"}}
            start = i + 1
        else:
            start = max(done, start + 1) if done >= start else start + 1
    return [records[i] for i in sorted(records)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stage", action="append")
    ap.add_argument("--log")
    ap.add_argument("--corpus", help="reuse a base job built before")
    ap.add_argument("--child")
    ap.add_argument("--work")
    ap.add_argument("--from", dest="start", type=int, default=0)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    if a.child:
        return _child(a.child, a.n, a.seed, Path(a.corpus), Path(a.work), a.start, Path(a.out))
    from tests.fuzz.stages import STAGES

    tmp = Path(tempfile.mkdtemp(prefix="maintplan-fuzz-"))
    if a.corpus:
        corpus = Path(a.corpus)
    else:
        from tests.fuzz.corpus import build

        corpus = build(tmp / "base")
    log = open(a.log, "a") if a.log else None
    print(f"{'stage':22s} {'cases':>5s} " + " ".join(f"{k:>9s}" for k in KINDS) + "   seconds",
          flush=True)
    for stage in a.stage or list(STAGES):
        t0 = time.perf_counter()
        recs = run_stage(stage, a.n, a.seed, corpus, tmp)
        counts = {k: sum(1 for r in recs if k in r["problems"]) for k in KINDS}
        print(f"{stage:22s} {len(recs):5d} " + " ".join(f"{counts[k]:9d}" for k in KINDS)
              + f"   {time.perf_counter() - t0:7.1f}", flush=True)
        if log:
            for r in recs:
                if r["problems"]:
                    log.write(json.dumps({"stage": stage, **r}) + "\n")
            log.flush()
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
