"""Compile every numba kernel once, in parallel processes, before the first real run.

A fresh install (or an edit to a kernel module, which starts a new cache directory, see
:mod:`maintplan_cli.jit`) compiles the kernels at their first call: about two minutes of
one core for all of them. Left to the test workers, each compiled the same planners again
(lattice search, RRT and RRT-Connect, the batch checks: 115-120 s of compilation in each of
two pytest-xdist workers on a cold cache). :func:`warm` instead runs small real workloads,
one kernel family per process, in two stages so that no family compiles what another is
compiling: first the shared robot kernels (FK/IK, batch and motion checks, smoothing) beside
the sequencing, fusion and DSL ones; then the three planner kernels, each in its own process,
which find their robot callees in the cache. On a warm cache every job only loads.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from maintplan_cli.pathplan.load import plan_tiny, tiny_map


def _robot() -> None:
    """FK, IK, the batch and motion checks and smoothing, for a point robot and an arm."""
    import numpy as np

    from maintplan_cli.pathplan import smoothing
    from maintplan_cli.robots.collision import CollisionChecker
    from maintplan_cli.robots.load import load_robot
    from maintplan_cli.robots.pack import CARTESIAN, POINT, env_tuple, robot_model

    pm = tiny_map()
    E = env_tuple(pm)
    rng = np.random.default_rng(0)
    for spec, mode in (("sphere:0.03", POINT), ("ur5", CARTESIAN)):
        robot = load_robot(spec)
        q0 = np.full(3, 0.1) if robot.is_point else robot.home()
        Q = np.stack([q0, q0 + 0.01, q0 + 0.02])
        if not robot.is_point:
            robot.ik(robot.fk(Q[1])[0], q0)
        cc = CollisionChecker(pm, robot, self_collision=True)
        cc.check(Q), cc.check_motion(Q), cc.clearance(Q)
        M = robot_model(robot, mode, target=None if robot.is_point else robot.fk(q0)[0])
        smoothing.smooth(Q, M, E, pm.resolution, rng)
        smoothing.densify(Q, M, pm.resolution)


def _exact() -> None:
    """Exact obstacles (pathplan-set): validity, motion and clearance of an arm against a box and
    a sphere, and the joint-space RRT-Connect between two configurations."""
    import numpy as np

    from maintplan_cli.errors import NoSolution
    from maintplan_cli.pathplan.connect import ConnectOptions, plan_connect
    from maintplan_cli.robots.load import load_robot
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    T = np.eye(4)
    T[:3, 3] = [0.5, 0.4, 0.3]
    obs = Obstacles(kind=np.array([0, 2], np.int64), pose=np.stack([T, T]),
                    size=np.array([[0.05, 0.05, 0.05], [0.08, 0.0, 0.0]]), names=["box", "ball"])
    robot = load_robot("ur5")
    cc = ObstacleChecker(robot, obs)
    q0 = robot.home()
    q1 = q0 + 0.3
    Q = np.stack([q0, q1])
    cc.check(Q), cc.check_motion(Q), cc.clearance(Q)
    try:
        plan_connect(cc, q0, q1, ConnectOptions(time_limit=5.0), np.random.default_rng(0))
    except NoSolution:
        pass


def _lattice() -> None:
    plan_tiny("astar")


def _rrt() -> None:
    plan_tiny("rrt")


def _birrt() -> None:
    plan_tiny("birrt")


def _mapping() -> None:
    """The ray-casting fusion of a scan (voxelize with point clouds) and the space division."""
    import numpy as np

    from maintplan_cli.asd.division import divide_grid
    from maintplan_cli.mapping.fusion import integrate_points
    from maintplan_cli.mapping.grid import VoxelGrid

    grid = VoxelGrid.empty([0.0, 0.0, 0.0], [0.32, 0.32, 0.32], 0.02)
    pts = np.random.default_rng(0).uniform(0.05, 0.3, (50, 3))
    integrate_points(grid, pts, [0.01, 0.01, 0.01])
    divide_grid(grid, s_max=0.16, rho_limit=0.02).leaf_at(pts)


def _stages() -> None:
    """Sequencing (DP, local search, nearest neighbour, A*), the fusion filter, the DSL parser,
    the voxel map's ray casting and the space division."""
    from maintplan_cli.dsl.parse import warm_up as dsl_warm
    from maintplan_cli.fuse.kernels_bayes import warm_up as fuse_warm
    from maintplan_cli.sequence.solve import warm_up

    for solver in ("auto", "astar-mst", "ls"):  # (the A* family: one kernel, the heuristic an argument)
        warm_up(solver)
    fuse_warm()
    dsl_warm()
    _mapping()


JOBS = {"robot": _robot, "stages": _stages, "lattice": _lattice, "birrt": _birrt, "rrt": _rrt, "exact": _exact}
# stage 1 compiles what the planners of stage 2 call; within a stage the jobs share nothing
STAGES = (("robot", "stages"), ("lattice", "birrt", "rrt", "exact"))


def _run(name: str) -> tuple[str, float]:
    t = time.perf_counter()
    JOBS[name]()
    return name, time.perf_counter() - t


def _marker(name: str) -> Path | None:
    """The file that says job ``name`` ran to its end for the current kernel sources: it lives
    in the cache directory named after them (:mod:`maintplan_cli.jit`), so an edit to a kernel,
    an upgrade or a deleted cache all leave no marker."""
    d = os.environ.get("NUMBA_CACHE_DIR")
    if d is None:
        from maintplan_cli.jit import cache_dir

        d = cache_dir()
    return Path(d) / f"warm-{name}.done"


def pending(jobs=None) -> list[str]:
    """The jobs (all registered by default) whose kernels are not yet compiled for these sources."""
    from maintplan_cli.jit import kernel_jobs

    return [j for j in (kernel_jobs() if not jobs else list(jobs)) if not _marker(j).exists()]


def warm(jobs=None, workers: int | None = None, progress=None, force: bool = True) -> dict[str, float]:
    """Run the warm-up jobs (all by default), ``workers`` processes at a time (the CPU count);
    returns each job's seconds. ``progress(name, seconds)`` is called as each one ends.
    ``force=False`` skips the jobs that already ran for the current kernel sources."""
    from maintplan_cli.errors import UsageError
    from maintplan_cli.jit import configure_cache, kernel_jobs

    chosen = kernel_jobs() if not jobs else list(jobs)
    unknown = [j for j in chosen if j not in JOBS]
    if unknown:
        raise UsageError(f"warmup: unknown job {unknown[0]!r} (known: {', '.join(JOBS)})")
    configure_cache()  # the job processes inherit it
    if not force:
        chosen = pending(chosen)
    workers = max(1, workers or os.cpu_count() or 1)
    done: dict[str, float] = {}
    # spawned, not forked: each job starts from a clean interpreter (numba and the map state
    # of the parent are not copied); the cache directory comes with the environment
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        for stage in STAGES:
            names = [n for n in stage if n in chosen]
            for name, dt in pool.map(_run, names):
                done[name] = dt
                try:
                    _marker(name).parent.mkdir(parents=True, exist_ok=True)
                    _marker(name).write_text(f"{dt:.1f} s\n")
                except OSError:
                    pass  # (a read-only cache: the next warm-up runs the job again)
                if progress is not None:
                    progress(name, dt)
    return done
