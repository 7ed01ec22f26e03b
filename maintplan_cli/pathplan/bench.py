"""The paper-layout benchmark: every planner x {s_min, s_Delta, s_max} on one problem.

5 runs (seeds) for the search-based planners, 30 for the sampling-based ones, a time
limit per run; means and medians of t_p, t_c, |p|, |dp*|, kappa, |V| and the success
rate S, printed like Tables II/III, and written as JSON and in OMPL's benchmark log
format (pathplan/ompl_log.py: the text OMPL's ``ompl_benchmark_statistics`` turns into
a Planner Arena database).
"""

from __future__ import annotations

import time

import numpy as np

from maintplan_cli.errors import NoSolution
from maintplan_cli.pathplan.ompl_log import failed_record, path_clearance, planner_name, run_record
from maintplan_cli.pathplan.ompl_log import ompl_log as write_log
from maintplan_cli.pathplan.planner import PlanOptions, plan_path

STEPS = (("min", "s_min"), ("adaptive", "s_D"), ("max", "s_max"))
METRICS = ("t_p", "t_c", "length", "deviation", "smoothness", "vertices")
LABEL = {"greedy": "Greedy", "astar": "A*", "rrt": "RRT", "birrt": "bi-RRT"}


def run_benchmark(pm, robot, start, goal, *, planners=("greedy", "astar", "rrt", "birrt"), runs_search: int = 5,
                  runs_sampling: int = 30, time_limit: float = 1.0, space: str = "cartesian",
                  self_collision: bool = True, seed: int = 0, smooth: bool = True) -> dict:
    """{(planner, step): {"runs": [...], "mean": {...}, "median": {...}, "success": S}}."""
    out = {}
    for planner in planners:
        n = runs_search if planner in ("greedy", "astar") else runs_sampling
        # one untimed run first: a kernel numba has to load (or, with a stale cache, compile)
        # would otherwise land in the first run's t_p (seconds, against a mean of milliseconds)
        try:
            plan_path(pm, robot, start, goal, PlanOptions(planner=planner, step="max", space=space, time_limit=time_limit,
                                                          self_collision=self_collision, smooth=smooth),
                      np.random.default_rng(seed))
        except NoSolution:
            pass
        for step, _ in STEPS:
            runs = []
            for k in range(n):
                opts = PlanOptions(planner=planner, step=step, space=space, time_limit=time_limit,
                                   self_collision=self_collision, smooth=smooth)
                t0 = time.perf_counter()
                try:
                    r = plan_path(pm, robot, start, goal, opts, np.random.default_rng(seed + k))
                    m = dict(r.metrics)
                    m["ompl"] = run_record(m, path_clearance(pm, robot, r.smoothed_q))
                except NoSolution as e:
                    m = {"success": False, "t_p": time.perf_counter() - t0}
                    m["ompl"] = failed_record(e, m["t_p"])
                runs.append(m)
            ok = [r for r in runs if r.get("success")]
            out[(planner, step)] = {
                "runs": runs,
                "success": len(ok) / n,
                "mean": {k: float(np.mean([r[k] for r in ok])) for k in METRICS} if ok else {},
                "median": {k: float(np.median([r[k] for r in ok])) for k in METRICS} if ok else {},
            }
    return out


def format_table(res: dict, title: str, stat: str = "mean") -> str:
    """A table in the layout of the paper's Tables II/III (columns planner x step)."""
    cols = sorted({k for k in res}, key=lambda k: (list(LABEL).index(k[0]), [s for s, _ in STEPS].index(k[1])))
    names = {s: lbl for s, lbl in STEPS}
    head = [f"{LABEL[p]}({names[s]})" for p, s in cols]
    rows = [("t_p [ms]", "t_p", 1e3), ("t_c [ms]", "t_c", 1e3), ("|p| [m]", "length", 1), ("|dp*|", "deviation", 1),
             ("kappa [rad]", "smoothness", 1), ("|V|", "vertices", 1)]
    w = max(11, *(len(h) for h in head))
    lines = [f"{title} ({stat} over successful runs)", f"{'':12}" + "".join(f"{h:>{w + 1}}" for h in head)]
    for label, key, scale in rows:
        cells = []
        for c in cols:
            v = res[c][stat].get(key)
            cells.append("-" if v is None else (f"{v * scale:.0f}" if key == "vertices" else f"{v * scale:.3f}"))
        lines.append(f"{label:12}" + "".join(f"{x:>{w + 1}}" for x in cells))
    lines.append(f"{'S':12}" + "".join(f"{res[c]['success']:>{w + 1}.2f}" for c in cols))
    return "\n".join(lines)


def ompl_log(res: dict, experiment: str, time_limit: float, *, seed: int = 0, setup: str = "") -> str:
    """The benchmark as OMPL's benchmark log (pathplan/ompl_log.py): one planner per planner x step."""
    planners = [(planner_name(p, s), [m["ompl"] for m in r["runs"]]) for (p, s), r in res.items()]
    total = sum(float(m.get("t_p", 0.0)) for r in res.values() for m in r["runs"])
    return write_log(experiment, planners, time_limit=time_limit, seed=seed, total_time=total,
                     setup=setup or f"maintplan pathplan benchmark {experiment}")


def to_json(res: dict) -> dict:
    """Means, medians and every run's t_p and |V| (the spread behind Fig. 9's box plots)."""
    return {f"{p}/{s}": {"success": r["success"], "mean": r["mean"], "median": r["median"], "runs": len(r["runs"]),
                         "t_p": [float(x["t_p"]) for x in r["runs"]],
                         "vertices": [int(x["vertices"]) if x.get("success") else None for x in r["runs"]]}
            for (p, s), r in res.items()}
