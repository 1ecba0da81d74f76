"""Nodes that FreeCAD's getNodesByFace is sure to find on a planar face, told without asking it.

getNodesByFace keeps a node when its BRepExtrema distance to the bounded face is under the face's
tolerance. That distance query costs about 0.1-0.4 ms a node on a plane, more the more edges the
plane has (2 ms on a 33-edge face of Idflibs' 0805 resistor), and planes took 2.3 of the 2.4 s the
check spent on the bundled bracket. On a plane the answer follows from geometry alone: a node
within a quarter of the tolerance of the plane whose foot lies inside the face's wires, clear of
them, is within the tolerance of the face. Nodes near the wires or off the plane are left to
FreeCAD's own search, so nothing it would miss can pass.
"""
import numpy as np

from ..core.polygon_inside import inside_clear_of_border

# The wires become polylines off their curves by at most this fraction of the face's size.
_WIRE_DEFLECTION = 1e-4


def nodes_surely_on_plane(face, points):
    """A boolean mask over points (n, 3): True where getNodesByFace(face) certainly finds the
    node. None when face is not planar (nothing is told then)."""
    plane = face.Surface
    if plane.__class__.__name__ != "Plane":
        return None
    origin = np.array(plane.Position, dtype=float)
    normal = np.array(plane.Axis, dtype=float)
    normal /= np.linalg.norm(normal)
    first_axis = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    first_axis /= np.linalg.norm(first_axis)
    axes = (first_axis, np.cross(normal, first_axis))
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    on_plane = np.abs(_along(points - origin, normal)) <= 0.25 * face.Tolerance
    deflection = _WIRE_DEFLECTION * face.BoundBox.DiagonalLength
    segments = [_in_plane(polyline - origin, axes) for polyline in _closed_edge_polylines(face, deflection)]
    # The region the polylines bound differs from the face's (bounded by its edges' curves on the
    # plane, each within its tolerance of the 3D curve) only within this band of them.
    band = (deflection + max(edge.Tolerance for edge in face.Edges)
            + max(vertex.Tolerance for vertex in face.Vertexes) + face.Tolerance)
    inside = inside_clear_of_border(_in_plane(points[on_plane] - origin, axes),
                                    np.vstack([np.stack([s[:-1], s[1:]], axis=1) for s in segments]), band)
    surely = np.zeros(len(points), dtype=bool)
    surely[np.flatnonzero(on_plane)[inside]] = True
    return surely


def _along(offsets, axis):
    """Components of offsets (n, 3) along axis, by elementwise operations only: the same point
    gets the same bits wherever it sits in the array (a BLAS product need not), which keeps the
    projected polylines closed."""
    return offsets[:, 0] * axis[0] + offsets[:, 1] * axis[1] + offsets[:, 2] * axis[2]


def _in_plane(offsets, axes):
    return np.stack([_along(offsets, axis) for axis in axes], axis=1)


def _closed_edge_polylines(face, deflection):
    """Each edge of the face as points along its 3D curve, its two ends exactly its vertices'
    points, so that the polylines of a wire close bit for bit."""
    polylines = []
    for edge in face.Edges:
        if edge.Degenerated:
            continue
        polyline = np.array([tuple(p) for p in edge.discretize(Deflection=deflection)], dtype=float)
        ends = [np.array(tuple(v.Point), dtype=float) for v in edge.Vertexes]
        first, last = ends if len(ends) == 2 else (ends[0], ends[0])
        if len(ends) == 2 and (np.linalg.norm(polyline[0] - last) + np.linalg.norm(polyline[-1] - first)
                               < np.linalg.norm(polyline[0] - first) + np.linalg.norm(polyline[-1] - last)):
            first, last = last, first
        polyline[0], polyline[-1] = first, last
        polylines.append(polyline)
    return polylines
