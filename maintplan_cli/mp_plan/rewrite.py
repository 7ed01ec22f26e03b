"""How a primitive changes the relational model (the effect half of Eq. 2-3).

* ``pull`` (effect ``remove``): the component leaves; its connections stop
  constraining its neighbours (the planner just marks it removed).
* ``twist`` (effect ``unscrew``): every screwed feature of the component's connections
  becomes a concentric one on the same axis, so the screw becomes ``fits`` and the
  parts it held may move. Meshes give a thread's flanks as congruent planes oblique to
  the axis; they belong to the screwed relation and go with it.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.assembly import Feature

#: a congruent plane of a screwed connection whose normal is more than this angle
#: away from both the screw axis and its perpendicular is a thread flank (ISO metric
#: flanks sit at 30 deg; seat faces at 0 deg, radial faces at 90 deg)
FLANK_MARGIN = np.deg2rad(5.0)


def rewrite_unscrewed(f: Feature) -> Feature:
    """A twisted-out screw: its screwed feature becomes concentric on the same axis."""
    if f.ssr != "screwed":
        return f
    fg = f.fg if f.fg in ("line", "circle") else "line"
    return f.model_copy(update={"ssr": "concentric", "fg": fg})


def unscrew_features(features: list[Feature]) -> list[Feature]:
    """The features of a connection once its screw is twisted out (see the module docstring)."""
    axes = [np.asarray(f.axis, dtype=float) / np.linalg.norm(f.axis) for f in features if f.ssr == "screwed"]
    out = []
    lo, hi = np.sin(FLANK_MARGIN), np.cos(FLANK_MARGIN)
    for f in features:
        if f.ssr == "congruent" and axes:
            n = np.asarray(f.axis, dtype=float) / np.linalg.norm(f.axis)
            if any(lo < abs(float(n @ a)) < hi for a in axes):
                continue
        out.append(rewrite_unscrewed(f))
    return out
