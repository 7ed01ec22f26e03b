"""Accessibility space W_A: can the tool be placed at the primitive's approach pose? (Fig. 4).

The tool is the knowledge base's envelope: a cylinder of ``radius`` x ``length`` behind
the tool centre point along the approach axis. Placed at the primitive's approach
point with its axis along the primitive's direction (the side the tool and part leave
to), it is swept over the primitive's travel, so the body spans
``[gap, distance + length]`` along the direction. Every component it collides with
(python-fcl, mesh BVH against the cylinder primitive) blocks the primitive; like
visibility, this is computed once per primitive and reduced per disassembly state.

The approach point of a primitive is the part's reference point (its centre for the
mp-plan stage), so the envelope starts where the part itself ends along the direction
(the top of a screw head, the upper face of a block) plus ``GAP``: the tool engages
the part from there, and the part's own seat is no obstacle. The radius is shrunk by
the knowledge base's ``fcl_shrink`` so that sliding contacts do not count either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: m between the part's end along the direction and the start of the tool envelope.
GAP = 1e-3


def part_extent(vertices, approach, direction) -> float:
    """How far (m) the part reaches from ``approach`` along ``direction``; 0 without vertices.

    ``vertices``: (k, 3) float of the part (and its sub-assembly members), assembly frame.
    """
    v = np.asarray(vertices, dtype=float)
    if v.size == 0:
        return 0.0
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    return max(float(np.max((v - np.asarray(approach, dtype=float)) @ d)), 0.0)


@dataclass(frozen=True)
class ToolModel:
    """A tool envelope: cylinder ``radius`` x ``length`` (m), ``name`` and where the size came from."""

    name: str
    radius: float
    length: float
    source: str = "kb"


#: sizes used when no knowledge base is given or it has no entry for a tool: the
#: envelopes of the packaged default KB's families (m).
FALLBACK_TOOLS = {
    "sd": (0.015, 0.20),
    "wr": (0.02, 0.20),
    "gr": (0.045, 0.16),
}


def tool_model(tool: str, kb=None) -> ToolModel:
    """The envelope of ``tool`` from the knowledge base (``KnowledgeBase.spec``), else a family default.

    The family is the part before the first dot (``sd.M4`` -> ``sd``); an unknown family
    gets the gripper envelope, the largest, so accessibility errs on the safe side.
    """
    spec = kb.spec(tool) if kb is not None else None
    if spec is not None:
        return ToolModel(tool, float(spec.envelope.radius), float(spec.envelope.length), "kb")
    family = tool.split(".", 1)[0]
    r, length = FALLBACK_TOOLS.get(family, FALLBACK_TOOLS["gr"])
    return ToolModel(tool, r, length, "default")


def frame_along(direction) -> np.ndarray:
    """(3, 3) rotation whose z axis is ``direction`` (unit); x chosen deterministically."""
    z = np.asarray(direction, dtype=float)
    z = z / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def tool_transform(approach, direction, start: float, end: float) -> np.ndarray:
    """(4, 4) pose of a cylinder (centred, axis z) spanning [start, end] along ``direction`` from ``approach``."""
    T = np.eye(4)
    R = frame_along(direction)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(approach, dtype=float) + R[:, 2] * 0.5 * (start + end)
    return T


class CollisionWorld:
    """fcl collision objects of the components (assembly frame), built once."""

    def __init__(self, meshes: dict[str, object]):
        import fcl

        self._fcl = fcl
        self.objects = {}
        for cid, m in meshes.items():
            bvh = fcl.BVHModel()
            bvh.beginModel(len(m.vertices), len(m.faces))
            bvh.addSubModel(np.asarray(m.vertices, dtype=float), np.asarray(m.faces, dtype=np.int32))
            bvh.endModel()
            self.objects[cid] = fcl.CollisionObject(bvh, fcl.Transform())

    def colliding(self, tool: ToolModel, approach, direction, distance: float, *, shrink: float = 0.0,
                  ignore: set[str] | None = None, extent: float = 0.0) -> list[str]:
        """Components (sorted) that the swept tool envelope touches, except ``ignore``.

        The envelope spans ``[extent + GAP, extent + distance + length]`` along the
        direction from ``approach`` (``extent``: see :func:`part_extent`).
        """
        fcl = self._fcl
        start = float(extent) + GAP
        end = float(extent) + max(float(distance), 0.0) + tool.length
        r = max(tool.radius - shrink, 1e-6)
        T = tool_transform(approach, direction, start, end)
        cyl = fcl.CollisionObject(fcl.Cylinder(r, end - start), fcl.Transform(T[:3, :3], T[:3, 3]))
        hits = []
        req = fcl.CollisionRequest()
        for cid, obj in self.objects.items():
            if ignore and cid in ignore:
                continue
            res = fcl.CollisionResult()
            if fcl.collide(cyl, obj, req, res) > 0:
                hits.append(cid)
        return sorted(hits)
