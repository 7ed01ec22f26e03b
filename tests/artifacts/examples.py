"""One small, valid instance of every artifact kind (for round trips and fuzzing).

Stages replace or extend these with real outputs as they land; every kind in the
registry must have an entry here (a test checks it).
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.arrays import encode_array


def _assembly():
    from maintplan_cli.artifacts.assembly import Assembly

    return Assembly.model_validate(
        {
            "kind": "maintplan.assembly",
            "schema_version": 1,
            "data": {
                "name": "peg",
                "components": [{"id": "base", "type": "base"}, {"id": "peg", "type": "pin"}],
                "connections": [
                    {
                        "a": "peg",
                        "b": "base",
                        "features": [
                            {"ssr": "concentric", "fg": "line", "origin": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.004}
                        ],
                    }
                ],
            },
        }
    )


def _relgraph():
    from maintplan_cli.artifacts.relgraph import RelGraph

    asm = _assembly().data
    dirs = np.array([[0, 0, 1.0], [0, 0, -1.0]])
    space = {
        "indices": encode_array(np.array([0], dtype=np.int32)),
        "extreme_rays": [[0, 0, 1.0]],
        "summary": {"n_allowed": 1, "mean_direction": [0, 0, 1.0], "half_angle": 0.0, "dimension": 1},
    }
    return RelGraph(
        data={
            "assembly": asm,
            "n_samples": 0,
            "directions": encode_array(dirs),
            "components": [
                {"id": "peg", "sdof": "fits", "free_axes": ["+z"], "rotation_axis": [0, 0, 1.0], "space": space},
                {"id": "base", "sdof": "fix", "free_axes": [], "space": {**space, "indices": encode_array(
                    np.array([], dtype=np.int32)), "extreme_rays": [], "summary": {
                    "n_allowed": 0, "mean_direction": None, "half_angle": None, "dimension": 0}}},
            ],
            "connections": [{"a": "peg", "b": "base", "features": asm.connections[0].features, "sdof": "fits"}],
        },
        params={"seed": 0},
    )


def _kb():
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.kb import KB
    from maintplan_cli.mp_plan.kb import DEFAULT_KB_PATH

    return read_artifact(DEFAULT_KB_PATH, KB)


def _mpset():
    from maintplan_cli.artifacts.mpset import MPSet

    pose = {"approach": [0, 0, 0.01], "direction": [0, 0, 1.0], "distance": 0.06, "target": [0, 0, 0.07]}
    return MPSet(
        data={
            "target": "peg",
            "primitives": [
                {"id": "pull:peg", "op": "pull", "component": "peg", "tool": "gr.2f", "pre": "fits", "post": "free",
                 "pose": pose, "force": 10.0}
            ],
        }
    )


def _detections():
    from maintplan_cli.artifacts.detections import Detections

    return Detections(data={"frames": [{"t": 0.0, "detections": [{"component": "peg", "p": 0.8}]}]})


def _beliefs():
    from maintplan_cli.artifacts.beliefs import Beliefs

    return Beliefs(
        data={
            "components": [
                {"id": "peg", "probability": [0.8], "log_odds": [1.386], "state": "uncertain", "p_trust": 0.9,
                 "pose_source": "cad", "pose": {}}
            ],
            "visible": [],
            "accessible": [],
            "excluded": [{"primitive": "pull:peg", "reason": "not_accepted"}],
        }
    )


def _sequence():
    from maintplan_cli.artifacts.sequence import Sequence

    return Sequence(
        data={
            "order": ["pull:peg"],
            "cost": 1.5,
            "steps": [{"id": "pull:peg", "travel": 1.5, "tool_change": 0.0, "cost": 1.5}],
            "solver": "dp",
            "optimal": True,
            "lower_bound": 1.5,
        }
    )


def _costmatrix():
    from maintplan_cli.artifacts.sequence import CostMatrix

    return CostMatrix(data={"ids": ["start", "pull:peg"], "costs": [[0.0, 1.5], [1.5, 0.0]]})


def _scene():
    from maintplan_cli.artifacts.scene import Scene

    return Scene(
        data={"workspace": {"min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 1.0]}, "resolution": 0.01,
              "static": [{"name": "table", "box": [1.0, 1.0, 0.02], "pose": {"position": [0, 0, 0.01]}}]}
    )


def _voxelmap():
    from maintplan_cli.artifacts.voxelmap import VoxelMap

    lo = np.zeros((4, 4, 4), dtype=np.float32)
    lo[0] = 0.85
    return VoxelMap(
        data={"origin": [0, 0, 0], "resolution": 0.1, "shape": [4, 4, 4], "log_odds": encode_array(lo),
              "known": encode_array(np.ones((4, 4, 4), dtype=bool)), "counts": {"occupied": 16, "free": 48, "unknown": 0}}
    )


def _asdmap():
    from maintplan_cli.artifacts.asdmap import ASDMap

    return ASDMap(
        data={
            "voxelmap": "map.json",
            "rho_global": 0.25,
            "params": {"s_max": 0.2, "rho_limit": 0.5, "max_depth": 3},
            "s_min": 0.025,
            "leaves": [{"index_min": [0, 0, 0], "index_max": [4, 4, 4], "min": [0, 0, 0], "max": [0.4, 0.4, 0.4],
                        "depth": 0, "occupancy": 0.25, "step": 0.2}],
        }
    )


def _paths():
    from maintplan_cli.artifacts.paths import Paths

    pts = [[0, 0, 0], [0.1, 0, 0]]
    return Paths(
        data={
            "robot": "sphere:0.03",
            "map": "map.json",
            "paths": [{"name": "q", "planner": "astar", "step": "adaptive", "start": [0, 0, 0], "goal": [0.1, 0, 0],
                       "raw": pts, "smoothed": pts,
                       "metrics": {"length": 0.1, "deviation": 1.0, "smoothness": 0.0, "vertices": 2,
                                   "success": True}}],
        }
    )


def _runconfig():
    from maintplan_cli.artifacts.runconfig import RunConfig

    return RunConfig(
        data={"name": "peg", "assembly": "assembly.yaml", "target": "peg", "scene": "scene.yaml", "seed": 0,
              "stages": {"relgraph": {"options": {"samples": 2000}}, "pathplan": {"options": {"planner": "birrt"}}}}
    )


def _trace():
    from maintplan_cli.artifacts.trace import Trace

    return Trace(
        data={
            "program": "program.mpl", "skills": "skills.yaml", "dry_run": False, "outcome": "completed",
            "steps": [{"index": 0, "line": 9, "kind": "primitive", "statement": "pull peg with gr.2f ...",
                       "primitive": "pull:peg",
                       "skills": [{"skill": "retract", "params": {"goal": [0, 0, 0.07], "force": 10.0}}]}],
        }
    )


EXAMPLES = {
    "maintplan.assembly": _assembly,
    "maintplan.relgraph": _relgraph,
    "maintplan.mpset": _mpset,
    "maintplan.kb": _kb,
    "maintplan.detections": _detections,
    "maintplan.beliefs": _beliefs,
    "maintplan.sequence": _sequence,
    "maintplan.costmatrix": _costmatrix,
    "maintplan.scene": _scene,
    "maintplan.voxelmap": _voxelmap,
    "maintplan.asdmap": _asdmap,
    "maintplan.paths": _paths,
    "maintplan.runconfig": _runconfig,
    "maintplan.trace": _trace,
}
