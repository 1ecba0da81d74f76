"""A size field through the whole path (real FreeCAD, the real fcm-tet): a function given to the
pipeline, a .sol file given to make_mesh and kept by the mesh object for remesh, and the calls
that are refused without touching the document."""
import numpy as np
import pytest

import FreeCAD
import Part

import freecad_mesher
from conftest import add_part
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.parameters import MeshParameters

MAX_SIZE = 4.0


def graded(x, y, z):
    """1 mm at the x = 0 end of the bar, growing to max_size 20 mm away."""
    return min(MAX_SIZE, 1.0 + 0.15 * x)


def bar():
    return Part.makeBox(40, 10, 10)


def longest_edges(nodes, tets):
    p = nodes[tets]
    pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    return np.max([np.linalg.norm(p[:, i] - p[:, j], axis=1) for i, j in pairs], axis=0)


@pytest.fixture(scope="module")
def graded_and_uniform():
    graded_mesh = mesh_shape(bar(), MeshParameters(max_size=MAX_SIZE, element_order="1st", size_field=graded))
    uniform_mesh = mesh_shape(bar(), MeshParameters(max_size=MAX_SIZE, element_order="1st"))
    return graded_mesh, uniform_mesh


def test_every_edge_follows_the_function_at_its_midpoint(graded_and_uniform):
    mesh, _ = graded_and_uniform
    nodes, tets = np.asarray(mesh.nodes), np.asarray(mesh.volumes)
    edges = np.unique(np.sort(tets[:, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]].reshape(-1, 2), axis=1), axis=0)
    lengths = np.linalg.norm(nodes[edges[:, 0]] - nodes[edges[:, 1]], axis=1)
    wanted = np.array([graded(*p) for p in 0.5 * (nodes[edges[:, 0]] + nodes[edges[:, 1]])])
    # The mesher bounds each edge by the sampled field at its midpoint (at most the function: it
    # is concave); 5 % for the snapping and the snap repair, which move vertices afterwards.
    assert (lengths / wanted).max() <= 1.05
    far = nodes[tets][:, :, 0].min(axis=1) > 25.0
    assert np.median(longest_edges(nodes, tets)[far]) > 0.5 * MAX_SIZE
    assert mesh.quality.min_dihedral >= 15.0


def test_the_field_refines_only_where_it_is_small(graded_and_uniform):
    mesh, uniform = graded_and_uniform
    everywhere_fine = mesh_shape(bar(), MeshParameters(max_size=1.0, element_order="1st"))
    assert len(uniform.nodes) < len(mesh.nodes) < 0.5 * len(everywhere_fine.nodes)


def test_make_mesh_keeps_the_file_and_remesh_uses_it(doc, tmp_path):
    part = add_part(doc, bar(), "Bar")
    sol = freecad_mesher.write_size_field(graded, part, tmp_path / "graded.sol")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=MAX_SIZE, element_order="1st", size_field=sol)
    assert mesh.SizeFieldFile == str(sol)
    nodes = mesh.FemMesh.NodeCount
    uniform = freecad_mesher.make_mesh(doc, part, max_size=MAX_SIZE, element_order="1st")
    assert nodes > 2 * uniform.FemMesh.NodeCount
    freecad_mesher.remesh(mesh)
    assert mesh.FemMesh.NodeCount == nodes


def test_a_function_is_refused_by_make_mesh_and_the_document_is_untouched(doc):
    part = add_part(doc, bar(), "Bar")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(InvalidParameterError, match="write_size_field"):
        freecad_mesher.make_mesh(doc, part, max_size=MAX_SIZE, size_field=graded)
    with pytest.raises(InvalidParameterError, match="write_size_field"):
        freecad_mesher.make_mesh_object(doc, part, max_size=MAX_SIZE, size_field=graded)
    assert [o.Name for o in doc.Objects] == before


def test_a_field_that_misses_the_part_is_refused(tmp_path):
    far_away = freecad_mesher.write_size_field(graded, Part.makeBox(1, 1, 1, FreeCAD.Vector(1000, 0, 0)),
                                               tmp_path / "far.sol")
    with pytest.raises(InvalidParameterError, match=r"do not reach the part .*in mm"):
        mesh_shape(bar(), MeshParameters(max_size=MAX_SIZE, size_field=far_away))


def test_the_anisotropic_mesher_refuses_a_size_field():
    with pytest.raises(InvalidParameterError, match="a size field applies to the interleaved mesher"):
        mesh_shape(bar(), MeshParameters(max_size=MAX_SIZE, size_field=graded), metric=np.eye(3))
