"""mp-plan figures (issue 4): processing time per component on the Table I samples
(<= 0.1 ms; paper 4-10 ms) and the removal of a deep component of a generated
1,000-component assembly including the re-queries (<= 1 s).

Run alone: ``python -m tests.bench.run mp_plan``. Medians over several runs; the machine
is shared, so wall-clock and process (CPU) time are both printed, with the load average
and a reference loop (``sum(range(1000))``, ~10-15 us on an idle desktop core) to judge
how slow the machine was. Columns:

* ``t_pro``: the paper's processing time -- the processor (rules 4-5, transitions, every
  re-query, blocker sets, the irredundancy pass) on a compiled relation graph with empty
  answer caches (``RelationQuery.fresh``: the per-component cells are compiled once per
  relation graph, :mod:`maintplan_cli.mp_plan.cells`);
* ``cold``: the same from a new query object, compiling the components it touches;
* ``+poses``: ``plan_primitives`` cold (poses, precedences, efforts; no meshes, so no
  fcl sweep; the stored direction set decoded once, as the command does).

The deep removal is timed cold: a new query per run, everything included.
"""

from __future__ import annotations

import os
import time
import timeit

import numpy as np

PER_COMPONENT_TARGET_MS = 0.1
DEEP_TARGET_S = 1.0
SAMPLES = {"block": "block", "puzzle": "puzzle_1", "screwed_block": "block", "valve": "valve"}


def _median(fn, runs: int) -> dict:
    wall, cpu = [], []
    for _ in range(runs):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return {"wall_median_s": float(np.median(wall)), "wall_min_s": float(np.min(wall)),
            "wall_max_s": float(np.max(wall)), "cpu_median_s": float(np.median(cpu))}


def bench_samples(runs: int) -> dict:
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.mp_plan.build import plan_primitives
    from maintplan_cli.mp_plan.kb import load_kb
    from maintplan_cli.mp_plan.planner import Planner
    from maintplan_cli.mp_plan.query import RelationQuery
    from maintplan_cli.relgraph.sda import build_relation_graph
    from tests.conftest import SAMPLES as DIR

    kb = load_kb()
    out = {}
    for name, target in SAMPLES.items():
        asm = read_artifact(DIR / name / "assembly.yaml", Assembly).data
        rg = build_relation_graph(asm, n_samples=10_000, rng=np.random.default_rng(0))
        dirs = rg.directions.to_numpy()
        n = len(asm.components)
        compiled = RelationQuery(rg.assembly, dirs, rg.n_samples)
        for c in compiled.comps:
            compiled.compiled(c)

        def processor(target=target, compiled=compiled):
            return Planner(compiled.fresh(), kb, target).plan()

        def cold(rg=rg, dirs=dirs, target=target):
            return Planner(RelationQuery(rg.assembly, dirs, rg.n_samples), kb, target).plan()

        processor()
        pro = _median(processor, runs)
        cld = _median(cold, runs)
        full = _median(lambda rg=rg, target=target, dirs=dirs: plan_primitives(rg, target, kb, directions=dirs),
                       max(3, runs // 4))
        out[name] = {"components": n, "primitives": len(processor()),
                     "processing_ms_per_component": pro["wall_median_s"] * 1e3 / n,
                     "processing_cpu_ms_per_component": pro["cpu_median_s"] * 1e3 / n,
                     "processing_min_ms_per_component": pro["wall_min_s"] * 1e3 / n,
                     "cold_ms_per_component": cld["wall_median_s"] * 1e3 / n,
                     "cold_cpu_ms_per_component": cld["cpu_median_s"] * 1e3 / n,
                     "with_poses_ms_per_component": full["wall_median_s"] * 1e3 / n,
                     "with_poses_cpu_ms_per_component": full["cpu_median_s"] * 1e3 / n}
    return out


def bench_deep(runs: int, n_components: int = 1000) -> dict:
    from maintplan_cli.mp_plan.build import plan_primitives
    from maintplan_cli.mp_plan.kb import load_kb
    from maintplan_cli.mp_plan.planner import Planner
    from maintplan_cli.mp_plan.query import RelationQuery
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    kb = load_kb()
    asm = generate_assembly(n_components, np.random.default_rng(0))
    rg = build_relation_graph(asm, n_samples=10_000, rng=np.random.default_rng(0))
    dirs = rg.directions.to_numpy()
    # the deepest: the bottom-layer plate whose plan is longest
    bottom = [c.id for c in asm.components if c.id.startswith("plate_0_")]
    sizes = {t: len(Planner(RelationQuery(rg.assembly, dirs, rg.n_samples), kb, t).plan()) for t in bottom[:6]}
    target = max(sorted(sizes), key=lambda t: sizes[t])
    full = _median(lambda: plan_primitives(rg, target, kb, directions=dirs), runs)
    q = RelationQuery(rg.assembly, dirs, rg.n_samples)
    Planner(q, kb, target).plan()
    return {"components": len(asm.components), "connections": len(asm.connections), "target": target,
            "primitives": sizes[target], "re_queries": q.n_queries, "compiled_components": len(q._compiled), **full}


def run(quick: bool = False) -> dict:
    runs = 5 if quick else 25
    ref_us = min(timeit.repeat("sum(range(1000))", number=2000, repeat=5)) / 2000 * 1e6
    load = os.getloadavg()
    print(f"machine: load average {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} on {os.cpu_count()} cores; "
          f"reference loop sum(range(1000)) {ref_us:.1f} us")
    samples = bench_samples(runs)
    print(f"{'sample':<14}{'|C|':>4}{'|MP|':>5}{'t_pro ms/comp':>15}{'(min)':>9}{'cpu':>9}"
          f"{'cold':>9}{'cpu':>9}{'+poses':>9}{'cpu':>9}")
    for name, r in samples.items():
        print(f"{name:<14}{r['components']:>4}{r['primitives']:>5}{r['processing_ms_per_component']:>15.4f}"
              f"{r['processing_min_ms_per_component']:>9.4f}{r['processing_cpu_ms_per_component']:>9.4f}"
              f"{r['cold_ms_per_component']:>9.4f}{r['cold_cpu_ms_per_component']:>9.4f}"
              f"{r['with_poses_ms_per_component']:>9.4f}{r['with_poses_cpu_ms_per_component']:>9.4f}")
    worst = max(r["processing_ms_per_component"] for r in samples.values())
    worst_cpu = max(r["processing_cpu_ms_per_component"] for r in samples.values())
    worst_cold = max(r["cold_cpu_ms_per_component"] for r in samples.values())
    print(f"t_pro per component, worst sample median: {worst:.4f} ms wall, {worst_cpu:.4f} ms cpu "
          f"(cold, compiling the cells too: {worst_cold:.4f} ms cpu) (target <= {PER_COMPONENT_TARGET_MS} ms; "
          "paper 4-10 ms)")
    deep = bench_deep(3 if quick else 7)
    print(f"deep removal: {deep['target']} in {deep['components']} components / {deep['connections']} connections: "
          f"{deep['primitives']} primitives, {deep['re_queries']} re-queries, {deep['compiled_components']} "
          f"components compiled, {deep['wall_median_s']:.3f} s median wall (min {deep['wall_min_s']:.3f}, "
          f"cpu {deep['cpu_median_s']:.3f}) (target <= {DEEP_TARGET_S} s)")
    return {"machine": {"load_average": list(load), "reference_loop_us": ref_us}, "samples": samples, "deep": deep}
