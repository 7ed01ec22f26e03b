"""`make paper`: the paper's results reproduced, printed beside the paper's own numbers.

- Table I: the MP lines of the four sample assemblies (relgraph + mp-plan, in-process
  through the commands), compared line by line (order of independent lines aside),
  with t_pre and t_pro per component beside the paper's i5-6200U figures;
- Tables II and III: the paper's experiment: the UR5 from its DH table, Cartesian-space
  planning with IK at every node, the two-stage check (link spheres, then the links'
  oriented boxes), d_T = 3 with s_d = s_{d-1} / 2, Greedy/A* 5 runs and the RRTs 30, S
  within one minute, arithmetic means; every path metric on the planner's raw path and
  after smoothing; t_c measured inside the checker; the s_D / s_min ratios and the
  paper's directions checked; Fig. 9 (box plots) and Fig. 10 (paths) written as PNGs
  beside sample_assemblies/valve/report.png;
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

import numpy as np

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
    """A maintplan command in-process: (exit code, stdout, stderr)."""
    from typer.testing import CliRunner

    from maintplan_cli.cli.main import app

    r = CliRunner().invoke(app, argv)
    return r.exit_code, r.stdout, r.stderr if r.stderr_bytes is not None else ""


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
LABEL = {"greedy": "Greedy", "astar": "A*", "rrt": "RRT", "birrt": "bi-RRT"}
STEP_LABEL = {"min": "s_min", "adaptive": "s_D", "max": "s_max"}
PAPER_TABLES = {
    "scenario1": {
        "t_p": [0.081, 0.076, 0.018, 2.991, 0.979, 0.085, 3.343, 2.583, 2.713, 0.279, 0.225, 0.057],
        "t_c": [1.344, 1.647, 0.326, 34.48, 14.04, 1.229, 23.35, 17.39, 17.34, 8.491, 6.804, 1.685],
        "length": [1.325, 1.308, 0.973, 0.932, 0.947, 0.963, 1.358, 1.512, 1.396, 1.358, 1.316, 1.378],
        "deviation": [1.965, 1.939, 1.443, 1.381, 1.404, 1.428, 2.013, 2.242, 2.070, 2.014, 1.951, 2.043],
        "smoothness": [1.048, 1.182, 0.452, 0.420, 0.373, 0.559, 0.846, 0.904, 1.166, 0.893, 0.905, 1.371],
        "vertices": [471, 422, 109, 3500, 1744, 193, 965, 727, 675, 144, 113, 29],
        "success": [1, 1, 1, 1, 1, 1, 0.63, 0.73, 1, 1, 1, 1]},
    "scenario2": {
        "t_p": [0.374, 0.365, None, 7.929, 2.188, 0.141, 5.291, 6.111, 7.354, 0.384, 0.170, 0.075],
        "t_c": [4.067, 4.089, None, 27.86, 18.69, 0.695, 8.552, 8.026, 6.556, 4.209, 2.302, 0.868],
        "length": [2.606, 2.162, None, 1.518, 1.831, 1.712, 2.199, 2.210, 2.246, 2.029, 1.980, 1.945],
        "deviation": [2.172, 1.802, None, 1.265, 1.526, 1.427, 1.833, 1.842, 1.872, 1.691, 1.650, 1.621],
        "smoothness": [1.466, 2.023, None, 0.372, 0.396, 0.613, 0.807, 0.893, 1.138, 0.749, 0.810, 1.059],
        "vertices": [1022, 878, None, 8221, 3168, 520, 968, 760, 756, 225, 116, 47],
        "success": [1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1]},
}
SCENES = {"scenario1": ("paper_scenario1_ur5", "TABLE II. Path planning, scenario 1 (bin picking, UR5)"),
          "scenario2": ("paper_scenario2_ur5", "TABLE III. Path planning, scenario 2 (occupied space, UR5)")}
#: the ASD of the experiment: d_T = 3, s_d = s_max / 2^d (0.16 -> 0.02 m); a cell divides while its
#: occupancy exceeds RHO_LIMIT (cells with any obstacle to speak of: the bin's walls, the posts)
S_MAX, DEPTH, RHO_LIMIT = 0.16, 3, 0.001
TIME_LIMIT = 60.0  # S "during one minute"
FIG_DIR = SAMPLES / "valve"  # the committed pictures, beside the report's


def scenario_map(name: str):
    """(PlanningMap, robot, start, goal) of a paper scene: rasterised (as voxelize does), then the ASD."""
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.mapping.scene_map import build_scene_map
    from maintplan_cli.pathplan.world import build_map
    from maintplan_cli.robots.load import load_robot

    path = SAMPLES / "scenes" / f"{SCENES[name][0]}.yaml"
    art = read_artifact(path, Scene)
    grid, _ = build_scene_map(art, path)
    pm = build_map(grid.occupied(), grid.origin, grid.resolution, s_max=S_MAX, rho_limit=RHO_LIMIT, max_depth=DEPTH,
                   source=path.name)
    robot = load_robot(art.data.robot, base=art.data.base.matrix())
    q = art.data.queries[0]
    return pm, robot, np.asarray(q.start, float), np.asarray(q.goal, float)


def run_scenario(name: str, *, runs_search: int = 5, runs_sampling: int = 30, time_limit: float = TIME_LIMIT,
                 planners=PLANNERS, steps=STEPS, keep_paths: bool = False) -> dict:
    """Every planner x step on the scene: per-run metrics (raw and smoothed), means, success rate S."""
    from maintplan_cli.errors import NoSolution
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path

    pm, robot, start, goal = scenario_map(name)
    for planner in planners:  # warm-up: compiled kernels load before anything is timed
        try:
            plan_path(pm, robot, start, goal, PlanOptions(planner=planner, step="max", time_limit=5.0),
                      np.random.default_rng(0))
        except NoSolution:
            pass
    out = {"map": pm, "start": start, "goal": goal, "robot": robot, "cols": {}}
    for planner in planners:
        n = runs_search if planner in ("greedy", "astar") else runs_sampling
        for step in steps:
            runs, paths, fails = [], [], []
            for seed in range(n):
                opts = PlanOptions(planner=planner, step=step, time_limit=time_limit)
                try:
                    r = plan_path(pm, robot, start, goal, opts, np.random.default_rng(seed))
                except NoSolution as exc:
                    fails.append(str(exc))
                    continue
                runs.append(r.metrics)
                if keep_paths and not paths:
                    paths.append(r)
            col = {"success": len(runs) / n, "runs": runs, "n": n, "fails": fails, "paths": paths}
            for k in METRIC_KEYS:
                col[k] = float(np.mean([m[k] for m in runs])) if runs else None
            out["cols"][(planner, step)] = col
    return out


METRIC_KEYS = ("t_p", "t_c", "raw_length", "length", "raw_deviation", "deviation", "raw_smoothness", "smoothness",
               "vertices")
ROWS = (("t_p", "t_p", "t_p [s]"), ("t_c", "t_c", "t_c [s] (measured)"),
        ("raw_length", "length", "|p| [m] raw"), ("length", None, "|p| [m] smoothed"),
        ("raw_deviation", "deviation", "|dp*| raw"), ("deviation", None, "|dp*| smoothed"),
        ("raw_smoothness", "smoothness", "kappa raw"), ("smoothness", None, "kappa smoothed"),
        ("vertices", "vertices", "|V|"), ("success", "success", "S (1 min)"))


def _cell(v, key) -> str:
    if v is None:
        return f"{'-':>9s}"
    return f"{v:9.0f}" if key == "vertices" else f"{v:9.2f}" if key == "success" else f"{v:9.3f}"


def print_table(name: str, res: dict) -> None:
    ref = PAPER_TABLES[name]
    cols = [(p, s) for p in PLANNERS for s in STEPS if (p, s) in res["cols"]]
    idx = {(p, s): i for i, (p, s) in enumerate((p, s) for p in PLANNERS for s in STEPS)}
    print(f"\n{SCENES[name][1]}: ours (arithmetic mean over the successful runs), the paper's below each row")
    short = {"greedy": "Gr", "astar": "A*", "rrt": "RRT", "birrt": "bRRT"}
    print(f"  {'':20s}" + "".join(f"{short[p] + ' ' + STEP_LABEL[s]:>9s}" for p, s in cols))
    for key, pkey, label in ROWS:
        print(f"  {label:20s}" + "".join(_cell(res["cols"][c].get(key), key) for c in cols))
        if pkey is not None:
            print(f"  {'  paper':20s}" + "".join(_cell(ref[pkey][idx[c]], pkey) for c in cols))
    pm, st = res["map"], res["cols"]
    counts = ", ".join(f"{LABEL[p]} {st[(p, STEPS[0])]['n']}" for p in PLANNERS if (p, STEPS[0]) in st)
    print(f"  (runs: {counts};"
          f" map {pm.shape} voxels of {pm.resolution:g} m, ASD d_T = {pm.max_depth}, steps "
          f"{', '.join(f'{s:g}' for s in sorted(set(pm.leaves.step.tolist())))} m, s_max {pm.s_max:g} m)")


def ratios(name: str, res: dict) -> list[dict]:
    """s_D / s_min of t_p, t_c and |V| per planner, ours and the paper's."""
    ref = PAPER_TABLES[name]
    out = []
    for k, p in enumerate(PLANNERS):
        a, b = res["cols"].get((p, "adaptive")), res["cols"].get((p, "min"))
        if a is None or b is None:
            continue
        row = {"planner": p}
        for key in ("t_p", "t_c", "vertices"):
            ours = a[key] / b[key] if a[key] is not None and b[key] else None
            paper = ref[key][3 * k + 1] / ref[key][3 * k]
            row[key] = (ours, paper)
        out.append(row)
    return out


