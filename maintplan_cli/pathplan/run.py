"""The pathplan stage between artifacts: read map, robot and queries, plan, write.

``run_pathplan(request)`` is what ``maintplan pathplan`` and the ``run`` pipeline
call. Timings go to the artifact's ``timing`` only (``<query>.t_p`` etc.), so the
same inputs and seed give a byte-identical artifact.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError, NoSolution, UsageError
from maintplan_cli.pathplan.request import PathplanRequest
from maintplan_cli.runner import SILENT, Log, StageResult
from maintplan_cli.timelimit import resolve

#: OMPL's planner names (and other common spellings) for ours, compared case-insensitively
PLANNER_ALIASES = {"rrtconnect": "birrt", "bi-rrt": "birrt", "birrt": "birrt", "rrt": "rrt", "astar": "astar",
                   "a*": "astar", "greedy": "greedy", "gbfs": "greedy"}
CHOICES = {"planner": ("greedy", "astar", "rrt", "birrt"), "space": ("cartesian", "joint"),
           "unknown": ("occupied", "free")}


def planner_of(name: str) -> str:
    """Our planner for a name or an OMPL alias (``RRTConnect`` -> ``birrt``); UsageError otherwise."""
    p = PLANNER_ALIASES.get(str(name).lower())
    if p is None:
        from maintplan_cli.errors import did_you_mean

        raise UsageError(f"--planner {name}: use one of {', '.join(CHOICES['planner'])} or OMPL's RRTConnect, RRT"
                         f"{did_you_mean(name, [*CHOICES['planner'], 'RRTConnect', 'RRT'])}")
    return p


def check_request(req: PathplanRequest) -> None:
    """Options that do not fit together, or choices that are none of theirs (UsageError, exit 2),
    checked before any file is read."""
    from maintplan_cli.errors import did_you_mean

    planner_of(req.planner)
    if req.space not in CHOICES["space"]:
        raise UsageError(f"--space {req.space}: use cartesian or joint{did_you_mean(req.space, CHOICES['space'])}")
    if req.step not in ("min", "max", "adaptive"):
        try:
            ok = float(req.step) > 0
        except ValueError:
            ok = False
        if not ok:
            raise UsageError(f"--step {req.step}: use min, max, adaptive or a positive step in m"
                             f"{did_you_mean(req.step, ('min', 'max', 'adaptive'))}")
    if req.unknown not in ("occupied", "free"):
        raise UsageError(f"--unknown {req.unknown}: use occupied or free")
    if (req.start is None) != (req.goal is None):
        raise UsageError("--start and --goal go together")
    if sum(x is not None for x in (req.start, req.queries, req.sequence)) > 1:
        raise UsageError("give one query source: --start/--goal, --queries or --sequence")
    if req.pairwise and req.png is not None:
        raise UsageError("--png draws planned paths; --pairwise writes a cost matrix (leave one out)")
    if req.pairwise and req.ompl_log is not None:
        raise UsageError("--ompl-log records planned paths; --pairwise writes a cost matrix (leave one out)")
    if req.pairwise and req.mpset is None and req.sequence is None:
        raise UsageError("--pairwise needs --mpset (or a --sequence whose inputs name it)")


def _r(a, nd: int = 6) -> list:
    return np.round(np.asarray(a, float), nd).tolist()


def _mpset_path(req: PathplanRequest, seq_art) -> Path:
    from maintplan_cli.artifacts.io import resolve_input

    if req.mpset is not None:
        return req.mpset
    for ref in seq_art.inputs:
        if ref.role == "mpset" or ref.path.endswith(("mpset.json", ".mp.json", "mpset.yaml")):
            return resolve_input(req.sequence, ref)
    raise InputError(f"{req.sequence}: its inputs name no MP set; pass --mpset")


def run_pathplan(req: PathplanRequest, log: Log = SILENT) -> StageResult:
    """Plan every query of the request and write the paths (or, ``pairwise``, a cost matrix)."""
    check_request(req)
    req = req.model_copy(update={"planner": planner_of(req.planner)})
    progress = log.info
    from maintplan_cli.artifacts.io import read_artifact, refs, write_artifact
    from maintplan_cli.pathplan import queries as qmod
    from maintplan_cli.pathplan.planner import PlanOptions, plan_line, plan_path
    from maintplan_cli.pathplan.trajectory import TRAJECTORY_RATE_HZ
    from maintplan_cli.pathplan.world import load_map, load_reference_problem
    from maintplan_cli.robots.load import load_robot

    if req.png is not None:  # checked before any planning: a bad --png must not cost the run
        png = Path(req.png)
        if png.suffix.lower() != ".png":
            raise UsageError(f"--png {png}: give a file name ending in .png")
        from maintplan_cli.artifacts.io import make_parent

        make_parent(png)
    scene = placement = base = None
    if req.scene is not None:
        from maintplan_cli.artifacts.scene import read_scene

        scene = read_scene(req.scene)
        placement = scene.data.assembly.pose if scene.data.assembly else None
        base = scene.data.base.matrix()
    ref_meta = None
    if Path(req.map).suffix in (".json", ".npy") and _is_reference(req.map):
        pm, ref_meta = load_reference_problem(Path(req.map).with_suffix(".json"))
    else:
        pm = load_map(req.map, unknown=req.unknown)
        if pm.note:
            progress(pm.note)
    spec = req.robot or (scene.data.robot if scene else None) or "sphere:0.03"
    robot = load_robot(spec, base=base)
    if not robot.is_point and (req.tool_length or req.part_radius):
        robot = robot.attach(length=req.tool_length or None, part_radius=req.part_radius or None)
    limit = resolve(req.time_limit, req.no_time_limit)
    opts = PlanOptions(planner=req.planner, step=req.step, space=req.space,
                       time_limit=math.inf if limit is None else limit,
                       goal_bias=req.goal_bias, smooth=req.smooth, seed=req.seed, clearance=req.clearance)
    rng = np.random.default_rng(req.seed)
    inputs = [req.map, req.scene, req.queries, req.sequence]
    roles = ["map", "scene", "queries", "sequence"]
    params = {"robot": spec, "planner": req.planner, "step": req.step, "space": req.space, "seed": req.seed,
              "time_limit": limit, "goal_bias": req.goal_bias, "unknown": req.unknown, "clearance": req.clearance,
              "tool_length": req.tool_length, "part_radius": req.part_radius, "smooth": req.smooth,
              "trajectory_rate_hz": TRAJECTORY_RATE_HZ}

    mp = None
    if req.sequence is not None:
        from maintplan_cli.artifacts.mpset import MPSet
        from maintplan_cli.artifacts.sequence import Sequence

        seq = read_artifact(req.sequence, Sequence)
        mp_path = _mpset_path(req, seq)
        mp = read_artifact(mp_path, MPSet)
        inputs.append(mp_path)
        roles.append("mpset")
        qs = qmod.from_sequence(seq, mp, placement)
    elif req.mpset is not None:
        from maintplan_cli.artifacts.mpset import MPSet

        mp = read_artifact(req.mpset, MPSet)
        inputs.append(req.mpset)
        roles.append("mpset")
        qs = []
    elif req.queries is not None:
        qs = qmod.from_file(req.queries)
    elif req.start is not None:
        qs = [qmod.Query("query", qmod.parse_vector(req.start, "--start"), qmod.parse_vector(req.goal, "--goal"))]
    elif scene is not None and scene.data.queries:
        qs = [qmod.Query(q.name, list(q.start), list(q.goal)) for q in scene.data.queries]
    elif ref_meta is not None:
        pr = ref_meta.get("problem")
        if pr and not robot.is_point:
            qs = [qmod.Query(ref_meta["name"], pr["q_start"], pr["q_goal"])]
        else:
            qs = [qmod.Query(ref_meta["name"], ref_meta["start"], ref_meta["goal"])]
    else:
        raise UsageError("no query: give --start/--goal, --queries, --sequence or a --scene with queries")

    from maintplan_cli.pathplan.planner import check_end_size

    for q in qs:  # every query end has a length this robot takes, before any progress line
        check_end_size(robot, q.start, "start")
        check_end_size(robot, q.goal, "goal")
    timing = {"t_pre": pm.t_pre}
    _compile_notice(req.planner, progress)
    from maintplan_cli.pathplan.load import load_planner

    timing["t_load"] = round(load_planner(req.planner), 4)  # (kernels loaded before the first query's clock)
    if req.pairwise:
        return _pairwise(req, pm, robot, mp, placement, seq if req.sequence else None, opts, rng, inputs, roles,
                         params, timing, progress)

    from maintplan_cli.artifacts.paths import Paths
    from maintplan_cli.pathplan.ompl_log import failed_record, path_clearance, planner_name, run_record
    from maintplan_cli.pathplan.planner import free_along
    from maintplan_cli.pathplan.trajectory import trajectory_for

    out_paths = []
    runs: dict[str, list[dict]] = {}  # --ompl-log: OMPL planner name -> its runs, one per query
    pre = {}  # primitive -> its pre-approach: approach poses touch the part, so legs end before them
    last_end = None  # where the previous primitive's motion ended (retreated until free)
    for k, q in enumerate(qs, 1):
        log.step(f"planning {q.name}", k, len(qs))
        d = None if q.direction is None else np.asarray(q.direction, float)
        if q.kind == "primitive":
            # pre-approach (on the open side +d) -> approach, then approach -> target -> retreat
            s0 = pre.get(q.primitive, np.asarray(q.start, float))
            end = free_along(robot, pm, q.goal, d, opts) if d is not None else np.asarray(q.goal, float)
            res = plan_line(pm, robot, q.start, end[:3], opts, name=q.name, contact=True)
            if np.linalg.norm(np.asarray(s0[:3]) - q.start) > 1e-9:
                res = _join(plan_line(pm, robot, s0, q.start, opts, name=q.name, contact=True), res, q)
            last_end = end
        else:
            start = np.asarray(q.start, float) if last_end is None else last_end
            goal = np.asarray(q.goal, float)
            if q.kind == "leg" and d is not None:
                goal = free_along(robot, pm, goal, d, opts)
                pre[q.primitive] = goal
            t_q = time.perf_counter()
            try:
                res = plan_path(pm, robot, start, goal, opts, rng)
            except NoSolution as e:
                if req.ompl_log is not None:  # a failed run is a benchmark result too
                    runs.setdefault(planner_name(req.planner, str(req.step)), []).append(
                        failed_record(e, time.perf_counter() - t_q))
                    _write_ompl_log(req, runs, inputs)
                raise
        m = res.metrics
        if req.ompl_log is not None:
            name = planner_name("line" if q.kind == "primitive" else req.planner, str(req.step))
            runs.setdefault(name, []).append(run_record(m, path_clearance(pm, robot, res.smoothed_q)))
        for k in ("t_p", "t_c", "t_smooth"):
            timing[f"{q.name}.{k}"] = float(m[k])
        item = {
            "name": q.name, "kind": q.kind, "primitive": q.primitive,
            "planner": "line" if q.kind == "primitive" else req.planner, "step": str(req.step), "space": req.space,
            "start": [float(v) for v in q.start], "goal": [float(v) for v in q.goal],
            "raw": _r(res.raw), "smoothed": _r(res.smoothed),
            "trajectory": trajectory_for(robot, res.smoothed_q),
            "metrics": {"length": m["length"], "deviation": m["deviation"], "smoothness": m["smoothness"],
                        "raw_length": m["raw_length"], "raw_deviation": m["raw_deviation"],
                        "raw_smoothness": m["raw_smoothness"],
                        "vertices": m["vertices"], "success": True, "checks": m["checks"]},
        }
        if not robot.is_point:
            item["raw_joints"], item["smoothed_joints"] = _r(res.raw_q, 9), _r(res.smoothed_q, 9)
        out_paths.append(item)
    map_ref = refs(req.output, req.map)[0].path
    art = Paths(data={"robot": robot.name, "map": map_ref, "paths": out_paths},
                inputs=refs(req.output, *inputs, roles=roles), params=params, timing=timing)
    write_artifact(req.output, art, fmt=req.fmt)
    summary = {"output": str(req.output), "paths": len(out_paths),
               "length": round(sum(p["metrics"]["length"] for p in out_paths), 6)}
    if req.png is not None:
        from maintplan_cli.pathplan.plot import write_paths_png

        write_paths_png(req.png, pm, out_paths, forbid=[Path(x) for x in inputs if x is not None])
        summary["png"] = str(req.png)
    if req.ompl_log is not None:
        _write_ompl_log(req, runs, inputs)
        summary["ompl_log"] = str(req.ompl_log)
    extra = "".join(f", {k} {summary[k]}" for k in ("png", "ompl_log") if k in summary)
    log.done("ok", f"{len(out_paths)} path{'s' * (len(out_paths) != 1)}, {summary['length']:.3f} m in all"
                   f"{extra} -> {req.output}")
    return StageResult(Path(req.output), art, summary)


def _write_ompl_log(req: PathplanRequest, runs: dict[str, list[dict]], inputs) -> None:
    from maintplan_cli.artifacts.io import atomic_write_bytes
    from maintplan_cli.pathplan.ompl_log import ompl_log

    setup = (f"maintplan pathplan {Path(req.map).name}: robot {req.robot or 'default'}, planner {req.planner}, "
             f"step {req.step}, space {req.space}")
    total = sum(r["t_p"] or 0.0 for rs in runs.values() for r in rs)
    text = ompl_log(Path(req.output).stem, list(runs.items()), time_limit=resolve(req.time_limit, req.no_time_limit),
                    seed=req.seed, setup=setup, total_time=total)
    atomic_write_bytes(req.ompl_log, text.encode(), forbid=[Path(x) for x in inputs if x is not None])


def _compile_notice(planner: str, progress) -> None:
    """Say so when this run compiles the planner's kernels (a fresh install: once per machine)."""
    from maintplan_cli.jit import uncached
    from maintplan_cli.pathplan import kernels_lattice, kernels_rrt
    from maintplan_cli.robots import kernels_robot

    main = {"greedy": kernels_lattice.lattice_search, "astar": kernels_lattice.lattice_search,
            "rrt": kernels_rrt.rrt_chunk, "birrt": kernels_rrt.birrt_chunk}.get(planner)
    if uncached(kernels_robot.valid_batch, *([main] if main is not None else [])):
        progress("first run on this machine: compiling the planning kernels (once, about a minute; cached afterwards)")


