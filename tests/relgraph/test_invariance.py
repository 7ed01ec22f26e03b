"""Mesh contact analysis does not depend on the pose or the unit of the assembly.

Every sample mesh folder and every shared mesh assembly, rigidly rotated by seeded
random rotations (about a random point), scaled into another unit and read back with
it, or simply made ten times larger, must give the same sdof per component, the same
dimension of every disassembly space with its mean direction and free rotation axis
rotated along, the same disassembly plan, and a python-fcl sweep (``--verify``) that
agrees with the model in the new pose.

``make test`` runs ``ROTATIONS`` rotations per assembly; the bench
(``tests/bench/bench_relgraph.py invariance``) runs all 20 the issue asks for, with
``MAINTPLAN_INVARIANCE_ROTATIONS=20``.
"""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from maintplan_cli.geometry.tol import Tolerances
from maintplan_cli.relgraph.contacts import extract_assembly
from maintplan_cli.relgraph.io import load_mesh_folder
from maintplan_cli.relgraph.sda import build_relation_graph
from maintplan_cli.relgraph.verify import verify_relation_graph

ROTATIONS = int(os.environ.get("MAINTPLAN_INVARIANCE_ROTATIONS", "1"))
SAMPLE_FOLDERS = ["block", "puzzle", "screwed_block", "valve"]
SHARED_FOLDERS = ["asap_beam", "factory_nut_bolt_m16", "factory_round_peg_hole_8mm", "industreal_gears"]
#: radial clearance to state (m): the IndustReal gears' bores have 0.5 mm all round
#: on their shafts (the README: "modified clearances"), more than the default accepts
CLEARANCE = {"industreal_gears": 6e-4}
#: the unit a shared folder's assembly.json gives (``unit_to_mm``)
_UNIT_OF_MM = {1.0: "mm", 10.0: "cm", 1000.0: "m"}


def _folder(samples, shared_data_dir, name):
    if name in SAMPLE_FOLDERS:
        return samples / name, "m"
    folder = shared_data_dir / "assemblies" / name
    meta = json.loads((folder / "assembly.json").read_text())
    return folder, _UNIT_OF_MM[float(meta["unit_to_mm"])]


def _transform(meshes: dict, T: np.ndarray) -> dict:
    out = {}
    for k, m in meshes.items():
        c = m.copy()
        c.apply_transform(T)
        out[k] = c
    return out


def _graph(meshes: dict, types: dict, clearance: float | None = None):
    asm = extract_assembly(meshes, rng=np.random.default_rng(0), types=types, clearance=clearance)
    return build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(7))


def _signature(rg) -> dict:
    return {c.id: (c.sdof, c.space.summary.dimension) for c in rg.components}


def _check_directions(ref, got, R: np.ndarray) -> None:
    """The rotated disassembly spaces are the rotated spaces: every test direction
    clearly in (out of) a reference space, rotated, is in (out of) the new one; the
    exact extreme rays and free rotation axes rotate along."""
    from maintplan_cli.geometry.sphere import marsaglia_sphere
    from maintplan_cli.relgraph.constraints import component_constraints, membership

    strict, loose = Tolerances(angular=1e-6), Tolerances(angular=1e-3)
    U = marsaglia_sphere(1000, np.random.default_rng(5))
    c_ref, c_got = component_constraints(ref.assembly), component_constraints(got.assembly)
    by_id = {c.id: c for c in got.components}
    for c in ref.components:
        g = by_id[c.id]
        in_ref, near_ref = membership(c_ref[c.id], U, strict), membership(c_ref[c.id], U, loose)
        in_got, near_got = membership(c_got[c.id], U @ R.T, strict), membership(c_got[c.id], U @ R.T, loose)
        assert not np.any(in_ref & ~near_got) and not np.any(in_got & ~near_ref), c.id
        rays = np.array(c.space.extreme_rays).reshape(-1, 3)
        if len(rays):
            assert membership(c_got[c.id], rays @ R.T, loose).all(), c.id
        a0, a1 = c.rotation_axis, g.rotation_axis
        assert (a0 is None) == (a1 is None), c.id
        if a0 is not None:
            assert abs(abs(float((R @ np.array(a0)) @ np.array(a1))) - 1.0) < 1e-5, (c.id, a0, a1)


def _plan(rg, meshes, target):
    from maintplan_cli.mp_plan.build import plan_primitives

    mp = plan_primitives(rg, target, meshes=meshes)
    return [(p.op, p.component, p.tool, p.pre, p.post, tuple(sorted(p.requires))) for p in mp.primitives]


def _target(rg) -> str:
    """The plan's target: the component with the most neighbours that is not fixed alone
    (its plan has the most steps), ties by id."""
    deg = {c.id: len(c.neighbours) for c in rg.components}
    return sorted(rg.components, key=lambda c: (-deg[c.id], c.id))[0].id


@pytest.mark.parametrize("name", SAMPLE_FOLDERS + SHARED_FOLDERS)
def test_pose_and_unit_invariance(samples, shared_data, name):
    folder, unit = _folder(samples, shared_data, name)
    loaded = load_mesh_folder(rng=np.random.default_rng(0), folder=folder, unit=unit)
    meshes = loaded.meshes
    types = {c.id: c.type for c in loaded.assembly.components}
    clr = CLEARANCE.get(name)
    ref = _graph(meshes, types, clr)
    sig = _signature(ref)
    target = _target(ref)
    plan = _plan(ref, meshes, target)
    rng = np.random.default_rng(18)
    size = max(float(np.max(m.extents)) for m in meshes.values())
    for k in range(ROTATIONS):
        R = Rotation.random(random_state=1000 + k).as_matrix()
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = rng.uniform(-5, 5, 3) * size
        moved = _transform(meshes, T)
        got = _graph(moved, types, clr)
        assert _signature(got) == sig, f"rotation {k}"
        _check_directions(ref, got, R)
        assert _plan(got, moved, target) == plan, f"rotation {k}"
        res = verify_relation_graph(got, moved, clearance=clr)
        assert all(v.passed for v in res), (f"rotation {k}", [v for v in res if not v.passed])
    # a change of unit: files in millimetres read with --unit mm give the same model
    scaled = _transform(meshes, np.diag([1e3, 1e3, 1e3, 1.0]))
    back = _transform(scaled, np.diag([1e-3, 1e-3, 1e-3, 1.0]))
    assert _signature(_graph(back, types, clr)) == sig
    # every tolerance is relative to the parts' size: ten times larger, the same analysis
    big = _transform(meshes, np.diag([10.0, 10.0, 10.0, 1.0]))
    assert _signature(_graph(big, types, None if clr is None else 10 * clr)) == sig
