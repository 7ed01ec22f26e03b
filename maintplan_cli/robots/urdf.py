"""URDF robots via yourdfpy (optional extra ``urdf``): the serial chain root -> tip.

Each movable joint becomes ``T_i = A_i J(q_i)`` with ``A_i`` the fixed transforms
since the previous joint (its own origin included); fixed joints after the last one
become the flange (``tool``). Collision geometry: each moving link's collision
elements (box, cylinder, sphere or mesh, loaded with trimesh; ``package://`` paths are
looked up beside the URDF's folders) give, for their convex hull, a minimum-volume
oriented box (stage 2) and a row of spheres along its long axis (stage 1), each just
large enough for the hull inside its slab (:func:`_fit`); a link with no loadable
geometry gets spheres of 5 cm along its segment. Joint limits from ``<limit>``; continuous joints get +-2 pi.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.robots.robot import Robot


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


def _primitive(g):
    """A URDF box/cylinder/sphere as a polyhedron that contains it (its faces touch it from outside)."""
    import trimesh

    if g.box is not None:
        return trimesh.creation.box(extents=np.asarray(g.box.size, float))
    if g.cylinder is not None:
        n = 32  # a 32-gon circumscribing the circle: radius / cos(pi / n)
        return trimesh.creation.cylinder(radius=g.cylinder.radius / np.cos(np.pi / n), height=g.cylinder.length,
                                         sections=n)
    if g.sphere is not None:
        m = trimesh.creation.icosphere(subdivisions=2)
        inner = float(np.min(np.abs(np.einsum("ij,ij->i", m.face_normals, m.triangles[:, 0]))))
        return m.apply_scale(g.sphere.radius / inner)  # the face planes' nearest distance = the radius
    return None


def _link_points(link, urdf_dir: Path) -> np.ndarray | None:
    """Vertices (n, 3) in the link frame of a polyhedron per collision element that contains it, or None."""
    import trimesh

    pts = []
    for col in link.collisions or []:
        g, T = col.geometry, np.eye(4) if col.origin is None else np.asarray(col.origin)
        m = _primitive(g)
        if m is not None:
            local = m.vertices
        elif g.mesh is not None:
            path = _resolve(g.mesh.filename, urdf_dir)
            if path is None:
                continue
            try:
                local = trimesh.load(path, force="mesh").vertices
            except Exception:  # an unreadable mesh: fall back to segment spheres
                continue
            local = local * np.asarray(g.mesh.scale if g.mesh.scale is not None else [1, 1, 1], float)
        else:
            continue
        pts.append(np.asarray(local, float) @ T[:3, :3].T + T[:3, 3])
    return np.vstack(pts) if pts else None


def _fit(points: np.ndarray):
    """Stage-1 spheres and the stage-2 box of one link, both containing the points' convex hull.

    The box is trimesh's minimum-volume oriented box. The spheres sit on its long axis, one
    per slab as long as the box is thick; each one's radius reaches the farthest point of
    the hull inside its slab: a hull vertex there, or where a hull edge crosses a slab face.
    Returns (centres (k, 3), radii (k,), box pose (4, 4), half extents (3,)), link frame.
    """
    import trimesh

    to_origin, ext = trimesh.bounds.oriented_bounds(points)
    pose = np.linalg.inv(to_origin)
    hull = trimesh.convex.convex_hull(points)
    V = trimesh.transform_points(hull.vertices, to_origin)
    E = hull.edges_unique
    h = 0.5 * np.asarray(ext, float)
    ax = int(np.argmax(h))
    oth = [a for a in range(3) if a != ax]
    k = max(int(np.ceil(2 * h[ax] / max(2 * h[oth[0]], 2 * h[oth[1]], 1e-3))), 1)
    cuts = np.linspace(-h[ax], h[ax], k + 1)
    a, b = V[E[:, 0]], V[E[:, 1]]
    cross = []  # where the hull's edges meet the slab faces
    for t in cuts[1:-1]:
        da, db = a[:, ax] - t, b[:, ax] - t
        hit = da * db < 0
        w = (da[hit] / (da[hit] - db[hit]))[:, None]
        cross.append(a[hit] + w * (b[hit] - a[hit]))
    X = np.vstack([V, *cross])
    centres, radii = [], []
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        inside = X[(X[:, ax] >= lo - 1e-9) & (X[:, ax] <= hi + 1e-9)]
        c = np.zeros(3)
        c[ax] = 0.5 * (lo + hi)
        if len(inside):
            c[oth] = 0.5 * (inside[:, oth].min(axis=0) + inside[:, oth].max(axis=0))
            r = float(np.max(np.linalg.norm(inside - c, axis=1)))
        else:
            r = 0.5 * (hi - lo)
        centres.append(c)
        radii.append(r + 1e-4)
    C = trimesh.transform_points(np.array(centres), pose)
    return C, np.array(radii), pose, h


# element -> (attribute, how many numbers it holds), for the elements the chain and its geometry use
_NUMBERS = {"origin": (("xyz", 3), ("rpy", 3)), "axis": (("xyz", 3),), "box": (("size", 3),),
            "mesh": (("scale", 3),), "cylinder": (("radius", 1), ("length", 1)), "sphere": (("radius", 1),),
            "limit": (("lower", 1), ("upper", 1), ("velocity", 1), ("effort", 1))}
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


def _check_urdf(p: Path) -> None:
    """The URDF's own mistakes as ``file:line[:col]: what to fix`` (yourdfpy reports them
    without a place, or as an unrelated exception)."""
    from lxml import etree

    try:
        root = etree.parse(str(p), etree.XMLParser(remove_comments=True)).getroot()
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (exc.lineno, 0)
        raise InputError(f"{p}:{line}:{col}: not well-formed XML: {exc.msg}") from None
    if root.tag != "robot":
        raise InputError(f"{p}:{root.sourceline}: the root element is <{root.tag}>, expected <robot>")
    links = {lk.get("name") for lk in root.findall("link")}
    for el in root.iter(*_NUMBERS):
        for attr, k in _NUMBERS[el.tag]:
            v = el.get(attr)
            if v is None:
                continue
            try:
                ok = len([float(x) for x in v.split()]) == k
            except ValueError:
                ok = False
            if not ok:
                raise InputError(f"{p}:{el.sourceline}: <{el.tag} {attr}=\"{v}\">: expected {k} number{'s' * (k > 1)}")
    for j in root.findall("joint"):
        name, where = j.get("name"), f"{p}:{j.sourceline}: <joint name=\"{j.get('name')}\">"
        if not name:
            raise InputError(f"{p}:{j.sourceline}: <joint> has no name attribute")
        if j.get("type") not in _JOINT_TYPES:
            raise InputError(f"{where}: type {j.get('type')!r} is not a URDF joint type ({', '.join(_JOINT_TYPES)})")
        for role in ("parent", "child"):
            e = j.find(role)
            if e is None or not e.get("link"):
                raise InputError(f"{where}: needs a <{role} link=\"...\"/> element")
            if e.get("link") not in links:
                raise InputError(f"{p}:{e.sourceline}: <{role} link=\"{e.get('link')}\"> of joint {name!r}: no <link> of that name")


def load_urdf(path: str | Path, tip: str | None = None, *, geometry: bool = True) -> Robot:
    """``geometry=False``: the chain only (a caller that sets the bodies itself, e.g. from a
    spherized URDF, skips fitting them to the collision elements)."""
    import logging

    try:
        import yourdfpy
    except ImportError:
        raise InputError("URDF robots need the 'urdf' extra: pip install 'maintplan[urdf]'") from None
    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: URDF file not found")
    _check_urdf(p)
    log = logging.getLogger("yourdfpy")
    level = log.level
    log.setLevel(logging.CRITICAL)  # its parser logs each problem on stderr before raising it
    try:
        u = yourdfpy.URDF.load(str(p), load_meshes=False, build_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # lxml XMLSyntaxError (with its line), missing elements, bad values
        line = getattr(exc, "lineno", None)
        where = f"{p}:{line}" if line else str(p)
        raise InputError(f"{where}: URDF does not load ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
    finally:
        log.setLevel(level)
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
              jtype=np.array(jt, np.int64), limits=np.array(lim), tool=acc, joint_names=names,
              link_names=[chain[0].parent if chain else "base", *child_links, tip])
    if geometry:
        _geometry(r, [links[c] for c in child_links], p.parent)
    return r


def _geometry(r: Robot, links, urdf_dir: Path) -> None:
    n = r.A.shape[0]
    F = r.frames(np.clip(np.zeros(n), r.limits[:, 0], r.limits[:, 1]))[0]
    rows, rad = [], []
    for i, link in enumerate(links, start=1):
        P = _link_points(link, urdf_dir)
        if P is None:  # spheres of 5 cm along the segment to the next joint
            L = float(np.linalg.norm(F[i][:3, 3] - F[i - 1][:3, 3]))
            k = max(int(np.ceil(L / 0.05)), 1)
            for t in np.linspace(1.0 / k, 1.0, k):
                rows.append([1, i, t, 0, 0, 0, i])
                rad.append(0.05)
            continue
        C, R, _T, _h = _fit(P)
        for pnt, radius in zip(C, R):
            rows.append([0, i, 0, *pnt, i])
            rad.append(float(radius))
    r.spheres, r.sphere_r = np.array(rows, float).reshape(-1, 7), np.array(rad, float)
