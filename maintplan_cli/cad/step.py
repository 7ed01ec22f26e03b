"""STEP assemblies through OpenCASCADE (``OCP``, the ``step`` extra).

:func:`read_step` reads a STEP file (AP203/AP214/AP242) with its product structure
through XCAF: the tree of assemblies and parts with their names, every instance of a
part with its placement, and the file's length unit. A part (a product with a shape)
is read once however often it is placed: :class:`StepPart` holds its exact B-rep
faces (``cad.faces``) and its tessellation, in the part's own frame; an
:class:`Instance` places it.

Lengths: OpenCASCADE converts the file's unit to millimetres on reading (its
``xstep.cascade.unit``); :func:`read_step` returns metres and names the file's unit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError

#: tessellation chord error, as a fraction of the part's size (0.1 %: 0.02 mm on a
#: 20 mm screw, below the contact analysis' gap)
DEFLECTION_REL = 1e-3
#: tessellation angular deflection, rad
ANGULAR_DEFLECTION = 0.2


@dataclass
class StepPart:
    """A part (product with a shape) of a STEP file, in its own frame.

    Attributes
    ----------
    key : unique key in the file (the label's entry, e.g. ``0:1:1:3``)
    name : product name
    shape : the ``TopoDS_Shape`` (mm, OpenCASCADE's unit)
    """

    key: str
    name: str
    shape: object
    _mesh: object = None
    _faces: list | None = None

    def tessellation(self):
        """(vertices (n, 3) m, triangles (t, 3), face index per triangle (t,)), cached."""
        if self._mesh is None:
            self._mesh = tessellate(self.shape)
        return self._mesh


@dataclass
class Instance:
    """One placed occurrence of a part.

    Attributes
    ----------
    id : unique component id (the instance's name, made unique with ``_2``, ``_3``...)
    part : key of its :class:`StepPart`
    path : names from the root to the instance (the tree)
    matrix : (4, 4) placement in the assembly frame, m
    """

    id: str
    part: str
    path: list[str]
    matrix: np.ndarray


@dataclass
class StepAssembly:
    """What :func:`read_step` returns."""

    path: Path
    name: str
    unit: str
    unit_reason: str
    parts: dict[str, StepPart] = field(default_factory=dict)
    instances: list[Instance] = field(default_factory=list)

    def mesh(self, inst: Instance):
        """The instance's tessellation as a ``trimesh.Trimesh`` in the assembly frame, m."""
        import trimesh

        v, t, _ = self.parts[inst.part].tessellation()
        m = trimesh.Trimesh(vertices=v, faces=t, process=False)
        m.merge_vertices()  # faces keep their order (and their B-rep face index)
        m.apply_transform(inst.matrix)
        return m


def _require_ocp(path) -> None:
    from maintplan_cli.geometry.meshes import STEP_FIX, step_supported

    if not step_supported():
        raise InputError(f"{path}: reading STEP needs OpenCASCADE: {STEP_FIX}")


def _label_name(label) -> str:
    from OCP.TDataStd import TDataStd_Name

    attr = TDataStd_Name()
    if label.FindAttribute(TDataStd_Name.GetID_s(), attr):
        return attr.Get().ToExtString()
    return ""


def _entry(label) -> str:
    from OCP.TCollection import TCollection_AsciiString
    from OCP.TDF import TDF_Tool

    s = TCollection_AsciiString()
    TDF_Tool.Entry_s(label, s)
    return s.ToCString()


def _matrix(loc) -> np.ndarray:
    """gp_Trsf of a TopLoc_Location as a (4, 4) matrix with the translation in metres."""
    t = loc.Transformation()
    m = np.eye(4)
    for i in range(3):
        for j in range(4):
            m[i, j] = t.Value(i + 1, j + 1)
    m[:3, 3] *= 1e-3
    return m


def read_step(path: str | Path) -> StepAssembly:
    """Read a STEP file's product structure (module notes).

    Raises
    ------
    InputError : the file is missing, is not STEP, is truncated, or holds no solid
    """
    p = Path(path)
    _require_ocp(p)
    if not p.is_file():
        raise InputError(f"{p}: STEP file not found")
    head = p.read_bytes()[:64]
    if not head.lstrip().startswith(b"ISO-10303-21"):
        raise InputError(f"{p}: not a STEP file (no ISO-10303-21 header); export the assembly as STEP AP203/AP214/AP242")
    tail = p.read_bytes()[-256:]
    if b"END-ISO-10303-21" not in tail:
        raise InputError(f"{p}: STEP file is truncated (no END-ISO-10303-21); copy or export it again")
    from OCP.collections import Sequence_TDF_Label as TDF_LabelSequence
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPCAFControl import STEPCAFControl_Reader
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDF import TDF_Label
    from OCP.TDocStd import TDocStd_Document
    from OCP.TopLoc import TopLoc_Location
    from OCP.XCAFDoc import XCAFDoc_DocumentTool, XCAFDoc_ShapeTool

    from maintplan_cli.geometry.units import step_unit

    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    reader = STEPCAFControl_Reader()
    reader.SetNameMode(True)
    try:
        status = reader.ReadFile(str(p))
    except Exception as exc:  # OCP raises Standard_Failure subclasses
        raise InputError(f"{p}: STEP file does not parse ({exc}); export it again") from None
    if status != IFSelect_RetDone:
        raise InputError(f"{p}: STEP file does not parse (reader status {status}); export it again")
    if not reader.Transfer(doc):
        raise InputError(f"{p}: STEP file holds nothing OpenCASCADE can transfer; export it again")
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    unit = step_unit(p)
    out = StepAssembly(path=p, name=p.stem, unit=unit[0] if unit else "mm",
                       unit_reason=f"{p.name}: {unit[1]}" if unit else f"{p.name}: no LENGTH_UNIT (STEP default mm)")
    used: dict[str, int] = {}

    def add_part(label) -> str:
        key = _entry(label)
        if key not in out.parts:
            out.parts[key] = StepPart(key=key, name=_label_name(label) or f"part_{len(out.parts) + 1}",
                                      shape=XCAFDoc_ShapeTool.GetShape_s(label))
        return key

    def uid(name: str) -> str:
        base = "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name).strip("_") or "part"
        n = used.get(base, 0) + 1
        used[base] = n
        return base if n == 1 else f"{base}_{n}"

    def walk(label, loc: np.ndarray, path: list[str]) -> None:
        if XCAFDoc_ShapeTool.IsAssembly_s(label):
            comps = TDF_LabelSequence()
            XCAFDoc_ShapeTool.GetComponents_s(label, comps, False)
            for i in range(1, comps.Length() + 1):
                comp = comps.Value(i)
                ref = TDF_Label()
                if not XCAFDoc_ShapeTool.GetReferredShape_s(comp, ref):
                    continue
                m = loc @ _matrix(XCAFDoc_ShapeTool.GetLocation_s(comp))
                cname = _label_name(comp) or _label_name(ref)
                walk(ref, m, path + [cname])
            return
        if not _has_solid(XCAFDoc_ShapeTool.GetShape_s(label)):
            return
        key = add_part(label)
        name = path[-1] if path else out.parts[key].name
        out.instances.append(Instance(id=uid(name), part=key, path=path or [name], matrix=loc))

    roots = TDF_LabelSequence()
    tool.GetFreeShapes(roots)
    for i in range(1, roots.Length() + 1):
        root = roots.Value(i)
        name = _label_name(root)
        if roots.Length() == 1 and name:
            out.name = name
        walk(root, _matrix(TopLoc_Location()), [] if XCAFDoc_ShapeTool.IsAssembly_s(root) else [name])
    if not out.instances:
        raise InputError(f"{p}: STEP file holds no solid (only surfaces, curves or nothing); export the parts as solids")
    return out


def _has_solid(shape) -> bool:
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    return TopExp_Explorer(shape, TopAbs_SOLID).More()


def tessellate(shape, deflection_rel: float = DEFLECTION_REL):
    """Triangles of a shape through ``BRepMesh_IncrementalMesh``.

    Returns
    -------
    vertices : (n, 3) float, m (the shape's own frame)
    triangles : (t, 3) int, outward (reversed faces flipped)
    face : (t,) int, index of the B-rep face (``TopExp_Explorer`` order) of each triangle
    """
    from OCP.Bnd import Bnd_Box
    from OCP.BRep import BRep_Tool
    from OCP.BRepBndLib import BRepBndLib
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS

    box = Bnd_Box()
    BRepBndLib.Add_s(shape, box)
    lo, hi = np.array(box.CornerMin().Coord()), np.array(box.CornerMax().Coord())
    size = float(np.linalg.norm(hi - lo)) or 1.0
    BRepMesh_IncrementalMesh(shape, deflection_rel * size, False, ANGULAR_DEFLECTION, True)
    verts, tris, owner = [], [], []
    base = 0
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    k = 0
    while exp.More():
        face = TopoDS.Face(exp.Current())
        loc = TopLoc_Location()
        tri = BRep_Tool.Triangulation_s(face, loc)
        if tri is not None:
            trsf = loc.Transformation()
            n = tri.NbNodes()
            v = np.array([tri.Node(i).Transformed(trsf).Coord() for i in range(1, n + 1)], dtype=np.float64)
            t = np.array([tri.Triangle(i).Get() for i in range(1, tri.NbTriangles() + 1)], dtype=np.int64) - 1
            if face.Orientation() == TopAbs_REVERSED:
                t = t[:, ::-1]
            verts.append(v)
            tris.append(t + base)
            owner.append(np.full(len(t), k))
            base += n
        k += 1
        exp.Next()
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=np.int64)
    return np.concatenate(verts) * 1e-3, np.concatenate(tris), np.concatenate(owner)


def step_part_mesh(path: str | Path):
    """A STEP file as one ``trimesh.Trimesh`` in the file's unit (a part of a mesh
    folder): every instance placed and merged."""
    import trimesh

    asm = read_step(path)
    meshes = [asm.mesh(i) for i in asm.instances]
    m = trimesh.util.concatenate(meshes) if len(meshes) > 1 else meshes[0]
    from maintplan_cli.geometry.units import FILE_UNITS

    m.apply_scale(1.0 / FILE_UNITS[asm.unit])  # back to the file's unit: the folder applies it
    return trimesh.Trimesh(vertices=m.vertices, faces=m.faces, process=True)
