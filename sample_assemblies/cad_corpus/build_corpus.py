"""Generate the realistic STEP corpus: four machine assemblies built with build123d
(housings, brackets, covers, flanges) and bd_warehouse (ISO 4014/4762 screws, ISO 4032
nuts, ISO 7089 washers, a 608 ball bearing), written as STEP AP214 in millimetres.

    python sample_assemblies/cad_corpus/build_corpus.py OUT_DIR [--screws N]

writes ``flange_joint.step``, ``gearbox_cover.step``, ``motor_bracket.step`` and
``valve_block.step`` (``--screws N``: the flange joint with N screw sets instead of 6;
``--only NAME`` one of them). ``make corpus`` rebuilds them into ``.cache/corpus``
(they are not committed). Conventions every assembly follows, so that the relation
graph is what the design means:

* tapped holes and nut bores are modelled at the thread's minor diameter (the tap
  drill), which is where bd_warehouse's simple screws model their threaded length: the
  threaded shank touches the hole wall all round, which the contact analysis reads as
  the screwed joint of a fastener (nuts are built here to ISO 4032 sizes with that
  bore, bd_warehouse's simple nut has a nominal-diameter bore);
* clearance holes are ISO 273 medium (M6: 6.6 mm, M12: 13.5 mm), washers ISO 7089:
  no contact with the shank;
* fasteners are bd_warehouse's ``simple`` models (no helix) and carry their ISO
  designation in the product name (``M6``): a cylinder plus the thread metadata;
* every part touches its neighbours face to face, none overlaps another.

The expected plans and why the paper's rules give them are in ``README.md``.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def _parts():
    from bd_warehouse.bearing import SingleRowDeepGrooveBallBearing
    from bd_warehouse.fastener import HexHeadScrew, HexNut, PlainWasher, SocketHeadCapScrew

    cache: dict = {}

    def get(key, make):
        if key not in cache:
            cache[key] = make()
        return cache[key]

    return {
        "hex_screw": lambda size, length: get(("hs", size, length), lambda: HexHeadScrew(
            size=size, length=length, fastener_type="iso4014", simple=True)),
        "cap_screw": lambda size, length: get(("cs", size, length), lambda: SocketHeadCapScrew(
            size=size, length=length, fastener_type="iso4762", simple=True)),
        "nut": lambda size, minor: get(("n", size), lambda: _nut(HexNut(size=size, fastener_type="iso4032",
                                                                          simple=True), minor)),
        "washer": lambda size: get(("w", size), lambda: _washer(size, PlainWasher)),
        "bearing": lambda: get(("b",), lambda: SingleRowDeepGrooveBallBearing(size="M8-22-7", bearing_type="SKT")),
    }


#: ISO 273 medium clearance holes (mm): small washers get this bore, as the ISO 7089
#: bore (M5: 5.3 mm) would cut into the screw's under-head fillet
CLEARANCE_BORE = {"M5": 5.5, "M6": 6.6}


def _washer(size, PlainWasher):
    """An ISO 7089 washer (bd_warehouse); for M5 and M6 its outer size and thickness
    with a clearance-hole bore."""
    w = PlainWasher(size=size, fastener_type="iso7089")
    if size not in CLEARANCE_BORE:
        return w
    from build123d import Align, Cylinder

    bb = w.bounding_box()
    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    return Cylinder(bb.max.X, bb.max.Z - bb.min.Z, align=z0) - Cylinder(CLEARANCE_BORE[size] / 2, bb.max.Z, align=z0)


def minor_radius(screw) -> float:
    """The radius of a simple screw's threaded length (its smallest cylinder), mm."""
    from build123d import GeomType
    from OCP.BRepAdaptor import BRepAdaptor_Surface

    return min(BRepAdaptor_Surface(f.wrapped).Cylinder().Radius() for f in screw.faces()
               if f.geom_type == GeomType.CYLINDER)


def _nut(iso_nut, minor: float):
    """An ISO 4032 hex nut of bd_warehouse's size with its bore at the minor radius."""
    from build123d import Align, Cylinder, RegularPolygon, extrude

    bb = iso_nut.bounding_box()
    flats = bb.max.Y - bb.min.Y
    body = extrude(RegularPolygon(flats / 2, 6, major_radius=False), bb.max.Z - bb.min.Z)
    return body - Cylinder(minor, bb.max.Z - bb.min.Z, align=(Align.CENTER, Align.CENTER, Align.MIN))


def _thickness(shape) -> float:
    bb = shape.bounding_box()
    return bb.max.Z - bb.min.Z


def _place(shape, label, loc):
    """A placed copy of ``shape`` (sharing its geometry: one STEP product, many instances)."""
    c = shape.moved(loc)
    c.label = label
    return c


