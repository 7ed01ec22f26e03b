"""fuse figures (issue 5): the filter on 10,000 components x 1,000 frames in-process (<= 50 ms),
``maintplan fuse`` on 100 components x 1,000 frames end to end (<= 2 s).

Run alone: ``python -m tests.bench.run fuse``. Medians over several runs; the machine
is shared, so the spread and the CPU time (what the run itself used) are printed too.
The end-to-end figure is measured for both forms of a detections file: one mapping per
detection (``frames``, 9.9 MB) and the columnar ``table`` (0.5 MB), on a 10 x 10 grid of
boxes seen from above, every detection with a pose.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

FILTER_TARGET_MS = 50.0
CLI_TARGET_S = 2.0


def _median(fn, runs: int, cpu: list | None = None) -> tuple[float, float, float]:
    """Median, min, max wall time; with ``cpu`` also appends this process's CPU time per run."""
    ts = []
    for _ in range(runs):
        c = time.process_time()
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
        if cpu is not None:
            cpu.append(time.process_time() - c)
    return float(np.median(ts)), float(np.min(ts)), float(np.max(ts))


def bench_filter(n: int = 10_000, frames: int = 1_000, runs: int = 7) -> dict:
    from maintplan_cli.fuse.bayes import run_filter
    from maintplan_cli.fuse.kernels_bayes import warm_up

    warm_up()
    rng = np.random.default_rng(0)
    P = rng.uniform(0.05, 0.95, size=(frames, n))
    P[rng.random((frames, n)) < 0.1] = np.nan  # 10 % not visible: no update
    prior = np.full(n, 0.5)
    out = {}
    buf = np.empty((frames, n))
    for name, kw in (
        ("clamped (default)", {}),
        ("clamped, history into a reused buffer", {"out": buf}),
        ("clamped, float32 history", {"history_dtype": np.float32}),
        ("unclamped (log-odds cumsum)", {"clamp": None}),
    ):
        cpu: list = []
        med, lo, hi = _median(lambda kw=kw: run_filter(P, prior, **kw), runs, cpu)
        out[name] = {"median_ms": med * 1e3, "min_ms": lo * 1e3, "max_ms": hi * 1e3,
                     "cpu_median_ms": float(np.median(cpu)) * 1e3}
    return out


def make_case(folder: Path, n: int = 100, frames: int = 1_000, seed: int = 0) -> tuple[Path, Path, Path]:
    """A 10 x 10 grid of 100 boxes on nothing, one pull each, detections for every frame."""
    import trimesh

    rng = np.random.default_rng(seed)
    comps, prims = [], []
    for k in range(n):
        i, j = divmod(k, 10)
        x, y = 0.05 * i, 0.05 * j
        m = trimesh.creation.box(bounds=[[x, y, 0.0], [x + 0.02, y + 0.02, 0.02]])
        m.export(folder / f"c{k}.stl")
        comps.append({"id": f"c{k}", "type": "part", "mesh": f"c{k}.stl"})
        a = [x + 0.01, y + 0.01, 0.01]
        prims.append({"id": f"pull:c{k}", "op": "pull", "component": f"c{k}", "tool": "sd", "pre": "fits",
                      "post": "free", "pose": {"approach": a, "direction": [0, 0, 1], "distance": 0.02,
                                               "target": [a[0], a[1], 0.03]}})
    asm = folder / "assembly.json"
    asm.write_text(json.dumps({"kind": "maintplan.assembly", "schema_version": 1,
                               "data": {"name": "grid", "components": comps}}))
    mp = folder / "mp.json"
    mp.write_text(json.dumps({"kind": "maintplan.mpset", "schema_version": 1,
                              "data": {"target": "c0", "primitives": prims}}))
    fr = []
    for t in range(frames):
        dets = [{"component": f"c{k}", "p": round(float(rng.uniform(0.6, 0.95)), 4),
                 "pose": {"position": [0.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}}
                for k in range(n) if rng.random() > 0.1]
        fr.append({"t": round(0.05 * t, 6), "detections": dets})
    det = folder / "det.json"
    c = 0.225
    camera = {"position": [c, c, 1.0], "quaternion": [1.0, 0.0, 0.0, 0.0]}
    det.write_text(json.dumps({"kind": "maintplan.detections", "schema_version": 1,
                               "data": {"camera": camera, "frames": fr}}))
    from maintplan_cli.artifacts.detection_table import make_table

    table = make_table(fr).model_dump(mode="json")
    (folder / "det_table.json").write_text(json.dumps({"kind": "maintplan.detections", "schema_version": 1,
                                                       "data": {"camera": camera, "table": table}}))
    return asm, mp, det


def bench_cli(runs: int = 3, frames: int = 1_000) -> dict:
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        asm, mp, det = make_case(folder, frames=frames)
        for form, path in (("rows", det), ("table", folder / "det_table.json")):
            exe = [sys.executable, "-m", "maintplan_cli", "fuse", str(mp), str(path), "--assembly", str(asm), "-q"]
            subprocess.run([*exe, "-o", str(folder / "warm.json")], check=True)  # .pyc, page cache
            k = iter(range(runs))
            cpu = []

            def once(exe=exe, k=k, cpu=cpu, form=form):
                import resource

                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                subprocess.run([*exe, "-o", str(folder / f"{form}{next(k)}.json")], check=True)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)

            med, lo, hi = _median(once, runs)
            timing = json.loads((folder / f"{form}0.json").read_text())["timing"]
            out[form] = {"median_s": med, "min_s": lo, "max_s": hi, "cpu_median_s": float(np.median(cpu)),
                         "det_mb": path.stat().st_size / 1e6,
                         "out_mb": (folder / f"{form}0.json").stat().st_size / 1e6, "in_process": timing}
    return out


def run(quick: bool = False) -> dict:
    filt = bench_filter(frames=200 if quick else 1_000, runs=3 if quick else 7)
    print(f"{'filter, 10,000 components x ' + ('200' if quick else '1,000') + ' frames':<52}{'median ms':>10}{'min':>8}"
          f"{'max':>8}{'CPU ms':>9}")
    for name, r in filt.items():
        print(f"  {name:<50}{r['median_ms']:>10.1f}{r['min_ms']:>8.1f}{r['max_ms']:>8.1f}{r['cpu_median_ms']:>9.1f}")
    print(f"  target <= {FILTER_TARGET_MS:.0f} ms (default filter): "
          f"{'met' if filt['clamped (default)']['median_ms'] <= FILTER_TARGET_MS else 'NOT met'} (wall; the machine "
          f"is shared: CPU time shows the work when other jobs hold the cores)")
    cli = bench_cli(runs=2 if quick else 3, frames=200 if quick else 1_000)
    n = "200" if quick else "1,000"
    print(f"maintplan fuse, 100 components x {n} frames, end to end (subprocess):")
    for form, r in cli.items():
        print(f"  {form:<6} detections {r['det_mb']:.1f} MB: wall median {r['median_s']:.2f} s (min {r['min_s']:.2f}, "
              f"max {r['max_s']:.2f}), CPU {r['cpu_median_s']:.2f} s; in-process read {r['in_process'].get('read_s', 0):.2f} s, "
              f"fuse {r['in_process'].get('fuse_s', 0):.2f} s; output {r['out_mb']:.1f} MB")
        print(f"         target <= {CLI_TARGET_S:.0f} s: {'met' if r['median_s'] <= CLI_TARGET_S else 'NOT met'} (wall)")
    return {"filter": filt, "cli": cli}


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)
