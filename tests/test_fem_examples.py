"""FreeCAD's CalculiX examples with our mesh in place of theirs, solved by CalculiX.

References: FreeCAD's own Gmsh tool (FemMeshGmsh, 2nd order, PyPI gmsh 4.15.2) on the same
documents, on this machine:
- material_multiple_bendingbeam_fiveboxes: CharacteristicLengthMax 1, 76,592 nodes, max
  displacement 1.04065 mm (Gmsh at 1.25: 1.03959, at 2: 1.03605);
- thermomech_bimetall: CharacteristicLengthMax 0.7, 33,565 nodes, 5.70366 mm (Gmsh at 1: 5.70198;
  its shipped mesh gives 5.69657 with CalculiX 2.20; the example's docstring quotes 7.15 from
  another set-up);
- constraint_contact_solid_solid (two solids that touch nowhere, with a contact pair between
  them): CharacteristicLengthMax 9.31, 23,326 nodes, 0.0239123 mm; our mesh at 13.97 (35,137
  nodes) gives 0.0239080 (`bench/fem_examples.py --examples constraint_contact_solid_solid`).
"""
import sys

import pytest

import FreeCAD
from femmesh import meshtools

import freecad_mesher
from conftest import FREECAD_SHARE
from freecad_mesher.app.calculix import run_static_analysis

sys.path.append(f"{FREECAD_SHARE}/Mod/Part")  # BOPTools, which the examples import

# example -> (our max_size in mm, the reference's max displacement in mm)
CASES = {
    "material_multiple_bendingbeam_fiveboxes": (4.0, 1.04065),
    "thermomech_bimetall": (3.0, 5.70366),
    "constraint_contact_solid_solid": (23.28, 0.0239123),
}


@pytest.mark.parametrize("example", sorted(CASES))
def test_example_with_our_mesh_is_within_two_percent_of_fine_gmsh(example, tmp_path):
    module = __import__(f"femexamples.{example}", fromlist=["setup"])
    doc = module.setup()
    try:
        part = next(m for m in doc.Analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")).Part
        size, reference = CASES[example]
        mesh = freecad_mesher.make_mesh(doc, part, max_size=size, element_order="2nd", analysis=doc.Analysis)
        materials = [{"Object": m} for m in doc.Analysis.Group if m.isDerivedFrom("App::MaterialObjectPython")]
        if len(materials) > 1:
            # One volume group per material, holding all the mesh's volumes between them: FreeCAD's
            # CalculiX writer uses them instead of searching each solid's elements.
            assert meshtools.get_femelement_sets_from_group_data(mesh.FemMesh, materials) is True
        result = run_static_analysis(doc.Analysis, str(tmp_path))
        displacement = max(result.DisplacementLengths)
        print(f"{example}: {mesh.FemMesh.NodeCount} nodes, max displacement {displacement:.6g} mm, "
              f"Gmsh reference {reference} ({100 * (displacement / reference - 1):+.2f} %)")
        assert displacement == pytest.approx(reference, rel=0.02)
    finally:
        FreeCAD.closeDocument(doc.Name)