def _solid(shape, label):
    shape.label = label
    return shape


def flange_joint(n_screws: int = 6):
    """Two flanged pipe ends, a gasket, n hex screws M12 with washers and nuts."""
    from build123d import Align, Box, Compound, Cylinder, Location, Pos, Rot  # noqa: F401

    P = _parts()
    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    r_pcd = max(60.0, 4.6 * n_screws)  # washers (24 mm) 28 mm apart at least
    r_flange = r_pcd + 15.0

    def flanged_pipe(sign: float):
        flange = Cylinder(r_flange, 16, align=z0)
        pipe = Pos(0, 0, 16) * Cylinder(30.15, 100, align=z0)
        body = flange + pipe - Cylinder(26.25, 116, align=z0)
        for k in range(n_screws):
            a = 2 * math.pi * k / n_screws
            body -= Pos(r_pcd * math.cos(a), r_pcd * math.sin(a), 0) * Cylinder(6.75, 16, align=z0)
        return body if sign > 0 else Rot(180, 0, 0) * body

    parts = [
        _solid(Pos(0, 0, 2) * flanged_pipe(+1), "pipe_flange_b"),
        _solid(flanged_pipe(-1), "pipe_flange_a"),
        _solid(Cylinder(50, 2, align=z0) - Cylinder(31, 2, align=z0), "gasket"),
    ]
    screw, washer = P["hex_screw"]("M12-1.75", 50), P["washer"]("M12")
    nut = P["nut"]("M12-1.75", minor_radius(screw))
    for k in range(n_screws):
        a = 2 * math.pi * k / n_screws
        x, y = r_pcd * math.cos(a), r_pcd * math.sin(a)
        i = k + 1
        parts.append(_place(washer, f"washer_top_{i} M12 ISO7089", Location((x, y, 18))))
        parts.append(_place(screw, f"screw_{i} M12x50 ISO4014", Location((x, y, 20.7))))
        parts.append(_place(washer, f"washer_bottom_{i} M12 ISO7089", Location((x, y, -16), (180, 0, 0))))
        parts.append(_place(nut, f"nut_{i} M12 ISO4032", Location((x, y, -18.7), (180, 0, 0))))
    return Compound(children=parts, label="flange_joint")


def gearbox_cover():
    """A gearbox housing closed by a gasket and a cover held by 8 cap screws M6 (with
    washers) in tapped holes; a shaft runs in a 608 bearing seated in the cover."""
    from build123d import Align, Box, Compound, Cylinder, Location, Pos

    P = _parts()
    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    holes = [(sx * 75, sy * 55) for sx in (-1, 1) for sy in (-1, 1)] + [(0, 55), (0, -55), (75, 0), (-75, 0)]
    housing = Box(160, 120, 80, align=z0) - Pos(0, 0, 10) * Box(140, 100, 70, align=z0)
    screw = P["cap_screw"]("M6-1", 20)
    for x, y in holes:
        housing -= Pos(x, y, 65) * Cylinder(minor_radius(screw), 15, align=z0)  # tapped M6
    gasket = Pos(0, 0, 80) * (Box(160, 120, 1.5, align=z0) - Box(140, 100, 1.5, align=z0))
    cover = Pos(0, 0, 81.5) * Box(160, 120, 8, align=z0)
    cover -= Pos(0, 0, 82.5) * Cylinder(11.0, 7, align=z0)  # bearing seat (608: 22 mm)
    cover -= Pos(0, 0, 81.5) * Cylinder(9.0, 1, align=z0)  # the seat's shoulder
    for x, y in holes:
        gasket -= Pos(x, y, 80) * Cylinder(3.3, 1.5, align=z0)
        cover -= Pos(x, y, 81.5) * Cylinder(3.3, 8, align=z0)
    shaft = Pos(0, 0, 40) * Cylinder(4.0, 75, align=z0) + Pos(0, 0, 89.5) * Cylinder(6.0, 3, align=z0)
    bearing_solid = P["bearing"]().moved(Location((0, 0, 82.5)))
    parts = [
        _solid(housing, "housing"),
        _solid(gasket, "gasket"),
        _solid(cover, "cover"),
        _solid(shaft, "shaft"),
        _solid(Compound(bearing_solid.solids()), "bearing 608"),
    ]
    washer = P["washer"]("M6")
    t = _thickness(washer)
    for k, (x, y) in enumerate(holes, start=1):
        parts.append(_place(washer, f"washer_{k} M6 ISO7089", Location((x, y, 89.5))))
        parts.append(_place(screw, f"screw_{k} M6x20 ISO4762", Location((x, y, 89.5 + t))))
    return Compound(children=parts, label="gearbox_cover")


