"""Real STEP parts of FreeCAD's Idflibs library (freecad-common ships them) that once failed,
at the size bench/step_library.py uses (bounding-box diagonal / 15)."""
import json

import numpy as np
import pytest

import Part

import freecad_mesher
from conftest import FREECAD_SHARE, add_part
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.app.volume_mesh import TO_NATIVE_TET10
from freecad_mesher.core.parameters import MeshParameters
from freecad_mesher.core.quality import signed_volumes
from freecad_mesher.core.second_order import tet10_jacobians

IDFLIBS = f"{FREECAD_SHARE}/Mod/Idf/Idflibs"


def test_an_inductor_whose_terminals_stand_off_its_body_meshes_solid_by_solid(doc):
    """RLF_12545: its three solids share no point (0.01 mm gaps), so each is meshed on its own;
    meshed together they refined on for 16 minutes, and then were refused for the gap."""
    shape = Part.read(f"{IDFLIBS}/RLF_12545.stp")
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, shape, "RLF_12545"),
                                    max_size=shape.BoundBox.DiagonalLength / 15, element_order="1st")
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert stats["solid_group_runs"] == 3
    for number, solid in enumerate(shape.Solids, start=1):
        assert stats["mesh_volume_per_solid"][str(number)] == pytest.approx(solid.Volume, rel=0.01)


def test_the_tet10_of_a_package_with_leads_bent_on_small_radii_are_valid():
    """MSOP_10: caps whose four corners lie on a lead's 0.127 mm bend inverted once curved (12
    elements were left inverted); their two boundary triangles now swap diagonals first. Through
    make_mesh the part still fails, later: its node check finds 56 nodes of Face9 off the face,
    on a crease of a neighbouring face that meets it at 1.2 degrees, 0.5 um away (README)."""
    shape = Part.read(f"{IDFLIBS}/MSOP_10.stp")
    mesh = mesh_shape(shape, MeshParameters(max_size=shape.BoundBox.DiagonalLength / 15, element_order="2nd"))
    assert mesh.native_stats["curved_caps_removed"] > 0
    assert mesh.volumes.shape[1] == 10 and len(mesh.volumes) > 10000
    nodes = mesh.nodes[mesh.volumes[:, TO_NATIVE_TET10]]
    assert tet10_jacobians(nodes).min() > 0  # mesh_shape checks it too; asserted here on its own


def test_a_chamfer_ending_in_a_cusp_keeps_its_triangles_and_nodes_on_its_own_face(doc):
    """EPL22_6_16: its chamfer Face16 ends in cusps between its line edge with the side Face7 and
    an ellipse tangent to that line. Triangles lying in a cusp's thin tip had their duals cross
    Face7 and took its label, which left 28 nodes of Face7 0.0025-0.022 mm off it, under min_size,
    at the first attempt and after local refinement. They now take the one face that holds their three vertices, and the part
    meshes at the first attempt with every node found on its face (make_mesh's check)."""
    shape = Part.read(f"{IDFLIBS}/EPL22_6_16.stp")
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, shape, "EPL22"), max_size=shape.BoundBox.DiagonalLength / 15)
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert stats["triangles_relabelled"] > 0 and stats["topology_violations"] == 0
    assert "local_refinement_retries" not in stats


def _resistor_0805():
    shape = Part.read(f"{IDFLIBS}/0805_SMD.stp")
    return shape, shape.BoundBox.DiagonalLength / 15


