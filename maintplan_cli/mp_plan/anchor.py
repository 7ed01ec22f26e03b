"""Which component stays put: the knowledge base's anchors, ``--base``, or an inferred base.

A relational model written by hand names its base by type (``base``, ``housing``, ...;
the knowledge base's ``anchors``). A model derived from a folder of meshes has every
component typed ``part``, so nothing would be anchored and a plan could lift the base
plate off the gears that sit on it. When no component is an anchor and meshes exist,
the base is inferred: the component with the largest bounding box (volume, m^3: the
mesh's, else its features'), ties by the most connections, then the smallest id.
``--base ID`` names it instead.
"""

from __future__ import annotations

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.errors import InputError
from maintplan_cli.mp_plan.kb import KnowledgeBase


def infer_base(assembly: AssemblyData, box) -> str | None:
    """The component with the largest bounding box, ties by connections then id.

    Parameters
    ----------
    box : ``cid -> (lo, hi)`` bounds in m (``poses.Geometry.box``: the mesh's, else the
        features')
    """
    degree: dict[str, int] = {}
    for con in assembly.connections:
        degree[con.a] = degree.get(con.a, 0) + 1
        degree[con.b] = degree.get(con.b, 0) + 1
    best = None
    for c in assembly.components:
        lo, hi = box(c.id)
        ext = [float(b - a) for a, b in zip(lo, hi)]
        key = (-round(ext[0] * ext[1] * ext[2], 15), -degree.get(c.id, 0), c.id)
        if best is None or key < best[0]:
            best = (key, c.id)
    return None if best is None else best[1]


def anchors_of(assembly: AssemblyData, kb: KnowledgeBase, box, *, base: str | None = None,
               meshes: dict | None = None) -> tuple[list[str], str | None]:
    """(every anchored component id, the base added to the knowledge base's anchors).

    The base is inferred only for a model derived from meshes (``meshes`` given or a
    component with a ``mesh`` file) in which no component is an anchor already.

    Raises
    ------
    InputError : ``base`` names no component
    """
    ids = {c.id for c in assembly.components}
    if base is not None and base not in ids:
        known = ", ".join(sorted(ids)[:8])
        raise InputError(f"--base: unknown component {base!r} (the assembly has {known}, ...)")
    fixed = sorted(c.id for c in assembly.components if kb.is_anchor(c))
    from_meshes = bool(meshes) or any(c.mesh for c in assembly.components)
    extra = base if base is not None else (infer_base(assembly, box) if from_meshes and not fixed else None)
    if extra is not None and extra not in fixed:
        fixed = sorted(fixed + [extra])
    return fixed, extra