def motor_bracket():
    """A motor on an angle bracket (4 cap screws M5 with washers into the motor face), a
    coupling to a driven shaft in a pillow block; bracket and block screwed to a plate."""
    from build123d import Align, Box, Compound, Cylinder, Location, Pos, Rot

    P = _parts()
    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    axis_z = 55.0
    plate = Box(200, 200, 10, align=z0)
    r5 = minor_radius(P["cap_screw"]("M5-0.8", 16))
    foot = [(-35, -20), (35, -20)]
    block_holes = [(-14, -90), (14, -90)]
    for x, y in foot + block_holes:
        plate -= Pos(x, y, 0) * Cylinder(r5, 10, align=z0)  # tapped M5
    bracket = Pos(0, 5, 10) * Box(100, 10, 90, align=z0) + Pos(0, -15, 10) * Box(100, 30, 10, align=z0)
    bracket -= Pos(0, 0, axis_z) * Rot(-90, 0, 0) * Cylinder(11.0, 10, align=z0)  # motor pilot bore
    motor_holes = [(sx * 18, sz * 18) for sx in (-1, 1) for sz in (-1, 1)]
    for x, z in motor_holes:
        bracket -= Pos(x, 0, axis_z + z) * Rot(-90, 0, 0) * Cylinder(2.75, 10, align=z0)
    for x, y in foot:
        bracket -= Pos(x, y, 10) * Cylinder(2.75, 10, align=z0)
    # the motor: body along +y behind the bracket, pilot in the bore, shaft out through it
    motor = Pos(0, 10, axis_z) * Rot(-90, 0, 0) * Cylinder(30, 80, align=z0)
    motor += Pos(0, 0, axis_z) * Rot(-90, 0, 0) * Cylinder(11.0, 10, align=z0)
    motor += Pos(0, -30, axis_z) * Rot(-90, 0, 0) * Cylinder(4.0, 30, align=z0)
    for x, z in motor_holes:
        motor -= Pos(x, 10, axis_z + z) * Rot(-90, 0, 0) * Cylinder(r5, 12, align=z0)  # tapped M5
    coupling = Pos(0, -45, axis_z) * Rot(-90, 0, 0) * (Cylinder(10, 30, align=z0) - Cylinder(4.0, 30, align=z0))
    shaft = Pos(0, -110, axis_z) * Rot(-90, 0, 0) * Cylinder(4.0, 80, align=z0)
    block = Pos(0, -90, 10) * Box(40, 20, 60, align=z0) - Pos(0, -100, axis_z) * Rot(-90, 0, 0) * Cylinder(
        4.0, 20, align=z0)
    for x, y in block_holes:
        block -= Pos(x, y, 10) * Cylinder(2.75, 60, align=z0)
    parts = [_solid(plate, "base_plate"), _solid(bracket, "bracket"), _solid(motor, "motor"),
             _solid(coupling, "coupling"), _solid(shaft, "driven_shaft"), _solid(block, "pillow_block")]
    washer = P["washer"]("M5")
    t = _thickness(washer)
    k = 0
    for x, z in motor_holes:
        k += 1
        parts.append(_place(washer, f"washer_m{k} M5 ISO7089", Location((x, 0, axis_z + z), (90, 0, 0))))
        parts.append(_place(P["cap_screw"]("M5-0.8", 20), f"screw_m{k} M5x20 ISO4762",
                            Location((x, -t, axis_z + z), (90, 0, 0))))
    for x, y in foot:
        k += 1
        parts.append(_place(washer, f"washer_f{k} M5 ISO7089", Location((x, y, 20))))
        parts.append(_place(P["cap_screw"]("M5-0.8", 16), f"screw_f{k} M5x16 ISO4762", Location((x, y, 20 + t))))
    for x, y in block_holes:
        k += 1
        parts.append(_place(washer, f"washer_b{k} M5 ISO7089", Location((x, y, 70))))
        parts.append(_place(P["cap_screw"]("M5-0.8", 65), f"screw_b{k} M5x65 ISO4762", Location((x, y, 70 + t))))
    return Compound(children=parts, label="motor_bracket")


