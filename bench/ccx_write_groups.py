"""Time FreeCAD's CalculiX input writer on a 5-solid model with and without our volume groups.

    /usr/bin/python3 bench/ccx_write_groups.py [--max-size 1.6]

FreeCAD's material_multiple_bendingbeam_fiveboxes (5 boxes, 3 materials) meshed by us with tet10
at --max-size (1.6: about 100k nodes). The writer (FemToolsCcx.write_inp_file) is timed twice on
the same mesh: as made (one volume group per material, "<Material>_Solid<k>...", which the writer
takes instead of searching the elements of each solid), and on a copy of the mesh holding the
same nodes and volumes but no groups (the writer then finds each material's elements
geometrically, as for a mesh without groups).
"""
import argparse
import sys
import tempfile
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401

import FreeCAD  # noqa: E402
import Fem  # noqa: E402
sys.path.append(f"{conftest.FREECAD_SHARE}/Mod/Part")

import freecad_mesher  # noqa: E402
from femtools import ccxtools  # noqa: E402
from femexamples import material_multiple_bendingbeam_fiveboxes as fiveboxes  # noqa: E402


def without_groups(femmesh):
    copy = Fem.FemMesh()
    for node, point in femmesh.Nodes.items():
        copy.addNode(point.x, point.y, point.z, node)
    for volume in femmesh.Volumes:
        copy.addVolume(list(femmesh.getElementNodes(volume)), volume)
    return copy


def time_writer(analysis):
    with tempfile.TemporaryDirectory() as folder:
        fea = ccxtools.FemToolsCcx(analysis=analysis)
        fea.update_objects()
        fea.setup_working_dir(folder)
        fea.setup_ccx()
        start = time.perf_counter()
        fea.write_inp_file()
        return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--max-size", type=float, default=1.6)
    options = parser.parse_args()
    doc = fiveboxes.setup()
    start = time.perf_counter()
    mesh = freecad_mesher.make_mesh(doc, doc.CompSolid, max_size=options.max_size, element_order="2nd",
                                    analysis=doc.Analysis)
    femmesh = mesh.FemMesh
    groups = [femmesh.getGroupName(g) for g in femmesh.Groups if femmesh.getGroupElementType(g) == "Volume"]
    print(f"mesh: {femmesh.NodeCount} nodes, {femmesh.VolumeCount} tet10, {time.perf_counter() - start:.1f} s; "
          f"volume groups {groups}", flush=True)
    with_groups = time_writer(doc.Analysis)
    mesh.FemMesh = without_groups(femmesh)
    plain = time_writer(doc.Analysis)
    print(f"write_inp_file with the material volume groups: {with_groups:.2f} s; "
          f"same mesh without groups: {plain:.2f} s ({plain / with_groups:.1f}x)")
    FreeCAD.closeDocument(doc.Name)


if __name__ == "__main__":
    main()
