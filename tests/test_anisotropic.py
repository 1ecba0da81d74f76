"""The anisotropic CAD path on real FreeCAD: mesh_shape(metric=) on a Part box with a 4:1
stretched metric, snapped boundary nodes FreeCAD's own getNodesByFace finds, tet4 and tet10."""
import json

import numpy as np
import pytest

import FreeCAD
import Part

import freecad_mesher
from conftest import add_part

from freecad_mesher.app.anisotropic import merge_failure_hint
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.app.femmesh_writer import build_femmesh
from freecad_mesher.app.mesh_regions import group_plan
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
    return mesh_shape(box, MeshParameters(max_size=2.0, element_order="1st"), metric=STRETCHED)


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
    check_constraint_nodes(tet4_mesh)  # raises naming the face that loses nodes
    assert build_femmesh(tet4_mesh, group_plan(tet4_mesh)).VolumeCount == len(tet4_mesh.volumes)


def test_tet10_has_mid_nodes_and_the_cad_volume(box):
    mesh = mesh_shape(box, MeshParameters(max_size=2.0, element_order="2nd"), metric=STRETCHED)
    assert mesh.volumes.shape[1] == 10
    assert mesh.native_stats["mesh_volume"] == pytest.approx(box.Volume, rel=1e-6)


def test_a_bad_metric_is_refused_before_any_work(box):
    with pytest.raises(InvalidParameterError, match="not positive definite"):
        mesh_shape(box, MeshParameters(max_size=2.0), metric=[[1, 0, 0], [0, 1, 0], [0, 0, -1]])


def test_make_mesh_takes_the_anisotropic_algorithm_and_remesh_keeps_it(doc):
    part = add_part(doc, Part.makeBox(10, 10, 4), "Box")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st",
                                    algorithm="anisotropic", metric=STRETCHED)
    assert mesh.Algorithm == "Anisotropic" and tuple(mesh.MetricSizes) == pytest.approx((2, 2, 0.5))
    native = json.loads(mesh.MeshStatistics)["native"]
    assert native["inconsistent_stars"] == 0 and mesh.FemMesh.VolumeCount == native["tets"]
    mesh.MetricSizes = (2.0, 2.0, 1.0)  # half as anisotropic: fewer tets
    freecad_mesher.remesh(mesh)
    assert json.loads(mesh.MeshStatistics)["native"]["tets"] < native["tets"]


def test_a_metric_for_the_interleaved_mesher_is_refused(doc):
    part = add_part(doc, Part.makeBox(10, 10, 4), "Box")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(InvalidParameterError, match="metric= applies to algorithm='anisotropic' only"):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, metric=STRETCHED)
    assert [o.Name for o in doc.Objects] == before


def test_a_multi_solid_part_is_refused_by_the_anisotropic_mesher(doc):
    touching = Part.makeCompound([Part.makeBox(10, 10, 4), Part.makeBox(10, 10, 4, FreeCAD.Vector(10, 0, 0))])
    part = add_part(doc, touching, "TwoBoxes")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(InvalidParameterError, match="meshes a single solid and this part has 2"):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, algorithm="anisotropic", metric=STRETCHED)
    assert [o.Name for o in doc.Objects] == before


def test_a_failed_anisotropic_mesh_says_what_the_mesher_left_undone():
    # fcm-aniso's STATS of the plate with a hole under a result metric (issue 4), where snapping
    # turns tets inside out: the advice must name the stars and the surface, not max_size.
    stats = {"inconsistent_stars": 8563.0, "sites": 9247.0, "cavities_unfilled": 19.0,
             "boundary_triangles_off_surface": 8207.0}
    hint = merge_failure_hint(stats)
    assert "max_size is not the cause" in hint and "8563 of its 9247 stars stayed inconsistent" in hint
    assert "19 cavities unfilled" in hint and "8207 boundary triangles off the CAD surface" in hint
    assert merge_failure_hint({"vertices": 10.0, "tets": 20.0}) == ""  # fcm-tet's STATS
    # A closed boundary on the surface (the plate's tet10 at the hole's rim, 1 run of 9): the
    # elements are too thin for the curvature, and the merge is not to blame.
    closed = merge_failure_hint({"inconsistent_stars": 660.0, "sites": 1002.0, "cavities_unfilled": 0.0,
                                 "boundary_triangles_off_surface": 0.0})
    assert "boundary lies on the CAD faces" in closed and "660 of its 1002 stars" in closed
    assert "merge" not in closed and "element_order='1st'" in closed
