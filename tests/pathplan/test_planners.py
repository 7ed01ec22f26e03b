"""Planners: every path ends within half a voxel of its query and is collision-free
under an independent half-voxel check; failures are exit-3 errors with progress."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError, NoSolution, UsageError
from maintplan_cli.pathplan.planner import PLANNERS, PlanOptions, plan_path
from maintplan_cli.robots.load import load_robot
from tests.pathplan.helpers import (
    GOAL,
    RES,
    ROOM_GOAL,
    ROOM_START,
    START,
    independent_point_check,
    room_map,
    wall_grid,
    wall_map,
)


@pytest.fixture(scope="module")
def pmap():
    return wall_map()


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("step", ["min", "adaptive", "max"])
def test_paths_end_at_query_and_are_free(pmap, planner, step):
    robot = load_robot("sphere:0.03")
    try:
        res = plan_path(pmap, robot, START, GOAL, PlanOptions(planner=planner, step=step, time_limit=2.0),
                        np.random.default_rng(3))
    except NoSolution:
        assert step == "max" and planner in ("greedy", "astar"), f"{planner}/{step} should find the hole"
        return
    for path in (res.raw, res.smoothed):
        assert np.linalg.norm(path[0] - START) <= 0.5 * RES
        assert np.linalg.norm(path[-1] - GOAL) <= 0.5 * RES
        assert independent_point_check(path, wall_grid(), pmap.origin, RES, 0.03)
    m = res.metrics
    assert m["success"] and m["vertices"] > 0
    assert m["length"] >= np.linalg.norm(GOAL - START) - 1e-9
    assert m["deviation"] >= 1.0 - 1e-9
    assert m["smoothness"] >= 0.0
    assert m["t_c"] <= m["t_p"]


def test_astar_adaptive_near_min_length():
    room, robot, s, g = room_map(), load_robot("sphere:0.03"), ROOM_START, ROOM_GOAL
    a_min = plan_path(room, robot, s, g, PlanOptions(planner="astar", step="min"))
    a_ad = plan_path(room, robot, s, g, PlanOptions(planner="astar", step="adaptive"))
    assert a_ad.metrics["vertices"] < a_min.metrics["vertices"]
    assert a_ad.metrics["raw_length"] <= 1.1 * a_min.metrics["raw_length"]


def _lattice_dijkstra(pm, start, goal, step, radius):
    """Shortest 26-connected lattice path (step ``step``, anchored at the map origin) between
    two lattice points, vertices and edges valid under the planners' own exact edge test."""
    import heapq

    from maintplan_cli.robots.kernels_robot import _edge_point
    from maintplan_cli.robots.pack import env_tuple

    E = env_tuple(pm)
    offs = [np.array(o) for o in np.ndindex(3, 3, 3) if o != (1, 1, 1)]
    key = lambda p: tuple(np.round((p - pm.origin) / step).astype(int))  # noqa: E731
    dist, openh = {key(start): 0.0}, [(0.0, key(start))]
    while openh:
        d, u = heapq.heappop(openh)
        if d > dist[u]:
            continue
        if u == key(goal):
            return d
        pu = pm.origin + np.array(u) * step
        for o in offs:
            v = tuple(np.array(u) + o - 1)
            pv = pm.origin + np.array(v) * step
            dv = d + step * float(np.linalg.norm(o - 1))
            if dv >= dist.get(v, np.inf) or not pm.clearance(pv[None])[0] > radius:
                continue
            if _edge_point(pu, pv, E, radius, 0.5 * pm.resolution):
                dist[v] = dv
                heapq.heappush(openh, (dv, v))
    return np.inf


def test_astar_is_optimal_on_its_lattice(pmap):
    """A* (octile heuristic, deeper-node tie-break) returns a shortest lattice path; a weighted
    or otherwise inadmissible heuristic finds a longer way round the pillar and through the hole."""
    robot = load_robot("sphere:0.03")
    s, g = np.array([0.08, 0.12, 0.28]), np.array([0.68, 0.48, 0.16])
    res = plan_path(pmap, robot, s, g, PlanOptions(planner="astar", step=0.04, smooth=False))
    best = _lattice_dijkstra(pmap, s, g, 0.04, 0.03)
    assert np.isfinite(best)
    assert res.metrics["raw_length"] == pytest.approx(best, rel=1e-5)
    greedy = plan_path(pmap, robot, s, g, PlanOptions(planner="greedy", step=0.04, smooth=False))
    assert greedy.metrics["raw_length"] >= best - 1e-9


