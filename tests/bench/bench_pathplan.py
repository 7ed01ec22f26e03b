"""pathplan figures (issue 8): bi-RRT vs OMPL RRTConnect, A* s_Delta vs s_min, UR5 joint
space, and the paper-layout table (Tables II/III) with JSON and an OMPL benchmark log.

Peers run in the same process on the same validity rule, the exact one of
../shared/data/scenes/README.md (a body's distance to every occupied voxel's box exceeds its
radius), written for them without maintplan code (:func:`exact_checker`).
"""

from __future__ import annotations

import heapq
import json
import time
from pathlib import Path

import numpy as np

SCENES = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "scenes"
OUT = Path("bench_out")


def _ours(pm, robot, start, goal, planner, step, runs, **kw):
    from maintplan_cli.errors import NoSolution
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path

    ts, ok, res = [], 0, None
    for k in range(runs):
        try:
            res = plan_path(pm, robot, start, goal, PlanOptions(planner=planner, step=step,
                                                                self_collision=False, **kw), np.random.default_rng(k))
            ts.append(res.metrics["t_p"])
            ok += 1
        except NoSolution:
            pass
    return (float(np.median(ts)) if ts else float("nan")), ok, res


def exact_checker(pm, radius):
    """The README's exact rule as a peer would write it (no maintplan code): p is valid iff it lies
    in the map and its distance to every occupied voxel's box exceeds the radius. The distance
    field between voxel centres bounds that distance from both sides (e - |p - c| - √3/2 res,
    e + |p - c| - res/2); the states in between measure it exactly against the occupied voxels of
    the cube around p (numpy)."""
    lo, hi = pm.bounds
    o0, o1, o2 = (float(v) for v in pm.origin)
    n0, n1, n2 = (int(v) for v in pm.shape)
    res = float(pm.resolution)
    inv, r = 1.0 / res, float(radius)
    edt = (pm.clear.astype(np.float64) + 0.5 * res)
    item, occ = edt.item, pm.occupied
    sq3h, h = 0.8660254037844386 * res, 0.5 * res
    w = int(np.ceil(r * inv)) + 1
    origin = np.asarray(pm.origin, float)

    def valid(s):
        x, y, z = s[0], s[1], s[2]
        if x < o0 or y < o1 or z < o2:
            return False
        i, j, k = int((x - o0) * inv), int((y - o1) * inv), int((z - o2) * inv)
        if i >= n0 or j >= n1 or k >= n2:
            return False
        e = item(i, j, k)
        dx, dy, dz = x - (o0 + (i + 0.5) * res), y - (o1 + (j + 0.5) * res), z - (o2 + (k + 0.5) * res)
        dl = (dx * dx + dy * dy + dz * dz) ** 0.5
        if e - dl - sq3h - 1e-7 > r:
            return True
        if e + dl - h + 1e-7 <= r:
            return False
        sub = occ[max(i - w, 0):i + w + 1, max(j - w, 0):j + w + 1, max(k - w, 0):k + w + 1]
        idx = np.argwhere(sub)
        if not len(idx):
            return True
        blo = origin + (idx + [max(i - w, 0), max(j - w, 0), max(k - w, 0)]) * res
        p = np.array((x, y, z))
        c = np.clip(p, blo, blo + res)
        return bool(((c - p) ** 2).sum(axis=1).min() > r * r)

    return valid, lo, hi


