"""Exact B-rep faces of a STEP part: planes, cylinders, cones, and the rest.

:func:`part_faces` lists a shape's faces in ``TopExp_Explorer`` order (the order of
``cad.step.tessellate``'s face index) with their surface type and parameters, in
metres in the part's frame. :func:`exact_normal_fn` gives the contact analysis the
exact surface normal at any sample (a plane's normal, a cylinder's radial direction, a
cone's normal) instead of the normal of the triangle the sample fell on, and
:func:`curved_triangles` which triangles lie on curved faces.

:func:`fastener_kind` tells a fastener by its geometry: a screw is a solid of
revolution about one axis (every cylinder and cone on it, every plane across it, the
drive recess aside) longer than its shank is wide, with a head wider than the shank;
a nut is a short part with a coaxial bore and a hexagonal (or round) outside; a thread
is a modelled helical face, or an ISO designation (``M6``) in the product name.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

PLANE, CYLINDER, CONE, OTHER, ROUND = "plane", "cylinder", "cone", "other", "round"
_THREAD = re.compile(r"(?<![A-Za-z0-9])M(\d+(?:\.\d+)?)(?![0-9.])")  # ISO: a capital M
#: ISO 261 coarse series: nominal diameters (mm) a fitted diameter is matched to
ISO_COARSE = (1.6, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 14, 16, 20, 24, 30, 36, 42, 48)


@dataclass
class BrepFace:
    """One B-rep face.

    Attributes
    ----------
    kind : plane | cylinder | cone | round (sphere, torus) | other (B-spline, sweep)
    axis : (3,) unit normal (plane, outward) or axis (cylinder, cone)
    point : (3,) a point on the plane / axis, m
    radius : cylinder radius, cone reference radius, m (0 for planes)
    semi_angle : cone semi-angle, rad
    area : m^2
    """

    kind: str
    axis: np.ndarray
    point: np.ndarray
    radius: float
    semi_angle: float
    area: float


def part_faces(shape) -> list[BrepFace]:
    """The faces of ``shape`` in explorer order (module notes)."""
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.BRepGProp import BRepGProp
    from OCP.GeomAbs import GeomAbs_Cone, GeomAbs_Cylinder, GeomAbs_Plane, GeomAbs_Sphere, GeomAbs_Torus
    from OCP.GProp import GProp_GProps
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    out = []
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        face = TopoDS.Face(exp.Current())
        surf = BRepAdaptor_Surface(face, True)
        kind = surf.GetType()
        props = GProp_GProps()
        BRepGProp.SurfaceProperties_s(face, props)
        area = props.Mass() * 1e-6
        if kind == GeomAbs_Plane:
            pos = surf.Plane().Position()
            n = np.array(pos.Direction().Coord())
            if face.Orientation() == TopAbs_REVERSED:
                n = -n
            out.append(BrepFace(PLANE, n, np.array(pos.Location().Coord()) * 1e-3, 0.0, 0.0, area))
        elif kind == GeomAbs_Cylinder:
            c = surf.Cylinder()
            ax = c.Axis()
            out.append(BrepFace(CYLINDER, np.array(ax.Direction().Coord()), np.array(ax.Location().Coord()) * 1e-3,
                                c.Radius() * 1e-3, 0.0, area))
        elif kind == GeomAbs_Cone:
            c = surf.Cone()
            ax = c.Axis()
            out.append(BrepFace(CONE, np.array(ax.Direction().Coord()), np.array(ax.Location().Coord()) * 1e-3,
                                c.RefRadius() * 1e-3, c.SemiAngle(), area))
        elif kind in (GeomAbs_Sphere, GeomAbs_Torus):  # balls, fillets: never a thread
            out.append(BrepFace(ROUND, np.zeros(3), np.zeros(3), 0.0, 0.0, area))
        else:  # B-splines, sweeps: a modelled (helical) thread among them
            out.append(BrepFace(OTHER, np.zeros(3), np.zeros(3), 0.0, 0.0, area))
        exp.Next()
    return out


def curved_triangles(faces: list[BrepFace], tri_face: np.ndarray) -> np.ndarray:
    """(t,) bool: the triangle lies on a curved face (anything but a plane)."""
    kinds = np.array([f.kind != PLANE for f in faces] + [True])
    return kinds[np.minimum(tri_face, len(faces))]


def exact_normal_fn(faces: list[BrepFace], tri_face: np.ndarray):
    """A ``surface.sample_part`` ``exact`` callable for a part's B-rep faces.

    The normal's sense is the triangle's (outward); its direction is the surface's.
    """
    kind = [f.kind for f in faces]

    def exact(tri: np.ndarray, pts: np.ndarray, nrm: np.ndarray) -> np.ndarray:
        out = np.array(nrm, dtype=np.float64, copy=True)
        fidx = tri_face[tri]
        for k in np.unique(fidx):
            sel = np.flatnonzero(fidx == k)
            f = faces[int(k)]
            if kind[int(k)] == PLANE:
                e = np.broadcast_to(f.axis, (len(sel), 3)).copy()
            elif kind[int(k)] in (CYLINDER, CONE):
                rel = pts[sel] - f.point
                radial = rel - np.outer(rel @ f.axis, f.axis)
                norm = np.linalg.norm(radial, axis=1, keepdims=True)
                ok = norm[:, 0] > 1e-12
                u = np.where(ok[:, None], radial / np.maximum(norm, 1e-300), nrm[sel])
                if kind[int(k)] == CYLINDER:
                    e = u
                else:
                    a = f.semi_angle
                    e = math.cos(a) * u - math.sin(a) * f.axis
            else:
                continue
            s = np.where(np.einsum("ij,ij->i", e, nrm[sel]) >= 0, 1.0, -1.0)
            out[sel] = e * s[:, None]
        return out

    return exact


def thread_of_name(name: str) -> str | None:
    """An ISO metric designation in a product name (``M6``), or None."""
    m = _THREAD.search(name or "")
    return f"M{m.group(1)}" if m else None


def nearest_iso(diameter_m: float) -> str:
    """The ISO coarse designation nearest a diameter (m)."""
    d = diameter_m * 1e3
    best = min(ISO_COARSE, key=lambda x: abs(x - d))
    return f"M{best:g}"


def fastener_kind(faces: list[BrepFace], size: np.ndarray, name: str = "", vertices=None) -> tuple[str, str | None]:
    """(``screw`` | ``nut`` | ``part``, thread) from a part's B-rep (module notes).

    Parameters
    ----------
    faces : the part's faces
    size : (3,) principal extents, largest first, m
    name : product name (for an ISO designation, which also tells the thread)
    vertices : (n, 3) the part's tessellation, m (its extents along and across the axis)
    """
    cyl = [f for f in faces if f.kind in (CYLINDER, CONE)]
    if not cyl:
        return "part", None
    total = sum(f.area for f in faces) or 1.0
    # the main axis: the one carrying the most curved area
    axes: list[tuple[np.ndarray, np.ndarray, float, list]] = []
    for f in cyl:
        for i, (a, p, w, mem) in enumerate(axes):
            rel = f.point - p
            if abs(abs(float(f.axis @ a)) - 1) < 1e-6 and np.linalg.norm(rel - (rel @ a) * a) < 1e-6:
                axes[i] = (a, p, w + f.area, mem + [f])
                break
        else:
            axes.append((f.axis, f.point, f.area, [f]))
    a, p, w, members = max(axes, key=lambda t: t[2])
    helical = [f for f in faces if f.kind == OTHER]
    helical_area = sum(f.area for f in helical)
    on_axis = w + sum(f.area for f in faces if f.kind == PLANE and abs(abs(float(f.axis @ a)) - 1) < 1e-6)
    # the drive (hex socket, slot) or a hex outside may be off the axis; the rest must be on it
    revolution = (on_axis + helical_area) / total
    thread = thread_of_name(name)
    radii = sorted({round(f.radius, 7) for f in members if f.kind == CYLINDER})
    if not radii:
        return "part", None
    length, width = float(size[0]), float(size[1])
    r_small = radii[0]
    threaded = thread is not None or helical_area >= 0.05 * total
    if not threaded:
        return "part", None
    if vertices is not None:
        rel = np.asarray(vertices) - p
        t = rel @ a
        axial = float(np.ptp(t))
        across = 2.0 * float(np.max(np.linalg.norm(rel - np.outer(t, a), axis=1)))
    else:
        axial, across = length, width
    # a screw: longer along its axis than across its head, the head wider than the shank
    if revolution >= 0.6 and axial >= 1.5 * 2 * r_small and across > 2.2 * r_small and axial >= 0.9 * across:
        return "screw", thread or nearest_iso(2 * r_small)
    if axial < 0.3 * across:  # a washer, a disc
        return "part", None
    # a nut: short along its axis, a bore on the axis with planes (hex flats) around
    bore = [f for f in members if f.kind == CYLINDER and f.radius == radii[0]]
    flats = [f for f in faces if f.kind == PLANE and abs(float(f.axis @ a)) < 1e-6]
    if bore and (len(flats) == 6 or revolution >= 0.9) and float(size[2]) < 2.5 * 2 * r_small:
        return "nut", thread or nearest_iso(2 * r_small)
    return "part", None
