"""Tiny hand-checked assemblies for the planner (units m, z up).

* ``sandwich``: a plate on the base under a cover, a pin through cover and plate, and a
  bracket on the base beside them. Freeing the plate needs only the pin out (it then
  slides out sideways, agpp); the cover and the bracket block nothing and stay.
* ``interlock``: parts ``a`` and ``b`` between two walls of the base, a peg of ``a`` in
  ``b``'s hole. Neither moves alone; together they lift off (+z). Target ``a``: remove
  the pair, then ``a`` leaves ``b`` along -x.
* ``pocket``: a part in a closed pocket of the base with a lid that is part of the
  housing (type base, an anchor): no plan, the explanation names the lid.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.relgraph.sda import build_relation_graph


def plane(o, e):
    return {"ssr": "congruent", "fg": "plane", "origin": o, "axis": e}


def axis(o, e, ssr="concentric", **kw):
    return {"ssr": ssr, "fg": "line", "origin": o, "axis": e, **kw}


SANDWICH = {
    "name": "sandwich",
    "components": [
        {"id": "base", "type": "base"},
        {"id": "plate", "type": "plate"},
        {"id": "cover", "type": "cover"},
        {"id": "pin", "type": "pin"},
        {"id": "bracket", "type": "bracket"},
    ],
    "connections": [
        {"a": "plate", "b": "base", "features": [plane([0, 0, 0.01], [0, 0, 1])]},
        {"a": "cover", "b": "plate", "features": [plane([0, 0, 0.02], [0, 0, 1])]},
        {"a": "pin", "b": "plate", "features": [axis([0.02, 0, 0.015], [0, 0, 1], radius=0.002, extent=0.01)]},
        {"a": "pin", "b": "cover", "features": [axis([0.02, 0, 0.025], [0, 0, 1], radius=0.002, extent=0.01)]},
        {"a": "bracket", "b": "base", "features": [plane([0.1, 0, 0.01], [0, 0, 1])]},
    ],
}

INTERLOCK = {
    "name": "interlock",
    "components": [
        {"id": "base", "type": "base"},
        {"id": "a", "type": "block"},
        {"id": "b", "type": "block"},
    ],
    "connections": [
        {"a": "a", "b": "base", "features": [plane([0, 0, 0], [0, 0, 1]), plane([-0.02, 0, 0.01], [1, 0, 0])]},
        {"a": "b", "b": "base", "features": [plane([0.04, 0, 0], [0, 0, 1]), plane([0.06, 0, 0.01], [-1, 0, 0])]},
        {"a": "a", "b": "b", "features": [plane([0.02, 0, 0.01], [-1, 0, 0]),
                                         axis([0.025, 0, 0.01], [-1, 0, 0], radius=0.003, extent=0.01)]},
    ],
}

POCKET = {
    "name": "pocket",
    "components": [
        {"id": "housing", "type": "base"},
        {"id": "lid", "type": "base"},
        {"id": "part", "type": "block"},
    ],
    "connections": [
        {"a": "part", "b": "housing", "features": [
            plane([0, 0, 0], [0, 0, 1]), plane([-0.01, 0, 0.005], [1, 0, 0]), plane([0.01, 0, 0.005], [-1, 0, 0]),
            plane([0, -0.01, 0.005], [0, 1, 0]), plane([0, 0.01, 0.005], [0, -1, 0])]},
        {"a": "part", "b": "lid", "features": [plane([0, 0, 0.01], [0, 0, -1])]},
    ],
}


def relgraph_of(model: dict, n_samples: int = 2000, seed: int = 0):
    asm = AssemblyData.model_validate(model)
    return build_relation_graph(asm, n_samples=n_samples, rng=np.random.default_rng(seed))
