"""relgraph figures (issue 3), in-process library time, medians.

* Algorithm 1 per component at n = 10,000 on the four sample assemblies (target
  <= 1 ms; the paper's t_pre is 58 ms per component on an i5-6200U);
* a generated 1,000-component, ~3,000-connection stack, all in (target <= 2 s);
* growth over 100 / 1,000 / 10,000 components (should be linear: flat per-component);
* contact extraction from the meshes of a generated 50-part stack (target <= 10 s);
* a ~100-part STEP assembly (the corpus' flange joint with 25 screw sets, 103 parts) to
  a relation graph, file read and tessellation included (target <= 10 s), beside the
  6-screw joint: repeated instances cost almost nothing (per-part time falls);
* pose and unit invariance with all 20 rotations (``tests/relgraph/test_invariance.py``
  under ``MAINTPLAN_INVARIANCE_ROTATIONS=20``): pass/fail and time.

Run alone: ``python -m tests.bench.run relgraph``. The machine is shared, so min and
max are printed beside the medians.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

PER_COMPONENT_TARGET_MS = 1.0
STACK_TARGET_S = 2.0
MESH_TARGET_S = 10.0
SAMPLES = Path(__file__).resolve().parents[2] / "sample_assemblies"


CPU: list[float] = []  # CPU seconds of the last _timed call (median), beside its wall time


def _timed(fn, runs: int) -> tuple[float, float, float, object]:
    """Median, min, max wall seconds of ``fn`` over ``runs``; its median CPU time goes to CPU.

    The machine is shared with other jobs: the CPU time (``time.process_time``) shows
    what the code costs when the wall clock includes waiting for a core.
    """
    ts, cs, out = [], [], None
    for _ in range(runs):
        c = time.process_time()
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
        cs.append(time.process_time() - c)
    CPU[:] = [float(np.median(cs))]
    return float(np.median(ts)), float(np.min(ts)), float(np.max(ts)), out


def bench_samples(runs: int) -> dict:
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.relgraph.sda import build_relation_graph

    rows = {}
    for name in ("block", "puzzle", "screwed_block", "valve"):
        asm = read_artifact(SAMPLES / name / "assembly.yaml", Assembly).data
        med, lo, hi, _ = _timed(lambda asm=asm: build_relation_graph(asm, n_samples=10_000, rng=np.random.default_rng(0)), runs)
        n = len(asm.components)
        rows[name] = {"components": n, "connections": len(asm.connections), "total_ms": med * 1e3,
                      "per_component_ms": med * 1e3 / n, "min_ms": lo * 1e3 / n, "max_ms": hi * 1e3 / n,
                      "cpu_per_component_ms": CPU[0] * 1e3 / n}
    return rows


def bench_stacks(sizes: tuple[int, ...], runs: int) -> dict:
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    rows = {}
    for n in sizes:
        asm = generate_assembly(n, np.random.default_rng(0))
        r = runs if n <= 1000 else 1
        med, lo, hi, _ = _timed(lambda asm=asm: build_relation_graph(asm, n_samples=10_000, rng=np.random.default_rng(0)), r)
        rows[n] = {"components": n, "connections": len(asm.connections), "total_s": med, "min_s": lo, "max_s": hi,
                   "per_component_ms": med * 1e3 / n, "cpu_s": CPU[0]}
    return rows


def bench_mesh_extraction(n_parts: int, runs: int) -> dict:
    from maintplan_cli.relgraph.contacts import extract_assembly
    from maintplan_cli.relgraph.generator import generate_assembly_meshes

    model, meshes = generate_assembly_meshes(n_parts, np.random.default_rng(0))
    faces = sum(len(m.faces) for m in meshes.values())
    med, lo, hi, derived = _timed(lambda: extract_assembly(meshes, rng=np.random.default_rng(0)), runs)
    same = {frozenset((c.a, c.b)) for c in derived.connections} == {frozenset((c.a, c.b)) for c in model.connections}
    return {"parts": n_parts, "faces": faces, "connections_found": len(derived.connections),
            "connections_model": len(model.connections), "same_pairs": same, "total_s": med, "min_s": lo, "max_s": hi,
            "cpu_s": CPU[0]}


STEP_TARGET_S = 10.0


def bench_step(runs: int) -> dict:
    """STEP file -> relation graph (read, tessellate, contacts, Algorithm 1), in-process."""
    from maintplan_cli.cad.model import load_step
    from maintplan_cli.relgraph.sda import build_relation_graph

    corpus = SAMPLES.parent / ".cache" / "corpus"
    rows = {}
    for name in ("flange_joint", "flange_joint_25"):
        path = corpus / f"{name}.step"
        if not path.is_file():
            return {"missing": str(path), "hint": "make corpus"}
        load_step(path, rng=np.random.default_rng(0))  # warm: OCP's and numba's first-call costs are not the assembly's

        def once(path=path):
            loaded = load_step(path, rng=np.random.default_rng(0))
            return loaded, build_relation_graph(loaded.assembly, n_samples=10_000, rng=np.random.default_rng(0))

        med, lo, hi, (loaded, rg) = _timed(once, runs)
        n = len(rg.components)
        rows[name] = {"parts": n, "prototypes": len({c.attributes.get("part") for c in loaded.assembly.components}),
                      "connections": len(rg.connections), "total_s": med, "min_s": lo, "max_s": hi, "cpu_s": CPU[0],
                      "per_part_ms": med * 1e3 / n}
    return rows


def bench_invariance() -> dict:
    """The invariance test with 20 rotations per assembly (a subprocess running pytest)."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, MAINTPLAN_INVARIANCE_ROTATIONS="20")
    t = time.perf_counter()
    res = subprocess.run([sys.executable, "-m", "pytest", "tests/relgraph/test_invariance.py", "-q", "-n", "0",
                          "-p", "no:cacheprovider"], cwd=SAMPLES.parent, env=env, capture_output=True, text=True)
    tail = (res.stdout.strip().splitlines() or [""])[-1]
    return {"rotations": 20, "passed": res.returncode == 0, "summary": tail, "wall_s": time.perf_counter() - t}


