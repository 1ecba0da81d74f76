import numpy as np
import pytest

from freecad_mesher.core.errors import MesherCrashedError
from freecad_mesher.core.medit import MeditMesh, read_mesh, write_mesh
from freecad_mesher.core.quality import dihedral_angles, quality_report, radius_ratios
from freecad_mesher.core.second_order import tet10_jacobians, tet_edges

REGULAR = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
# Keep positive orientation for the Jacobian tests.
UNIT = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)


def test_medit_round_trip_keeps_coordinates_indices_and_refs(tmp_path):
    mesh = MeditMesh(
        vertices=np.random.default_rng(1).random((4, 3)), vertex_refs=np.array([3, 0, 0, 1]),
        edges=np.array([[0, 1]]), edge_refs=np.array([5]),
        triangles=np.array([[0, 1, 2]]), triangle_refs=np.array([2]),
        tetrahedra=np.array([[0, 1, 2, 3]]), tetrahedron_refs=np.array([1]),
        corners=np.array([0, 3]),
    )
    write_mesh(tmp_path / "m.mesh", mesh)
    back = read_mesh(tmp_path / "m.mesh")
    assert np.array_equal(back.vertices, mesh.vertices)  # %.17g is exact for doubles
    for name in ("vertex_refs", "edges", "edge_refs", "triangles", "triangle_refs", "tetrahedra",
                 "tetrahedron_refs", "corners"):
        assert np.array_equal(getattr(back, name), getattr(mesh, name)), name


@pytest.mark.parametrize("text, message", [
    ("Vertices\n2\n0 0 0 0\n", "truncated"),
    ("Vertices\n-1\n", "bad Vertices count"),
    ("Vertices\n1\n0 0 nan 0\nEnd\n", "non-finite"),
    ("Vertices\n1\n0 0 x 0\nEnd\n", "non-numeric"),
    ("Vertices\n1\n0 0 0 0\nTetrahedra\n1\n1 2 3 4 1\nEnd\n", "invalid vertex indices"),
    ("Hexahedra\n0\nEnd\n", "unknown section"),
])
def test_malformed_mesher_output_is_an_error_not_a_crash(tmp_path, text, message):
    path = tmp_path / "bad.mesh"
    path.write_text("MeshVersionFormatted 2\nDimension 3\n" + text)
    with pytest.raises(MesherCrashedError, match=message):
        read_mesh(path)


def test_regular_tet_has_all_dihedral_angles_arccos_one_third_and_radius_ratio_one():
    tets = np.array([[0, 1, 2, 3]])
    assert dihedral_angles(REGULAR, tets) == pytest.approx(np.degrees(np.arccos(1 / 3)))
    assert radius_ratios(REGULAR, tets) == pytest.approx(1.0)


def test_a_sliver_is_counted_under_5_degrees():
    sliver = np.array([[0, 0, 0], [1, 0, 0], [0.5, 0.5, 0.01], [0.5, -0.5, 0.01]], dtype=float)
    report = quality_report(np.vstack([REGULAR, sliver]), np.array([[0, 1, 2, 3], [4, 5, 6, 7]]))
    assert report.tets_under_5 == 1 and report.tets_under_15 == 1
    assert report.min_dihedral < 5 and report.max_dihedral > 175
    assert sum(report.dihedral_histogram) == 12


def tet10_nodes(corners):
    edges, edge_of_tet = tet_edges(np.array([[0, 1, 2, 3]]))
    mids = 0.5 * (corners[edges[:, 0]] + corners[edges[:, 1]])
    return np.concatenate([corners[None], mids[edge_of_tet]], axis=1)


def test_straight_tet10_has_constant_jacobian_equal_to_six_volumes():
    assert tet10_jacobians(tet10_nodes(UNIT)) == pytest.approx(1.0)


def test_a_mid_node_pushed_through_the_opposite_face_makes_the_jacobian_negative():
    nodes = tet10_nodes(UNIT)
    nodes[0, 7] = [0.0, 0.0, -0.6]  # mid(1,4), normally at z = 0.5, pulled below node 1
    assert tet10_jacobians(nodes).min() < 0


def test_tet10_volume_of_a_straight_tet_is_its_volume():
    from freecad_mesher.core.second_order import tet10_volumes
    assert tet10_volumes(tet10_nodes(2.0 * UNIT)) == pytest.approx(8.0 / 6.0)
