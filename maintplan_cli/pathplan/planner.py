"""``plan_path``: one query, any planner, any robot, with the paper's metrics.

The stage entry point. Planning states and spaces:

- point robot (``sphere:R``): the state is the centre, ``cartesian`` only;
- arm, ``cartesian``: the state is the TCP position; each new node gets an IK
  solution warm-started from its parent and the whole arm is checked;
- arm, ``joint``: the state is the joint vector; distances are weighted by the joints'
  lever arms so the range, like the ASD stepsize, is metres of robot motion.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.errors import InputError, NoSolution, UsageError
from maintplan_cli.robots.pack import CARTESIAN, JOINT, POINT, env_tuple, robot_model

PLANNERS = ("greedy", "astar", "rrt", "birrt")


@dataclass
class PlanOptions:
    planner: str = "birrt"
    step: str | float = "adaptive"
    space: str = "cartesian"
    time_limit: float = 1.0
    goal_bias: float = 0.05
    max_expansions: int = 5_000_000
    clearance: float = 0.0  # --clearance: a body is free iff its exact distance to occupied voxels exceeds it (m)
    self_collision: bool = True
    smooth: bool = True
    orientation: bool = False  # hold the start TCP orientation in Cartesian arm planning
    seed: int = 0  # the request's --seed: IK restarts, and the planners' generator when none is passed


@dataclass
class PlanResult:
    raw: np.ndarray  # (k, 3) TCP positions
    raw_q: np.ndarray  # (k, dof) configurations (the positions for a point robot)
    smoothed: np.ndarray
    smoothed_q: np.ndarray
    metrics: dict = field(default_factory=dict)


def _fmt(p) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in np.asarray(p, float)) + ")"


IK_SEEDS = 16  # other IK branches tried for a TCP goal whose first solution collides


def check_end_size(robot, value, which: str) -> None:
    """Raise InputError naming ``which`` unless ``value`` has a length this robot takes as a query end.

    A sphere takes x,y,z; an arm x,y,z, x,y,z + quaternion, or one value per joint. Cheap, so a
    run checks every query's ends with it before it plans (or reports progress on) the first.
    """
    n = np.asarray(value, dtype=float).reshape(-1).size
    if robot.is_point:
        if n != 3:
            raise InputError(f"--{which}: a sphere robot needs x,y,z (m), got {n} numbers")
    elif n not in (3, 7, robot.dof):
        raise InputError(f"--{which}: give x,y,z (+ quaternion x,y,z,w) or {robot.dof} joint values, got {n}")


def resolve_state(robot, pmap, value, which: str, *, q_hint=None, options: PlanOptions | None = None, checker=None,
                  branches: bool = False):
    """A query end (TCP position, or a joint vector for an arm) -> (tcp (3,), q (dof,)).

    Raises InputError naming ``which`` (start/goal) when it is outside the map, in
    collision (with its clearance) or out of IK reach. ``checker``: a CollisionChecker
    of this map and robot to reuse (callers testing many candidates). ``branches``: an arm's
    TCP end whose IK solution (warm-started from ``q_hint``) collides takes the collision-free
    solution nearest to it from IK_SEEDS seeded restarts instead (another IK branch).
    """
    v = np.asarray(value, dtype=float).reshape(-1)
    check_end_size(robot, v, which)
    T = None  # the TCP pose of a TCP end (a joint vector has none: no other IK branch to try)
    if robot.is_point:
        q = v
    elif v.size == robot.dof:
        q = v
    elif v.size in (3, 7):
        T = np.eye(4)
        T[:3, 3] = v[:3]
        if v.size == 7:
            from maintplan_cli.geometry.poses import pose_matrix

            T = pose_matrix(v[:3], v[3:])
        q0 = robot.home() if q_hint is None else q_hint
        try:
            q = robot.ik(T, q0, orientation=v.size == 7)
        except InputError as e:  # name the query end, as the other checks do
            raise InputError(f"--{which} {_fmt(v[:3])}: {e}") from None
    tcp = q[:3] if robot.is_point else robot.fk(q)[0, :3, 3]
    lo, hi = pmap.bounds
    if np.any(tcp < lo) or np.any(tcp >= hi):
        raise InputError(f"--{which} {_fmt(tcp)} lies outside the map {_fmt(lo)}..{_fmt(hi)}")
    from maintplan_cli.robots.collision import CollisionChecker

    cc = checker or CollisionChecker(pmap, robot, clearance=options.clearance if options else 0.0,
                                     self_collision=options.self_collision if options else True)
    free = cc.check(q[None])[0]
    if not free and branches and T is not None:
        alt = _free_branch(robot, T, cc, q, orientation=v.size == 7, seed=options.seed if options else 0)
        if alt is not None:  # (checked free by _free_branch)
            q, tcp, free = alt, robot.fk(alt)[0, :3, 3], True
    if not free:
        from maintplan_cli.pathplan.world import unknown_collision_hint

        hint = unknown_collision_hint(pmap, robot, q, clearance=options.clearance if options else 0.0,
                                      self_collision=options.self_collision if options else True)
        raise InputError(f"--{which} {_fmt(tcp)} is not collision-free: {cc.explain(q)} (move it, or use a smaller "
                         f"robot or --clearance){hint}")
    return tcp, q


def _free_branch(robot, T, cc, q_near, *, orientation: bool, seed: int):
    """The collision-free IK solution of pose T nearest to ``q_near`` (joint distance weighted
    by the joints' lever arms, so metres of robot motion) among restarts drawn from ``seed``
    (the request's: the same answer every run with it), or None. The nearest, not the first:
    a distant branch would make the arm's change of branch at the start a large sweep."""
    seeds = np.random.default_rng(seed).uniform(robot.limits[:, 0], robot.limits[:, 1], (IK_SEEDS, robot.dof))
    sols = []
    for s in seeds:
        try:
            sols.append(robot.ik(T, s, orientation=orientation))
        except InputError:
            continue
    if not sols:
        return None
    Q = np.stack(sols)
    Q = Q[cc.check(Q)]
    if not len(Q):
        return None
    return Q[int(np.argmin(np.abs(Q - q_near) @ robot.lever_arms()))]


def _reconfigure_start(robot, cc, qs, qg, xg, o: PlanOptions):
    """A Cartesian search warm-starts each node's IK from its parent, so it stays in the
    start's IK branch. When that branch collides (or has no solution) at the goal while the
    goal configuration, in another branch, is free, the arm first changes branch where it
    stands: the start TCP position in the goal's branch (IK warm-started from the goal), if
    that configuration and the joint motion to it are collision-free.

    ``cc``: the query's CollisionChecker. Returns (configuration to search from or None, the
    start's branch is blocked at the goal).
    """
    Ts = robot.fk(qs)[0]
    T = Ts.copy()
    T[:3, 3] = xg
    try:
        if cc.check(robot.ik(T, qs, orientation=o.orientation)[None])[0]:
            return None, False  # the start's branch reaches the goal free
    except InputError:
        pass
    try:
        q1 = robot.ik(Ts, qg, orientation=o.orientation)
    except InputError:
        return None, True
    if np.allclose(q1, qs, atol=1e-6) or not cc.check_motion(np.stack((qs, q1))):
        return None, True
    return q1, True


def plan_path(pmap, robot, start, goal, options: PlanOptions | None = None, rng: np.random.Generator | None = None
              ) -> PlanResult:
    """Plan one query; raises NoSolution (exit 3) with the closest distance reached.

    ``pmap`` is a :class:`~maintplan_cli.pathplan.world.PlanningMap` (its ``t_pre`` is
    reported, not counted in t_p); ``start``/``goal`` TCP positions or joint vectors.
    """
    from maintplan_cli.pathplan import lattice, rrt, smoothing
    from maintplan_cli.pathplan.metrics import raw_and_smoothed

    o = options or PlanOptions()
    rng = rng if rng is not None else np.random.default_rng(o.seed)
    if o.planner not in PLANNERS:
        raise UsageError(f"--planner {o.planner}: use one of {', '.join(PLANNERS)}")
    if o.space not in ("cartesian", "joint"):
        raise UsageError(f"--space {o.space}: use cartesian or joint")
    pm = pmap.with_step(o.step)
    mode = POINT if robot.is_point else (JOINT if o.space == "joint" else CARTESIAN)
    if mode == JOINT and o.planner in ("greedy", "astar"):
        raise UsageError("--planner greedy/astar search a Cartesian lattice: use --space cartesian or an RRT")
    from maintplan_cli.robots.collision import CollisionChecker

    cc = CollisionChecker(pm, robot, clearance=o.clearance, self_collision=o.self_collision)  # (one per query)
    xs, qs = resolve_state(robot, pm, start, "start", options=o, checker=cc)
    xg, qg = resolve_state(robot, pm, goal, "goal", q_hint=qs, options=o, checker=cc, branches=mode != POINT)

    def model(q):
        return robot_model(robot, mode, target=robot.fk(q)[0] if mode == CARTESIAN else None, orient=o.orientation,
                           self_collision=o.self_collision)

    M = model(qs)  # (set-up, kept outside t_p: a noticeable share of a short query)
    E = env_tuple(pm, o.clearance)
    if o.planner in ("greedy", "astar"):
        lattice.reserve(pm)  # (set-up too: the lattice index of this map)
    t0 = time.perf_counter()
    # (bi-RRT needs no change of branch first: its trees meet in joint space)
    q_from, blocked = qs, False
    if mode == CARTESIAN and o.planner != "birrt":
        q1, blocked = _reconfigure_start(robot, cc, qs, qg, xg, o)
        if q1 is not None:
            q_from = q1
            M = model(q1)
    if o.planner in ("greedy", "astar"):
        X, Q, stats = lattice.search(pm, M, E, xs, q_from, xg, qg, greedy=o.planner == "greedy",
                                     max_expansions=o.max_expansions, time_limit=o.time_limit)
    else:
        X, Q, stats = rrt.search(pm, M, E, mode, robot, xs, q_from, xg, qg, bidirectional=o.planner == "birrt",
                                 time_limit=o.time_limit, goal_bias=o.goal_bias, rng=rng)
    if len(X) and q_from is not qs:  # the change of branch where the arm stands comes first
        X, Q = np.vstack((X[:1], X)), np.vstack((qs[None], Q))
    t_p = time.perf_counter() - t0
    checks = int(E.counters[0])
    from maintplan_cli.robots.kernels_robot import checker_seconds

    t_c = checker_seconds(E)  # measured inside the checker, not estimated
    if len(X) == 0:
        why = stats.get("stop") or f"the time limit ({o.time_limit:g} s) was reached"
        hint = ("; in the start's IK branch the arm collides at the goal, Cartesian search keeps that branch, and no "
                "collision-free change of branch at the start was found (try --space joint or --planner birrt, whose "
                "trees meet in joint space)") if blocked and q_from is qs else ""
        raise NoSolution(f"{o.planner} ({o.step} step) found no path from {_fmt(xs)} to {_fmt(xg)}: {why}; "
                         f"closest distance reached {stats['closest']:.4f} m after {stats['vertices']} vertices "
                         f"and {t_p:.3f} s of search{hint}")
    P = Q if mode == POINT else X
    raw_tcp = np.asarray(P, float) if mode != JOINT else robot.fk(Q)[:, :3, 3]
    t1 = time.perf_counter()
    if o.smooth:
        SQ = smoothing.smooth(Q, M, E, pm.resolution, rng)
    else:
        SQ = smoothing.densify(Q, M, pm.resolution)
    t_smooth = time.perf_counter() - t1
    S_tcp = SQ[:, :3].copy() if mode == POINT else robot.fk(SQ)[:, :3, 3]
    m = raw_and_smoothed(raw_tcp, S_tcp, xs, xg)
    m.update(t_p=t_p, t_c=t_c, t_smooth=t_smooth, t_pre=pm.t_pre, vertices=int(stats["vertices"]), success=True,
             checks=checks)
    return PlanResult(raw=raw_tcp, raw_q=np.asarray(Q, float), smoothed=S_tcp, smoothed_q=SQ, metrics=m)


def free_along(robot, pmap, point, direction, options: PlanOptions | None = None, reach: float = 0.3):
    """The first point p + s d (s = 0, half a voxel, ...) where the robot is free: the
    pre-approach of a contact pose (the tool touches the part at its approach pose; a
    primitive moves its part along d, away from the assembly, so +d is the open side).
    Returns the point unchanged when it is free or nothing within ``reach`` is."""
    from maintplan_cli.errors import InputError

    p = np.asarray(point, float)[:3]
    d = np.asarray(direction, float)
    quat = []
    if not robot.is_point:  # arms: the tool axis (TCP z) along -d, into the part; the arm on the open side
        from maintplan_cli.artifacts.common import Pose
        from maintplan_cli.robots.robot import frame_with_x

        R = frame_with_x(-d)[:, [1, 2, 0]]  # columns y, z, x of a frame whose x is -d -> z along -d
        T = np.eye(4)
        T[:3, :3] = R
        quat = Pose.from_matrix(T).quaternion
    from maintplan_cli.robots.collision import CollisionChecker

    cc = CollisionChecker(pmap, robot, clearance=options.clearance if options else 0.0,
                          self_collision=options.self_collision if options else True)
    for s in np.arange(0.0, reach + 1e-12, 0.5 * pmap.resolution):
        cand = np.concatenate((p + s * d, quat))
        try:
            resolve_state(robot, pmap, cand, "start", options=options, checker=cc)
            return cand
        except InputError:
            continue
    return np.concatenate((p, quat))


def plan_line(pmap, robot, start, goal, options: PlanOptions | None = None, name: str = "line",
              contact: bool = False) -> PlanResult:
    """A primitive's own straight Cartesian motion: IK along the line (warm-started),
    every sample-to-sample motion checked at half-voxel spacing; no search.

    ``contact``: the tool touches the part along this motion (a primitive from its
    pre-approach through its approach pose), so only IK is checked, as in the dry run."""
    from maintplan_cli.pathplan.metrics import raw_and_smoothed
    from maintplan_cli.robots.collision import CollisionChecker

    o = options or PlanOptions()
    t0 = time.perf_counter()
    if contact:
        v = np.asarray(start, float)
        xs = v[:3]
        if robot.is_point:
            qs = xs.copy()
        elif v.size == 7:
            from maintplan_cli.geometry.poses import pose_matrix

            qs = robot.ik(pose_matrix(v[:3], v[3:]))
        else:
            qs = robot.ik(pose_at(robot, xs), orientation=False)
    else:
        xs, qs = resolve_state(robot, pmap, start, "start", options=o)
    xg = np.asarray(goal, float)[:3]
    k = max(int(np.ceil(np.linalg.norm(xg - xs) / (0.5 * pmap.resolution))), 1)
    X = xs + np.linspace(0, 1, k + 1)[:, None] * (xg - xs)
    if robot.is_point:
        Q = X.copy()
    else:
        from maintplan_cli.robots.kernels_ik import ik_batch

        T = np.tile(robot.fk(qs)[0], (len(X), 1, 1))
        T[:, :3, 3] = X
        Q, ok = ik_batch(T, qs, robot_model(robot, JOINT), 100, 1e-4, 0.05, False)
        if not ok.all():
            bad = X[int(np.argmin(ok))]
            raise NoSolution(f"{name}: no IK solution along the straight motion at {_fmt(bad)}")
    cc = CollisionChecker(pmap, robot, clearance=o.clearance, self_collision=o.self_collision)
    if not contact and not cc.check_motion(Q):
        free = cc.check(Q)
        bad = X[int(np.argmin(free))] if not free.all() else X[-1]
        raise NoSolution(f"{name}: the straight motion collides near {_fmt(bad)} (closest distance reached "
                         f"{np.linalg.norm(bad - xg):.4f} m)")
    m = raw_and_smoothed(X, X, xs, xg)
    m.update(t_p=time.perf_counter() - t0, t_c=0.0, t_smooth=0.0, t_pre=pmap.t_pre, vertices=len(X), success=True,
             checks=len(X))
    return PlanResult(raw=X, raw_q=Q, smoothed=X, smoothed_q=Q, metrics=m)


def pose_at(robot, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T