def test_seeded_runs_repeat(pmap):
    robot = load_robot("sphere:0.03")
    a = plan_path(pmap, robot, START, GOAL, PlanOptions(planner="birrt"), np.random.default_rng(7))
    b = plan_path(pmap, robot, START, GOAL, PlanOptions(planner="birrt"), np.random.default_rng(7))
    np.testing.assert_array_equal(a.raw, b.raw)
    np.testing.assert_array_equal(a.smoothed, b.smoothed)


def test_no_path_reports_closest_distance():
    closed = wall_map(hole=False)
    robot = load_robot("sphere:0.03")
    with pytest.raises(NoSolution, match="closest distance reached"):
        plan_path(closed, robot, START, GOAL, PlanOptions(planner="astar", step="adaptive"))
    with pytest.raises(NoSolution, match="closest distance reached"):
        plan_path(closed, robot, START, GOAL, PlanOptions(planner="birrt", time_limit=0.2))


@pytest.mark.parametrize("planner", ["astar", "greedy"])
def test_search_planners_say_why_they_stopped(planner):
    """Exhausted lattice, expansion limit and time limit each end the search with their own
    reason; the clock is read every CLOCK_EVERY expansions, so a deadline already past stops
    the search at exactly that many."""
    from maintplan_cli.pathplan.kernels_lattice import CLOCK_EVERY

    closed = wall_map(hole=False)
    robot = load_robot("sphere:0.03")
    o = dict(planner=planner, step="min", time_limit=0.0)
    with pytest.raises(NoSolution, match="every lattice node reachable from the start was expanded") as e:
        plan_path(closed, robot, START, GOAL, PlanOptions(**o))
    exhausted = int(str(e.value).rsplit("after ", 1)[1].split()[0])
    assert exhausted > 3 * CLOCK_EVERY
    with pytest.raises(NoSolution, match=r"the expansion limit \(500\) was reached; .* after 500 vertices"):
        plan_path(closed, robot, START, GOAL, PlanOptions(**{**o, "max_expansions": 500}))
    # (the clock is read at the first expansion, then every CLOCK_EVERY)
    with pytest.raises(NoSolution, match=r"the time limit \(1e-09 s\) was reached; .* after 1 vertices"):
        plan_path(closed, robot, START, GOAL, PlanOptions(**{**o, "time_limit": 1e-9}))


def test_bad_ends_name_start_goal_and_clearance(pmap):
    robot = load_robot("sphere:0.03")
    with pytest.raises(InputError, match=r"--start .* is not collision-free: the robot is [0-9.]+ mm inside occupied voxels near \("):
        plan_path(pmap, robot, [0.4, 0.1, 0.1], GOAL)
    with pytest.raises(InputError, match=r"--goal .* outside the map"):
        plan_path(pmap, robot, START, [2.0, 0.3, 0.3])
    with pytest.raises(UsageError):
        plan_path(pmap, load_robot("ur5"), START, GOAL, PlanOptions(planner="astar", space="joint"))


def test_lattice_index_is_handed_back_clean(pmap):
    """The dense lattice index is kept between queries: every entry a search wrote (nodes and
    invalid points, found or not) is empty again afterwards, so the next query is unaffected."""
    from maintplan_cli.pathplan import lattice
    from maintplan_cli.pathplan.kernels_lattice import _EMPTY

    robot = load_robot("sphere:0.03")
    lattice._INDEXES.clear()
    first = plan_path(pmap, robot, START, GOAL, PlanOptions(planner="astar", step="adaptive", smooth=False))
    (grid,) = lattice._INDEXES.values()
    assert (grid == _EMPTY).all()
    with pytest.raises(NoSolution):
        plan_path(wall_map(hole=False), robot, START, GOAL, PlanOptions(planner="astar", step="adaptive"))
    assert lattice._INDEXES[grid.size] is grid and (grid == _EMPTY).all()
    again = plan_path(pmap, robot, START, GOAL, PlanOptions(planner="astar", step="adaptive", smooth=False))
    np.testing.assert_array_equal(first.raw, again.raw)
    assert again.metrics["vertices"] == first.metrics["vertices"]
