"""A problem set in one call: many problems, each with its own scene, one paths artifact.

A *problem* is a MoveIt planning scene + motion-plan request pair (:mod:`.moveit`), as
MotionBenchMaker writes them: ``sceneNNNN.yaml`` beside ``requestNNNN.yaml``. ``--problems`` names a
request file (its scene beside it), or a folder searched recursively for such pairs. Each problem
is planned in joint space with RRT-Connect (:mod:`.connect`) against its scene's obstacles as
they are (exact primitives; no voxels), and gives one entry of the artifact: the path, or
``success: false`` with the reason (a start in collision, a missing joint, no path in the time
limit). The robot is loaded once; only the obstacles change between problems.

Robots: ``mbm:panda`` (the problems' own Panda: ``panda_spherized.urdf`` spheres, ``panda.srdf``,
fetched with :mod:`.mbm`), or a URDF: a spherized one (sphere collision elements) gives its spheres
as the bodies, with ``--srdf`` disabling pairs; any other URDF or built-in arm its own bodies.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from maintplan_cli.errors import InputError, NoSolution, UsageError


@dataclass
class Problem:
    name: str
    scene: Path
    request: Path


@dataclass
class ProblemSetRequest:
    problems: Path
    output: Path
    robot: str = "mbm:panda"
    srdf: Optional[Path] = None
    time_limit: float = 5.0
    range: float = 1.0
    clearance: float = 0.0
    smooth: bool = True
    seed: int = 0
    limit: Optional[int] = None
    map: Optional[Path] = None
    fmt: Optional[str] = None
    names: list[str] = field(default_factory=list)


def find_problems(path: str | Path) -> list[Problem]:
    """Scene + request pairs under ``path`` (a request file, or a folder searched recursively), sorted."""
    p = Path(path)
    if not p.exists():
        raise InputError(f"--problems {p}: no such file or folder")
    reqs = [p] if p.is_file() else sorted(p.rglob("request*.yaml"))
    out = []
    for rq in reqs:
        sc = rq.with_name(rq.name.replace("request", "scene", 1))
        if not sc.exists():
            raise InputError(f"{rq}: its planning scene {sc.name} is not beside it (problems are sceneNNNN.yaml + "
                             f"requestNNNN.yaml pairs)")
        rel = rq.relative_to(p) if p.is_dir() else Path(rq.name)
        name = str(rel.with_suffix("")).replace("request", "", 1) if p.is_dir() else rq.stem
        out.append(Problem(name=name.strip("/") or rq.stem, scene=sc, request=rq))
    if not out:
        raise InputError(f"--problems {p}: no requestNNNN.yaml + sceneNNNN.yaml pairs found")
    return out


def load_problem_robot(spec: str, srdf: Path | None = None):
    """``mbm:panda`` | a spherized or ordinary URDF | a built-in arm (see the module docstring)."""
    s = str(spec)
    if s == "mbm:panda":
        from maintplan_cli.pathplan import mbm

        return mbm.panda(mbm.fetch(), bound_meshes=False)
    if s.lower().endswith(".urdf"):
        from lxml import etree

        from maintplan_cli.robots.urdf import load_urdf

        try:
            spherized = etree.parse(s).getroot().find(".//collision/geometry/sphere") is not None
        except (OSError, etree.XMLSyntaxError):
            spherized = False  # (load_urdf names the problem)
        robot = load_urdf(s, geometry=not spherized)
        if spherized:
            from maintplan_cli.robots.spheres import sphere_model

            return sphere_model(robot, s, srdf)
        return robot
    from maintplan_cli.robots.load import load_robot

    robot = load_robot(s)
    if robot.is_point:
        raise InputError(f"--robot {s}: problem sets are joint-space problems for an arm")
    return robot


def plan_problems(problems: list[Problem], robot, *, seed: int, options=None, clearance: float = 0.0,
                  pmap=None, progress: Callable[[str], None] = lambda s: None) -> tuple[list[dict], dict]:
    """Plan every problem; returns (results, timing). A result: {problem, scene, request, success,
    reason | path fields}; timing: ``<name>.t_p`` / ``.t_smooth`` / ``.t_setup`` (reading the files,
    building the obstacles and the checker). ``pmap``: a voxel map (camera data) whose occupied
    voxels are obstacles in every problem, besides its scene's. ``seed`` (the request's, required)
    gives problem i the generator ``default_rng([seed, i])``."""
    from maintplan_cli.pathplan.connect import ConnectOptions, plan_connect
    from maintplan_cli.pathplan.moveit import read_motion_request, read_planning_scene
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    o = options or ConnectOptions()
    out, timing = [], {}
    for i, pb in enumerate(problems):
        progress(f"planning {pb.name}")
        t0 = time.perf_counter()
        item = {"problem": pb, "success": False}
        try:
            sc = read_planning_scene(pb.scene)
            rq = read_motion_request(pb.request)
            qs, qg = rq.vectors(robot.joint_names, str(pb.request))
            cc = ObstacleChecker(robot, Obstacles.from_scene(sc.obstacles, pb.scene.parent), pmap, margin=clearance)
            item.update(start=qs, goal=qg)
            timing[f"{pb.name}.t_setup"] = time.perf_counter() - t0
            # one generator per problem, from (seed, index): a problem's path does not depend on the others'
            res = plan_connect(cc, qs, qg, o, np.random.default_rng([seed, i]))
        except (InputError, NoSolution) as exc:
            item["reason"] = str(exc)
            timing.setdefault(f"{pb.name}.t_setup", time.perf_counter() - t0)
            out.append(item)
            continue
        item.update(success=True, result=res)
        timing[f"{pb.name}.t_p"] = res["t_p"]
        timing[f"{pb.name}.t_smooth"] = res["t_smooth"]
        out.append(item)
    return out, timing


def _r(a, nd: int = 9) -> list:
    return np.round(np.asarray(a, float), nd).tolist()


def run_problemset(req: ProblemSetRequest, progress: Callable[[str], None] = lambda s: None) -> dict:
    from maintplan_cli.artifacts.io import refs, write_artifact
    from maintplan_cli.artifacts.paths import Paths
    from maintplan_cli.pathplan.connect import ConnectOptions
    from maintplan_cli.pathplan.metrics import path_metrics

    if not req.time_limit > 0:  # (math.inf: no limit; the command line checks with maintplan_cli.timelimit)
        raise UsageError(f"--time-limit {req.time_limit}: give a positive time in s")
    if req.range <= 0:
        raise UsageError(f"--range {req.range}: give a positive joint-space step in rad")
    if req.clearance < 0:
        raise UsageError(f"--clearance {req.clearance}: give a margin >= 0 m")
    t_all = time.perf_counter()
    probs = find_problems(req.problems)
    if req.names:
        keep = [p for p in probs if any(n in p.name for n in req.names)]
        if not keep:
            raise InputError(f"--only {','.join(req.names)}: matches none of the {len(probs)} problems")
        probs = keep
    if req.limit is not None:
        probs = probs[:req.limit]
    t0 = time.perf_counter()
    robot = load_problem_robot(req.robot, req.srdf)
    t_robot = time.perf_counter() - t0
    pm = None
    if req.map is not None:
        from maintplan_cli.pathplan.world import load_map

        pm = load_map(req.map)
    opts = ConnectOptions(range=req.range, time_limit=req.time_limit, smooth=req.smooth)
    results, timing = plan_problems(probs, robot, options=opts, seed=req.seed, clearance=req.clearance, pmap=pm,
                                    progress=progress)
    out_dir = Path(req.output).resolve().parent
    paths = []
    for it in results:
        pb = it["problem"]
        rel = Path(os.path.relpath(pb.scene.resolve(), out_dir)).as_posix()
        base = {"name": pb.name, "kind": "problem", "planner": "rrt-connect", "step": f"range {req.range:g} rad",
                "space": "joint", "scene": rel}
        if not it["success"]:
            s, g = it.get("start"), it.get("goal")
            paths.append({**base, "start": _r(s) if s is not None else [], "goal": _r(g) if g is not None else [],
                          "raw": [], "smoothed": [], "reason": it["reason"],
                          "metrics": {"length": None, "deviation": None, "smoothness": None, "vertices": 0,
                                      "success": False}})
            continue
        res = it["result"]
        raw_tcp, sm_tcp = robot.fk(res["raw"])[:, :3, 3], robot.fk(res["smoothed"])[:, :3, 3]
        m = path_metrics(sm_tcp, sm_tcp[0], sm_tcp[-1])
        paths.append({**base, "start": _r(it["start"]), "goal": _r(it["goal"]), "raw": _r(raw_tcp, 6),
                      "smoothed": _r(sm_tcp, 6), "raw_joints": _r(res["raw"]), "smoothed_joints": _r(res["smoothed"]),
                      "metrics": {"length": m["length"], "deviation": m["deviation"], "smoothness": m["smoothness"],
                                  "vertices": res["vertices"], "success": True, "checks": res["checks"],
                                  "joint_length": round(res["length"], 9)}})
    solved = sum(p["metrics"]["success"] for p in paths)
    timing.update(t_robot=t_robot, t_total=time.perf_counter() - t_all)
    params = {"robot": req.robot, "srdf": str(req.srdf) if req.srdf else None, "planner": "rrt-connect",
              "range": req.range, "time_limit": req.time_limit, "clearance": req.clearance, "smooth": req.smooth,
              "seed": req.seed, "problems": len(paths), "limit": req.limit, "only": req.names,
              "map": str(req.map) if req.map is not None else None}
    files = [f for it in results for f in (it["problem"].scene, it["problem"].request)]
    roles = [r for _ in results for r in ("scene", "request")]
    if req.map is not None:
        files, roles = [req.map, *files], ["map", *roles]
    map_ref = refs(req.output, req.map)[0].path if req.map is not None else ""
    art = Paths(data={"robot": robot.name, "map": map_ref, "paths": paths}, inputs=refs(req.output, *files, roles=roles),
                params=params, timing=timing)
    write_artifact(req.output, art, fmt=req.fmt)
    tp = [timing[f"{p['name']}.t_p"] for p in paths if p["metrics"]["success"]]
    return {"output": str(req.output), "problems": len(paths), "solved": solved,
            "median_t_p_ms": round(float(np.median(tp)) * 1e3, 3) if tp else None,
            "wall_s": round(timing["t_total"], 3)}
