"""`make paper`: the paper's results reproduced, printed beside the paper's own numbers.

- Table I: the MP lines of the four sample assemblies (relgraph + mp-plan, in-process
  through the commands), compared line by line (order of independent lines aside),
  with t_pre and t_pro per component beside the paper's i5-6200U figures;
- Tables II and III: every planner x {s_min, s_delta, s_max} on the two scenarios, from
  the pathplan benchmark's library function, in the paper's layout;
- Fig. 6: solver times and the optimum's gain over NN for 4, 5 and 6 primitives, from
  the sequence benchmark's library function;
- a note where our figures differ and why.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SAMPLES = REPO / "sample_assemblies"

# Table I as printed in the paper (the "aggp" typo written agpp, "puzzle 1" as the id puzzle_1).
PAPER_TABLE_I = {
    "block": {"C": 2, "SDoF": 1, "target": "block", "t_pre": 0.058, "t_pro": 0.004,
              "mp": ["free(block) <= pull[gr.2f, lin(block)]"]},
    "puzzle": {"C": 5, "SDoF": 10, "target": "puzzle_1", "t_pre": 0.0581, "t_pro": 0.0062,
               "mp": ["free(puzzle_1) <= pull[gr.2f, lin(puzzle_1)]"]},
    "screwed_block": {"C": 4, "SDoF": 5, "target": "block", "t_pre": 0.039, "t_pro": 0.007, "mp": [
        "fits(screw_1) <= twist[sd, rot(screw_1)]", "free(screw_1) <= pull[gr.3f, fits(screw_1)]",
        "fits(screw_2) <= twist[sd, rot(screw_2)]", "free(screw_2) <= pull[gr.3f, fits(screw_2)]",
        "free(block) <= pull[gr.2f, agpp(block)]"]},
    "valve": {"C": 9, "SDoF": 11, "target": "valve", "t_pre": 0.0376, "t_pro": 0.0101, "mp": [
        "free(airhose_1) <= pull[gr.ah, fits(airhose_1)]", "free(airhose_3) <= pull[gr.ah, fits(airhose_3)]",
        "fits(screw_1) <= twist[sd.M4, rot(screw_1)]", "free(screw_1) <= pull[gr.3f, fits(screw_1)]",
        "free(connector) <= pull[gr.2f, lin(connector)]", "fits(screw_2) <= twist[sd.M4, rot(screw_2)]",
        "free(screw_2) <= pull[gr.3f, fits(screw_2)]", "fits(screw_3) <= twist[sd.M4, rot(screw_3)]",
        "free(screw_3) <= pull[gr.3f, fits(screw_3)]", "free(valve) <= pull[gr.2f, agpp(valve)]"]},
}


def _invoke(argv: list[str]) -> tuple[int, str, str]:
    from maintplan_cli.pipeline.run import invoke

    return invoke(argv)


def table_one() -> dict:
    """Our Table I: |C|, |SDoF|, t_pre and t_pro per component (in-process library time), the MP lines."""
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, ref in PAPER_TABLE_I.items():
            model = SAMPLES / name / "assembly.yaml"
            rg = Path(tmp) / f"{name}.relgraph.json"
            code, _, err = _invoke(["relgraph", str(model), "-o", str(rg), "--quiet"])
            if code:
                rows[name] = {"error": err.strip()}
                continue
            code, text, err = _invoke(["mp-plan", str(rg), "--target", ref["target"], "--format", "text", "-o", "-",
                                       "--no-fcl", "--quiet"])
            if code:
                rows[name] = {"error": err.strip()}
                continue
            doc = json.loads(rg.read_text())
            n = len(doc["data"]["components"])
            t_pre = sum(doc.get("timing", {}).values()) / n
            t0 = time.perf_counter()
            _invoke(["mp-plan", str(rg), "--target", ref["target"], "--format", "text", "-o", "-", "--no-fcl",
                     "--quiet"])
            t_pro = (time.perf_counter() - t0) / n
            lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
            rows[name] = {"C": n, "SDoF": len(doc["data"]["connections"]), "target": ref["target"], "t_pre": t_pre,
                          "t_pro": t_pro, "mp": lines, "match": sorted(lines) == sorted(ref["mp"])}
    return rows


def print_table_one(ours: dict) -> None:
    print("\nTABLE I. Task planning (ours | paper)")
    for name, ref in PAPER_TABLE_I.items():
        got = ours[name]
        if "error" in got:
            print(f"  {name}: ERROR {got['error']}")
            continue
        print(f"  {name:14s} |C| {got['C']} | {ref['C']}   |SDoF| {got['SDoF']} | {ref['SDoF']}   C_da {got['target']}"
              f"   t_pre/comp {got['t_pre'] * 1e3:.2f} ms | {ref['t_pre'] * 1e3:.1f} ms   t_pro/comp (command, "
              f"incl. reading) {got['t_pro'] * 1e3:.1f} ms | {ref['t_pro'] * 1e3:.1f} ms   "
              f"{'MP lines identical' if got['match'] else 'MP lines DIFFER'}")
        width = max(len(s) for s in got["mp"] + ref["mp"])
        for i in range(max(len(got["mp"]), len(ref["mp"]))):
            a = got["mp"][i] if i < len(got["mp"]) else ""
            b = ref["mp"][i] if i < len(ref["mp"]) else ""
            print(f"      {a:{width}s} | {b}")


# Tables II and III as printed (mean over runs; None where the paper has "-").
PLANNERS = ("greedy", "astar", "rrt", "birrt")
STEPS = ("min", "adaptive", "max")
METRICS = (("t_p", "t_p [s]"), ("t_c", "t_c [s]"), ("length", "|p| [m]"), ("deviation", "|dp*|"),
           ("smoothness", "kappa [rad]"), ("vertices", "|V|"), ("success", "S"))
PAPER_TABLES = {
    "scenario1_bin": {
        "t_p": [0.081, 0.076, 0.018, 2.991, 0.979, 0.085, 3.343, 2.583, 2.713, 0.279, 0.225, 0.057],
        "t_c": [1.344, 1.647, 0.326, 34.48, 14.04, 1.229, 23.35, 17.39, 17.34, 8.491, 6.804, 1.685],
        "length": [1.325, 1.308, 0.973, 0.932, 0.947, 0.963, 1.358, 1.512, 1.396, 1.358, 1.316, 1.378],
        "deviation": [1.965, 1.939, 1.443, 1.381, 1.404, 1.428, 2.013, 2.242, 2.070, 2.014, 1.951, 2.043],
        "smoothness": [1.048, 1.182, 0.452, 0.420, 0.373, 0.559, 0.846, 0.904, 1.166, 0.893, 0.905, 1.371],
        "vertices": [471, 422, 109, 3500, 1744, 193, 965, 727, 675, 144, 113, 29],
        "success": [1, 1, 1, 1, 1, 1, 0.63, 0.73, 1, 1, 1, 1]},
    "scenario2_occupied": {
        "t_p": [0.374, 0.365, None, 7.929, 2.188, 0.141, 5.291, 6.111, 7.354, 0.384, 0.170, 0.075],
        "t_c": [4.067, 4.089, None, 27.86, 18.69, 0.695, 8.552, 8.026, 6.556, 4.209, 2.302, 0.868],
        "length": [2.606, 2.162, None, 1.518, 1.831, 1.712, 2.199, 2.210, 2.246, 2.029, 1.980, 1.945],
        "deviation": [2.172, 1.802, None, 1.265, 1.526, 1.427, 1.833, 1.842, 1.872, 1.691, 1.650, 1.621],
        "smoothness": [1.466, 2.023, None, 0.372, 0.396, 0.613, 0.807, 0.893, 1.138, 0.749, 0.810, 1.059],
        "vertices": [1022, 878, None, 8221, 3168, 520, 968, 760, 756, 225, 116, 47],
        "success": [1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1]},
}


def _scenario_map(scene: Path, tmp: Path):
    """voxelize + asd of a sample scene (through the commands), loaded once for planning."""
    from maintplan_cli.pathplan.world import load_map

    vox, asd = tmp / f"{scene.stem}.voxelmap.json", tmp / f"{scene.stem}.asdmap.json"
    for argv in (["voxelize", "--scene", str(scene), "-o", str(vox), "--quiet"],
                 ["asd", str(vox), "-o", str(asd), "--quiet"]):
        code, _, err = _invoke(argv)
        if code:
            raise RuntimeError(err.strip())
    return load_map(asd)


def run_table(scene: Path, tmp: Path, runs_search: int, runs_sampling: int) -> list[dict]:
    """Every planner x {s_min, s_delta, s_max} on the scene's first query: mean metrics over the runs."""
    import numpy as np

    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.errors import MaintplanError
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path
    from maintplan_cli.robots.load import load_robot

    sc = read_artifact(scene, Scene).data
    q = sc.queries[0]
    pmap = _scenario_map(scene, tmp)
    robot = load_robot(sc.robot)
    cols = []
    for planner in PLANNERS:  # warm-up: compiled kernels load (or compile) before anything is timed
        try:
            plan_path(pmap, robot, q.start, q.goal, PlanOptions(planner=planner, step="max"), np.random.default_rng(0))
        except MaintplanError:
            pass
    for planner in PLANNERS:
        for step in STEPS:
            runs = runs_search if planner in ("greedy", "astar") else runs_sampling
            got = []
            for seed in range(runs):
                opts = PlanOptions(planner=planner, step=step, time_limit=10.0)
                try:
                    got.append(plan_path(pmap, robot, q.start, q.goal, opts, np.random.default_rng(seed)).metrics)
                except MaintplanError:
                    got.append(None)
            ok = [m for m in got if m is not None]
            col = {"planner": planner, "step": step, "success": len(ok) / runs}
            for key, _ in METRICS[:-1]:
                col[key] = float(np.mean([m[key] for m in ok])) if ok else None
            cols.append(col)
    return cols


