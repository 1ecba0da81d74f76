"""The check every mesh passes before it reaches a document (app/self_check.py): FreeCAD's own
getNodesByFace, which constraints use, finds every node of every face; a node off its face is
an error naming the face. make_mesh runs it on every mesh."""
import re

import numpy as np
import pytest

import FreeCAD
import Part

from conftest import add_part
from freecad_mesher import make_mesh
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.app.self_check import check_constraint_nodes, small_feature_hint
from freecad_mesher.core.errors import MeshingError, NodesOffFaceError
from freecad_mesher.core.parameters import MeshParameters


@pytest.fixture(scope="module")
def box_mesh():
    return mesh_shape(Part.makeBox(10, 10, 10), MeshParameters(max_size=2.0, element_order="1st"))


def test_every_face_node_is_found(box_mesh):
    check_constraint_nodes(box_mesh)


def check_with_nodes_moved_off_face1(box_mesh, offsets, min_size=None):
    """check_constraint_nodes with interior nodes of Face1 (x = 0) moved `offsets` (mm) into the solid."""
    faces = box_mesh.inventory.source.Faces
    assert abs(faces[0].BoundBox.XMax) < 1e-12
    on_face = box_mesh.nodes_of_patches(box_mesh.inventory.meshed_numbers("Face", 1))
    inside = [n for n in on_face if 0.5 < box_mesh.nodes[n, 1] < 9.5 and 0.5 < box_mesh.nodes[n, 2] < 9.5]
    moved = box_mesh.nodes.copy()
    moved[inside[:len(offsets)], 0] = offsets
    original, box_mesh.nodes = box_mesh.nodes, moved
    try:
        check_constraint_nodes(box_mesh, min_size=min_size)
    finally:
        box_mesh.nodes = original
    return len(on_face)


def test_a_node_off_its_face_is_named_with_its_distance(box_mesh):
    with pytest.raises(MeshingError) as error:
        check_with_nodes_moved_off_face1(box_mesh, [0.1])
    on_face = len(box_mesh.nodes_of_patches(box_mesh.inventory.meshed_numbers("Face", 1)))
    assert str(error.value) == (f"1 of the {on_face} mesh nodes on Face1 are farther from the face than its "
                                f"tolerance (1e-07 mm), 0.1 mm off it, so constraints on Face1 would miss them")


def test_nodes_off_their_face_closer_than_min_size_are_said_to_be_so(box_mesh):
    """As where the surface mesh ran over a feature under min_size (Idflibs' EPL22 inductor: a
    crease 0.01 mm from Face7 at min_size 0.037 mm)."""
    with pytest.raises(MeshingError, match=r"nodes on Face1 are farther from the face than its tolerance "
                       r"\(1e-07 mm\), 0.01 to 0.02 mm off it, so constraints on Face1 would miss them: the "
                       r"surface mesh joined Face1 to a feature 0.01 mm from it, under min_size = 0.04 mm, the "
                       r"smallest size the mesher resolves$"):
        check_with_nodes_moved_off_face1(box_mesh, [0.02, 0.01], min_size=0.04)


def test_the_error_holds_each_node_off_its_face_and_its_distance_for_a_refined_run(box_mesh):
    """The pipeline meshes again with the distance as the size at each node (core/local_refinement.py)."""
    with pytest.raises(NodesOffFaceError) as error:
        check_with_nodes_moved_off_face1(box_mesh, [0.02, 0.01])
    assert sorted(error.value.sizes) == pytest.approx([0.01, 0.02])
    assert sorted(error.value.spots[:, 0]) == pytest.approx([0.01, 0.02])  # the nodes moved to x = offset
    assert np.all((error.value.spots[:, 1:] > 0.5) & (error.value.spots[:, 1:] < 9.5))


def test_progress_names_each_face(box_mesh):
    phases = []
    check_constraint_nodes(box_mesh, lambda phase, done, total, text: phases.append((phase, done, total, text)))
    assert phases[0] == ("check", 0, 6, "nodes FreeCAD finds on Face1")
    assert [done for _, done, _, _ in phases] == list(range(6))


def test_make_mesh_runs_it(doc):
    part = add_part(doc, Part.makeBox(10, 10, 10))
    phases = []
    make_mesh(doc, part, max_size=4.0, element_order="1st",
              progress=lambda phase, done, total, text: phases.append((phase, text)))
    assert [text for phase, text in phases if phase == "check"] == [
        f"nodes FreeCAD finds on Face{n}" for n in range(1, 7)]


def test_the_failure_hint_names_faces_narrower_than_min_size():
    """A marking embossed 2 micrometres on a face (as on FreeCAD's Idflibs SMD parts, whose
    snapping fails there) has walls 0.002 mm wide and edges 0.002 mm long: both are named."""
    body = Part.makeBox(3, 2, 1)
    marking = Part.makeBox(1, 0.2, 0.002, FreeCAD.Vector(1, 0.9, 1))
    shape = body.fuse(marking).Solids[0]
    hint = small_feature_hint(shape, min_size=0.005)
    walls = [n for n, face in enumerate(shape.Faces, start=1) if abs(face.BoundBox.ZLength - 0.002) < 1e-9]
    assert len(walls) == 4
    assert "4 edge(s) shorter than min_size = 0.005 mm" in hint
    assert "4 face(s) narrower than it: " in hint
    for number in walls:  # 2 area / perimeter: 0.002 for the long walls, 0.00198 for the short
        assert re.search(rf"Face{number} \(about 0.00(2|198) mm wide\)", hint)
    assert "Part > Defeaturing" in hint
    assert small_feature_hint(body, min_size=0.005) == ""