def test_cells_that_join_or_leave_the_mesh_for_its_faces_keep_its_boundary_closed():
    """0805_SMD: at its marking, 2 um high, the min-size guard stops refinement before every
    boundary triangle has its vertices on its face (61 did not); 14 outside Delaunay cells, none
    a sliver, join the mesh there and 13 caps leave it, which leaves 7 (fcm-tet's
    boundary_conformity). Whatever joins or leaves, the boundary triangles are exactly the tet
    faces on one tet, each of their edges is on two of them, and the volume is the part's."""
    shape, max_size = _resistor_0805()
    mesh = mesh_shape(shape, MeshParameters(max_size=max_size, element_order="1st"))
    stats = mesh.native_stats
    assert stats["boundary_cells_added"] > 0 and stats["boundary_cells_removed"] > 0
    tets = mesh.volumes
    faces = np.sort(np.vstack([tets[:, [1, 2, 3]], tets[:, [0, 2, 3]], tets[:, [0, 1, 3]], tets[:, [0, 1, 2]]]), axis=1)
    unique, counts = np.unique(faces, axis=0, return_counts=True)
    assert counts.max() == 2
    assert {tuple(f) for f in unique[counts == 1].tolist()} == {tuple(f) for f in np.sort(mesh.faces, axis=1).tolist()}
    edges = np.sort(np.vstack([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [0, 2]]]), axis=1)
    assert set(np.unique(edges, axis=0, return_counts=True)[1].tolist()) == {2}
    assert abs(signed_volumes(mesh.nodes, tets)).sum() == pytest.approx(shape.Volume, rel=0.01)
    assert mesh.quality.min_dihedral > 0


def test_a_resistor_whose_marking_inverts_tet10_meshes_again_refined_there(doc):
    """0805_SMD: at its marking, embossed 2 um high, 6 tet10 elements stay inverted after edge
    removal and sliding; the part is meshed again with half their longest edge there, graded up
    to max_size (core/local_refinement.py), and then every element is valid and FreeCAD finds
    every node of every face."""
    shape, max_size = _resistor_0805()
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, shape, "R0805"), max_size=max_size)
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert stats["local_refinement_retries"] >= 1
    assert stats["defects_per_run"][0].endswith("elements turned inside out on the CAD")
    assert max(stats["refinement_spot_sizes"]) < max_size / 10
    femmesh = mesh.FemMesh
    nodes = np.array([list(femmesh.getNodeById(n)) for n in range(1, femmesh.NodeCount + 1)])
    elements = np.array([femmesh.getElementNodes(v) for v in femmesh.Volumes]) - 1
    assert tet10_jacobians(nodes[elements[:, TO_NATIVE_TET10]]).min() > 0


def test_without_retries_the_inverted_elements_are_an_error_that_leaves_the_document_as_it_was(doc):
    shape, max_size = _resistor_0805()
    part = add_part(doc, shape, "R0805")
    with pytest.raises(freecad_mesher.InvertedElementsError) as caught:
        freecad_mesher.make_mesh(doc, part, max_size=max_size, local_refinement_retries=0)
    assert "second-order elements have a non-positive Jacobian" in str(caught.value)
    assert "local refinement" not in str(caught.value)
    assert caught.value.spots.shape[1:] == (3,) and len(caught.value.spots) == len(caught.value.sizes) > 0
    assert [obj.Name for obj in doc.Objects] == [part.Name]


def test_a_refined_run_that_explodes_stops_and_the_defect_it_refined_is_the_error(doc):
    """SOD_523: 67 nodes of Face15 lie off it (a feature 1.7e-5 mm from it), and other faces miss
    nodes too; the run refined there resolves the part's 1 um features everywhere (a default
    min_size follows the finest spot / 50) and ran past 20 minutes. It now stops at 5 times the
    first run's time, and make_mesh raises the node error with why it stayed; the document is
    left as it was."""
    shape = Part.read(f"{IDFLIBS}/SOD_523.stp")
    part = add_part(doc, shape, "SOD_523")
    with pytest.raises(freecad_mesher.NodesOffFaceError) as caught:
        freecad_mesher.make_mesh(doc, part, max_size=shape.BoundBox.DiagonalLength / 15)
    message = str(caught.value)
    assert "mesh nodes on Face15 are farther from the face than its tolerance" in message
    assert "meshing again with 1 round of local refinement at" in message
    assert "stopped: it did not finish within" in message and "set time_limit_s to let it run longer" in message
    assert [obj.Name for obj in doc.Objects] == [part.Name]
