"""Corners, then CAD mid-nodes, slid along the CAD to untangle a curved tet10
(app/tet10_sliding.py), on a real FreeCAD cylinder: the nodes stay on its face, the CAD vertex
does not move."""
import numpy as np
import pytest

import Part

from freecad_mesher.app.cad_supports import CadSupports
from freecad_mesher.app.inventory import take_inventory
from freecad_mesher.app.snapping import locate_boundary_vertices
from freecad_mesher.app.tet10_sliding import _MID_NODE_REACH, _scaled_worst_jacobian, slide_corners, slide_mid_nodes
from freecad_mesher.core.medit import MeditMesh
from freecad_mesher.core.quality import signed_volumes
from freecad_mesher.core.second_order import tet_edges


def on_cylinder(angle_degrees, z):
    angle = np.radians(angle_degrees)
    return [np.cos(angle), np.sin(angle), z]


def curved_tet_on_cylinder(points, vertex_refs, on_seam=()):
    """A tet (0, 1, 2, 3) whose face (0, 1, 2) lies on the lateral face of a cylinder of radius
    1 and height 2; vertex_refs as in the native output (non-zero: on a CAD vertex), the
    vertices `on_seam` on the lateral face's seam, the line x = 1, y = 0. Returns (points, tets,
    edges, edge_of_tet, on_cad, mids curved onto the cylinder, supports)."""
    inventory = take_inventory(Part.makeCylinder(1.0, 2.0))
    lateral = next(n for n, face in enumerate(inventory.faces, start=1)
                   if face.Surface.__class__.__name__ == "Cylinder")
    points = np.array(points, dtype=float)
    tets = np.array([[0, 1, 2, 3]])
    assert signed_volumes(points, tets)[0] > 0
    mesh = MeditMesh(vertices=points, vertex_refs=np.array(vertex_refs), triangles=np.array([[0, 1, 2]]),
                     triangle_refs=np.array([lateral]))
    location = locate_boundary_vertices(mesh)
    seam = next(n for n, edge in enumerate(inventory.edges, start=1) if edge.Curve.__class__.__name__ == "Line")
    location.crease[list(on_seam)] = seam  # a lone vertex has no crease segment to say so
    supports = CadSupports(mesh, location, inventory)
    edges, edge_of_tet = tet_edges(tets)
    on_cad = np.array([tuple(edge) in supports.of_edge for edge in edges.tolist()])
    mids = np.array([supports.mid_node(tuple(edge), points[edge[0]], points[edge[1]]) if cad
                     else 0.5 * (points[edge[0]] + points[edge[1]]) for edge, cad in zip(edges.tolist(), on_cad)])
    assert _scaled_worst_jacobian(points, mids, tets, edge_of_tet)[0] < 0  # curving inverts it
    return points, tets, edges, edge_of_tet, on_cad, mids, supports


@pytest.mark.parametrize("apex_offset", [0.05, 0.1, 0.15])
def test_face_corners_slide_over_the_cylinder_until_the_element_is_valid(apex_offset):
    """A tet with one face on a cylinder of radius 1 and its apex, a CAD vertex, just outside it
    (as at a hole): curving the face's edges onto the cylinder bends them towards the apex and
    turns the tet10 inside out; sliding the three face corners over the cylinder shortens the
    chords and untangles it."""
    points, tets, edges, edge_of_tet, on_cad, mids, supports = curved_tet_on_cylinder(
        [on_cylinder(-35, 0.5), on_cylinder(35, 0.5), on_cylinder(0, 1.3), [1.0 + apex_offset, 0.0, 0.9]],
        [0, 0, 0, 1])

    slid, slid_mids, moved = slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, np.array([0]), supports)

    assert _scaled_worst_jacobian(slid, slid_mids, tets, edge_of_tet)[0] > 0
    assert moved == [0, 1, 2]
    assert np.allclose(np.linalg.norm(slid[:3, :2], axis=1), 1.0)  # still on the cylinder
    assert np.all((slid[:3, 2] > 0) & (slid[:3, 2] < 2))
    assert np.array_equal(slid[3], points[3])  # the CAD vertex
    for edge, cad, mid in zip(edges.tolist(), on_cad, slid_mids):
        if cad:  # the curved mid-nodes followed their corners onto the cylinder
            assert np.allclose(mid, supports.mid_node(tuple(edge), slid[edge[0]], slid[edge[1]]))


def test_a_crease_corner_stops_short_of_its_edge_end():
    """Sliding a corner on the seam up towards the top circle helps the element all the way:
    projected onto the seam, the corner would land on the CAD vertex at its top, where the
    mesh has a node of other tets (node 4 here; the Idflibs 0603 resistor got two nodes in one
    place so). It stops short of it, and the element is valid there."""
    points, tets, edges, edge_of_tet, on_cad, mids, supports = curved_tet_on_cylinder(
        [[1.0, 0.0, 1.8226], [0.7807, -0.6249, 1.7917], [0.785, 0.6195, 1.8613], [1.2251, 0.1018, 1.2876]],
        [0, 0, 0, 1], on_seam=[0])
    points = np.vstack([points, [1.0, 0.0, 2.0]])

    slid, slid_mids, moved = slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, np.array([0]), supports)

    assert 0 in moved
    assert np.allclose(slid[0, :2], [1.0, 0.0])  # on the seam
    assert 1.9 < slid[0, 2] < 2.0 - 1e-6
    assert _scaled_worst_jacobian(slid, slid_mids, tets, edge_of_tet)[0] > 0


def test_mid_nodes_slide_along_the_cylinder_where_the_corners_cannot_move():
    """The same kind of tet with all four corners on CAD vertices: it inverts at one end of a
    curved edge only, and moving that edge's mid-node along the cylinder, off the arc's
    midpoint, turns the curved edge's end tangent and untangles it. The corners stay, the moved
    mid-nodes stay on the cylinder within reach of where curving put them, the free ones stay."""
    points, tets, edges, edge_of_tet, on_cad, mids, supports = curved_tet_on_cylinder(
        [on_cylinder(-28, 0.5), on_cylinder(4.6, 0.5), on_cylinder(2.4, 0.83), [1.152, 0.114, 0.523]],
        [1, 2, 3, 4])

    assert slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, np.array([0]), supports)[2] == []
    slid, slid_mids, moved = slide_mid_nodes(points, tets, edges, edge_of_tet, mids, on_cad, np.array([0]), supports)

    assert _scaled_worst_jacobian(slid, slid_mids, tets, edge_of_tet)[0] > 0
    assert np.array_equal(slid, points)
    assert moved and all(on_cad[moved])
    for mid in moved:
        assert np.isclose(np.linalg.norm(slid_mids[mid, :2]), 1.0)
        length = np.linalg.norm(points[edges[mid, 0]] - points[edges[mid, 1]])
        assert np.linalg.norm(slid_mids[mid] - mids[mid]) <= _MID_NODE_REACH * length + 1e-12
    assert np.array_equal(slid_mids[~on_cad], mids[~on_cad])
