"""``plan_connect``: joint-space RRT-Connect against exact obstacles, with path simplification.

The driver of :mod:`kernels_connect`: seeded uniform samples from the one generator, chunks of
iterations (256 first, doubling to 4096) with the time limit checked between them, trees grown
when full. ``t_p`` is the search alone (the direct motion tried first included); simplification is
``t_smooth``. The ends are checked before the clock starts, each with its own reason.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import InputError, NoSolution


@dataclass
class ConnectOptions:
    range: float = 1.0  # rad of joint motion per tree step (Euclidean in joint space)
    time_limit: float = 5.0
    smooth: bool = True
    shortcuts: int = 64  # random shortcut tries after the greedy vertex reduction


def joint_length(Q) -> float:
    Q = np.asarray(Q, float)
    return float(np.linalg.norm(np.diff(Q, axis=0), axis=1).sum()) if len(Q) > 1 else 0.0


def check_end(cc, q, which: str) -> None:
    """InputError naming the end (start/goal) that is outside the joint limits or in collision."""
    lim = cc.robot.limits
    out = np.flatnonzero((q < lim[:, 0]) | (q > lim[:, 1]))
    if len(out):
        j = int(out[0])
        name = cc.robot.joint_names[j] if j < len(cc.robot.joint_names) else f"joint {j + 1}"
        raise InputError(f"--{which}: {name} = {q[j]:.6g} rad is outside its limits [{lim[j, 0]:.6g}, {lim[j, 1]:.6g}]")
    if not cc.check(q[None])[0]:
        c = float(cc.clearance(q[None])[0])
        what = f"{-c * 1e3:.1f} mm inside an obstacle" if c < 0 else f"closer than the margin ({c * 1e3:.1f} mm clear)"
        if c >= cc.Ob[3][0]:
            what = "in self-collision" if cc.Ob[3][1] == 0.0 else "in collision with the voxel map or itself"
        raise InputError(f"--{which} is in collision: a robot sphere is {what}")


def plan_connect(cc, qs, qg, options: ConnectOptions | None, rng: np.random.Generator) -> dict:
    """Plan from qs to qg with checker ``cc`` (:class:`~maintplan_cli.robots.obstacles.ObstacleChecker`).

    Returns {raw (k, dof), smoothed (k', dof), t_p, t_smooth, vertices, checks, length,
    raw_length}; raises InputError for a bad end, NoSolution when the time limit passes.
    ``rng`` (required) comes from the request's seed: the same seed gives the same path."""
    from maintplan_cli.pathplan.kernels_connect import connect_chunk, shortcut

    o = options or ConnectOptions()
    qs = np.ascontiguousarray(qs, float)
    qg = np.ascontiguousarray(qg, float)
    dof = cc.robot.dof
    if qs.shape != (dof,) or qg.shape != (dof,):
        raise InputError(f"start and goal need {dof} joint values, got {qs.size} and {qg.size}")
    check_end(cc, qs, "start")
    check_end(cc, qg, "goal")
    M, Ob, E = cc.M, cc.Ob, cc.E
    lo, hi = (np.ascontiguousarray(cc.robot.limits[:, k], float) for k in (0, 1))
    E.counters[0] = 0
    t0 = time.perf_counter()
    if cc.check_motion(np.stack((qs, qg))):
        Q = np.stack((qs, qg))
        verts, status = 2, 1
    else:
        cap = 1024
        XA, XB = np.empty((cap, dof)), np.empty((cap, dof))
        PA, PB = np.empty(cap, np.int64), np.empty(cap, np.int64)
        XA[0], XB[0], PA[0], PB[0] = qs, qg, -1, -1
        cnt = np.array([1, 1, 0, 0], np.int64)
        PX = np.empty((2 * cap, dof))
        chunk = 256
        while True:
            U = rng.random((chunk, dof))
            n_sig = len(connect_chunk.overloads)
            status = connect_chunk(XA, PA, XB, PB, cnt, U, lo, hi, float(o.range), M, Ob, E, cc.spacing, PX)
            if len(connect_chunk.overloads) != n_sig:
                t0 = time.perf_counter()  # this call compiled the kernel: the clock is for planning
            if status == 1:
                break
            if status == 2:
                XA, XB = np.concatenate((XA, np.empty_like(XA))), np.concatenate((XB, np.empty_like(XB)))
                PA, PB = np.concatenate((PA, np.empty_like(PA))), np.concatenate((PB, np.empty_like(PB)))
                PX = np.empty((len(XA) + len(XB), dof))
                continue
            if time.perf_counter() - t0 > o.time_limit:
                break
            cnt[2] += chunk % 2  # (keep the alternation across chunks)
            chunk = min(chunk * 2, 4096)
        verts = int(cnt[0] + cnt[1])
        Q = PX[:int(cnt[3])].copy() if status == 1 else None
    t_p = time.perf_counter() - t0
    checks = int(E.counters[0])
    if Q is None:
        raise NoSolution(f"rrt-connect found no path within the time limit ({o.time_limit:g} s) after {verts} vertices")
    t1 = time.perf_counter()
    S = shortcut(np.ascontiguousarray(Q), M, Ob, E, cc.spacing, rng.random((o.shortcuts, 2))) if o.smooth and len(Q) > 2 else Q
    t_smooth = time.perf_counter() - t1
    return {"raw": Q, "smoothed": S, "t_p": t_p, "t_smooth": t_smooth, "vertices": verts, "checks": checks,
            "length": joint_length(S), "raw_length": joint_length(Q)}
