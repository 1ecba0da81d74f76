"""The nodes the constraint check need not ask FreeCAD about (app/planar_face_nodes.py): every
node it calls sure is one getNodesByFace finds, and it calls sure the nodes clear of a plane's
wires."""
import numpy as np

import FreeCAD
import Fem
import Part

from freecad_mesher.app.planar_face_nodes import nodes_surely_on_plane
from freecad_mesher.core.polygon_inside import inside_clear_of_border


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


def test_sure_nodes_are_those_freecad_finds_and_most_of_the_face():
    plate, top = _plate_with_hole_and_notch()
    rotation, shift = plate.Placement.Rotation, plate.Placement.Base
    rng = np.random.default_rng(7)
    local = np.column_stack([rng.uniform(-1, 21, 3000), rng.uniform(-1, 13, 3000), np.full(3000, 2.0)])
    # Some points just off the plane: within the face tolerance (1e-7) and beyond it.
    local[:300, 2] += rng.choice([2e-8, 6e-8, 2e-7, 1e-3], size=300)
    # Some points on the wires and next to them.
    edges = top.Edges
    for index in range(300, 600):
        edge = edges[index % len(edges)]
        on_edge = plate.Placement.inverse().multVec(edge.valueAt(rng.uniform(edge.FirstParameter, edge.LastParameter)))
        local[index] = (on_edge.x + rng.normal(0, 1e-3), on_edge.y + rng.normal(0, 1e-3), 2.0)
    points = np.array([tuple(shift + rotation.multVec(FreeCAD.Vector(*p))) for p in local])
    sure = nodes_surely_on_plane(top, points)
    found = _found_by_freecad(top, points)
    assert not (sure & ~found).any(), "called sure a node FreeCAD's search misses"
    clear = np.array([top.distToShape(Part.Vertex(*p))[0] < 1e-12 and min(
        edge.distToShape(Part.Vertex(*p))[0] for edge in edges) > 0.01 for p in points[600:]])
    assert clear.sum() > 1000
    assert sure[600:][clear].all(), "a node on the plane clear of its wires was left to the search"


def test_a_curved_face_is_not_told():
    cylinder = Part.makeCylinder(2, 5)
    curved = next(face for face in cylinder.Faces if face.Surface.__class__.__name__ == "Cylinder")
    assert nodes_surely_on_plane(curved, np.zeros((3, 3))) is None
