"""Small maps and an independent validity check for the pathplan tests."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

RES = 0.02
ORIGIN = np.array([0.0, 0.0, 0.0])
SHAPE = (40, 30, 30)  # 0.8 x 0.6 x 0.6 m


def wall_grid(hole: bool = True) -> np.ndarray:
    """A wall at x in [0.38, 0.42) m with (optionally) a 12 cm square hole, plus a pillar."""
    occ = np.zeros(SHAPE, bool)
    occ[19:21, :, :] = True
    if hole:
        occ[19:21, 12:18, 12:18] = False
    occ[8:10, 5:25, 0:20] = True  # a pillar before the wall
    return occ


START = np.array([0.1, 0.3, 0.3])
GOAL = np.array([0.7, 0.3, 0.3])


def wall_map(hole: bool = True):
    from maintplan_cli.pathplan.world import build_map

    return build_map(wall_grid(hole), ORIGIN, RES, s_max=0.16, rho_limit=0.02, max_depth=3)


ROOM_START, ROOM_GOAL = np.array([0.1, 0.1, 0.5]), np.array([1.2, 0.32, 0.32])


def room_map():
    """1.28 x 0.64 x 0.64 m of open space before a wall with a 16 cm hole (0.88 m along x):
    the ASD leaves half the room coarse, where s_Delta saves most of the search. (The wall
    map is 68 % refined around its pillar and hole: there s_Delta cannot save expansions.)"""
    from maintplan_cli.pathplan.world import build_map

    occ = np.zeros((64, 32, 32), bool)
    occ[44:46] = True
    occ[44:46, 12:20, 12:20] = False
    return build_map(occ, ORIGIN, RES, s_max=0.16, rho_limit=0.02, max_depth=3)


def write_problem(tmp: Path, hole: bool = True, name: str = "wall") -> Path:
    """A reference-style problem (.npy + .json) like ../shared/data/scenes."""
    np.save(tmp / f"{name}.npy", wall_grid(hole).astype(np.uint8))
    meta = {"name": name, "resolution": RES, "origin": ORIGIN.tolist(), "shape": list(SHAPE), "occupied_value": 1,
            "start": START.tolist(), "goal": GOAL.tolist(), "robot_radius": 0.03}
    p = tmp / f"{name}.json"
    p.write_text(json.dumps(meta))
    return p


def independent_point_check(points, occ, origin, res, radius, margin: float = 0.0) -> bool:
    """The exact rule of ../shared/data/scenes/README.md on the polyline densely sampled
    (every 1 mm), from scratch: brute-force distances to the occupied voxels' boxes
    (tests.robots.reference, which shares no code with the planner)."""
    from tests.robots.reference import VoxelBoxes, densify

    S = densify(np.asarray(points, float), 0.001)
    return bool(VoxelBoxes(occ, origin, res).clearance(S).min() > radius + margin)
