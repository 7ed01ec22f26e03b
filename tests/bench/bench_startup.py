"""Start-up, honest clocks and time limits (issue 19), whole processes timed from outside.

Three tables, each beside ``maintplan --version`` measured in the same run:

1. start-up: every stage command on its sample input (the valve demo's chain, inputs made
   once by ``maintplan run``) and ``maintplan run`` of the demo itself: wall and CPU, medians
   of ``RUNS``; ``cold`` is one run with an empty kernel cache (what a machine pays when the
   install's warm-up did not run: the compile), ``first`` the first run after ``maintplan
   warmup`` filled that cache (a fresh install), ``warm`` the median of repeated runs;
2. the first query's ``t_p`` against the median of the same query repeated in one process,
   per planner, on the shared bin and clutter problems;
3. ``--time-limit`` 0.01, 0.1 and 1 s on the UR5 A* and RRT queries (bin) and on ESC78 and
   kro124p.1 (sequence): the command's wall time and the search's own time (``t_p`` /
   ``solve_s``, or the seconds a stopped search reports).

``python -m tests.bench.run startup`` (``--quick``: fewer runs, no cold column).
"""

from __future__ import annotations

import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "data"
SCENES = SHARED / "scenes"
TSPLIB = SHARED / "tsplib"
VALVE = ROOT / "sample_assemblies" / "valve"
EXE = [sys.executable, "-m", "maintplan_cli"]
RUNS = 5


def _env(cache: Path | None = None) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = str(cache)
    return env


