"""A metric from a real CalculiX result (app/adaptation.ResultMetric) and the scripted adaptation
loop (app/adaptation_loop.adapt_to_result), on a 20 x 5 x 5 mm steel beam fixed at x = 0 with
10 MPa on its top face: bending, so von Mises stress grows toward the fixed end."""
import numpy as np
import pytest

import FreeCAD
import ObjectsFem
import Part

import freecad_mesher
from freecad_mesher import InvalidParameterError
from freecad_mesher.app.adaptation import ResultMetric, nodal_field
from freecad_mesher.app.adaptation_loop import adapt_to_result
from freecad_mesher.app.calculix import new_static_analysis, run_static_analysis
from freecad_mesher.app.fem_compat import set_quantity
from freecad_mesher.app.mesh_object import metric_argument

MAX_SIZE = 2.5


def beam_analysis(doc):
    beam = doc.addObject("Part::Feature", "Beam")
    beam.Shape = Part.makeBox(20, 5, 5)
    doc.recompute()
    analysis = new_static_analysis(doc)
    face_at = {tuple(round(c, 3) for c in face.CenterOfMass): f"Face{i}"
               for i, face in enumerate(beam.Shape.Faces, start=1)}
    fixed = ObjectsFem.makeConstraintFixed(doc, "Fixed")
    fixed.References = [(beam, face_at[(0, 2.5, 2.5)])]
    analysis.addObject(fixed)
    pressure = ObjectsFem.makeConstraintPressure(doc, "Top")
    pressure.References = [(beam, face_at[(10, 2.5, 5)])]
    set_quantity(pressure, "Pressure", 10.0, "MPa")
    analysis.addObject(pressure)
    doc.recompute()
    return beam, analysis


@pytest.fixture(scope="module")
def solved_beam(tmp_path_factory):
    doc = FreeCAD.newDocument("BeamResult")
    beam, analysis = beam_analysis(doc)
    mesh = freecad_mesher.make_mesh(doc, beam, max_size=MAX_SIZE, analysis=analysis)
    result = run_static_analysis(analysis, str(tmp_path_factory.mktemp("ccx")))
    yield doc, beam, mesh, result
    FreeCAD.closeDocument(doc.Name)


def test_nodal_field_is_the_result_on_the_corner_nodes(solved_beam):
    _, _, mesh, result = solved_beam
    points, tets, values = nodal_field(result)
    stress_of = dict(zip(result.NodeNumbers, result.vonMises))
    corner_ids = sorted({node for volume in mesh.FemMesh.Volumes for node in mesh.FemMesh.getElementNodes(volume)[:4]})
    assert len(points) == len(corner_ids) < mesh.FemMesh.NodeCount  # tet10 mid-nodes left out
    assert tets.shape == (mesh.FemMesh.VolumeCount, 4) and tets.max() == len(points) - 1
    np.testing.assert_allclose(values, [stress_of[node] for node in corner_ids])
    np.testing.assert_allclose(points[0], tuple(mesh.FemMesh.Nodes[corner_ids[0]]))


def test_the_metric_is_finer_where_the_stress_curves(solved_beam):
    _, _, _, result = solved_beam
    field = ResultMetric(result, relative_error=0.02).metric_field(MAX_SIZE, 0.05)
    smallest_size = 1.0 / np.sqrt(np.linalg.eigvalsh(field.tensors)[:, 2])
    x = field.points[:, 0]
    near_fixed_end, near_free_end = smallest_size[x < 5].mean(), smallest_size[x > 15].mean()
    assert near_fixed_end < 0.7 * near_free_end, (near_fixed_end, near_free_end)
    assert smallest_size.min() >= 0.05 - 1e-9 and smallest_size.max() <= MAX_SIZE + 1e-9


def test_bad_result_metrics_are_refused_by_name(doc, solved_beam):
    _, _, _, result = solved_beam
    with pytest.raises(InvalidParameterError, match="relative_error must lie in"):
        ResultMetric(result, relative_error=2.0)
    with pytest.raises(InvalidParameterError, match="the result field must be one of"):
        ResultMetric(result, field="temperature")
    with pytest.raises(InvalidParameterError, match="needs a FEM result object"):
        ResultMetric(doc)
    empty = ObjectsFem.makeResultMechanical(doc, "EmptyResult")
    with pytest.raises(InvalidParameterError, match="EmptyResult has no volume mesh to derive a metric from"):
        ResultMetric(empty).metric_field(MAX_SIZE, 0.05)


def test_the_mesh_object_keeps_the_result_metric(solved_beam):
    doc, beam, _, result = solved_beam
    mesh = freecad_mesher.make_mesh_object(doc, beam, max_size=MAX_SIZE, algorithm="anisotropic",
                                           metric=ResultMetric(result, 0.03, "displacement"))
    try:
        assert (mesh.MetricSource, mesh.MetricResult, mesh.MetricTargetError, mesh.MetricResultField) == (
            "CalculiX result", result, 0.03, "displacement")
        assert metric_argument(mesh) == ResultMetric(result, 0.03, "displacement")
    finally:
        doc.removeObject(mesh.Name)


def test_the_loop_meshes_solves_derives_remeshes_and_solves_again(tmp_path):
    doc = FreeCAD.newDocument("BeamLoop")
    try:
        beam, analysis = beam_analysis(doc)
        steps = adapt_to_result(doc, analysis, beam, MAX_SIZE, cycles=1, relative_error=0.05,
                                working_dir=str(tmp_path))
        isotropic, adapted = steps
        assert isotropic.mesh.Algorithm == "Interleaved" and adapted.mesh.Algorithm == "Anisotropic"
        assert adapted.mesh.MetricResult == isotropic.result
        assert [m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")] == [adapted.mesh]
        for step in steps:  # each result was solved on its own mesh
            assert step.result.Mesh.FemMesh.NodeCount == step.mesh.FemMesh.NodeCount == step.nodes
        # The adapted mesh gathers its nodes where the stress curves, at the fixed end; the
        # isotropic one spreads them evenly.
        def nodes_near_fixed_and_free_end(step):
            x = np.array([node.x for node in step.mesh.FemMesh.Nodes.values()])
            return (x < 5).sum(), (x > 15).sum()
        iso_fixed, iso_free = nodes_near_fixed_and_free_end(isotropic)
        adapted_fixed, adapted_free = nodes_near_fixed_and_free_end(adapted)
        assert 0.5 < iso_fixed / iso_free < 2 and adapted_fixed > 2 * adapted_free, (
            iso_fixed, iso_free, adapted_fixed, adapted_free)
        # Both are valid FE models of the same beam: the tip deflection agrees.
        assert adapted.peak_displacement == pytest.approx(isotropic.peak_displacement, rel=0.05)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_cycles_must_be_a_positive_integer(doc):
    with pytest.raises(InvalidParameterError, match="cycles must be a positive integer"):
        adapt_to_result(doc, None, None, MAX_SIZE, cycles=0)
