"""A hand-built valve-like job (the paper's Table I valve, shortened) as artifacts on disk.

Components base, valve, connector, screw_1, screw_2, airhose_1; the primitives of
Table I: pull the air hose, twist and pull each screw, pull the connector, pull the
valve. The assembly sits at (0.5, 0, 0.2) in the world; the map is a free box over a
table slab, so a sphere robot can replay every motion.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.arrays import encode_array
from maintplan_cli.artifacts.io import refs, write_artifact

PLACEMENT = [0.5, 0.0, 0.2]
COMPONENTS = ["base", "valve", "connector", "screw_1", "screw_2", "airhose_1"]
SDOF = {"base": "fix", "valve": "fix", "connector": "fix", "screw_1": "rot", "screw_2": "rot", "airhose_1": "fits"}
EDGES = [("valve", "base"), ("connector", "valve"), ("screw_1", "connector"), ("screw_2", "connector"),
         ("airhose_1", "connector")]
# (op, component, tool, pre, post, approach, direction, distance, force, torque)
PRIMITIVES = [
    ("pull", "airhose_1", "gr.ah", "fits", "free", [0.05, 0.0, 0.06], [0, 0, 1.0], 0.05, 15.0, None),
    ("twist", "screw_1", "sd.M4", "rot", "fits", [-0.03, 0.02, 0.05], [0, 0, 1.0], 0.006, None, 0.8),
    ("pull", "screw_1", "gr.3f", "fits", "free", [-0.03, 0.02, 0.056], [0, 0, 1.0], 0.04, 5.0, None),
    ("twist", "screw_2", "sd.M4", "rot", "fits", [-0.03, -0.02, 0.05], [0, 0, 1.0], 0.006, None, 0.8),
    ("pull", "screw_2", "gr.3f", "fits", "free", [-0.03, -0.02, 0.056], [0, 0, 1.0], 0.04, 5.0, None),
    ("pull", "connector", "gr.2f", "lin", "free", [0.0, 0.0, 0.05], [0, 0, 1.0], 0.08, 20.0, None),
    ("pull", "valve", "gr.2f", "agpp", "free", [0.0, 0.0, 0.03], [0, 0, 1.0], 0.1, 30.0, None),
]


def _space():
    return {"indices": encode_array(np.array([0], dtype=np.int32)), "extreme_rays": [[0, 0, 1.0]],
            "summary": {"n_allowed": 1, "mean_direction": [0, 0, 1.0], "half_angle": 0.0, "dimension": 1}}


def write_valve(folder: Path, *, obstacle: bool = False, paths: bool = True) -> dict[str, Path]:
    """Write the job into ``folder``; returns the file of each kind.

    ``obstacle`` puts a box into the leg towards ``pull:connector`` (for dry-run tests).
    """
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.beliefs import Beliefs
    from maintplan_cli.artifacts.mpset import MPSet
    from maintplan_cli.artifacts.paths import Paths
    from maintplan_cli.artifacts.relgraph import RelGraph
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.artifacts.sequence import Sequence
    from maintplan_cli.artifacts.voxelmap import VoxelMap

    folder = Path(folder)
    f = {k: folder / f"{k}.json" for k in ("assembly", "relgraph", "mpset", "beliefs", "sequence", "paths", "scene",
                                           "voxelmap")}
    feat = [{"ssr": "congruent", "fg": "plane", "origin": [0, 0, 0], "axis": [0, 0, 1.0]}]
    asm = Assembly(data={"name": "valve", "components": [{"id": c} for c in COMPONENTS],
                         "connections": [{"a": a, "b": b, "features": feat} for a, b in EDGES]})
    write_artifact(f["assembly"], asm)
    rg = RelGraph(data={
        "assembly": asm.data, "n_samples": 0, "directions": encode_array(np.array([[0, 0, 1.0]])),
        "components": [{"id": c, "sdof": SDOF[c], "free_axes": ["+z"], "space": _space(),
                        "rotation_axis": [0, 0, 1.0] if c.startswith("screw") else None} for c in COMPONENTS],
        "connections": [{"a": a, "b": b, "features": feat, "sdof": SDOF[a]} for a, b in EDGES],
    }, inputs=refs(f["relgraph"], f["assembly"]), params={"seed": 0})
    write_artifact(f["relgraph"], rg)
    prims = []
    for op, comp, tool, pre, post, app, d, dist, force, torque in PRIMITIVES:
        target = (np.asarray(app) + dist * np.asarray(d)).tolist()
        prims.append({"id": f"{op}:{comp}", "op": op, "component": comp, "tool": tool, "pre": pre, "post": post,
                      "pose": {"approach": app, "direction": d, "distance": dist, "target": target,
                               "rotation": 12.566 if op == "twist" else None},
                      "force": force, "torque": torque})
    write_artifact(f["mpset"], MPSet(data={"target": "valve", "primitives": prims}, inputs=refs(f["mpset"], f["relgraph"])))
    write_artifact(f["beliefs"], Beliefs(data={
        "components": [{"id": c, "probability": [0.6, 0.95], "log_odds": [0.405, 2.944], "state": "accepted",
                        "p_trust": 0.9, "pose_source": "cad", "pose": {}} for c in COMPONENTS],
        "visible": [p["id"] for p in prims], "accessible": [p["id"] for p in prims]},
        inputs=refs(f["beliefs"], f["mpset"])))
    order = [p["id"] for p in prims]
    write_artifact(f["sequence"], Sequence(data={
        "order": order, "cost": 7.0, "steps": [{"id": i, "travel": 1.0, "tool_change": 0.0, "cost": 1.0} for i in order],
        "solver": "astar", "optimal": True, "lower_bound": 7.0}, inputs=refs(f["sequence"], f["mpset"], f["beliefs"])))
    scene = Scene(data={"robot": "sphere:0.02", "workspace": {"min": [0.0, -0.5, 0.0], "max": [1.0, 0.5, 0.8]},
                        "resolution": 0.02, "assembly": {"model": "assembly.json", "pose": {"position": PLACEMENT}}})
    write_artifact(f["scene"], scene)
    # map: 50 x 50 x 40 voxels of 2 cm, a table slab below z = 0.1 m
    shape = (50, 50, 40)
    lo = np.full(shape, -2.0, np.float32)
    lo[:, :, :5] = 3.5
    if obstacle:  # a block above the connector's approach, at about z = 0.32..0.40 m
        lo[25:26, 25:26, 16:20] = 3.5
    write_artifact(f["voxelmap"], VoxelMap(data={
        "origin": [0.0, -0.5, 0.0], "resolution": 0.02, "shape": list(shape), "log_odds": encode_array(lo),
        "known": encode_array(np.ones(shape, dtype=bool)), "counts": {}}))
    if paths:
        start = np.array([0.3, 0.0, 0.5])
        legs, prev = [], start
        for k, p in enumerate(prims):
            a = np.asarray(p["pose"]["approach"]) + PLACEMENT
            up = np.array([a[0], a[1], 0.45])
            pts = [prev.tolist(), [prev[0], prev[1], 0.45], up.tolist(), a.tolist()]
            prev = np.asarray(p["pose"]["target"]) + PLACEMENT
            metrics = {"length": 1.0, "deviation": 1.0, "smoothness": 0.0, "vertices": 4, "success": True}
            legs.append({"name": f"leg:{k}->{p['id']}", "kind": "leg", "primitive": p["id"], "planner": "astar",
                         "step": "adaptive", "start": pts[0], "goal": pts[-1], "raw": pts, "smoothed": pts,
                         "metrics": metrics})
            if p["op"] == "pull":  # the planner's straight primitive motions (as pathplan names them: the id)
                line = [a.tolist(), prev.tolist()]
                legs.append({"name": p["id"], "kind": "primitive", "primitive": p["id"], "planner": "line",
                             "step": "adaptive", "start": line[0], "goal": line[1], "raw": line, "smoothed": line,
                             "metrics": metrics})
        write_artifact(f["paths"], Paths(data={"robot": "sphere:0.02", "map": "voxelmap.json", "paths": legs},
                                         inputs=refs(f["paths"], f["sequence"], f["scene"])))
    else:
        del f["paths"]
    return f
