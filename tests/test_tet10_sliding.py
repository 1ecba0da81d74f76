"""Corners slid along the CAD to untangle a curved tet10 (app/tet10_sliding.py), on a real
FreeCAD cylinder: the corners stay on its face, the CAD vertex does not move."""
import numpy as np
import pytest

import Part

from freecad_mesher.app.cad_supports import CadSupports
from freecad_mesher.app.inventory import take_inventory
from freecad_mesher.app.snapping import locate_boundary_vertices
from freecad_mesher.app.tet10_sliding import _scaled_worst_jacobian, slide_corners
from freecad_mesher.core.medit import MeditMesh
from freecad_mesher.core.quality import signed_volumes
from freecad_mesher.core.second_order import tet_edges


def on_cylinder(angle_degrees, z):
    angle = np.radians(angle_degrees)
    return [np.cos(angle), np.sin(angle), z]


@pytest.mark.parametrize("apex_offset", [0.05, 0.1, 0.15])
def test_face_corners_slide_over_the_cylinder_until_the_element_is_valid(apex_offset):
    """A tet with one face on a cylinder of radius 1 and its apex, a CAD vertex, just outside it
    (as at a hole): curving the face's edges onto the cylinder bends them towards the apex and
    turns the tet10 inside out; sliding the three face corners over the cylinder shortens the
    chords and untangles it."""
    inventory = take_inventory(Part.makeCylinder(1.0, 2.0))
    lateral = next(n for n, face in enumerate(inventory.faces, start=1)
                   if face.Surface.__class__.__name__ == "Cylinder")
    points = np.array([on_cylinder(-35, 0.5), on_cylinder(35, 0.5), on_cylinder(0, 1.3),
                       [1.0 + apex_offset, 0.0, 0.9]])
    tets = np.array([[0, 1, 2, 3]])
    assert signed_volumes(points, tets)[0] > 0
    mesh = MeditMesh(vertices=points, vertex_refs=np.array([0, 0, 0, 1]), triangles=np.array([[0, 1, 2]]),
                     triangle_refs=np.array([lateral]))
    supports = CadSupports(mesh, locate_boundary_vertices(mesh), inventory)
    edges, edge_of_tet = tet_edges(tets)
    on_cad = np.array([tuple(edge) in supports.of_edge for edge in edges.tolist()])
    mids = np.array([supports.mid_node(tuple(edge), points[edge[0]], points[edge[1]]) if cad
                     else 0.5 * (points[edge[0]] + points[edge[1]]) for edge, cad in zip(edges.tolist(), on_cad)])
    assert _scaled_worst_jacobian(points, mids, tets, edge_of_tet)[0] < 0

    slid, slid_mids, moved = slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, np.array([0]), supports)

    assert _scaled_worst_jacobian(slid, slid_mids, tets, edge_of_tet)[0] > 0
    assert moved == [0, 1, 2]
    assert np.allclose(np.linalg.norm(slid[:3, :2], axis=1), 1.0)  # still on the cylinder
    assert np.all((slid[:3, 2] > 0) & (slid[:3, 2] < 2))
    assert np.array_equal(slid[3], points[3])  # the CAD vertex
    for edge, cad, mid in zip(edges.tolist(), on_cad, slid_mids):
        if cad:  # the curved mid-nodes followed their corners onto the cylinder
            assert np.allclose(mid, supports.mid_node(tuple(edge), slid[edge[0]], slid[edge[1]]))
