"""A robot's collision spheres from a URDF whose collision elements are spheres (a *spherized*
URDF, as VAMP ships for the Panda: ``panda_spherized.urdf``), every link included.

``sphere_model(robot, urdf, srdf=None, pad=None)`` returns a copy of a chain robot (from
:func:`maintplan_cli.robots.urdf.load_urdf`, the same joints) whose bodies are the URDF's spheres:
each link's spheres are carried to the chain frame that moves it through the fixed joints between
(the hand and the fingers of a gripper ride on the flange), the root link's on the base frame.
Self-collision is checked between the spheres of links that are neither adjacent (parent and child)
nor a pair the SRDF disables (``<disable_collisions link1 link2>``); links joined by fixed joints
move as one and are never checked against each other. ``pad`` (link -> m) grows a link's spheres
(:func:`mesh_pad` finds the growth that makes them bound the link's collision mesh).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError


def _load(path: Path):
    import logging

    import yourdfpy

    if not Path(path).exists():
        raise InputError(f"{path}: URDF file not found")
    log = logging.getLogger("yourdfpy")
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        return yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:
        raise InputError(f"{path}: URDF does not load ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
    finally:
        log.setLevel(level)


def srdf_disabled(path: str | Path | None, links: set[str] | None = None) -> set[frozenset]:
    """The SRDF's ``<disable_collisions>`` pairs; InputError naming a link the robot does not have."""
    if path is None:
        return set()
    from lxml import etree

    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: SRDF file not found")
    try:
        root = etree.parse(str(p)).getroot()
    except etree.XMLSyntaxError as exc:
        raise InputError(f"{p}:{exc.lineno}: not well-formed XML: {exc.msg}") from None
    out = set()
    for e in root.iter("disable_collisions"):
        a, b = e.get("link1"), e.get("link2")
        for n in (a, b):
            if links is not None and n not in links:
                raise InputError(f"{p}:{e.sourceline}: <disable_collisions> names link {n!r}, which the URDF does not have")
        out.add(frozenset((a, b)))
    return out


def link_frames(u, robot) -> dict[str, tuple[int, np.ndarray]]:
    """link -> (chain frame index, fixed transform from that frame to the link) for every link
    rigidly attached to a chain frame (through fixed joints); frame 0 is the base."""
    by_child = {j.child: j for j in u.robot.joints}
    moving = {name: i + 1 for i, name in enumerate(robot.joint_names)}
    out = {}
    for lk in u.robot.links:
        T, name = np.eye(4), lk.name
        while True:
            j = by_child.get(name)
            if j is None:  # the root: the base frame
                out[lk.name] = (0, T)
                break
            if j.type != "fixed":
                if j.name in moving:
                    out[lk.name] = (moving[j.name], T)
                break  # a link moved by a joint outside the chain is not part of this robot
            T = (np.eye(4) if j.origin is None else np.asarray(j.origin, float)) @ T
            name = j.parent
    return out


def sphere_model(robot, urdf: str | Path, srdf: str | Path | None = None, pad: dict | None = None):
    """``robot`` with the URDF's collision spheres as its bodies (see the module docstring)."""
    u = _load(Path(urdf))
    frames = link_frames(u, robot)
    links = {lk.name: lk for lk in u.robot.links}
    disabled = srdf_disabled(srdf, set(links))
    pad = pad or {}
    rows, rad, owner = [], [], []
    for name, (f, T) in frames.items():
        for col in links[name].collisions or []:
            g = col.geometry
            if g.sphere is None:
                continue
            c = (np.eye(4) if col.origin is None else np.asarray(col.origin, float))[:3, 3]
            p = T[:3, :3] @ c + T[:3, 3]
            rows.append([0, f, 0, *p, f])
            rad.append(float(g.sphere.radius) + float(pad.get(name, 0.0)))
            owner.append(name)
    if not rows:
        raise InputError(f"{urdf}: no <sphere> collision elements on the chain's links (a spherized URDF is needed)")
    # adjacency: parent and child links of any joint, and links that move as one (same frame)
    adjacent = {frozenset((j.parent, j.child)) for j in u.robot.joints}
    link_of = np.array([frames[o][0] for o in owner])
    i, j = np.triu_indices(len(owner), 1)
    keep = []
    for a, b in zip(i, j):
        la, lb = owner[a], owner[b]
        if la == lb or link_of[a] == link_of[b]:
            continue
        pair = frozenset((la, lb))
        if pair in adjacent or pair in disabled:
            continue
        keep.append((a, b))
    r = replace(robot, spheres=np.array(rows, float), sphere_r=np.array(rad, float))
    r.self_pairs = np.array(keep, np.int64).reshape(-1, 2)
    r.sphere_links = owner
    return r


def mesh_pad(robot, urdf_meshes: str | Path, *, spacing: float = 0.003, seed: int = 0) -> dict[str, float]:
    """link -> the growth (m) of its spheres that makes them contain its collision mesh from
    ``urdf_meshes`` (the robot's ordinary URDF): the largest distance of a mesh vertex or a
    surface sample (``spacing`` apart) outside the link's spheres, plus the sampling's own slack."""
    import trimesh

    from maintplan_cli.robots.urdf import _resolve

    path = Path(urdf_meshes)
    u = _load(path)
    frames = link_frames(u, robot)
    owner = getattr(robot, "sphere_links", None)
    if owner is None:
        raise InputError("mesh_pad needs a robot from sphere_model")
    out = {}
    rng = np.random.default_rng(seed)
    for lk in u.robot.links:
        if lk.name not in frames:
            continue
        f, T = frames[lk.name]
        mine = [k for k, o in enumerate(owner) if o == lk.name]
        if not mine:
            continue
        pts = []
        for col in lk.collisions or []:
            g = col.geometry
            if g.mesh is None:
                continue
            fp = _resolve(g.mesh.filename, path.parent)
            if fp is None:
                raise InputError(f"{path}: link {lk.name}: collision mesh {g.mesh.filename} not found")
            m = trimesh.load(fp, force="mesh")
            if g.mesh.scale is not None:
                m.apply_scale(np.asarray(g.mesh.scale, float))
            Tc = np.eye(4) if col.origin is None else np.asarray(col.origin, float)
            n = max(int(m.area / spacing**2), 100)
            S = np.vstack([m.vertices, trimesh.sample.sample_surface(m, n, seed=int(rng.integers(1 << 31)))[0]])
            pts.append(S @ Tc[:3, :3].T + Tc[:3, 3])
        if not pts:
            continue
        P = np.vstack(pts) @ T[:3, :3].T + T[:3, 3]  # in the chain frame, as the spheres
        C = robot.spheres[mine, 3:6]
        R = robot.sphere_r[mine]
        ex = np.min(np.linalg.norm(P[:, None, :] - C[None], axis=2) - R[None], axis=1)
        worst = float(ex.max())
        if worst > 0:
            out[lk.name] = worst + spacing
    return out
