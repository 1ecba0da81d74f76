"""FreeCAD's own ccx_cantilever_faceload example, solved by CalculiX on our mesh.

Converged maximum displacement: 88.43 mm (DESIGN.md section 4); FreeCAD's shipped coarse mesh
gives 87.31, Gmsh with 785 nodes 88.15. Beam theory for this 8000 x 1000 x 1000 mm steel beam
under 9 MN: Euler-Bernoulli F L^3 / (3 E I) = 87.77 mm, plus Timoshenko shear F L / (k G A) =
1.07 mm; the 3D solution lies between the two.
"""
import pytest

import FreeCAD
from femexamples import ccx_cantilever_faceload  # not `import setup`: pytest would call it

import freecad_mesher
from freecad_mesher.app.calculix import run_static_analysis

CONVERGED_MM = 88.43
EULER_BERNOULLI_MM = 9e6 * 8000 ** 3 / (3 * 210000 * 1000 ** 4 / 12)


@pytest.fixture(scope="module")
def cantilever_result(tmp_path_factory):
    doc = ccx_cantilever_faceload.setup()
    shipped = [m for m in doc.Analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")]
    mesh = freecad_mesher.make_mesh(doc, doc.Box, max_size=900.0, element_order="2nd",
                                    analysis=doc.Analysis)
    assert shipped and shipped[0] not in doc.Analysis.Group
    result = run_static_analysis(doc.Analysis, str(tmp_path_factory.mktemp("cantilever")))
    yield mesh.FemMesh.NodeCount, max(result.DisplacementLengths)
    FreeCAD.closeDocument(doc.Name)


def test_node_count_is_near_800(cantilever_result):
    nodes, _ = cantilever_result
    assert 600 <= nodes <= 1000


def test_max_displacement_within_half_a_percent_of_the_converged_value(cantilever_result):
    _, displacement = cantilever_result
    print(f"max displacement {displacement:.3f} mm, error {100 * (displacement / CONVERGED_MM - 1):+.2f} %")
    assert displacement == pytest.approx(CONVERGED_MM, rel=0.005)
    assert displacement > EULER_BERNOULLI_MM  # shear adds to bending in a beam this stocky