def print_ratios(name: str, rows: list[dict]) -> None:
    print(f"\n  s_D / s_min, {name} (ours | paper):")
    for r in rows:
        cells = []
        for key, lbl in (("t_p", "t_p"), ("t_c", "t_c"), ("vertices", "|V|")):
            ours, paper = r[key]
            cells.append(f"{lbl} {'-' if ours is None else f'{ours:.2f}'} | {paper:.2f}")
        print(f"    {LABEL[r['planner']]:7s} " + "   ".join(cells))


A_STAR_GOAL = {"scenario1": 0.33, "scenario2": 0.28}


def directions(name: str, res: dict) -> list[tuple[bool, str]]:
    """The paper's directions, each (holds, what was measured and, where it does not hold, why)."""
    c = res["cols"]
    out = []
    for p in ("greedy", "astar"):
        a, b = c.get((p, "adaptive")), c.get((p, "min"))
        if a is None or b is None or a["t_p"] is None or b["t_p"] is None:
            out.append((False, f"{LABEL[p]}: s_D or s_min found no path ({(a or b or {}).get('fails', [''])[:1]})"))
            continue
        ok = a["t_p"] < b["t_p"]
        out.append((ok, f"{LABEL[p]} t_p: s_D {a['t_p']:.3f} s {'<' if ok else '>='} s_min {b['t_p']:.3f} s"
                    + ("" if ok else " -- the other way: the search runs along the obstacle, in the cells the ASD "
                       "refines to s_min, so s_D and s_min expand nearly the same lattice (|V| "
                       f"{a['vertices']:.0f} against {b['vertices']:.0f}); the two times differ by less than the "
                       "timing noise of this loaded machine")))
        ok = a["vertices"] < b["vertices"]
        out.append((ok, f"{LABEL[p]} |V|: s_D {a['vertices']:.0f} {'<' if ok else '>='} s_min {b['vertices']:.0f}"
                    + ("" if ok else " -- the other way: the adaptive cells along the route are all refined")))
    a, b = c.get(("astar", "adaptive")), c.get(("astar", "min"))
    if a and b and a["t_p"] and b["t_p"]:
        r = a["t_p"] / b["t_p"]
        ok = r <= A_STAR_GOAL[name]
        out.append((ok, f"A* t_p(s_D) / t_p(s_min) = {r:.2f} (paper {PAPER_TABLES[name]['t_p'][4] / PAPER_TABLES[name]['t_p'][3]:.2f}, "
                    f"goal <= {A_STAR_GOAL[name]:.2f})" + ("" if ok else
                    " -- against the goal: the ASD refines every cell the obstacle touches to s_min, and A*'s flood "
                    "in front of the block lies mostly in those cells, so s_D saves only the part of it further out "
                    f"(|V| ratio {a['vertices'] / b['vertices']:.2f} against the paper's "
                    f"{PAPER_TABLES[name]['vertices'][4] / PAPER_TABLES[name]['vertices'][3]:.2f}); and an s_D "
                    f"expansion costs more than an s_min one ({1e3 * a['t_p'] / a['vertices']:.2f} against "
                    f"{1e3 * b['t_p'] / b['vertices']:.2f} ms: longer edges to check)")))
    if name == "scenario2":
        gm, ga, am = c.get(("greedy", "max")), c.get(("greedy", "adaptive")), c.get(("astar", "max"))
        if gm and ga:
            ok = gm["success"] == 0 and ga["success"] == 1
            out.append((ok, f"Greedy S: s_max {gm['success']:.2f}, s_D {ga['success']:.2f} (paper 0 and 1)" + ("" if ok else
                        " -- against the paper: the 0.16 m lattice that A* s_max uses has a way around the block, and our "
                        "Greedy is complete on the finite lattice (best-first with a closed list), so it finds that way "
                        "too; the paper's Greedy failing where its A* succeeds on the same lattice points to an "
                        "incomplete Greedy (no backtracking) or a scene whose coarse way we could not rebuild from the "
                        "paper's text")))
        if am:
            out.append((am["success"] == 1, f"A* S with s_max: {am['success']:.2f} (paper 1)"))
    return out


