"""Every path the planners return is free under the exact rule, checked independently.

The reference (tests.robots.reference) shares no code with the planner: the occupied voxels
are boxes in a scipy k-d tree, distances are numpy point-box distances, the UR5's FK is the
DH formula written out here. Every planner x step on scenario 1, scenario 2, the valve cell
and the two shared problems, the given queries plus seeded random free start/goal pairs
(half of them with a 5 mm --clearance); every raw and smoothed path, densely interpolated
(1 mm), keeps its clearance above r + margin. Then the UR5: the shared problem in joint space
and Cartesian legs in the valve cell, every body sphere along the joint path.
"""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import NoSolution
from maintplan_cli.pathplan.planner import PlanOptions, plan_path
from maintplan_cli.pathplan.world import build_map, load_reference_problem
from maintplan_cli.robots.load import load_robot
from tests.robots.reference import VoxelBoxes, densify

R = 0.03
PLANNERS = ("greedy", "astar", "rrt", "birrt")
STEPS = ("min", "adaptive", "max")


def _scene_map(path):
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.mapping.scene_map import build_scene_map

    scene = read_artifact(path, Scene)
    grid, _ = build_scene_map(scene, path)
    return build_map(grid.occupied("occupied"), grid.origin, grid.resolution, source=str(path)), scene.data


@pytest.fixture(scope="module")
def maps():
    from tests.conftest import SAMPLES as samples
    from tests.conftest import SHARED_DATA as shared_data

    if not shared_data.is_dir():
        pytest.skip(f"reference data not found at {shared_data}")
    out = {}
    for name in ("bin", "clutter"):
        pm, meta = load_reference_problem(shared_data / "scenes" / f"{name}_1cm.json")
        out[name] = (pm, [(meta["start"], meta["goal"])])
    for name, path in (("scenario1", samples / "scenes" / "scenario1_bin.yaml"),
                       ("scenario2", samples / "scenes" / "scenario2_occupied.yaml"),
                       ("valve", samples / "valve" / "scene.yaml")):
        pm, d = _scene_map(path)
        out[name] = (pm, [(list(q.start), list(q.goal)) for q in (d.queries or [])])
    return out


def _free_pairs(pm, ref, rng, k, margin):
    """k random start/goal pairs 0.15-0.4 m apart, both free by the reference with 1 cm to spare."""
    lo, hi = pm.bounds
    out = []
    while len(out) < k:
        a = rng.uniform(lo + 0.05, hi - 0.05, (50, 3))
        u = rng.normal(size=(50, 3))
        b = a + u / np.linalg.norm(u, axis=1)[:, None] * rng.uniform(0.15, 0.4, (50, 1))
        ok = (ref.clearance(a) > R + margin + 0.01) & (ref.clearance(b) > R + margin + 0.01) \
            & np.all((b > lo + 0.05) & (b < hi - 0.05), axis=1)
        out.extend((a[i].tolist(), b[i].tolist()) for i in np.nonzero(ok)[0][: k - len(out)])
    return out


def test_every_planner_and_step_keeps_exact_clearance(maps):
    rng = np.random.default_rng(17)
    robot = load_robot(f"sphere:{R}")
    n_queries = n_paths = 0
    worst = np.inf
    for name, (pm, given) in maps.items():
        ref = VoxelBoxes(pm.occupied, pm.origin, pm.resolution)
        for planner in PLANNERS:
            for step in STEPS:
                margin = 0.005 if (PLANNERS.index(planner) + STEPS.index(step)) % 2 else 0.0
                queries = (given if step == "adaptive" else []) + _free_pairs(pm, ref, rng, 2, margin)
                for start, goal in queries:
                    n_queries += 1
                    o = PlanOptions(planner=planner, step=step, time_limit=0.1, clearance=margin,
                                    max_expansions=100_000)
                    try:
                        res = plan_path(pm, robot, start, goal, o, np.random.default_rng(n_queries))
                    except NoSolution:
                        continue
                    for path in (res.raw_q, res.smoothed_q):
                        S = densify(path, 0.001)
                        d = ref.clearance(S)
                        assert d.min() > R + margin, (name, planner, step, start, goal, float(d.min()))
                        worst = min(worst, float(d.min() - R - margin))
                        n_paths += 1
    assert n_queries >= 100 and n_paths >= 150, (n_queries, n_paths)
    assert worst >= 0.0