def _ompl(pm, start, goal, radius, rng_range, runs):
    """OMPL RRTConnect, Python validity checker with the README's exact rule; motions by OMPL's
    discrete motion validator at its default resolution (1 % of the space's extent)."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    valid, lo, hi = exact_checker(pm, radius)

    space = ob.RealVectorStateSpace(3)
    b = ob.RealVectorBounds(3)
    for a in range(3):
        b.setLow(a, float(lo[a]))
        b.setHigh(a, float(hi[a]) - 1e-9)
    space.setBounds(b)
    ts, ok = [], 0
    for _ in range(runs):
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(valid)
        st, gl = space.allocState(), space.allocState()
        for a in range(3):
            st[a], gl[a] = float(start[a]), float(goal[a])
        ss.setStartAndGoalStates(st, gl)
        pl = og.RRTConnect(ss.getSpaceInformation())
        pl.setRange(rng_range)
        ss.setPlanner(pl)
        ss.setup()
        # a 1 s condition without a checking thread: solve(1.0) starts one (OMPL does for limits of
        # 1 s and more), which cost the peer 0.1-0.8 ms a query on these problems
        ptc = ob.timedPlannerTerminationCondition(1.0)
        t = time.perf_counter()
        solved = ss.solve(ptc)
        dt = time.perf_counter() - t
        if solved and ss.haveExactSolutionPath():
            ok += 1
            ts.append(dt)
    return (float(np.median(ts)) if ts else float("nan")), ok


def _heapq_astar(pm, start, goal, radius):
    """A plain heapq A* in Python, 26-connected, one voxel per step, voxel centres by the exact rule."""
    res, origin = pm.resolution, pm.origin
    valid = exact_checker(pm, radius)[0]
    o0, o1, o2 = (float(v) + 0.5 * res for v in origin)
    s = tuple(np.floor((np.asarray(start) - origin) / res).astype(int))
    g = tuple(np.floor((np.asarray(goal) - origin) / res).astype(int))
    nb = [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1) if (a, b, c) != (0, 0, 0)]
    cost = {d: float(np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)) for d in nb}
    shape = pm.shape

    def h(u):
        return ((u[0] - g[0]) ** 2 + (u[1] - g[1]) ** 2 + (u[2] - g[2]) ** 2) ** 0.5

    G, openh, closed, exp = {s: 0.0}, [(h(s), s)], set(), 0
    t = time.perf_counter()
    while openh:
        _, u = heapq.heappop(openh)
        if u in closed:
            continue
        if u == g:
            break
        closed.add(u)
        exp += 1
        for d in nb:
            v = (u[0] + d[0], u[1] + d[1], u[2] + d[2])
            if not (0 <= v[0] < shape[0] and 0 <= v[1] < shape[1] and 0 <= v[2] < shape[2]):
                continue
            if v in closed or not valid((o0 + v[0] * res, o1 + v[1] * res, o2 + v[2] * res)):
                continue
            gv = G[u] + cost[d]
            if gv < G.get(v, 1e300):
                G[v] = gv
                heapq.heappush(openh, (gv + h(v), v))
    return time.perf_counter() - t, exp


def run(quick: bool = False) -> dict:
    from maintplan_cli.pathplan.bench import format_table, ompl_log, run_benchmark, to_json
    from maintplan_cli.pathplan.world import load_reference_problem
    from maintplan_cli.robots.dh import robot_from_reference
    from maintplan_cli.robots.load import load_robot

    OUT.mkdir(exist_ok=True)
    figures = {}
    n_s = 10 if quick else 30
    robot = load_robot("sphere:0.03")
    rounds = 3 if quick else 5
    print(f"bi-RRT (s_D) vs OMPL RRTConnect, sphere:0.03, the exact validity rule (both): OMPL's best range (medians of {n_s}),"
          f" then {rounds} alternating rounds of {n_s} runs each; ratio = median of the rounds' ratios")
    print(f"{'problem':10}{'ours ms':>10}{'ok':>5}{'OMPL best ms':>14}{'range':>7}{'ok':>5}{'ratio':>8}  rounds")
    maps = {}
    for name in ("bin", "clutter"):
        pm, meta = load_reference_problem(SCENES / f"{name}_1cm.json")
        maps[name] = (pm, meta)
        _ours(pm, robot, meta["start"], meta["goal"], "birrt", "adaptive", 2)  # load the compiled kernels
        best = (float("nan"), 0, None)
        try:
            for rr in (0.02, 0.05, 0.1, 0.2):
                t, ok = _ompl(pm, meta["start"], meta["goal"], 0.03, rr, n_s)
                if ok == n_s and not (t >= best[0]):
                    best = (t, ok, rr)
        except ImportError:
            best = (float("nan"), 0, "ompl not installed (README: bin 0.15/0.06 ms, clutter 5.4/0.81 ms)")
        # ours and the peer alternate, a round each, so a slow phase of the host (common on this
        # machine: whole-run swings of 1.5x) falls on both rather than on one side's block
        mine, peer, ratios, oks, oks_peer = [], [], [], [], []
        for _ in range(rounds if best[1] else 1):
            t_o, k_o, _ = _ours(pm, robot, meta["start"], meta["goal"], "birrt", "adaptive", n_s)
            mine.append(t_o)
            oks.append(k_o)
            if best[1]:
                t_p, k_p = _ompl(pm, meta["start"], meta["goal"], 0.03, best[2], n_s)
                peer.append(t_p)
                oks_peer.append(k_p)
                ratios.append(t_o / t_p)
        ok_ours, ok_peer = min(oks), min(oks_peer, default=0)  # successes of the worst round
        t_ours = float(np.median(mine))
        t_peer = float(np.median(peer)) if peer else float("nan")
        ratio = float(np.median(ratios)) if ratios else float("nan")
        print(f"{name:10}{t_ours * 1e3:>10.3f}{ok_ours:>5}{t_peer * 1e3:>14.3f}{str(best[2]):>7}{ok_peer:>5}"
              f"{ratio:>8.2f}  {' '.join(f'{r:.2f}' for r in ratios)}")
        figures[f"birrt_vs_ompl/{name}"] = {"ours_ms": t_ours * 1e3, "ours_ok": ok_ours, "ompl_ms": t_peer * 1e3,
                                            "ompl_range": best[2], "ompl_ok": ok_peer, "ratio": ratio,
                                            "round_ratios": ratios, "runs_per_round": n_s}

    # the paper's scenario 2 (sample scene): voxelize + asd with their defaults
    import subprocess
    import sys

    scene = Path(__file__).resolve().parents[2] / "sample_assemblies" / "scenes" / "scenario2_occupied.yaml"
    exe = [sys.executable, "-m", "maintplan_cli"]
    vm, am = OUT / "scenario2.voxelmap.json", OUT / "scenario2.asdmap.json"
    subprocess.run([*exe, "voxelize", "--scene", str(scene), "-o", str(vm), "-q"], check=True)
    subprocess.run([*exe, "asd", str(vm), "-o", str(am), "-q"], check=True)
    from maintplan_cli.pathplan.world import load_map

    maps["scenario2"] = (load_map(am), {"start": [-0.45, 0.0, 0.5], "goal": [0.45, 0.0, 0.5]})

    # A* is deterministic: its runs differ only in timing noise, so s_min and s_Delta alternate
    # run by run (a slow phase of the host then slows both) and each time is a median of 15
    n_a = 5 if quick else 15
    print(f"\nA* s_D vs s_min (medians of {n_a}, alternating), and per-expansion cost vs a heapq A* in Python")
    print(f"{'problem':10}{'t min ms':>10}{'t sD ms':>10}{'t ratio':>9}{'len ratio':>10}{'us/exp sD':>10}{'heapq us/exp':>13}")
    for name, (pm, meta) in maps.items():
        tms, tas = [], []
        for _ in range(n_a):
            t, _, rm = _ours(pm, robot, meta["start"], meta["goal"], "astar", "min", 1)
            tms.append(t)
            t, _, ra = _ours(pm, robot, meta["start"], meta["goal"], "astar", "adaptive", 1)
            tas.append(t)
        tm, ta = float(np.median(tms)), float(np.median(tas))
        per = ta / max(ra.metrics["vertices"], 1) * 1e6
        th, eh = float("nan"), 1
        if name == "bin":
            th, eh = _heapq_astar(pm, meta["start"], meta["goal"], 0.03)
        hq = th / max(eh, 1) * 1e6
        lr = ra.metrics["raw_length"] / rm.metrics["raw_length"]
        print(f"{name:10}{tm * 1e3:>10.2f}{ta * 1e3:>10.2f}{ta / tm:>9.2f}{lr:>10.3f}{per:>10.2f}{hq:>13.2f}")
        figures[f"astar/{name}"] = {"t_min_ms": tm * 1e3, "t_adaptive_ms": ta * 1e3, "time_ratio": ta / tm,
                                    "length_ratio": lr, "us_per_expansion": per, "heapq_us_per_expansion": hq,
                                    "vertices_min": rm.metrics["vertices"], "vertices_adaptive": ra.metrics["vertices"],
                                    "runs": n_a}

    pm, meta = load_reference_problem(SCENES / "bin_1cm_ur5_problem.json")
    ur5 = robot_from_reference(meta)
    pr = meta["problem"]
    _ours(pm, ur5, pr["q_start"], pr["q_goal"], "birrt", "adaptive", 2, space="joint")
    tu, oku, ru = _ours(pm, ur5, pr["q_start"], pr["q_goal"], "birrt", "adaptive", n_s, space="joint")
    print(f"\nUR5 joint space, bin, bi-RRT s_D: median {tu * 1e3:.2f} ms, {oku}/{n_s} ok (target <= 3 ms; "
          f"OMPL with a compiled checker: 1.2 ms per README)")
    figures["ur5_joint_bin"] = {"median_ms": tu * 1e3, "ok": oku, "runs": n_s}
    # the same UR5 problem in Cartesian space (IK per lattice node; the start and goal lie in
    # different wrist branches, so the arm changes branch at the start first)
    line = []
    for planner in ("astar", "greedy"):
        tm_, ta_ = [], []
        for _ in range(3 if quick else 5):
            t, ok_m, rm_ = _ours(pm, ur5, pr["q_start"], pr["q_goal"], planner, "min", 1, time_limit=5.0)
            tm_.append(t)
            t, ok_a, ra_ = _ours(pm, ur5, pr["q_start"], pr["q_goal"], planner, "adaptive", 1, time_limit=5.0)
            ta_.append(t)
        tmu, tau = float(np.median(tm_)), float(np.median(ta_))
        line.append(f"{planner} s_min {tmu * 1e3:.1f} ms ({rm_.metrics['vertices']} exp), s_D {tau * 1e3:.1f} ms "
                    f"({ra_.metrics['vertices']} exp), ratio {tau / tmu:.2f}")
        figures[f"ur5_cartesian_bin/{planner}"] = {"t_min_ms": tmu * 1e3, "t_adaptive_ms": tau * 1e3,
                                                   "time_ratio": tau / tmu, "vertices_min": rm_.metrics["vertices"],
                                                   "vertices_adaptive": ra_.metrics["vertices"]}
    print("UR5 Cartesian space, bin (medians, alternating): " + "; ".join(line))

    for name, (pm, meta) in maps.items():
        res = run_benchmark(pm, robot, meta["start"], meta["goal"], runs_search=3 if quick else 5,
                            runs_sampling=10 if quick else 30, time_limit=1.0, self_collision=False)
        print("\n" + format_table(res, f"{name}: paper layout (Tables II/III)"))
        (OUT / f"pathplan_{name}.json").write_text(json.dumps(to_json(res), indent=1) + "\n")
        (OUT / f"pathplan_{name}.log").write_text(ompl_log(res, f"maintplan_{name}", 1.0))
        figures[f"table/{name}"] = to_json(res)
    return figures