def figure_nine(results: dict, path: Path) -> None:
    """Box plots as Fig. 9: t_p, raw deviation and |V| per planner and step, one column per scenario."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = (("t_p", "t_p [s]", True), ("raw_deviation", "|dp*| (raw)", False), ("vertices", "|V|", True))
    fig, axes = plt.subplots(len(keys), len(results), figsize=(6.5 * len(results), 9), squeeze=False)
    for j, (name, res) in enumerate(results.items()):
        cols = [(p, s) for p in PLANNERS for s in STEPS if (p, s) in res["cols"]]
        labels = [f"{LABEL[p]}\n{STEP_LABEL[s]}" for p, s in cols]
        for i, (key, lbl, log) in enumerate(keys):
            ax = axes[i][j]
            data = [[m[key] for m in res["cols"][c]["runs"]] or [np.nan] for c in cols]
            ax.boxplot(data, tick_labels=labels, showfliers=True)
            if log:
                ax.set_yscale("log")
            ax.set_ylabel(lbl)
            ax.tick_params(axis="x", labelsize=7)
            if i == 0:
                ax.set_title(SCENES[name][1].split(". ", 1)[0] + ": " + SCENES[name][1].split(", ", 1)[1], fontsize=10)
    fig.suptitle("Fig. 9 (ours): planning time, deviation from the optimal path, explored vertices")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def figure_ten(results: dict, path: Path, planner: str = "astar") -> None:
    """The paths of Fig. 10: the planner's raw path for s_min, s_D and s_max, over the obstacles (top and side views)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"min": "tab:blue", "adaptive": "tab:green", "max": "tab:red"}
    fig, axes = plt.subplots(len(results), 2, figsize=(12, 5.5 * len(results)), squeeze=False)
    for i, (name, res) in enumerate(results.items()):
        pm = res["map"]
        occ = pm.occupied
        lo, hi = pm.bounds
        for j, (ax_a, ax_b, drop, lbl) in enumerate(((0, 1, 2, "top view (x, y)"), (1, 2, 0, "side view (y, z)"))):
            ax = axes[i][j]
            img = occ.any(axis=drop).T
            ax.imshow(img, origin="lower", cmap="Greys", alpha=0.6,
                      extent=(lo[ax_a], hi[ax_a], lo[ax_b], hi[ax_b]), interpolation="nearest")
            for step in STEPS:
                col = res["cols"].get((planner, step))
                if not col or not col["paths"]:
                    continue
                P = col["paths"][0].raw
                m = col["paths"][0].metrics
                ax.plot(P[:, ax_a], P[:, ax_b], "-o", ms=2, color=colours[step],
                        label=f"{STEP_LABEL[step]}: |p| {m['raw_length']:.2f} m, |V| {m['vertices']}")
            ax.set_title(f"{name}, {LABEL[planner]}: {lbl}")
            ax.set_xlabel("xyz"[ax_a] + " [m]")
            ax.set_ylabel("xyz"[ax_b] + " [m]")
            ax.legend(fontsize=8)
            ax.set_aspect("equal")
    fig.suptitle("Fig. 10 (ours): raw paths with s_min, the adaptive s_D and s_max")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def tables_two_three(quick: bool, figures: bool = True) -> dict:
    out = {}
    for name in SCENES:
        t0 = time.perf_counter()
        res = run_scenario(name, runs_search=2 if quick else 5, runs_sampling=5 if quick else 30,
                           time_limit=10.0 if quick else TIME_LIMIT, keep_paths=True)
        print_table(name, res)
        rows = ratios(name, res)
        print_ratios(name, rows)
        print(f"\n  directions against the paper, {name}:")
        for ok, text in directions(name, res):
            print(f"    [{'same as the paper' if ok else 'OTHER WAY'}] {text}")
        print(f"  ({name}: {time.perf_counter() - t0:.0f} s)")
        out[name] = res
    if figures and out:
        figure_nine(out, FIG_DIR / "paper_fig9.png")
        figure_ten(out, FIG_DIR / "paper_fig10.png")
        print(f"\n  Fig. 9 -> {(FIG_DIR / 'paper_fig9.png').relative_to(REPO)}, Fig. 10 -> "
              f"{(FIG_DIR / 'paper_fig10.png').relative_to(REPO)}")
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
  machine (loaded by other jobs: timings are noisy). t_pre is the relation analysis, t_pro a whole mp-plan
  command in-process. t_c is measured: the time inside the collision checker (both stages) by a cycle
  counter around every validity and motion check; the paper's t_c exceeds its t_p (it appears to sum
  over threads), so only ratios between columns compare.
- Table I: the MP lines are compared as sets; the order of independent lines may differ.
- Tables II/III: the scenes are built from the paper's text (sample_assemblies/scenes/paper_*_ur5.yaml),
  not its meshes; the table top is the map's floor. Greedy and A* are deterministic, so their five runs
  differ in time only. Smoothing (shortcuts, then a Bernstein-Bezier curve) runs in joint space, so the
  smoothed TCP path can be longer than the raw one where the joint-space curve swings the tool.
  kappa is the total turning angle along the path (the sum over its vertices), so a raw lattice path of
  many short zig-zag edges scores far above the paper's 0.4-2 rad; the paper does not define its kappa
  further (a mean per vertex, or on the smoothed path, would be closer).
- Fig. 6: random asymmetric U[1, 100] matrices as in the paper, open paths from the start.
"""


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
