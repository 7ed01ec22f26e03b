"""URDF robots via yourdfpy (optional extra ``urdf``): the serial chain root -> tip.

Each movable joint becomes ``T_i = A_i J(q_i)`` with ``A_i`` the fixed transforms
since the previous joint (its own origin included); fixed joints after the last one
become the flange (``tool``). Collision geometry: each moving link's collision
elements (box, cylinder, sphere or mesh, loaded with trimesh; ``package://`` paths are
looked up beside the URDF's folders) give an oriented box in the link frame and the
spheres that cover it; a link with no loadable geometry gets spheres of 5 cm along
its segment. Joint limits from ``<limit>``; continuous joints get +-2 pi.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.pathplan.robots import Robot


def _resolve(filename: str, urdf_dir: Path) -> Path | None:
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        for parent in [urdf_dir, *urdf_dir.parents]:
            cand = parent / rest
            if cand.exists():
                return cand
            # package name then path inside it
            cand = parent / rest.split("/", 1)[-1]
            if cand.exists():
                return cand
        return None
    p = Path(filename)
    p = p if p.is_absolute() else urdf_dir / p
    return p if p.exists() else None


def _link_bounds(link, urdf_dir: Path):
    """Axis-aligned bounds (lo, hi) of a link's collision geometry in the link frame, or None."""
    import trimesh

    pts = []
    for col in link.collisions or []:
        g, T = col.geometry, np.eye(4) if col.origin is None else np.asarray(col.origin)
        if g.box is not None:
            h = 0.5 * np.asarray(g.box.size, float)
            local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        elif g.cylinder is not None:
            r, L = g.cylinder.radius, g.cylinder.length
            local = np.array([[sx * r, sy * r, sz * L / 2] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        elif g.sphere is not None:
            r = g.sphere.radius
            local = np.array([[sx * r, sy * r, sz * r] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        elif g.mesh is not None:
            path = _resolve(g.mesh.filename, urdf_dir)
            if path is None:
                continue
            try:
                m = trimesh.load(path, force="mesh")
            except Exception:  # an unreadable mesh: fall back to segment spheres
                continue
            scale = np.asarray(g.mesh.scale if g.mesh.scale is not None else [1, 1, 1], float)
            local = np.asarray(m.bounds, float)
            local = np.array([[x, y, z] for x in local[:, 0] for y in local[:, 1] for z in local[:, 2]]) * scale
        else:
            continue
        pts.append(local @ T[:3, :3].T + T[:3, 3])
    if not pts:
        return None
    P = np.vstack(pts)
    return P.min(axis=0), P.max(axis=0)


def load_urdf(path: str | Path, tip: str | None = None) -> Robot:
    try:
        import yourdfpy
    except ImportError:
        raise InputError("URDF robots need the 'urdf' extra: pip install 'maintplan[urdf]'") from None
    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: URDF file not found")
    try:
        u = yourdfpy.URDF.load(str(p), load_meshes=False, build_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # lxml XMLSyntaxError (with its line), missing elements, bad values
        line = getattr(exc, "lineno", None)
        where = f"{p}:{line}" if line else str(p)
        raise InputError(f"{where}: URDF does not load ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
    joints = {j.child: j for j in u.robot.joints}
    links = {lk.name: lk for lk in u.robot.links}
    if not links:
        raise InputError(f"{p}: URDF has no <link> elements")
    children = {}
    for j in u.robot.joints:
        children.setdefault(j.parent, []).append(j)

    def movable_depth(name):
        j, d = joints.get(name), 0
        while j is not None:
            d += j.type != "fixed"
            j = joints.get(j.parent)
        return d

    leaves = [n for n in links if n not in children]
    if tip is None:  # the flange by its usual names, else the deepest leaf (grippers' fingers excluded)
        named = [n for n in ("tool0", "panda_hand_tcp", "panda_hand", "panda_link8", "ee_link") if n in links]
        arms = [n for n in leaves if "finger" not in n] or leaves
        tip = named[0] if named else max(arms, key=lambda n: (movable_depth(n), n))
    if tip not in links:
        raise InputError(f"{p}: no link named {tip!r} (the chain's tip)")
    chain, name = [], tip
    while name in joints:
        chain.append(joints[name])
        name = joints[name].parent
    chain.reverse()
    A, axes, jt, lim, names, child_links, acc = [], [], [], [], [], [], np.eye(4)
    for j in chain:
        T = np.eye(4) if j.origin is None else np.asarray(j.origin, float)
        acc = acc @ T
        if j.type == "fixed":
            continue
        if j.type not in ("revolute", "continuous", "prismatic"):
            raise InputError(f"{p}: <joint name=\"{j.name}\"> type {j.type!r} is not supported (revolute, continuous, prismatic, fixed)")
        ax = np.asarray(j.axis if j.axis is not None else [1, 0, 0], float)
        axes.append(ax / np.linalg.norm(ax))
        jt.append(1 if j.type == "prismatic" else 0)
        if j.type == "continuous" or j.limit is None or j.limit.lower is None:
            lim.append([-2 * np.pi, 2 * np.pi])
        else:
            lim.append([float(j.limit.lower), float(j.limit.upper)])
        A.append(acc)
        acc = np.eye(4)
        names.append(j.name)
        child_links.append(j.child)
    n = len(A)
    if n == 0:
        raise InputError(f"{p}: the chain to {tip!r} has no movable joint")
    r = Robot(name=p.stem, A=np.array(A), B=np.tile(np.eye(4), (n, 1, 1)), axis=np.array(axes),
              jtype=np.array(jt, np.int64), limits=np.array(lim), tool=acc, joint_names=names)
    _geometry(r, [links[c] for c in child_links], p.parent)
    return r


def _geometry(r: Robot, links, urdf_dir: Path) -> None:

    n = r.A.shape[0]
    F = r.frames(np.clip(np.zeros(n), r.limits[:, 0], r.limits[:, 1]))[0]
    rows, rad, bpose, bhalf, bframe, blink = [], [], [], [], [], []
    for i, link in enumerate(links, start=1):
        b = _link_bounds(link, urdf_dir)
        if b is None:  # spheres of 5 cm along the segment to the next joint
            L = float(np.linalg.norm(F[i][:3, 3] - F[i - 1][:3, 3]))
            k = max(int(np.ceil(L / 0.05)), 1)
            for t in np.linspace(1.0 / k, 1.0, k):
                rows.append([1, i, t, 0, 0, 0, i])
                rad.append(0.05)
            continue
        lo, hi = b
        c, h = 0.5 * (lo + hi), 0.5 * (hi - lo)
        ax = int(np.argmax(h))
        other = [a for a in range(3) if a != ax]
        dmax = max(h[other[0]], h[other[1]], 1e-3)
        k = max(int(np.ceil(2 * h[ax] / dmax)), 1)
        delta = 2 * h[ax] / k
        radius = float(np.sqrt(h[other[0]] ** 2 + h[other[1]] ** 2 + (0.5 * delta) ** 2))
        for s in np.linspace(-h[ax] + 0.5 * delta, h[ax] - 0.5 * delta, k):
            pnt = c.copy()
            pnt[ax] += s
            rows.append([0, i, 0, *pnt, i])
            rad.append(radius)
        T = np.eye(4)
        T[:3, 3] = c
        bpose.append(T)
        bhalf.append(h)
        bframe.append(i)
        blink.append(i)
    r.spheres, r.sphere_r = np.array(rows, float).reshape(-1, 7), np.array(rad, float)
    r.box_pose = np.array(bpose).reshape(-1, 4, 4)
    r.box_half = np.array(bhalf, float).reshape(-1, 3)
    r.box_frame, r.box_link = np.array(bframe, np.int64), np.array(blink, np.int64)
