"""Pipeline and batch figures (issues 10 and 11), end to end through the installed command.

- the valve demo: a fresh ``maintplan run`` (target <= 10 s) and a rerun with nothing
  changed (target <= 1 s), medians, each a new process as a user would run it;
- ``maintplan batch`` relgraph + mp-plan over N generated assemblies (N = 1,000; one
  target per assembly) on 1 and 2 local workers: wall time (target <= 60 s on 2 cores)
  and the speed-up 1 -> 2 (target >= 1.7x), medians of 3 alternating runs, plus a check that both give the same rows.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MAINTPLAN = [str(Path(sys.executable).with_name("maintplan"))]
DEMO = REPO / "sample_assemblies" / "valve" / "run.yaml"


def _timed(argv: list[str]) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    res = subprocess.run(argv, capture_output=True, text=True, cwd=REPO)
    return time.perf_counter() - t0, res


def _cpu_jiffies() -> tuple[int, int] | None:
    """(user+system, steal) of the whole machine in 1/100 s, from /proc/stat (None elsewhere).

    On a virtual machine the hypervisor may not give both vCPUs at once ("steal"): that
    time is lost to a 2-worker run but not to a 1-worker run, so the bench reports it.
    """
    try:
        with open("/proc/stat") as fh:
            f = fh.readline().split()
        return int(f[1]) + int(f[3]), int(f[8])
    except (OSError, IndexError, ValueError):
        return None


def demo_figures(runs: int) -> dict:
    if not DEMO.exists():
        return {"error": f"{DEMO} missing"}
    fresh, again, cpu = [], [], []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "demo_out"
            t, res = _timed([*MAINTPLAN, "run", str(DEMO), "-o", str(out), "--quiet", "--json"])
            if res.returncode != 0:
                return {"error": f"demo failed (exit {res.returncode}): {res.stderr.strip()[-300:]}"}
            fresh.append(t)
            cpu.append(json.loads(res.stdout)["cpu"])
            kept = 0
            for _ in range(6):  # a rerun counts only when it did no work (a source edit in between reruns all)
                t2, res2 = _timed([*MAINTPLAN, "run", str(DEMO), "-o", str(out), "--quiet", "--json"])
                statuses = {s["status"] for s in json.loads(res2.stdout)["stages"]}
                if statuses <= {"cached", "disabled"}:
                    again.append(t2)
                    kept += 1
                    if kept == 3:
                        break
    stages = {s["stage"]: round(s["time"], 3) for s in json.loads(res.stdout)["stages"] if s["status"] == "ok"}
    return {"fresh_s": statistics.median(fresh), "fresh_cpu_s": statistics.median(cpu),
            "rerun_s": statistics.median(again) if again else float("nan"), "stage_s": stages}


_CHURN = """
import json, time
rows = [{"a": i, "b": [i, i + 1, {"c": str(i)}]} for i in range(20000)]
t = time.perf_counter()
for _ in range(REPS):
    rows2 = [dict(e) for e in json.loads(json.dumps(rows))]