def valve_block():
    """A valve block screwed to a plate (4 cap screws M5, washers), four push-in fittings
    M8 screwed into its top with a hose pushed into each, two M8 plugs in its side."""
    from build123d import Align, Box, Compound, Cylinder, Location, Pos, Rot

    P = _parts()
    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    plate = Box(160, 100, 10, align=z0)
    corners = [(sx * 32, sy * 22) for sx in (-1, 1) for sy in (-1, 1)]
    ports = [(-24, 0), (-8, 0), (8, 0), (24, 0)]
    r5 = minor_radius(P["cap_screw"]("M5-0.8", 45))
    for x, y in corners:
        plate -= Pos(x, y, 0) * Cylinder(r5, 10, align=z0)  # tapped M5
    block = Pos(0, 0, 10) * Box(80, 60, 40, align=z0)
    for x, y in corners:
        block -= Pos(x, y, 10) * Cylinder(2.75, 40, align=z0)
    for x, y in ports:
        block -= Pos(x, y, 40) * Cylinder(4.0, 10, align=z0)  # tapped M8
    for y in (-12, 12):
        block -= Pos(40, y, 30) * Rot(0, -90, 0) * Cylinder(4.0, 10, align=z0)  # side ports, tapped M8
    fitting = Pos(0, 0, 0) * Cylinder(4.0, 10, align=z0) + Pos(0, 0, 10) * Cylinder(7.0, 12, align=z0)
    fitting -= Pos(0, 0, 12) * Cylinder(3.0, 10, align=z0)  # the collet bore for a 6 mm hose
    fitting -= Pos(0, 0, 0) * Cylinder(2.0, 12, align=z0)  # the flow bore
    hose = Cylinder(3.0, 100, align=z0) - Cylinder(2.0, 100, align=z0)
    plug = Cylinder(4.0, 8, align=z0) + Pos(0, 0, 8) * Cylinder(7.0, 5, align=z0)
    parts = [_solid(plate, "base_plate"), _solid(block, "valve_block")]
    fit_solid = _solid(fitting, "push_in_fitting M8")
    hose_solid = _solid(hose, "hose 6x4")
    plug_solid = _solid(plug, "plug M8")
    for k, (x, y) in enumerate(ports, start=1):
        parts.append(_place(fit_solid, f"fitting_{k} M8", Location((x, y, 40))))
        parts.append(_place(hose_solid, f"hose_{k}", Location((x, y, 52))))
    for k, y in enumerate((-12, 12), start=1):
        parts.append(_place(plug_solid, f"plug_{k} M8", Location((32, y, 30), (0, 90, 0))))
    washer, screw = P["washer"]("M5"), P["cap_screw"]("M5-0.8", 45)
    t = _thickness(washer)
    for k, (x, y) in enumerate(corners, start=1):
        parts.append(_place(washer, f"washer_{k} M5 ISO7089", Location((x, y, 50))))
        parts.append(_place(screw, f"screw_{k} M5x45 ISO4762", Location((x, y, 50 + t))))
    return Compound(children=parts, label="valve_block")


def bad_inputs(out_dir: Path) -> list[Path]:
    """Small broken STEP files for the bad-input tests: interpenetrating parts, a part
    kilometres long (a wrong unit), a file with a face but no solid."""
    from build123d import Align, Box, Compound, Pos, Rectangle, export_step

    z0 = (Align.CENTER, Align.CENTER, Align.MIN)
    out_dir.mkdir(parents=True, exist_ok=True)
    a = _solid(Box(40, 40, 10, align=z0), "plate")
    b = _solid(Pos(5, 0, 8) * Box(10, 10, 10, align=z0), "block")  # 2 mm into the plate
    cases = {
        "overlap.step": Compound(children=[a, b], label="overlap"),
        "kilometres.step": Compound(children=[_solid(Box(2e6, 40, 10, align=z0), "beam"),
                                              _solid(Pos(0, 0, 10) * Box(40, 40, 10, align=z0), "cap")],
                                    label="kilometres"),
        "no_solid.step": Compound(children=[_solid(Rectangle(40, 40).faces()[0], "sheet")], label="no_solid"),
    }
    written = []
    for name, shape in cases.items():
        export_step(shape, str(out_dir / name))
        written.append(out_dir / name)
    return written


BUILDERS = {"flange_joint": flange_joint, "gearbox_cover": gearbox_cover, "motor_bracket": motor_bracket,
            "valve_block": valve_block}


def build(out_dir: Path, names=None, screws: int | None = None) -> list[Path]:
    """Write the corpus' STEP files into ``out_dir`` (atomically each); the paths."""
    from build123d import Unit, export_step

    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name in names or list(BUILDERS):
        asm = flange_joint(screws) if (name == "flange_joint" and screws) else BUILDERS[name]()
        stem = name if not (name == "flange_joint" and screws) else f"flange_joint_{screws}"
        target = out_dir / f"{stem}.step"
        tmp = target.with_suffix(".step.tmp")
        export_step(asm, str(tmp), unit=Unit.MM)
        tmp.replace(target)
        written.append(target)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", type=Path)
    ap.add_argument("--only", action="append", choices=sorted(BUILDERS))
    ap.add_argument("--screws", type=int, default=None, help="flange joint with this many screw sets")
    ap.add_argument("--bad", action="store_true", help="also write the bad-input files")
    args = ap.parse_args(argv)
    for p in build(args.out_dir, args.only, args.screws):
        print(p)
    if args.bad:
        for p in bad_inputs(args.out_dir):
            print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
