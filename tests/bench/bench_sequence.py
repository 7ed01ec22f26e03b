"""`make bench` for the sequence stage (issue 6, paper §III.C, Fig. 6).

1. Proofs: ESC07, ESC11, ESC12, br17.10, br17.12 (target <= 1 s each) and ESC25 (<= 10 s),
   ``--solver auto``; optimal must be True and the cost the known value.
2. Anytime at ``--time-limit 1``: ESC25, ESC47, p43.1, ft53.1, ry48p.1, rbg048a, ESC78,
   kro124p.1 (SOP) and br17, ftv33, ftv35, p43, ry48p (ATSP): feasibility, gap to the known
   value, time; OR-Tools routing (with precedences) and elkai (LKH, ATSP only) beside it when
   installed (the ``bench`` extra).
3. Fig. 6: 100 random asymmetric U[1, 100] matrices for 4, 5, 6 (.. 12) primitives plus a
   start, open paths: median planning time per solver and mean (cost_NN - cost_opt) / cost_NN;
   and the same with robot-like costs (travel between poses at 0.25 m/s + tool changes).

Timings are medians over repeats; the machine may be shared, so they are noisy.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from tests.conftest import SHARED_DATA

TSP = SHARED_DATA / "tsplib"
# Known values from ../shared/data/tsplib/README.md. ESC78: the README lists 18320, but the
# literature's best known value is 18230, and this solver's feasible orders reach 18230 (the
# cost is recomputed from the raw file below), so 18320 looks like a transposed digit.
KNOWN = {"ESC07": 2125, "ESC11": 2075, "ESC12": 1675, "br17.10": 55, "br17.12": 55, "ESC25": 1681,
         "ESC47": 1288, "p43.1": 28140, "ft53.1": 7531, "ry48p.1": 15805, "rbg048a": 351, "ESC78": 18230,
         "kro124p.1": 39420, "br17": 39, "ftv33": 1286, "ftv35": 1473, "p43": 5620, "ry48p": 14422}
PROOFS = ["ESC07", "ESC11", "ESC12", "br17.10", "br17.12", "ESC25"]
ANYTIME_SOP = ["ESC25", "ESC47", "p43.1", "ft53.1", "ry48p.1", "rbg048a", "ESC78", "kro124p.1"]
ANYTIME_ATSP = ["br17", "ftv33", "ftv35", "p43", "ry48p"]


def _file(name: str) -> Path:
    return TSP / "atsp" / f"{name}.atsp" if name in ANYTIME_ATSP else TSP / "sop" / f"{name}.sop"


def _raw_matrix(path: Path) -> np.ndarray:
    """An independent reader (drops SOP's leading DIMENSION token) to recompute costs."""
    text = path.read_text()
    n = int(next(ln.split(":")[1] for ln in text.splitlines() if ln.strip().upper().startswith("DIMENSION")))
    toks = text.split("EDGE_WEIGHT_SECTION")[1].split("EOF")[0].split()
    if path.suffix == ".sop":
        toks = toks[1:]
    return np.array(toks[: n * n], dtype=float).reshape(n, n)


def _check(name: str, order: list[str]) -> float:
    """Recompute the objective of a TSPLIB order and check precedences, from the raw file."""
    w = _raw_matrix(_file(name))
    nodes = [int(x) - 1 for x in order]
    n = w.shape[0]
    assert sorted(nodes) == list(range(n)), name
    if _file(name).suffix == ".atsp":
        return float(sum(w[a, b] for a, b in zip(nodes, nodes[1:] + nodes[:1])))
    pos = {v: k for k, v in enumerate(nodes)}
    for i in range(n):
        for j in range(n):
            if i != j and w[i, j] == -1:
                assert pos[j] < pos[i], f"{name}: node {j + 1} must precede {i + 1}"
    return float(sum(w[a, b] for a, b in zip(nodes, nodes[1:])))


def _ours(name: str, time_limit: float, seed: int):
    from maintplan_cli.sequence.order import order_tsplib

    t = time.perf_counter()
    d = order_tsplib(_file(name), solver="auto", time_limit=time_limit, rng=np.random.default_rng(seed))
    took = time.perf_counter() - t
    cost = _check(name, d.order)
    assert abs(cost - d.cost) < 1e-6, (name, cost, d.cost)
    return d, took


def bench_proofs(repeats: int) -> list[dict]:
    rows = []
    print(f"\nproved optima, --solver auto (median of {repeats})")
    print(f"{'instance':10s} {'n':>4s} {'known':>7s} {'cost':>7s} {'optimal':>8s} {'time s':>7s} {'target':>7s}")
    for name in PROOFS:
        runs = [_ours(name, 10.0, s) for s in range(repeats)]
        d = runs[0][0]
        t = float(np.median([r[1] for r in runs]))
        ok = all(r[0].optimal and r[0].cost == KNOWN[name] for r in runs)
        target = 10.0 if name == "ESC25" else 1.0
        rows.append({"instance": name, "n": len(d.order), "known": KNOWN[name], "cost": d.cost, "optimal": ok,
                     "time_s": t, "target_s": target, "met": ok and t <= target})
        print(f"{name:10s} {len(d.order):4d} {KNOWN[name]:7d} {d.cost:7.0f} {str(ok):>8s} {t:7.3f} {target:7.1f}")
    return rows


def _peer_ortools(name: str, time_limit: float):
    try:
        from ortools.constraint_solver import pywrapcp, routing_enums_pb2
    except ImportError:
        return None
    from maintplan_cli.sequence.tsplib import read_tsplib

    p = read_tsplib(_file(name))
    n = p.n
    c = np.where(p.costs >= p.big, 10**9, p.costs).astype(np.int64)
    man = pywrapcp.RoutingIndexManager(n, 1, [0], [n - 1])
    routing = pywrapcp.RoutingModel(man)
    cb = routing.RegisterTransitCallback(lambda a, b: int(c[man.IndexToNode(a), man.IndexToNode(b)]))
    routing.SetArcCostEvaluatorOfAllVehicles(cb)
    one = routing.RegisterTransitCallback(lambda a, b: 1)
    routing.AddDimension(one, 0, n + 1, True, "rank")
    rank = routing.GetDimensionOrDie("rank")
    solver = routing.solver()
    for i, j in zip(*np.nonzero(p.before)):
        if i != 0 and j != n - 1:
            solver.Add(rank.CumulVar(man.NodeToIndex(int(i))) < rank.CumulVar(man.NodeToIndex(int(j))))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    params.time_limit.FromMilliseconds(int(1000 * time_limit))
    sop = bool(p.before[1:-1, 1:-1].any())
    if sop:
        from maintplan_cli.sequence.local_search import solve_sequence_nn

        nn, _ = solve_sequence_nn(p)  # (before the clock: its first call loads compiled code)
    t = time.perf_counter()
    start = "own"
    if sop:
        # with precedences none of OR-Tools' first-solution heuristics finds a feasible order
        # (ROUTING_FAIL in 0.01-1 s with PATH_CHEAPEST_ARC, the insertions, SAVINGS, AUTOMATIC):
        # its guided local search starts from the nearest-neighbour order instead
        routing.CloseModelWithParameters(params)
        init = routing.ReadAssignmentFromRoutes([[int(k) for k in nn[1:-1]]], True)
        sol = routing.SolveFromAssignmentWithParameters(init, params) if init is not None else None
        start = "nn"
    else:
        sol = routing.SolveWithParameters(params)
    took = time.perf_counter() - t
    if sol is None:
        return {"feasible": False, "time_s": took, "start": start}
    idx, path = routing.Start(0), []
    while not routing.IsEnd(idx):
        path.append(man.IndexToNode(idx))
        idx = sol.Value(routing.NextVar(idx))
    path.append(man.IndexToNode(idx))
    ok = p.is_feasible(np.array(path))
    return {"feasible": bool(ok), "cost": p.path_cost(path) if ok else None, "time_s": took, "start": start}


def _peer_elkai(name: str):
    if _file(name).suffix != ".atsp":
        return None
    try:
        import elkai
    except ImportError:
        return None
    w = _raw_matrix(_file(name))
    np.fill_diagonal(w, 0)
    t = time.perf_counter()
    tour = elkai.DistanceMatrix(w.astype(int).tolist()).solve_tsp(runs=1)
    took = time.perf_counter() - t
    tour = tour[:-1] if tour[0] == tour[-1] else tour
    cost = float(sum(w[a, b] for a, b in zip(tour, tour[1:] + tour[:1])))
    return {"feasible": True, "cost": cost, "time_s": took}


def bench_anytime(seeds: int, peers: bool) -> dict:
    print(f"\n--time-limit 1, --solver auto ({seeds} seeds; gap to the known value; peers in the same run)")
    print(f"{'instance':10s} {'known':>7s} {'best':>7s} {'gap mean%':>9s} {'gap max%':>8s} {'time s':>7s} "
          f"{'proved':>6s} | {'OR-Tools gap% (t)':>18s} | {'elkai/LKH gap% (t)':>18s}")
    rows = []
    for name in ANYTIME_SOP + ANYTIME_ATSP:
        runs = [_ours(name, 1.0, s) for s in range(seeds)]
        gaps = [100 * (r[0].cost - KNOWN[name]) / KNOWN[name] for r in runs]
        t = float(np.median([r[1] for r in runs]))
        row = {"instance": name, "known": KNOWN[name], "best": min(r[0].cost for r in runs),
               "gap_mean": float(np.mean(gaps)), "gap_max": float(np.max(gaps)), "time_s": t,
               "time_max_s": float(max(r[1] for r in runs)), "proved": sum(r[0].optimal for r in runs),
               "feasible": True}
        cols = []
        for key, fn, arg in (("ortools", _peer_ortools, (name, 1.0)), ("elkai", _peer_elkai, (name,))):
            res = fn(*arg) if peers else None
            row[key] = res
            if res is None:
                cols.append("n/a")
            elif not res["feasible"]:
                cols.append(f"infeasible ({res['time_s']:.2f})")
            else:
                cols.append(f"{100 * (res['cost'] - KNOWN[name]) / KNOWN[name]:6.2f} ({res['time_s']:.2f})")
        rows.append(row)
        print(f"{name:10s} {KNOWN[name]:7d} {row['best']:7.0f} {row['gap_mean']:9.2f} {row['gap_max']:8.2f} "
              f"{t:7.2f} {row['proved']:4d}/{seeds} | {cols[0]:>18s} | {cols[1]:>18s}")
    sop = [r for r in rows if r["instance"] in ANYTIME_SOP]
    summary = {"sop_gap_mean": float(np.mean([r["gap_mean"] for r in sop])),
               "sop_gap_worst": float(max(r["gap_max"] for r in sop)),
               "atsp_gap_worst": float(max(r["gap_max"] for r in rows if r["instance"] in ANYTIME_ATSP)),
               "time_max_s": float(max(r["time_max_s"] for r in rows))}
    if peers:
        print("(OR-Tools: guided local search, 1 s; on the SOP instances it starts from the nearest-neighbour "
              "order, as its own first-solution heuristics find no order that keeps the precedences)")
    print(f"SOP mean gap {summary['sop_gap_mean']:.2f} % (target <= 1), worst {summary['sop_gap_worst']:.2f} % "
          f"(<= 3); ATSP worst {summary['atsp_gap_worst']:.2f} % (<= 1); slowest run {summary['time_max_s']:.2f} s")
    return {"rows": rows, "summary": summary}


def _robot_like(rng, m):
    """Primitives at random poses in a 0.4 m cube, three tools; costs as the sequence stage builds them."""
    from maintplan_cli.sequence.costs import DEFAULT_SPEED

    pts = rng.uniform(-0.2, 0.2, size=(m + 1, 3))
    tools = rng.integers(0, 3, size=m + 1)
    travel = np.linalg.norm(pts[:, None] - pts[None], axis=2) / DEFAULT_SPEED
    change = np.array([[0.0, 4.0, 8.0], [4.0, 0.0, 8.0], [8.0, 8.0, 0.0]])  # two grippers, a screwdriver
    c = travel + change[tools[:, None], tools[None, :]]
    c[:, 0] = 0.0
    return c


def bench_fig6(instances: int, sizes: list[int]) -> dict:
    from maintplan_cli.sequence.astar import solve_sequence_astar
    from maintplan_cli.sequence.dp import solve_sequence_dp
    from maintplan_cli.sequence.local_search import solve_sequence_nn
    from maintplan_cli.sequence.problem import open_path_problem

    solvers = {"nn": lambda p: solve_sequence_nn(p)[1],
               "dijkstra": lambda p: solve_sequence_astar(p, heuristic="zero").cost,
               "astar-nn": lambda p: solve_sequence_astar(p, heuristic="nn").cost,
               "astar-mst": lambda p: solve_sequence_astar(p, heuristic="mst").cost,
               "dp": lambda p: solve_sequence_dp(p, incumbent=solve_sequence_nn(p)[0]).cost}
    out = {}
    for label, make in (("random U[1,100]", lambda rng, m: rng.integers(1, 101, size=(m + 1, m + 1)).astype(float)),
                        ("robot-like", _robot_like)):
        print(f"\nFig. 6, {label}: {instances} instances per size, open path from the start; "
              "median planning time (ms) and mean (cost_NN - cost_opt) / cost_NN")
        print(f"{'prims':>5s} " + " ".join(f"{s:>10s}" for s in solvers) + f" {'NN gap %':>9s} {'expanded mst':>12s}")
        rng = np.random.default_rng(6)
        res = []
        for m in sizes:
            times = {s: [] for s in solvers}
            gains, exp = [], []
            for _ in range(instances):
                p = open_path_problem(make(rng, m), np.zeros((m + 1, m + 1), bool), ["start"] + [str(k) for k in range(m)])
                costs = {}
                for s, fn in solvers.items():
                    t = time.perf_counter()
                    costs[s] = fn(p)
                    times[s].append(time.perf_counter() - t)
                opt = costs["dp"]
                assert all(abs(costs[s] - opt) < 1e-6 for s in ("dijkstra", "astar-nn", "astar-mst"))
                gains.append((costs["nn"] - opt) / costs["nn"])
                exp.append(solve_sequence_astar(p, heuristic="mst").expanded)
            row = {"primitives": m, "time_ms": {s: 1e3 * float(np.median(v)) for s, v in times.items()},
                   "nn_gap": float(np.mean(gains)), "expanded_mst": float(np.median(exp))}
            res.append(row)
            print(f"{m:5d} " + " ".join(f"{row['time_ms'][s]:10.3f}" for s in solvers)
                  + f" {100 * row['nn_gap']:9.1f} {row['expanded_mst']:12.0f}")
        out[label] = res
    return out


def _warm_up() -> None:
    """Load (or compile, on a fresh checkout) every kernel and scipy before anything is timed."""
    from maintplan_cli.sequence.solve import warm_up

    seconds = sum(warm_up(s) for s in ("auto", "ls", "dijkstra", "astar-nn", "astar-mst"))
    print(f"kernels loaded in {seconds:.2f} s (not part of any timing below)")


def run(quick: bool = False) -> dict:
    if not TSP.is_dir():
        print(f"skipped: {TSP} not found")
        return {"skipped": True}
    _warm_up()
    result = {"proofs": bench_proofs(1 if quick else 3),
              "anytime": bench_anytime(1 if quick else 3, peers=not quick),
              "fig6": bench_fig6(20 if quick else 100, [4, 5, 6] if quick else [4, 5, 6, 8, 10, 12])}
    out = Path("bench_out")
    out.mkdir(exist_ok=True)
    (out / "sequence.json").write_text(json.dumps(result, indent=2, default=str) + "\n")
    print("\nsaved bench_out/sequence.json")
    return result


if __name__ == "__main__":
    run()
