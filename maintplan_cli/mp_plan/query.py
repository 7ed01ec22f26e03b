"""The planner's re-query of the relation analysis (the pre-processor query of §III.A.1).

After every primitive the relational model changes: a ``pull`` removes the component
and with it its connections; a ``twist`` that unscrews a part rewrites its ``screwed``
features as ``concentric`` ones on the same axis. :class:`RelationQuery` answers, for
a component in such a modified model, Eq. (1) and the sdof rule of the relation graph
stage: the cells of ``relgraph.subspace.get_sub_space`` with that module's tolerance
tests, ``relgraph.classify.dimension`` and ``classify``, over the relation graph's
stored direction set.

How a re-query stays cheap
--------------------------
* Each component is compiled once (:mod:`maintplan_cli.mp_plan.cells`): its candidate
  rays, its distinct cells and, per side (one connection seen from it, as modelled and
  with the screw twisted out), the cells it contributes and the rays it allows, all as
  Python ``int`` bitsets.
* A component's answer depends only on which of *its* neighbours are gone and which of
  its screwed partners are twisted out, so the cache key is the component and those two
  small sets (``neighbours & removed``): a ``pull`` invalidates nothing but the answers
  of the removed part's neighbours, because only their keys change.
* On a miss the allowed rays are the AND of the active sides' ray bitsets, and the
  rank of Eq. (1)'s set is cached per distinct *cell set* (the OR of the sides' cell
  bitsets), which many states share: removing a neighbour whose cells another
  neighbour repeats changes nothing.

``tests/mp_plan/test_query.py`` checks the answers against
``relgraph.sda.analyze_components`` on rebuilt models (samples, random states).
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData, Component, Feature
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.mp_plan.answer import Answer, Side, SideGeom, State, dedupe_rays, unit  # noqa: F401 - re-exported
from maintplan_cli.mp_plan.cells import AXIS, HALF, SCREW, Compiled, compile_component
from maintplan_cli.mp_plan.rank import classify_cells, probe_margin, probe_margin_vector, rank
from maintplan_cli.mp_plan.rewrite import rewrite_unscrewed, unscrew_features  # noqa: F401 - re-exported
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.subspace import halfspace_eps, halfspaces_mask

#: allowed random samples used for the rank test: a set that any sample hits is a
#: solid cone (rank 3), which a few hundred of its samples already show; the exact
#: rays are always all included.
RANK_SAMPLES = 512

#: a probe direction at least this far (sine of the angle) inside every half-space
#: proves a solid cone that the relation graph's 10,000 samples certainly hit (a cap
#: of 0.1 rad holds ~25 of them), so the sample masks are skipped; thinner cones fall
#: back to the samples, as the relation graph does.
SOLID_MARGIN = float(np.sin(0.1))
_NO_NORMALS = np.zeros((0, 3))
#: normals up to which the interior probes run on plain floats (rays: four times as many)
SCALAR_MAX = 48


class RelationQuery:
    """Re-query of sdof and disassembly space for components of a modified model.

    Parameters
    ----------
    assembly : the relational model of the relation graph
    directions : (N, 3) float, the relation graph's stored direction set
    n_samples : how many of them are Marsaglia samples (the rest are exact rays)
    tol : tolerances (the relation graph's)

    Notes
    -----
    Every cache is a pure function of the original model, so one query object can serve
    any number of plans on the same relation graph (``plan_primitives(query=...)``).
    """

    def __init__(self, assembly: AssemblyData, directions: np.ndarray, n_samples: int, tol: Tolerances = DEFAULT):
        self.assembly = assembly
        self.tol = tol
        self.directions = np.asarray(directions, dtype=np.float64)
        self.n_samples = int(n_samples)
        self.samples = self.directions[: self.n_samples]
        self.comps: dict[str, Component] = {c.id: c for c in assembly.components}
        sides: dict[str, list[Side]] = {c.id: [] for c in assembly.components}
        for ci, con in enumerate(assembly.connections):
            feats = con.features
            scr = any(f.ssr == "screwed" for f in feats)
            sides[con.a].append(Side(con.b, ci, feats, 1.0, scr))
            sides[con.b].append(Side(con.a, ci, feats, -1.0, scr))
        self.sides = sides
        self._nb = {cid: frozenset(s.partner for s in ss) for cid, ss in sides.items()}
        self.neighbours = {cid: sorted(nb) for cid, nb in self._nb.items()}
        self._screw_nb = {cid: frozenset(s.partner for s in ss if s.screwed) for cid, ss in sides.items()}
        self._compiled: dict[str, Compiled] = {}
        self._unscrewed: dict[int, list[Feature]] = {}  # connection -> its features twisted out
        self._geom: dict[tuple[str, int, bool], SideGeom] = {}
        self._answers: dict[tuple, Answer] = {}
        self._cores: dict[tuple[str, int], tuple[np.ndarray, np.ndarray, bool, int]] = {}
        self.blockers: dict[tuple, list[frozenset[str]]] = {}  # filled by blockers.blocker_sets
        self.n_queries = 0  # answers computed (cache misses)
        self.n_cores = 0  # ranks computed (distinct cell sets)

    def fresh(self) -> RelationQuery:
        """A query on the same compiled model (sides, cells) with empty answer caches."""
        q = object.__new__(RelationQuery)
        q.__dict__.update(self.__dict__)
        q._answers, q._cores, q.blockers = {}, {}, {}
        q.n_queries = q.n_cores = 0
        return q

    # ------------------------------------------------------------------ one component
    def compiled(self, cid: str) -> Compiled:
        """The compiled cells of ``cid`` (built on first use)."""
        got = self._compiled.get(cid)
        if got is None:
            got = self._compiled[cid] = compile_component(self.sides[cid], self.tol, unscrewed=self._unscrewed)
        return got

    def candidate_rays(self, cid: str) -> np.ndarray:
        """(r, 3) exact rays of a component: the six axes, its feature axes (both signs),
        cross products of pairs of its planar normals, over all its original sides."""
        return self.compiled(cid).rays

    def side_features(self, cid: str, k: int, unscrewed: bool) -> list[Feature]:
        s = self.sides[cid][k]
        if not unscrewed:
            return s.features
        got = self._unscrewed.get(s.conn)
        if got is None:
            got = self._unscrewed[s.conn] = unscrew_features(s.features)
        return got

    def side_geom(self, cid: str, k: int, unscrewed: bool) -> SideGeom:
        """getSubSpace of side ``k`` of ``cid`` (``unscrewed``: its screw twisted out)."""
        key = (cid, k, unscrewed)
        got = self._geom.get(key)
        if got is None:
            c = self.compiled(cid)
            cells = [c.cells[i] for i in c.side_cells[(k, unscrewed)]]
            got = self._geom[key] = SideGeom(
                c.ray_bool(c.side_rays[(k, unscrewed)]),
                np.array([x.e for x in cells if x.kind == HALF], dtype=np.float64).reshape(-1, 3),
                [(x.e, x.o) for x in cells if x.kind == AXIS],
                [(x.e, x.o) for x in cells if x.kind == SCREW],
                [x.both for x in cells if x.kind == AXIS],
            )
        return got

    def side_samples(self, cid: str, k: int, unscrewed: bool) -> np.ndarray:
        """(n,) bool: the samples side ``k`` allows (none when an axis or screw holds it)."""
        g = self.side_geom(cid, k, unscrewed)
        if g.samples is None:
            if g.axes or g.screwed:
                g.samples = np.zeros(self.n_samples, dtype=bool)
            else:
                g.samples = halfspaces_mask(self.samples, g.normals, self.tol)
        return g.samples

    def side_allows(self, cid: str, k: int, unscrewed: bool, d) -> bool:
        """Does side ``k`` of ``cid`` allow the unit direction ``d`` (the cells' own tests)?"""
        c = self.compiled(cid)
        eps, cos_t = halfspace_eps(self.tol), math.cos(self.tol.angular)
        x, y, z = (float(v) for v in d)
        for i in c.side_cells[(k, unscrewed)]:
            cell = c.cells[i]
            if cell.kind == SCREW:
                return False
            e = cell.e
            dot = x * float(e[0]) + y * float(e[1]) + z * float(e[2])
            if cell.kind == HALF:
                if dot < -eps:
                    return False
            elif not (dot >= cos_t or (cell.both and dot <= -cos_t)):
                return False
        return True

    # ------------------------------------------------------------------ state keys
    def state_key(self, cid: str, state: State, extra_removed: tuple[str, ...] = ()) -> tuple:
        """What of ``state`` the answer for ``cid`` depends on: its removed neighbours and
        its twisted-out screw partners (``True``: it is itself twisted out)."""
        nb = self._nb[cid]
        rem = nb & state.removed
        if extra_removed:
            rem = rem | nb.intersection(extra_removed)
        uns = True if cid in state.unscrewed else self._screw_nb[cid] & state.unscrewed
        return cid, rem, uns

    def _active(self, cid: str, rem: frozenset, uns) -> list[tuple[int, bool]]:
        return [(k, s.screwed and (uns is True or s.partner in uns))
                for k, s in enumerate(self.sides[cid]) if s.partner not in rem]

    def active_sides(self, cid: str, state: State) -> list[tuple[int, bool]]:
        """(side, unscrewed) of the connections of ``cid`` whose partner is present."""
        _, rem, uns = self.state_key(cid, state)
        return self._active(cid, rem, uns)

    # ------------------------------------------------------------------ Eq. (1) + sdof
    def dimension(self, normals: np.ndarray, ok_rays: np.ndarray, confined: bool, *, distinct: bool = False) -> int:
        """Rank of the allowed set, as the relation graph computes it.

        Notes
        -----
        With an axis or screwed feature no sample is allowed: the rank of the allowed
        rays. With half-spaces only, probes decide whether the cone has an interior
        without the 10,000-sample mask: a pointed cone's extreme rays are cross products
        of its normals (candidate rays), so the sum of the allowed rays is inside when
        there is an inside; a wedge (coplanar normals, lineality L) has its edges among
        ``L x n``; a half-space contains its normal. A probe at least SOLID_MARGIN
        inside means samples are certainly allowed (rank 3); none strictly inside means
        no sample can be (rank of the rays); only thin cones in between take the samples.
        """
        if confined or len(normals) == 0:
            if confined and len(ok_rays) and 2 * self.tol.angular < cl.FLATNESS / 10:
                return 1  # rays within tol of one axis: relgraph's rank test gives 1
            return cl.dimension(ok_rays) if confined else 3
        uniq = normals if distinct else dedupe_rays(normals)
        return self._cone_rank(uniq.tolist(), ok_rays.tolist(), lambda: (uniq, ok_rays))

    def _cone_rank(self, uniq: list, ok: list, arrays) -> int:
        """Rank of a cone of distinct half-spaces ``uniq`` with allowed exact rays ``ok``
        (plain floats; ``arrays()`` gives both as numpy arrays for the large or thin cases)."""
        eps = halfspace_eps(self.tol)
        small = len(uniq) <= SCALAR_MAX and len(ok) <= 4 * SCALAR_MAX
        margin = probe_margin(uniq, ok, eps) if small else probe_margin_vector(*arrays(), eps)
        if margin >= SOLID_MARGIN:
            return 3
        if margin <= 1e-9:
            got = rank(ok, cl.FLATNESS) if small else None
            return cl.dimension(arrays()[1]) if got is None else got
        un, ok_rays = arrays()
        smask = halfspaces_mask(self.samples, un, self.tol)  # a thin cone: do as the samples do
        if smask.any():
            return cl.dimension(np.concatenate([self.samples[smask][:RANK_SAMPLES], ok_rays]))
        return cl.dimension(ok_rays)

    def _core(self, cid: str, c: Compiled, bits: int, ray_bits: int) -> tuple[list, bool, int]:
        """(allowed rays as tuples, confined, rank) of one set of cells."""
        key = (cid, bits)
        got = self._cores.get(key)
        if got is None:
            self.n_cores += 1
            confined = bool(bits & (c.axis_bits | c.screw_bits))
            ok = [c.ray_tuples[i] for i in c.ray_indices(ray_bits)]
            if confined:
                dim = 0 if not ok else (1 if 2 * self.tol.angular < cl.FLATNESS / 10 else cl.dimension(np.array(ok)))
            else:
                half = c.ray_indices(bits & c.half_bits)
                uniq = [c.cells[i].et for i in half]
                dim = 3 if not uniq else self._cone_rank(
                    uniq, ok, lambda: (np.array(uniq, dtype=np.float64).reshape(-1, 3), c.ray_array(ray_bits)))
            got = self._cores[key] = (ok, confined, dim)
        return got

    def query(self, cid: str, state: State, *, extra_removed: tuple[str, ...] = ()) -> Answer:
        """sdof and allowed directions of ``cid`` in ``state`` (minus ``extra_removed``)."""
        key = self.state_key(cid, state, extra_removed)
        got = self._answers.get(key)
        if got is not None:
            return got
        return self._answer(key)

    def _answer(self, key: tuple) -> Answer:
        self.n_queries += 1
        cid, rem, uns = key
        c = self.compiled(cid)
        act = self._active(cid, rem, uns)
        if not act:
            ans = self._answers[key] = Answer("free", c.rays, _NO_NORMALS, False, None, None, [])
            return ans
        bits, ray_bits = 0, (1 << len(c.rays)) - 1
        order: dict[int, None] = {}
        for a in act:
            bits |= c.side_bits[a]
            ray_bits &= c.side_rays[a]
            order.update(dict.fromkeys(c.side_cells[a]))
        ok, confined, dim = self._core(cid, c, bits, ray_bits)
        cells = [c.cells[i] for i in order]
        sdof, held, sign = classify_cells(dim, ok[0] if ok else None, [x for x in cells if x.kind == AXIS],
                                          [x for x in cells if x.kind == SCREW], self.tol)
        rax = rorg = None
        if held is not None:
            rax, rorg = (np.array(ok[0]) * float(sign)) if sdof == "fits" else held.e, held.o
        sides = self.sides[cid]
        ans = self._answers[key] = Answer.of_cells(sdof, c, ray_bits, bits & c.half_bits, confined, rax, rorg,
                                                   [sides[k].partner for k, _ in act])
        return ans

    def allowed_samples(self, ans: Answer) -> np.ndarray:
        """(k, 3) the samples inside an answer's disassembly space (for poses)."""
        if ans.confined:
            return np.zeros((0, 3))
        if len(ans.normals) == 0:
            return self.samples
        return self.samples[halfspaces_mask(self.samples, ans.normals, self.tol)]
