"""Compile (or load) the planning kernels for a robot and planner ahead of a pathplan run.

``maintplan run`` starts this in a second process when the kernels are not in numba's disk
cache yet (a fresh install): it compiles on the otherwise idle core while the stages before
pathplan run, and pathplan then loads the machine code from the cache. It plans on a small
empty map with the same robot model and planner, so the kernels get the signatures the real
run uses; it writes nothing but the cache and its outcome never matters to the run.

    python -m maintplan_cli.pathplan.warm --robot ur5 --planner birrt --space cartesian
"""

from __future__ import annotations

import argparse

import numpy as np


def warm(robot_spec: str = "sphere:0.03", planner: str = "birrt", space: str = "cartesian") -> bool:
    """Plan one small query and one straight line; True when both ran (the kernels are loaded)."""
    from maintplan_cli.pathplan.planner import PlanOptions, plan_line, plan_path
    from maintplan_cli.pathplan.robots import load_robot
    from maintplan_cli.pathplan.world import build_map

    robot = load_robot(robot_spec)
    rng = np.random.default_rng(0)
    if robot.is_point:
        a, b = np.array([-0.3, 0.0, 0.0]), np.array([0.3, 0.05, 0.0])
        pts = np.stack((a, b))
    else:  # two nearby configurations; the map spans the TCP positions the arm reaches
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        q0 = robot.home() + 0.3 * rng.uniform(-1, 1, robot.dof) * np.minimum(hi - lo, np.pi) / np.pi
        q0 = np.clip(q0, lo, hi)
        qa, qb = q0, np.clip(q0 + 0.2, lo, hi)
        pts = robot.fk(np.stack((qa, qb)))[:, :3, 3]
        a, b = (qa, qb) if space == "joint" else (pts[0], pts[1])
    reach = robot.fk(rng.uniform(robot.limits[:, 0], robot.limits[:, 1], (256, robot.dof)))[:, :3, 3] \
        if not robot.is_point else pts
    lo_w = np.minimum(reach.min(axis=0), pts.min(axis=0)) - 0.3
    hi_w = np.maximum(reach.max(axis=0), pts.max(axis=0)) + 0.3
    res = 0.05
    shape = np.maximum(np.ceil((hi_w - lo_w) / res).astype(int), 8)
    occ = np.zeros(shape, bool)
    occ[0, 0, 0] = True  # one occupied voxel: a distance field like a real map's
    pm = build_map(occ, lo_w, res)
    opts = PlanOptions(planner=planner, space=space, time_limit=2.0)
    plan_path(pm, robot, a, b, opts, rng)
    plan_line(pm, robot, pts[0], pts[1], opts)
    return True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m maintplan_cli.pathplan.warm", description=__doc__.split("\n")[0])
    ap.add_argument("--robot", default="sphere:0.03")
    ap.add_argument("--planner", default="birrt")
    ap.add_argument("--space", default="cartesian")
    a = ap.parse_args(argv)
    try:
        warm(a.robot, a.planner, a.space)
    except Exception as exc:  # best effort: the real run compiles whatever is missing
        print(f"warm-up incomplete: {exc}")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