print(time.perf_counter() - t)
"""


def machine_ceiling(reps: int = 15) -> dict:
    """The speed-up this machine gives a Python workload like a batch job's (JSON and dicts, no I/O).

    One process alone, then two at once: ceiling = 2 x t_alone / t_together. On a shared
    virtual machine the second core does not come free (cache and memory bandwidth shared
    with the first, and with other tenants), so this is the peer for the batch speed-up.
    """
    code = _CHURN.replace("REPS", str(reps))
    alone = float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout)
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    together = max(float(p.communicate()[0]) for p in procs)
    return {"alone_s": alone, "together_s": together, "ceiling": 2 * alone / together}


def _strip(rows: list[dict]) -> list[dict]:
    def go(o):
        if isinstance(o, dict):
            return {k: go(v) for k, v in o.items() if k != "time"}
        if isinstance(o, list):
            return [go(v) for v in o]
        return o

    return go(rows)


def batch_figures(n: int, repeats: int = 3) -> dict:
    from maintplan_cli.pipeline.batch_results import load_rows

    with tempfile.TemporaryDirectory() as tmp:
        ds = Path(tmp) / "ds"
        res = subprocess.run([*MAINTPLAN, "batch", str(ds), "--generate", str(n), "--seed", "1", "--quiet"],
                             capture_output=True, text=True)
        if res.returncode != 0:
            return {"error": f"--generate failed: {res.stderr.strip()[-300:]}"}
        out: dict = {}
        rows = {}
        walls: dict[int, list[float]] = {1: [], 2: []}
        cpu: dict[int, list[float]] = {}
        steal: dict[int, list[float]] = {}
        for rep in range(repeats):  # 1, 2, 1, 2, ...: both see the same drift of a shared machine
            for w in (1, 2):
                r = Path(tmp) / f"r{w}_{rep}"
                j0 = _cpu_jiffies()
                t, res = _timed([*MAINTPLAN, "batch", str(ds), "-o", str(r), "--workers", str(w), "--max-targets",
                                 "1", "--seed", "1", "--quiet", "--json", "--no-html"])
                if res.returncode != 0:
                    return {"error": f"batch failed (exit {res.returncode}): {res.stderr.strip()[-300:]}"}
                j1 = _cpu_jiffies()
                if j0 and j1:
                    cpu.setdefault(w, []).append((j1[0] - j0[0]) / 100)
                    steal.setdefault(w, []).append((j1[1] - j0[1]) / 100)
                s = json.loads(res.stdout)
                walls[w].append(t)
                out[f"ok_{w}w"] = s["ok"]
                out["rows"] = s["rows"]
                rows.setdefault(w, _strip(load_rows(r / "results.jsonl")))
        for w in (1, 2):
            out[f"wall_{w}w_s"] = statistics.median(walls[w])
            out[f"walls_{w}w_s"] = walls[w]
        out["speedup"] = out["wall_1w_s"] / out["wall_2w_s"]
        out["speedups"] = [a / b for a, b in zip(walls[1], walls[2])]
        out["same_rows"] = rows[1] == rows[2]
        ceil = [machine_ceiling() for _ in range(repeats)]
        out["ceiling"] = statistics.median(c["ceiling"] for c in ceil)
        out["ceilings"] = [c["ceiling"] for c in ceil]
        for w in cpu:
            out[f"cpu_{w}w_s"] = statistics.median(cpu[w])
            out[f"steal_{w}w_s"] = statistics.median(steal[w])
        return out


def run(quick: bool = False, parts: tuple[str, ...] = ("demo", "batch")) -> dict:
    import os

    load = [round(x, 1) for x in os.getloadavg()]
    demo = demo_figures(1 if quick else 3) if "demo" in parts else {"error": "not run"}
    n = 100 if quick else 1000
    batch = batch_figures(n, 1 if quick else 3) if "batch" in parts else {"error": "not run"}
    load_after = [round(x, 1) for x in os.getloadavg()]
    print(f"(load average before {load}, after {load_after} on {os.cpu_count()} cores: wall times on a shared "
          "machine are upper bounds)")
    print(f"{'figure':44s} {'measured':>12s} {'target':>10s}")
    if "error" in demo:
        print(f"{'valve demo':44s} {demo['error']}")
    else:
        print(f"{'valve demo, fresh maintplan run (s)':44s} {demo['fresh_s']:12.2f} {'<= 10':>10s}")
        print(f"{'  the same, CPU time of the run (s)':44s} {demo['fresh_cpu_s']:12.2f}")
        print(f"{'valve demo, rerun with nothing changed (s)':44s} {demo['rerun_s']:12.2f} {'<= 1':>10s}")
        print("  stage times of the fresh run (s): " + ", ".join(f"{k} {v}" for k, v in demo["stage_s"].items()))
    if "error" in batch:
        print(f"{'batch':44s} {batch['error']}")
    else:
        print(f"{f'batch relgraph+mp-plan, {n} assemblies, 1 worker (s)':44s} {batch['wall_1w_s']:12.1f}")
        print(f"{f'batch relgraph+mp-plan, {n} assemblies, 2 workers (s)':44s} {batch['wall_2w_s']:12.1f} "
              f"{'<= 60' if n == 1000 else '':>10s}")
        print(f"{'speed-up 1 -> 2 workers (ratio of medians)':44s} {batch['speedup']:12.2f} {'>= 1.7':>10s}")
        print("  runs (s), 1 worker: " + ", ".join(f"{x:.1f}" for x in batch["walls_1w_s"]) + "; 2 workers: "
              + ", ".join(f"{x:.1f}" for x in batch["walls_2w_s"]) + "; paired speed-ups: "
              + ", ".join(f"{x:.2f}" for x in batch["speedups"]))
        print(f"{'  peer: this machine, 1 -> 2 processes':44s} {batch['ceiling']:12.2f}   (runs: "
              + ", ".join(f"{x:.2f}" for x in batch["ceilings"]) + "; a JSON/dict workload alone vs two at once)")
        print(f"{'  batch speed-up / ceiling':44s} {batch['speedup'] / batch['ceiling']:12.2f}")
        if "cpu_2w_s" in batch:
            print(f"  machine CPU time (s), 1 / 2 workers: {batch['cpu_1w_s']:.1f} / {batch['cpu_2w_s']:.1f}; "
                  f"CPU stolen by the hypervisor: {batch['steal_1w_s']:.1f} / {batch['steal_2w_s']:.1f}")
        print(f"{'rows ok (1 / 2 workers), identical rows':44s} {batch['ok_1w']:>5d} / {batch['ok_2w']:<5d} "
              f"{str(batch['same_rows']):>5s}")
    return {"demo": demo, "batch": batch, "n": n, "load": [load, load_after]}


if __name__ == "__main__":
    run(quick="--quick" in sys.argv, parts=tuple(a for a in sys.argv[1:] if not a.startswith("-")) or ("demo", "batch"))
