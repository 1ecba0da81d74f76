"""The anisotropic CAD path on real FreeCAD: mesh_shape_anisotropic on a Part box with a 4:1
stretched metric, snapped boundary nodes FreeCAD's own getNodesByFace finds, tet4 and tet10."""
import numpy as np
import pytest

import Part

from freecad_mesher.app.anisotropic import mesh_shape_anisotropic
from freecad_mesher.app.femmesh_writer import build_femmesh
from freecad_mesher.app.self_check import check_constraint_nodes
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import metric_measures, tensor_from_sizes
from freecad_mesher.core.parameters import MeshParameters

STRETCHED = tensor_from_sizes(2.0, 2.0, 0.5)  # 4:1, thin along z


@pytest.fixture(scope="module")
def box():
    return Part.makeBox(10, 10, 4)


@pytest.fixture(scope="module")
def tet4_mesh(box):
    return mesh_shape_anisotropic(box, MeshParameters(max_size=2.0, element_order="1st"), STRETCHED)


def test_stars_are_consistent_and_edges_follow_the_metric(tet4_mesh):
    stats = tet4_mesh.native_stats
    assert stats["inconsistent_stars"] == 0
    assert stats["boundary_triangles_off_surface"] == 0
    measures = metric_measures(tet4_mesh.nodes, tet4_mesh.volumes, np.array([STRETCHED] * len(tet4_mesh.nodes)))
    assert measures.share_in_range > 0.85
    # Edges along z are about 4 times shorter than in x and y: the mesh really is anisotropic.
    edges = np.unique(np.sort(tet4_mesh.volumes[:, [0, 1, 0, 2, 0, 3, 1, 2, 1, 3, 2, 3]].reshape(-1, 2), axis=1), axis=0)
    vectors = np.abs(tet4_mesh.nodes[edges[:, 1]] - tet4_mesh.nodes[edges[:, 0]])
    along_z = vectors[:, 2] > 2 * np.hypot(vectors[:, 0], vectors[:, 1])
    along_xy = np.hypot(vectors[:, 0], vectors[:, 1]) > 2 * vectors[:, 2]
    assert np.median(vectors[along_xy].max(axis=1)) > 2.5 * np.median(vectors[along_z][:, 2])


def test_freecad_finds_every_boundary_node_of_every_face(box, tet4_mesh):
    femmesh = build_femmesh(tet4_mesh)
    check_constraint_nodes(femmesh, box, tet4_mesh)  # raises naming the face that loses nodes
    assert femmesh.VolumeCount == len(tet4_mesh.volumes)


def test_tet10_has_mid_nodes_and_the_cad_volume(box):
    mesh = mesh_shape_anisotropic(box, MeshParameters(max_size=2.0, element_order="2nd"), STRETCHED)
    assert mesh.volumes.shape[1] == 10
    assert mesh.native_stats["mesh_volume"] == pytest.approx(box.Volume, rel=1e-6)


def test_a_bad_metric_is_refused_before_any_work(box):
    with pytest.raises(InvalidParameterError, match="not positive definite"):
        mesh_shape_anisotropic(box, MeshParameters(max_size=2.0), [[1, 0, 0], [0, 1, 0], [0, 0, -1]])
