"""The planner's state and the answers of a re-query (data only; see ``query``).

* :class:`Side` -- one connection seen from one of its components;
* :class:`SideGeom` -- getSubSpace of one side (normals, axes, screws, allowed rays);
* :class:`State` -- which components are removed and which are twisted out;
* :class:`Answer` -- Eq. (1) and the sdof of one component in one state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.assembly import Feature
from maintplan_cli.geometry.sphere import ray_keys
from maintplan_cli.mp_plan.cells import Compiled


@dataclass(slots=True)
class Side:
    """One connection seen from one of its components."""

    partner: str
    conn: int
    features: list[Feature]
    sign: float  # +1: the component is the connection's ``a``; -1: it is ``b``
    screwed: bool  # the connection has a screwed feature


@dataclass
class SideGeom:
    """getSubSpace of one side over the component's candidate rays (distinct cells)."""

    rays: np.ndarray  # (r,) bool over the component's candidate rays
    normals: np.ndarray  # (h, 3) half-space normals, signed for the component
    axes: list[tuple[np.ndarray, np.ndarray]]  # concentric (e, o)
    screwed: list[tuple[np.ndarray, np.ndarray]]  # screwed (e, o)
    axis_both: list[bool] = field(default_factory=list)  # per axis: both ways allowed
    samples: np.ndarray | None = None  # (n,) bool over the samples, computed on demand


@dataclass
class State:
    """Removed and unscrewed components of the model during planning."""

    removed: set[str] = field(default_factory=set)
    unscrewed: set[str] = field(default_factory=set)

    def copy(self) -> State:
        return State(set(self.removed), set(self.unscrewed))


class Answer:
    """Eq. (1) and the sdof of one component in one state.

    ``rays`` ((k, 3) allowed exact candidate rays) and ``normals`` ((h, 3) active
    half-space normals, distinct) are numpy arrays, built on first use when the answer
    comes from a re-query (most answers only ever need their sdof).
    """

    __slots__ = ("sdof", "_rays", "_normals", "confined", "rotation_axis", "rotation_origin", "active", "_src")

    def __init__(self, sdof: str, rays, normals, confined: bool, rotation_axis, rotation_origin, active: list[str]):
        self.sdof = sdof
        self._rays, self._normals = rays, normals
        self.confined = confined  # an axis or screwed feature holds it: no random sample is allowed
        self.rotation_axis = rotation_axis
        self.rotation_origin = rotation_origin
        self.active = active  # present neighbours
        self._src = None

    @classmethod
    def of_cells(cls, sdof: str, c: Compiled, ray_bits: int, half_bits: int, confined: bool, rax, rorg,
                 active: list[str]) -> Answer:
        ans = cls(sdof, None, None, confined, rax, rorg, active)
        ans._src = (c, ray_bits, half_bits)
        return ans

    @property
    def rays(self) -> np.ndarray:
        if self._rays is None:
            c, ray_bits, _ = self._src
            self._rays = c.ray_array(ray_bits)
        return self._rays

    @property
    def normals(self) -> np.ndarray:
        if self._normals is None:
            c, _, half = self._src
            self._normals = np.array([c.cells[i].et for i in c.ray_indices(half)], dtype=np.float64).reshape(-1, 3)
        return self._normals


def unit(v) -> np.ndarray:
    e = np.asarray(v, dtype=np.float64)
    return e / np.linalg.norm(e)


def _cross(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Row-wise cross product with broadcasting (np.cross costs ~20x more on small arrays)."""
    x, y = np.broadcast_arrays(np.atleast_2d(x), np.atleast_2d(y))
    return np.stack([x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1], x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2],
                     x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]], axis=1)


def dedupe_rays(rays: np.ndarray) -> np.ndarray:
    """Distinct rays, first occurrences in order (a set of rounded keys: np.unique with
    axis=0 costs ~100 us on a few dozen rays)."""
    seen, keep = set(), []
    for i, k in enumerate(map(tuple, ray_keys(rays).tolist())):
        if k not in seen:
            seen.add(k)
            keep.append(i)
    return rays[keep]