def _time(argv: list[str], env: dict) -> tuple[float, float, int, str]:
    """(wall s, CPU s of the process, exit code, stderr) of one run."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu, p.returncode, p.stderr


def _median(argv, env, runs) -> dict:
    walls, cpus, code, err = [], [], 0, ""
    for _ in range(runs):
        w, c, code, err = _time(argv, env)
        walls.append(w)
        cpus.append(c)
    out = {"wall_s": statistics.median(walls), "cpu_s": statistics.median(cpus), "exit": code}
    if code not in (0, 3):
        out["stderr"] = err.strip().splitlines()[-1:] if err.strip() else []
    return out


def _demo_inputs(work: Path, env: dict) -> Path:
    """The valve demo's artifacts (every stage's sample input), made once."""
    out = work / "demo"
    subprocess.run([*EXE, "run", str(VALVE / "run.yaml"), "-o", str(out), "--quiet"], env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return out


def stage_commands(d: Path, o: Path) -> dict[str, list[str]]:
    """Every stage command on its sample input (the demo's own options, outputs into ``o``)."""
    sc = str(VALVE / "scene.yaml")
    return {
        "--version": ["--version"],
        "relgraph": ["relgraph", str(VALVE / "assembly.yaml"), "-o", str(o / "relgraph.json"), "--seed", "0",
                     "--samples", "10000"],
        "mp-plan": ["mp-plan", str(d / "relgraph.json"), "--target", "valve", "-o", str(o / "mpset.json")],
        "simulate-detections": ["simulate-detections", str(d / "mpset.json"), "--scene", sc, "-o",
                                str(o / "detections.json"), "--seed", "0", "--frames", "10"],
        "fuse": ["fuse", str(d / "mpset.json"), str(d / "detections.json"), "--scene", sc, "-o",
                 str(o / "beliefs.json"), "--seed", "0"],
        "sequence": ["sequence", str(d / "mpset.json"), "--beliefs", str(d / "beliefs.json"), "-o",
                     str(o / "sequence.json"), "--seed", "0"],
        "sequence ESC07": ["sequence", "--tsplib", str(TSPLIB / "sop" / "ESC07.sop"), "-o", str(o / "esc07.json")],
        "voxelize": ["voxelize", "--scene", sc, "-o", str(o / "voxelmap.json"), "--seed", "0"],
        "asd": ["asd", str(d / "voxelmap.json"), "-o", str(o / "asdmap.json")],
        "pathplan (demo)": ["pathplan", str(d / "asdmap.json"), "--sequence", str(d / "sequence.json"), "--scene", sc,
                            "--robot", "ur5", "-o", str(o / "paths.json"), "--seed", "0"],
        "pathplan bin query": ["pathplan", str(SCENES / "bin_1cm.json"), "-o", str(o / "bin.json")],
        "compile-dsl": ["compile-dsl", str(d / "sequence.json"), "--paths", str(d / "paths.json"), "--scene", sc,
                        "-o", str(o / "program.mpl")],
        "validate": ["validate", str(d / "paths.json")],
        "run (valve demo)": ["run", str(VALVE / "run.yaml"), "-o", str(o / "run"), "--quiet", "--force"],
    }


def startup_table(work: Path, runs: int, cold: bool) -> dict:
    env = _env()
    d = _demo_inputs(work, env)
    o = work / "out"
    o.mkdir()
    cmds = stage_commands(d, o)
    rows = {}
    for name, args in cmds.items():
        row = {}
        if cold:
            cache = Path(tempfile.mkdtemp(prefix="mp-cold-", dir=work))
            row["cold"] = _median([*EXE, *args], _env(cache), 1)  # empty kernel cache: compiles
            cache2 = Path(tempfile.mkdtemp(prefix="mp-inst-", dir=work))
            subprocess.run([*EXE, "warmup", "-q"], env=_env(cache2), check=True)
            row["first"] = _median([*EXE, *args], _env(cache2), 1)  # after install's warm-up
        row["warm"] = _median([*EXE, *args], env, runs)
        rows[name] = row
        cells = "  ".join(f"{k} {v['wall_s']:6.2f} s (cpu {v['cpu_s']:5.2f})" for k, v in row.items())
        print(f"  {name:22} {cells}  exit {row['warm']['exit']}", flush=True)
    return rows


def _queries_file(path: Path, start, goal, n: int) -> Path:
    path.write_text(json.dumps([{"name": f"q{k}", "start": list(start), "goal": list(goal)} for k in range(n)]))
    return path


def first_query_ratio(work: Path, repeats: int = 8) -> dict:
    """t_p of the first query of a process / median t_p of the same query repeated after it."""
    env = _env()
    out = {}
    for prob in ("bin_1cm", "clutter_1cm"):
        meta = json.loads((SCENES / f"{prob}.json").read_text())
        qf = _queries_file(work / f"{prob}_q.json", meta["start"], meta["goal"], repeats)
        for planner in ("greedy", "astar", "rrt", "birrt"):
            art = work / f"{prob}_{planner}.json"
            p = subprocess.run([*EXE, "pathplan", str(SCENES / f"{prob}.json"), "--queries", str(qf), "--planner",
                                planner, "-o", str(art), "-q"], env=env, capture_output=True, text=True)
            if p.returncode != 0:
                out[f"{prob}/{planner}"] = {"exit": p.returncode, "stderr": p.stderr.strip()[-200:]}
                print(f"  {prob:12} {planner:7} exit {p.returncode}: {p.stderr.strip()[-120:]}")
                continue
            timing = json.loads(art.read_text())["timing"]
            tp = [timing[f"q{k}.t_p"] for k in range(repeats)]
            med = statistics.median(tp[1:])
            out[f"{prob}/{planner}"] = {"first_ms": tp[0] * 1e3, "median_ms": med * 1e3, "ratio": tp[0] / med,
                                        "t_load_s": timing.get("t_load")}
            print(f"  {prob:12} {planner:7} first {tp[0] * 1e3:8.3f} ms  median {med * 1e3:8.3f} ms  "
                  f"ratio {tp[0] / med:5.2f}  (t_load {timing.get('t_load', 0):.3f} s)", flush=True)
    return out


_SEARCH_S = re.compile(r"and ([0-9.]+) s of search")


def time_limits(work: Path, runs: int) -> dict:
    env = _env()
    ur5 = json.loads((SCENES / "bin_1cm.json").read_text())
    start, goal = ",".join(map(str, ur5["start"])), ",".join(map(str, ur5["goal"]))
    cases = {}
    for planner in ("astar", "rrt"):
        cases[f"UR5 {planner} (bin)"] = ("pathplan", ["pathplan", str(SCENES / "bin_1cm.json"), "--robot", "ur5",
                                                      "--planner", planner, "--start", start, "--goal", goal])
    for inst in ("ESC78", "kro124p.1"):
        cases[f"sequence {inst}"] = ("sequence", ["sequence", "--tsplib", str(TSPLIB / "sop" / f"{inst}.sop")])
    out = {}
    for name, (kind, args) in cases.items():
        for tl in (0.01, 0.1, 1.0):
            art = work / f"tl_{kind}.json"
            walls, search = [], []
            code = 0
            for _ in range(runs):
                art.unlink(missing_ok=True)
                w, _c, code, err = _time([*EXE, *args, "--time-limit", str(tl), "-o", str(art), "-q"], env)
                walls.append(w)
                if code == 0 and art.exists():
                    t = json.loads(art.read_text())["timing"]
                    search.append(t.get("solve_s") if kind == "sequence" else
                                  sum(v for k, v in t.items() if k.endswith(".t_p")))
                else:
                    m = _SEARCH_S.search(err)
                    search.append(float(m.group(1)) if m else float("nan"))
            row = {"wall_s": statistics.median(walls), "search_s": statistics.median(search), "exit": code}
            out[f"{name} @ {tl:g}"] = row
            print(f"  {name:20} --time-limit {tl:<5g} wall {row['wall_s']:6.3f} s  search {row['search_s']:7.4f} s"
                  f"  exit {code}", flush=True)
    return out


def run(quick: bool = False) -> dict:
    runs = 3 if quick else RUNS
    load = os.getloadavg()[0]
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} at the start (timings under load are slower)")
    with tempfile.TemporaryDirectory(prefix="mp-bench-startup-") as tmp:
        work = Path(tmp)
        print(f"\nstart-up (whole processes; medians of {runs}; cold = empty kernel cache, first = first run after "
              "maintplan warmup, warm = repeated)")
        table = startup_table(work, runs, cold=not quick)
        print("\nfirst query / median t_p of the same query repeated in one process")
        ratios = first_query_ratio(work)
        print(f"\n--time-limit: the command's wall time and the search's own time (medians of {runs})")
        limits = time_limits(work, runs)
    return {"load_average": load, "startup": table, "first_query": ratios, "time_limits": limits}


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)