def run(quick: bool = False) -> dict:
    runs = 3 if quick else 7
    samples = bench_samples(runs)
    print(f"{'sample':<14}{'|C|':>5}{'|SDoF|':>8}{'ms/comp':>10}{'min':>8}{'max':>8}{'cpu':>8}   (target <= "
          f"{PER_COMPONENT_TARGET_MS} ms; paper 58 ms)")
    for name, r in samples.items():
        print(f"{name:<14}{r['components']:>5}{r['connections']:>8}{r['per_component_ms']:>10.3f}"
              f"{r['min_ms']:>8.3f}{r['max_ms']:>8.3f}{r['cpu_per_component_ms']:>8.3f}")
    stacks = bench_stacks((100, 1000) if quick else (100, 1000, 10_000), 3 if quick else 5)
    print(f"\n{'stack |C|':<12}{'|SDoF|':>8}{'total s':>10}{'min':>8}{'max':>8}{'ms/comp':>10}{'cpu s':>8}")
    for n, r in stacks.items():
        print(f"{n:<12}{r['connections']:>8}{r['total_s']:>10.3f}{r['min_s']:>8.3f}{r['max_s']:>8.3f}"
              f"{r['per_component_ms']:>10.3f}{r['cpu_s']:>8.3f}")
    big = stacks[1000]
    print(f"1,000 components / {big['connections']} connections: {big['total_s']:.2f} s wall, {big['cpu_s']:.2f} s CPU "
          f"(target <= {STACK_TARGET_S} s)")
    mesh = bench_mesh_extraction(50, 1 if quick else 3)
    print(f"\ncontact extraction, {mesh['parts']}-part stack ({mesh['faces']} faces): {mesh['total_s']:.2f} s wall, "
          f"{mesh['cpu_s']:.2f} s CPU (min {mesh['min_s']:.2f}, max {mesh['max_s']:.2f}; target <= {MESH_TARGET_S} s); "
          f"{mesh['connections_found']} connections found, model has {mesh['connections_model']}, "
          f"same pairs: {mesh['same_pairs']}")
    step = bench_step(1 if quick else 3)
    if "missing" in step:
        print(f"\nSTEP: {step['missing']} missing ({step['hint']})")
    else:
        for name, r in step.items():
            print(f"\nSTEP {name}: {r['parts']} parts ({r['prototypes']} distinct), {r['connections']} connections: "
                  f"{r['total_s']:.2f} s wall, {r['cpu_s']:.2f} s CPU (min {r['min_s']:.2f}, max {r['max_s']:.2f}), "
                  f"{r['per_part_ms']:.0f} ms/part (target <= {STEP_TARGET_S} s for ~100 parts)")
    inv = bench_invariance() if not quick else None
    if inv is not None:
        print(f"\ninvariance, 20 rotations + unit + scale, 8 assemblies: {'pass' if inv['passed'] else 'FAIL'} "
              f"({inv['summary']}, {inv['wall_s']:.0f} s)")
    worst = max(r["per_component_ms"] for r in samples.values())
    return {
        "samples": samples,
        "stacks": {str(k): v for k, v in stacks.items()},
        "mesh_extraction": mesh,
        "per_component_ms_worst_sample": worst,
        "per_component_ok": worst <= PER_COMPONENT_TARGET_MS,
        "stack_1000_ok": big["total_s"] <= STACK_TARGET_S,
        "mesh_50_ok": mesh["total_s"] <= MESH_TARGET_S,
        "step": step,
        "step_100_ok": "flange_joint_25" in step and step["flange_joint_25"]["total_s"] <= STEP_TARGET_S,
        "invariance": inv,
    }
