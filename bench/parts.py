"""The benchmark's CAD parts, built with FreeCAD's Part API or read from real STEP files.

Run in a Python that can import FreeCAD (bench/common.py sets the path):

    python bench/parts.py OUTDIR [NAME ...]

writes, for each part, OUTDIR/NAME.brep (what our mesher and the CGAL driver's tessellation
read: OpenCASCADE's own format, lossless), OUTDIR/NAME.step (what Gmsh, Netgen and the TetGen
job read) and OUTDIR/NAME.json (volume, bounding box, B-rep counts, the STEP round-trip check).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

common.add_freecad_to_path()
import FreeCAD  # noqa: E402
import Part  # noqa: E402

V = FreeCAD.Vector
IDF = "/usr/share/freecad/Mod/Idf/Idflibs"


def long_box():
    """100 x 10 x 10 mm: 10:1 aspect ratio."""
    return Part.makeBox(100, 10, 10)


def fillets_and_holes():
    """60 x 40 x 20 block, vertical edges filleted R6, two through holes R5, top outline R2."""
    block = Part.makeBox(60, 40, 20)
    vertical = [e for e in block.Edges if abs(e.Vertexes[0].Z - e.Vertexes[1].Z) > 1]
    block = block.makeFillet(6, vertical)
    for x in (15, 45):
        block = block.cut(Part.makeCylinder(5, 20, V(x, 20, 0)))
    top_outline = [e for e in block.Edges
                   if e.BoundBox.ZMin > 20 - 1e-6
                   and not (abs(e.BoundBox.XLength - 10) < 1e-6 and abs(e.BoundBox.YLength - 10) < 1e-6)]
    return block.makeFillet(2, top_outline)


def flange():
    """Disc R50 x 10 with a hub R25 up to z = 30, bore R15, six bolt holes R4 on a R38 circle,
    a R3 fillet where the hub meets the disc."""
    body = Part.makeCylinder(50, 10).fuse(Part.makeCylinder(25, 30)).removeSplitter()
    junction = [e for e in body.Edges
                if abs(e.BoundBox.ZMin - 10) < 1e-6 and abs(e.BoundBox.ZMax - 10) < 1e-6
                and abs(e.BoundBox.XLength - 50) < 1e-6]
    body = body.makeFillet(3, junction)
    body = body.cut(Part.makeCylinder(15, 30))
    for k in range(6):
        angle = 2 * math.pi * k / 6
        body = body.cut(Part.makeCylinder(4, 10, V(38 * math.cos(angle), 38 * math.sin(angle), 0)))
    return body


def thin_plate_with_hole():
    """100 x 50 x 2 mm plate, central hole R10."""
    return Part.makeBox(100, 50, 2).cut(Part.makeCylinder(10, 2, V(50, 25, 0)))


def knife_wedge():
    """Prism whose cross-section has a 30-degree angle: a 30-degree knife edge 20 mm long."""
    length = 40.0
    height = length * math.tan(math.radians(30))
    section = Part.Face(Part.makePolygon([V(0, 0, 0), V(length, 0, 0), V(length, 0, height), V(0, 0, 0)]))
    solid = section.extrude(V(0, 20, 0))
    return solid if solid.Volume > 0 else solid.reversed()


def sphere():
    return Part.makeSphere(10)


def torus():
    return Part.makeTorus(20, 5)


def _step(path):
    def read():
        shape = Part.read(path)
        return shape.Solids[0] if len(shape.Solids) == 1 else shape
    read.__doc__ = f"STEP file {path}"
    return read


# name -> (builder, short description for the results table)
PARTS = {
    "long_box": (long_box, "box 100x10x10"),
    "fillets_holes": (fillets_and_holes, "block 60x40x20, fillets R6/R2, 2 holes"),
    "flange": (flange, "flange R50, hub, bore, 6 bolt holes, fillet"),
    "thin_plate": (thin_plate_with_hole, "plate 100x50x2, hole R10"),
    "wedge30": (knife_wedge, "30-degree knife-edge wedge"),
    "sphere": (sphere, "sphere R10"),
    "torus": (torus, "torus R20 r5"),
    "step_capacitor": (_step(f"{IDF}/CAP_50SGV_8_10.stp"), "STEP: FreeCAD Idflibs CAP_50SGV_8_10.stp"),
    "step_dpak": (_step(f"{IDF}/SOT428_DPAK.stp"), "STEP: FreeCAD Idflibs SOT428_DPAK.stp"),
    "step_bracket": (_step(os.path.join(common.REPOSITORY, "resources/examples/bracket.step")),
                     "STEP: resources/examples/bracket.step"),
}


def check(name, shape):
    if len(shape.Solids) != 1:
        raise ValueError(f"{name}: {len(shape.Solids)} solids, expected one")
    if not shape.isValid():
        raise ValueError(f"{name}: the shape is not valid")
    return shape.Solids[0]


def export(name, outdir):
    builder, description = PARTS[name]
    solid = check(name, builder())
    brep = os.path.join(outdir, f"{name}.brep")
    step = os.path.join(outdir, f"{name}.step")
    solid.exportBrep(brep)
    solid.exportStep(step)
    back = Part.read(step)
    info = {
        "name": name,
        "description": description,
        "volume": solid.Volume,
        "area": solid.Area,
        "bbox": [solid.BoundBox.XLength, solid.BoundBox.YLength, solid.BoundBox.ZLength],
        "diagonal": solid.BoundBox.DiagonalLength,
        "faces": len(solid.Faces),
        "edges": len(solid.Edges),
        "vertices": len(solid.Vertexes),
        "step_roundtrip_volume": back.Volume,
        "step_roundtrip_solids": len(back.Solids),
        "brep": brep,
        "step": step,
    }
    if abs(back.Volume - solid.Volume) > 1e-6 * solid.Volume or len(back.Solids) != 1:
        raise ValueError(f"{name}: the STEP export does not read back as the same solid: {info}")
    with open(os.path.join(outdir, f"{name}.json"), "w") as out:
        json.dump(info, out, indent=1)
    return info


def main(argv):
    outdir = argv[1]
    os.makedirs(outdir, exist_ok=True)
    names = argv[2:] or list(PARTS)
    failures = 0
    for name in names:
        try:
            info = export(name, outdir)
            print(f"{name}: volume {info['volume']:.6g}, {info['faces']} faces, {info['edges']} edges")
        except Exception as error:  # one bad part must not stop the others
            failures += 1
            print(f"{name}: FAILED {type(error).__name__}: {error}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