def _ur5_dh_frames(Q, a, d, alpha):
    """(k, 7, 4, 4) the UR5's DH frames 0..6 of k configurations, written out (standard DH)."""
    Q = np.atleast_2d(Q)
    k = len(Q)
    T = np.tile(np.eye(4), (k, 1, 1))
    out = [T]
    for i in range(6):
        ct, st = np.cos(Q[:, i]), np.sin(Q[:, i])
        ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
        A = np.zeros((k, 4, 4))
        A[:, 0, 0], A[:, 0, 1], A[:, 0, 2], A[:, 0, 3] = ct, -st * ca, st * sa, a[i] * ct
        A[:, 1, 0], A[:, 1, 1], A[:, 1, 2], A[:, 1, 3] = st, ct * ca, -ct * sa, a[i] * st
        A[:, 2, 1], A[:, 2, 2], A[:, 2, 3], A[:, 3, 3] = sa, ca, d[i], 1.0
        T = T @ A
        out.append(T)
    return np.stack(out, axis=1)


def _reference_spheres(meta, Q):
    """(k, m, 3) the shared UR5 problem's spheres (README: o / seg / tool) and (m,) radii, from
    _ur5_dh_frames; "seg i" read between frames i and i+1 (robot_from_reference's note)."""
    u, pr = meta["ur5"], meta["problem"]
    F = _ur5_dh_frames(Q, u["dh_a"], u["dh_d"], u["dh_alpha"])
    C, rad = [], []
    for kind, i, t, r in pr["spheres"]:
        if kind == "o":
            C.append(F[:, i, :3, 3])
        elif kind == "seg":
            C.append((1 - t) * F[:, i, :3, 3] + t * F[:, i + 1, :3, 3])
        else:
            C.append(F[:, 6, :3, 3] + t * F[:, 6, :3, 2])
        rad.append(r)
    return np.stack(C, axis=1), np.array(rad)


def test_ur5_joint_space_bodies_keep_exact_clearance(shared_data):
    from maintplan_cli.robots.dh import robot_from_reference

    pm, meta = load_reference_problem(shared_data / "scenes" / "bin_1cm_ur5_problem.json")
    robot, pr = robot_from_reference(meta), meta["problem"]
    ref = VoxelBoxes(pm.occupied, pm.origin, pm.resolution)
    for k in range(4):
        margin = 0.0 if k % 2 == 0 else 0.005
        res = plan_path(pm, robot, pr["q_start"], pr["q_goal"],
                        PlanOptions(planner="birrt", space="joint", self_collision=False, clearance=margin),
                        np.random.default_rng(k))
        for path in (res.raw_q, res.smoothed_q):
            # joint paths sampled so that no joint moves more than 2 mrad between samples
            Q = densify(path, 0.002)
            C, rad = _reference_spheres(meta, Q)
            d = ref.clearance(C.reshape(-1, 3), bounded=False).reshape(C.shape[:2]) - rad
            assert d.min() > margin, (k, float(d.min()))


def test_ur5_cartesian_legs_in_the_valve_cell_keep_exact_clearance(maps):
    """The built-in UR5 with a 0.1 m tool in the valve cell: Cartesian bi-RRT legs
    between poses over the table; every body sphere along the joint path (FK here)."""
    pm, _ = maps["valve"]
    robot = load_robot("ur5").attach(length=0.1)
    from maintplan_cli.robots.dh import UR5_DH

    dh = np.asarray(UR5_DH)
    ref = VoxelBoxes(pm.occupied, pm.origin, pm.resolution, zcut=0.0)  # the table the base stands on
    ref_all = VoxelBoxes(pm.occupied, pm.origin, pm.resolution)
    down = [1.0, 0.0, 0.0, 0.0]
    legs = [([0.3, -0.25, 0.35], [0.3, 0.25, 0.35]), ([0.25, 0.2, 0.45], [0.35, -0.1, 0.3])]
    checked = 0
    for planner in ("birrt",):
        for a, b in legs:
            try:
                res = plan_path(pm, robot, a + down, b + down, PlanOptions(planner=planner, time_limit=2.0),
                                np.random.default_rng(0))
            except NoSolution:
                continue
            Q = densify(res.smoothed_q, 0.002)
            F = _ur5_dh_frames(Q, dh[:, 0], dh[:, 2], dh[:, 1])
            C = []
            for kind, f, t, x, y, z, _ in robot.spheres:
                f = int(f)
                if kind == 1:
                    C.append((1 - t) * F[:, f - 1, :3, 3] + t * F[:, f, :3, 3])
                else:
                    C.append(F[:, f, :3, :3] @ np.array([x, y, z]) + F[:, f, :3, 3])
            C = np.stack(C, axis=1)  # (k, m, 3)
            mount = robot.spheres[:, 6].astype(int) == 1
            d = np.where(mount[None], ref.clearance(C.reshape(-1, 3), bounded=False).reshape(C.shape[:2]),
                         ref_all.clearance(C.reshape(-1, 3), bounded=False).reshape(C.shape[:2])) - robot.sphere_r
            assert d.min() > 0.0, (planner, a, b, float(d.min()))
            checked += 1
    assert checked == len(legs)