def _join(a, b, q):
    """Two straight contact motions a then b as one path (b starts where a ends)."""
    from maintplan_cli.pathplan.metrics import raw_and_smoothed
    from maintplan_cli.pathplan.planner import PlanResult

    raw, raw_q = np.concatenate((a.raw, b.raw[1:])), np.concatenate((a.raw_q, b.raw_q[1:]))
    m = raw_and_smoothed(raw, raw, raw[0], raw[-1])
    m.update({k: a.metrics[k] + b.metrics[k] for k in ("t_p", "t_c", "t_smooth", "vertices", "checks")})
    m.update(t_pre=a.metrics["t_pre"], success=True)
    return PlanResult(raw=raw, raw_q=raw_q, smoothed=raw, smoothed_q=raw_q, metrics=m)


def _is_reference(path) -> bool:
    import json

    p = Path(path).with_suffix(".json")
    try:
        doc = json.loads(p.read_text())
    except (OSError, ValueError, RecursionError):
        return False
    return isinstance(doc, dict) and "kind" not in doc and ("origin" in doc or "q_start" in doc)


def _pairwise(req, pm, robot, mp, placement, seq, opts, rng, inputs, roles, params, timing, progress) -> dict:
    """Plan between every pair of approach poses: costs[i][j] = smoothed path length (m)."""
    from maintplan_cli.artifacts.io import refs, write_artifact
    from maintplan_cli.artifacts.sequence import CostMatrix
    from maintplan_cli.pathplan.planner import plan_path
    from maintplan_cli.pathplan.queries import pairwise_ends

    start = seq.data.start if seq is not None else None
    ids, pts = pairwise_ends(mp, placement, start)
    n = len(ids)
    C = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            progress(f"planning {ids[i]} -> {ids[j]}")
            if np.linalg.norm(pts[i] - pts[j]) < 1e-9:
                cost = 0.0
            else:
                try:
                    cost = float(plan_path(pm, robot, pts[i], pts[j], opts, rng).metrics["length"])
                except NoSolution:
                    cost = None
            C[i][j] = C[j][i] = cost
    params = dict(params, pairwise=True)
    art = CostMatrix(data={"ids": ids, "costs": C, "unit": "m"}, inputs=refs(req.output, *inputs, roles=roles),
                     params=params, timing=timing)
    write_artifact(req.output, art, fmt=req.fmt)
    return StageResult(Path(req.output), art,
                       {"output": str(req.output), "ids": len(ids), "unreachable": sum(c is None for r in C for c in r)})
