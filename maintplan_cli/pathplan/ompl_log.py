"""OMPL's benchmark log: the text ``ompl_benchmark_statistics`` turns into a Planner Arena database.

The layout is the one ``ompl::tools::Benchmark::saveResultsToStream`` writes and
``ompl/_benchmark_statistics.py`` (``readBenchmarkLog``) parses: a header (library
version, experiment name, host, date, a ``<<<| setup |>>>`` block, seed, time and memory
limit, runs per planner, total time), the enum types, then per planner its name, common
properties, run properties with their SQL types, and one ``v1; v2; ...; `` line per run,
closed by ``.``.

``status`` uses OMPL's own ``ompl::base::PlannerStatus`` labels and values (Timeout = 4,
Exact solution = 6, Infeasible = 9, ...), so Planner Arena names them. ``solution
clearance`` is the smallest clearance along the smoothed path (m): the distance from the
robot's collision spheres to the nearest occupied voxel, as OMPL's
``StateValidityChecker::clearance``. Planner names follow OMPL where one exists
(``geometric_RRT``, ``geometric_RRTConnect`` for our bi-directional RRT), with the step
mode appended (``geometric_RRTConnect_adaptive``).

Runs per planner: the header line says how many when every planner has the same count;
when they differ (the paper's 5 search runs and 30 sampling runs) the line is left out,
which the script reads as -1, and each planner's own ``N runs`` line is exact.
"""

from __future__ import annotations

import platform
import time
from collections.abc import Sequence

import numpy as np

from maintplan_cli.errors import NoSolution

#: ompl::base::PlannerStatus::StatusType, in order (the value is the index)
STATUS = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
          "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible")
TIMEOUT, EXACT, INFEASIBLE = STATUS.index("Timeout"), STATUS.index("Exact solution"), STATUS.index("Infeasible")
OMPL_NAME = {"greedy": "Greedy", "astar": "Astar", "rrt": "RRT", "birrt": "RRTConnect"}
PROPERTIES = (("graph states", "INTEGER", "vertices"), ("solved", "BOOLEAN", "solved"),
              ("status", "ENUM", "status"), ("time", "REAL", "t_p"), ("collision time", "REAL", "t_c"),
              ("simplification time", "REAL", "t_smooth"), ("solution length", "REAL", "length"),
              ("solution smoothness", "REAL", "smoothness"), ("solution clearance", "REAL", "clearance"),
              ("approximate solution", "BOOLEAN", "approximate"))


def planner_name(planner: str, step: str) -> str:
    return f"geometric_{OMPL_NAME.get(planner, planner)}_{step}"


def path_clearance(pm, robot, smoothed_q) -> float:
    """Smallest clearance (m) along a smoothed path: sphere surface to the nearest occupied voxel."""
    Q = np.atleast_2d(np.asarray(smoothed_q, float))
    from maintplan_cli.robots.collision import CollisionChecker  # (the exact distances, point robot too)

    return float(np.min(CollisionChecker(pm, robot).clearance(Q)))


def run_record(metrics: dict, clearance: float | None) -> dict:
    """One solved run's log values from plan_path's metrics."""
    return {"vertices": int(metrics.get("vertices", 0)), "solved": 1, "status": EXACT,
            "t_p": float(metrics.get("t_p", 0.0)), "t_c": float(metrics.get("t_c", 0.0)),
            "t_smooth": float(metrics.get("t_smooth", 0.0)), "length": float(metrics["length"]),
            "smoothness": float(metrics["smoothness"]), "clearance": clearance, "approximate": 0}


def failed_record(exc: NoSolution, t_p: float) -> dict:
    """A run that found no path: Timeout when the time limit stopped it, else Infeasible."""
    status = TIMEOUT if "time limit" in str(exc) else INFEASIBLE
    return {"vertices": None, "solved": 0, "status": status, "t_p": float(t_p), "t_c": None, "t_smooth": None,
            "length": None, "smoothness": None, "clearance": None, "approximate": 0}


def _value(v) -> str:
    if v is None:
        return ""  # the script stores an empty value as NULL
    if isinstance(v, float):
        return repr(v) if np.isfinite(v) else "nan"
    return str(v)


def ompl_log(experiment: str, planners: Sequence[tuple[str, Sequence[dict]]], *, time_limit: float | None,
             seed: int = 0, setup: str = "", total_time: float = 0.0, version: str | None = None) -> str:
    """The log text of one experiment: ``planners`` is [(name, [run record, ...]), ...]."""
    from maintplan_cli import __version__

    counts = {len(runs) for _, runs in planners}
    lines = [f"maintplan version {version or __version__}", f"Experiment {experiment}",
             f"Running on {platform.node() or 'localhost'}", "Starting at " + time.strftime("%Y-%m-%d %H:%M:%S"),
             "<<<|", *(setup.strip().splitlines() or ["maintplan pathplan"]), "|>>>",
             "<<<|", f"{platform.machine()} {platform.processor()}".strip(), "|>>>",
             f"{seed} is the random seed",
             f"{time_limit if time_limit is not None else 0} seconds per run", "0 MB per run"]
    if len(counts) == 1:
        lines.append(f"{counts.pop()} runs per planner")
    lines += [f"{total_time!r} seconds spent to collect the data", "1 enum types", "|".join(("status",) + STATUS),
              f"{len(planners)} planners"]
    for name, runs in planners:
        lines += [name, "0 common properties", f"{len(PROPERTIES)} properties for each run"]
        lines += [f"{label} {kind}" for label, kind, _ in PROPERTIES]
        lines.append(f"{len(runs)} runs")
        for r in runs:
            lines.append("".join(f"{_value(r.get(key))}; " for _, _, key in PROPERTIES))
        lines.append(".")
    return "\n".join(lines) + "\n"
