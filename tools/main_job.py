"""The main job: mesh the bundled bracket, solve a static CalculiX analysis, print the numbers.

Run by tools/setup_and_run_example.sh as `freecadcmd tools/main_job.py`. The two bolt holes are
fixed, the central bore carries 10 MPa; 2nd-order mesh with max_size 4 mm.
"""
import os
import sys
import json
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
REPOSITORY = os.path.dirname(HERE)
sys.path.insert(0, REPOSITORY)

import FreeCAD  # noqa: E402
import ObjectsFem  # noqa: E402
import Part  # noqa: E402

import freecad_mesher  # noqa: E402
from freecad_mesher.app.calculix import new_static_analysis, run_static_analysis  # noqa: E402
from freecad_mesher.app.fem_compat import set_quantity  # noqa: E402

MAX_SIZE_MM = 4.0
PRESSURE_MPA = 10.0


def cylinder_faces(shape, radius):
    return [f"Face{i}" for i, face in enumerate(shape.Faces, start=1)
            if face.Surface.TypeId == "Part::GeomCylinder" and abs(face.Surface.Radius - radius) < 1e-6]


def main():
    doc = FreeCAD.newDocument("Bracket")
    bracket = doc.addObject("Part::Feature", "Bracket")
    bracket.Shape = Part.read(os.path.join(REPOSITORY, "resources", "examples", "bracket.step"))
    doc.recompute()

    analysis = new_static_analysis(doc)
    fixed = ObjectsFem.makeConstraintFixed(doc, "FixedBoltHoles")
    fixed.References = [(bracket, cylinder_faces(bracket.Shape, 4.0))]
    analysis.addObject(fixed)
    pressure = ObjectsFem.makeConstraintPressure(doc, "BorePressure")
    pressure.References = [(bracket, cylinder_faces(bracket.Shape, 8.0))]
    set_quantity(pressure, "Pressure", PRESSURE_MPA, "MPa")
    analysis.addObject(pressure)
    doc.recompute()

    started = time.monotonic()
    mesh = freecad_mesher.make_mesh(doc, bracket, max_size=MAX_SIZE_MM, element_order="2nd",
                                    analysis=analysis)
    meshing_seconds = time.monotonic() - started
    femmesh = mesh.FemMesh
    print(f"mesh: {femmesh.NodeCount} nodes, {femmesh.VolumeCount} tet10 in {meshing_seconds:.2f} s")
    quality = json.loads(mesh.MeshStatistics)["quality"]
    print(f"quality: dihedral angles [{quality['min_dihedral']:.2f}, {quality['max_dihedral']:.2f}] deg,"
          f" tets under 5/10/15 deg: {quality['tets_under_5']}/{quality['tets_under_10']}/"
          f"{quality['tets_under_15']}, min radius ratio {quality['min_radius_ratio']:.3f}")
    for constraint in (fixed, pressure):
        faces = constraint.References[0][1]
        found = sum(len(femmesh.getNodesByFace(bracket.Shape.getElement(f))) for f in faces)
        groups = [g for g in femmesh.Groups if femmesh.getGroupName(g) in faces]
        expected = sum(len(femmesh.getGroupElements(g)) for g in groups
                       if femmesh.getGroupElementType(g) == "Node")
        facets = sum(len(femmesh.getGroupElements(g)) for g in groups
                     if femmesh.getGroupElementType(g) == "Face")
        print(f"{constraint.Name}: FreeCAD finds {found} of the {expected} nodes on "
              f"{', '.join(faces)} ({facets} boundary facets)")

    result = run_static_analysis(analysis, os.path.join("/tmp", "freecad_mesher_main_job"))
    print(f"CalculiX: max displacement {max(result.DisplacementLengths):.6f} mm, "
          f"max von Mises stress {max(result.vonMises):.2f} MPa")


try:
    main()
except Exception:  # freecadcmd exits 0 on an uncaught exception; make the failure visible
    traceback.print_exc()
    sys.exit(1)