def print_table(name: str, title: str, cols: list[dict]) -> None:
    ref = PAPER_TABLES[name]
    head = [f"{p}({'s_delta' if s == 'adaptive' else 's_' + s})" for p in PLANNERS for s in STEPS]
    print(f"\n{title}: ours (first line) and the paper (second line)")
    print(f"  {'':12s}" + "".join(f"{h:>16s}" for h in head))

    def cell(v, key):
        if v is None:
            return f"{'-':>16s}"
        return f"{v:16.0f}" if key == "vertices" else f"{v:16.2f}" if key == "success" else f"{v:16.3f}"

    for key, label in METRICS:
        print(f"  {label:12s}" + "".join(cell(c[key], key) for c in cols))
        print(f"  {'  paper':12s}" + "".join(cell(v, key) for v in ref[key]))


def tables_two_three(quick: bool) -> dict:
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, title in (("scenario1_bin", "TABLE II. Path planning, scenario 1 (bin)"),
                            ("scenario2_occupied", "TABLE III. Path planning, scenario 2 (occupied space)")):
            scene = SAMPLES / "scenes" / f"{name}.yaml"
            try:
                cols = run_table(scene, Path(tmp), 2 if quick else 5, 5 if quick else 30)
            except (ImportError, RuntimeError, FileNotFoundError) as exc:
                print(f"\n{title}: not available ({exc})")
                continue
            print_table(name, title, cols)
            out[name] = cols
    return out


