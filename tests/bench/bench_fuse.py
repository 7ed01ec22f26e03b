"""fuse figures (issue 5): the filter on 10,000 components x 1,000 frames in-process (<= 50 ms),
``maintplan fuse`` on 100 components x 1,000 frames end to end (<= 2 s).

Run alone: ``python -m tests.bench.run fuse``. Medians over several runs; the machine
is shared, so the spread is printed too.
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


def _median(fn, runs: int) -> tuple[float, float, float]:
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), float(np.min(ts)), float(np.max(ts))


def bench_filter(n: int = 10_000, frames: int = 1_000, runs: int = 7) -> dict:
    from maintplan_cli.fuse._kernels import warm_up
    from maintplan_cli.fuse.bayes import run_filter

    warm_up()
    rng = np.random.default_rng(0)
    P = rng.uniform(0.05, 0.95, size=(frames, n))
    P[rng.random((frames, n)) < 0.1] = np.nan  # 10 % not visible: no update
    prior = np.full(n, 0.5)
    out = {}
    for name, kw in (
        ("clamped (default)", {}),
        ("clamped, float32 history", {"history_dtype": np.float32}),
        ("unclamped (log-odds cumsum)", {"clamp": None}),
    ):
        med, lo, hi = _median(lambda kw=kw: run_filter(P, prior, **kw), runs)
        out[name] = {"median_ms": med * 1e3, "min_ms": lo * 1e3, "max_ms": hi * 1e3}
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
    det.write_text(json.dumps({"kind": "maintplan.detections", "schema_version": 1,
                               "data": {"camera": {"position": [c, c, 1.0], "quaternion": [1.0, 0.0, 0.0, 0.0]},
                                        "frames": fr}}))
    return asm, mp, det


def bench_cli(runs: int = 3, frames: int = 1_000) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        asm, mp, det = make_case(folder, frames=frames)
        exe = [sys.executable, "-m", "maintplan_cli", "fuse", str(mp), str(det), "--assembly", str(asm), "-q"]
        subprocess.run([*exe, "-o", str(folder / "warm.json")], check=True)  # numba cache, .pyc
        k = iter(range(runs))

        def once():
            subprocess.run([*exe, "-o", str(folder / f"b{next(k)}.json")], check=True)

        med, lo, hi = _median(once, runs)
        size = (folder / "b0.json").stat().st_size
        timing = json.loads((folder / "b0.json").read_text())["timing"]
        det_mb = det.stat().st_size / 1e6
    return {"median_s": med, "min_s": lo, "max_s": hi, "det_mb": det_mb,
            "out_mb": size / 1e6, "in_process": timing}


def run(quick: bool = False) -> dict:
    filt = bench_filter(frames=200 if quick else 1_000, runs=3 if quick else 7)
    print(f"{'filter, 10,000 components x ' + ('200' if quick else '1,000') + ' frames':<52}{'median ms':>10}{'min':>8}{'max':>8}")
    for name, r in filt.items():
        print(f"  {name:<50}{r['median_ms']:>10.1f}{r['min_ms']:>8.1f}{r['max_ms']:>8.1f}")
    print(f"  target <= {FILTER_TARGET_MS:.0f} ms (default filter): "
          f"{'met' if filt['clamped (default)']['median_ms'] <= FILTER_TARGET_MS else 'NOT met'}")
    cli = bench_cli(runs=2 if quick else 3, frames=200 if quick else 1_000)
    print(f"maintplan fuse, 100 components x {'200' if quick else '1,000'} frames, end to end: median {cli['median_s']:.2f} s "
          f"(min {cli['min_s']:.2f}, max {cli['max_s']:.2f}); output {cli['out_mb']:.1f} MB; "
          f"in-process read {cli['in_process'].get('read_s', 0):.2f} s, fuse {cli['in_process'].get('fuse_s', 0):.2f} s")
    print(f"  target <= {CLI_TARGET_S:.0f} s: {'met' if cli['median_s'] <= CLI_TARGET_S else 'NOT met'}")
    return {"filter": filt, "cli": cli}


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)
