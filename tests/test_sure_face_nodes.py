"""The nodes the constraint check need not ask FreeCAD about (app/sure_face_nodes.py): every
node it calls sure is one getNodesByFace finds, and it calls sure the nodes on a face's edges and
vertices, and those clear of a plane's wires."""
import numpy as np

import FreeCAD
import Fem
import Part

from freecad_mesher.app.sure_face_nodes import nodes_surely_found
from freecad_mesher.core.polylines import inside_clear_of_border, near_polyline


def _loop(corners):
    corners = np.asarray(corners, dtype=float)
    return np.stack([corners, np.roll(corners, -1, axis=0)], axis=1)


def test_a_square_with_a_square_hole():
    segments = np.vstack([_loop([(0, 0), (10, 0), (10, 10), (0, 10)]),
                          _loop([(4, 4), (4, 6), (6, 6), (6, 4)])])
    points = np.array([(1, 1), (5, 5), (11, 5), (-1, 5), (3, 5), (9.95, 5), (4.05, 5), (5, 9.99)])
    inside = inside_clear_of_border(points, segments, band=0.1)
    assert inside.tolist() == [True, False, False, False, True, False, False, False]


def test_a_fine_circle_against_its_radius():
    """Many segments, so the points go through many strips, each against the segments near it."""
    angles = np.linspace(0.0, 2 * np.pi, 2001)[:-1]
    radius, band = 5.0, 0.01
    segments = _loop(np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1))
    points = np.random.default_rng(3).uniform(-6, 6, size=(20000, 2))
    inside = inside_clear_of_border(points, segments, band)
    distance = np.hypot(points[:, 0], points[:, 1])
    sagitta = radius * (1 - np.cos(np.pi / 2000))
    assert not inside[distance > radius - band].any()
    np.testing.assert_array_equal(inside[distance < radius - band - sagitta],
                                  True)


def _plate_with_hole_and_notch():
    """A non-convex planar face with an inner wire, placed off the axes (the face's Surface
    is then in the global frame)."""
    plate = Part.makeBox(20, 12, 2)
    plate = plate.cut(Part.makeCylinder(3, 2, FreeCAD.Vector(6, 6, 0)))
    plate = plate.cut(Part.makeBox(6, 5, 2, FreeCAD.Vector(12, 7, 0)))
    plate.Placement = FreeCAD.Placement(FreeCAD.Vector(3, -2, 5), FreeCAD.Rotation(FreeCAD.Vector(1, 2, 3), 37))
    top = next(face for face in plate.Faces
               if face.Surface.__class__.__name__ == "Plane" and len(face.Wires) == 2
               and abs(face.CenterOfMass.sub(plate.Placement.multVec(FreeCAD.Vector(10, 6, 2))).dot(
                   face.normalAt(0, 0))) < 1e-9)
    return plate, top


def _found_by_freecad(face, points):
    probe = Fem.FemMesh()
    for number, (x, y, z) in enumerate(points.tolist(), start=1):
        probe.addNode(x, y, z, number)
    found = probe.getNodesByFace(face)
    return np.array([number in found for number in range(1, len(points) + 1)])


def test_points_near_a_polyline():
    polyline = np.array([(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (10.0, 10.0, 0.0)])
    points = np.array([(5, 0.05, 0), (5, 0.2, 0), (10.05, 5, 0.05), (10.1, 10.1, 0), (0, 5, 0)])
    assert near_polyline(points, polyline, reach=0.1).tolist() == [True, False, True, False, False]


def _points_on_and_around(face, rng, count):
    """Points of the face's plane over its box (some just off the plane: within the tolerance,
    1e-7, and beyond it), on its edges and vertices, and next to its edges."""
    plane_point, normal = np.array(face.Surface.Position), np.array(face.Surface.Axis)
    box = face.BoundBox
    spread = rng.uniform([box.XMin - 1, box.YMin - 1, box.ZMin - 1], [box.XMax + 1, box.YMax + 1, box.ZMax + 1],
                         size=(count, 3))
    spread -= np.outer((spread - plane_point) @ normal, normal)
    spread[:count // 10] += np.outer(rng.choice([2e-8, 6e-8, 2e-7, 1e-3], size=count // 10), normal)
    edges = face.Edges
    on_edges = np.array([tuple(edges[k % len(edges)].valueAt(rng.uniform(edges[k % len(edges)].FirstParameter,
                                                                          edges[k % len(edges)].LastParameter)))
                         for k in range(count // 5)])
    beside = on_edges + rng.normal(0, 1e-3, size=on_edges.shape)
    corners = np.array([tuple(v.Point) for v in face.Vertexes])
    return np.vstack([spread, on_edges, beside, corners])


def _check_against_freecad(face, points):
    sure = nodes_surely_found(face, points)
    found = _found_by_freecad(face, points)
    assert not (sure & ~found).any(), "called sure a node FreeCAD's search misses"
    return sure


def test_sure_nodes_are_those_freecad_finds_and_most_of_the_face():
    plate, top = _plate_with_hole_and_notch()
    rng = np.random.default_rng(7)
    points = _points_on_and_around(top, rng, 3000)
    sure = _check_against_freecad(top, points)
    edges = top.Edges
    on_plane_clear = np.array([top.distToShape(Part.Vertex(*p))[0] < 1e-12 and min(
        edge.distToShape(Part.Vertex(*p))[0] for edge in edges) > 0.01 for p in points[:3000]])
    assert on_plane_clear.sum() > 500
    assert sure[:3000][on_plane_clear].all(), "a node on the plane clear of its wires was left to the search"
    assert sure[3000:3600].all(), "a node on an edge was left to the search"
    assert sure[-len(top.Vertexes):].all(), "a node on a vertex was left to the search"


def test_on_a_curved_face_the_nodes_on_its_edges_are_sure_and_the_others_searched():
    """A cylinder's side: its two circles and the seam."""
    cylinder = Part.makeCylinder(2, 5)
    cylinder.Placement = FreeCAD.Placement(FreeCAD.Vector(1, 2, 3), FreeCAD.Rotation(FreeCAD.Vector(0, 1, 1), 20))
    side = next(face for face in cylinder.Faces if face.Surface.__class__.__name__ == "Cylinder")
    rng = np.random.default_rng(11)
    on_edges = np.array([tuple(edge.valueAt(t)) for edge in side.Edges
                         for t in rng.uniform(edge.FirstParameter, edge.LastParameter, 50)])
    on_surface = np.array([tuple(side.valueAt(u, v)) for u, v in rng.uniform([0.1, 0.1], [6.1, 4.9], (100, 2))])
    sure = _check_against_freecad(side, np.vstack([on_edges, on_surface, on_edges + 1e-3]))
    assert sure[:len(on_edges)].all()
    assert not sure[len(on_edges):].any()