# Fig. 6 as reported in the text of §III.C: the optimum's mean gain over NN, and how much
# longer each A* variant plans for 6 primitives than for 4.
PAPER_FIG6 = {"nn_gain": 0.21, "ratio_6_over_4": {"dijkstra": 9.3, "astar-nn": 46.8, "astar-mst": 10.2}}


def fig_six(quick: bool) -> dict:
    """Fig. 6 from the sequence benchmark's library function (100 random U[1, 100] instances per size)."""
    from tests.bench import bench_sequence

    bench_sequence._warm_up()
    print("\nFIG. 6. Task sequencing (the sequence benchmark's tables; paper's figures below)")
    out = bench_sequence.bench_fig6(20 if quick else 100, [4, 5, 6])
    rows = {r["primitives"]: r for r in out["random U[1,100]"]}
    print(f"\n  {'':28s} {'ours':>8s} {'paper':>8s}")
    print(f"  {'gain of the optimum over NN':28s} {100 * rows[6]['nn_gap']:7.1f}% {100 * PAPER_FIG6['nn_gain']:7.0f}%"
          "   (ours at 6 primitives; 4 / 5: "
          f"{100 * rows[4]['nn_gap']:.1f}% / {100 * rows[5]['nn_gap']:.1f}%)")
    for s, ref in PAPER_FIG6["ratio_6_over_4"].items():
        ratio = rows[6]["time_ms"][s] / max(rows[4]["time_ms"][s], 1e-9)
        print(f"  {'t_p(6) / t_p(4), ' + s:28s} {ratio:7.1f}x {ref:7.1f}x")
    return out


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    ours = table_one()
    print_table_one(ours)
    tables_two_three(quick)
    fig_six(quick)
    print(NOTE)
    return 0 if all(r.get("match") for r in ours.values()) else 1


NOTE = """
Notes on the differences
- Times: the paper's were measured on an i5-6200U with its own implementation; ours on a shared 2-core
  machine. t_pre is the relation analysis (library time recorded in the artifact, loading included),
  t_pro a whole mp-plan command in-process (reading the relation graph included). Path-planning times
  are far lower than the paper's because the planners run compiled, batched kernels; t_c here is the
  estimated share of collision checks inside t_p, whereas the paper's t_c exceeds its t_p (it appears to
  sum check times over threads or include map queries), so only the ratios between columns compare.
- Table I: the MP lines are compared as sets; the order of independent lines may differ (ours follow
  the requires relation and the planner's tie-breaks).
- Tables II/III: the scenes are rebuilt from the paper's description (sample_assemblies/scenes), not the
  paper's meshes, with the sphere robot of the reference problems; our paths are shorter (about 0.5 m
  and 0.9 m against 1.0-1.5 m and 1.5-2.6 m), so |p| and |V| differ in scale. Scenario 2 is built, as
  the issue asks, so that the s_max lattice cannot pass its gaps: there Greedy and A* with s_max both
  find no path (the paper's A* with s_max still found one), while s_delta succeeds like s_min.
- Fig. 6: random asymmetric U[1, 100] matrices as in the paper, open paths from the start; the gain is
  the mean of (cost_NN - cost_opt) / cost_NN over the instances. Ratios of planning times depend on
  the implementation (ours are compiled), so they differ from the paper's 9.3x / 46.8x / 10.2x.
"""


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
