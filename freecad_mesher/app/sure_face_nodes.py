"""Nodes that FreeCAD's getNodesByFace is sure to find on a face, told without asking it.

getNodesByFace keeps a node when its BRepExtrema distance to the bounded face is under the face's
tolerance: the least distance to the face's surface inside its wires, to its edges' 3D curves
and to its vertices. That query costs 0.07-1.2 ms a node, more the more edges the face has (2.4
of the 5.3 s make_mesh took on the bundled bracket, 70 of 192 s on Idflibs' 0805 resistor). Three
cheaper facts settle most nodes, each leaving the distance under a quarter of the tolerance:

- the node is at one of the face's vertices;
- the node is on one of its edges: its projection onto the edge's 3D curve falls within the
  edge and is that close (snapping put every crease node there);
- on a plane, the node is that close to the plane and its foot lies inside the face's wires,
  clear of them (core/polylines.py).

Nodes none of them settles are left to FreeCAD's own search, so nothing it would miss can pass.
"""
import numpy as np

import FreeCAD
import Part

from ..core.polylines import inside_clear_of_border, near_polyline

# The edges become polylines off their curves by at most this fraction of the face's size.
_EDGE_DEFLECTION = 1e-4


def nodes_surely_found(face, points):
    """A boolean mask over points (n, 3): True where getNodesByFace(face) certainly finds the
    node."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    close = 0.25 * face.Tolerance
    deflection = _EDGE_DEFLECTION * face.BoundBox.DiagonalLength
    edges = [edge for edge in face.Edges if not edge.Degenerated]
    polylines = [_closed_polyline(edge, deflection) for edge in edges]
    sure = np.zeros(len(points), dtype=bool)
    surface = face.Surface
    if surface.__class__.__name__ == "Plane" and polylines:
        sure = _inside_plane(face, surface, points, polylines, deflection, close)
    for vertex in face.Vertexes:
        sure |= np.linalg.norm(points - np.array(tuple(vertex.Point)), axis=1) <= close
    for edge, polyline in zip(edges, polylines):
        # A node on the curve is within the polyline's deflection of it.
        candidates = np.flatnonzero(~sure & near_polyline(points, polyline, 2.0 * deflection + close))
        if len(candidates):
            sure[candidates] = _on_edge(edge, points[candidates], close)
    return sure


def _on_edge(edge, points, close):
    """True where the point's projection onto the edge's 3D curve lies within the edge and
    within `close` of the point."""
    try:
        curve = edge.Curve
    except (Part.OCCError, TypeError, RuntimeError):  # no 3D curve FreeCAD can hand out
        return np.zeros(len(points), dtype=bool)
    first, last = edge.FirstParameter, edge.LastParameter
    period = curve.period() if curve.isPeriodic() else None
    result = np.zeros(len(points), dtype=bool)
    for row, point in enumerate(points.tolist()):
        vector = FreeCAD.Vector(*point)
        try:
            parameter = curve.parameter(vector)
        except Part.OCCError:
            continue
        if period is not None:
            parameter = first + (parameter - first) % period
        result[row] = first <= parameter <= last and (curve.value(parameter) - vector).Length <= close
    return result


def _inside_plane(face, plane, points, polylines, deflection, close):
    origin = np.array(plane.Position, dtype=float)
    normal = np.array(plane.Axis, dtype=float)
    normal /= np.linalg.norm(normal)
    first_axis = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    first_axis /= np.linalg.norm(first_axis)
    axes = (first_axis, np.cross(normal, first_axis))
    on_plane = np.abs(_along(points - origin, normal)) <= close
    segments = [_in_plane(polyline - origin, axes) for polyline in polylines]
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


def _closed_polyline(edge, deflection):
    """The edge as points along its 3D curve, its two ends exactly its vertices' points, so that
    the polylines of a wire close bit for bit."""
    polyline = np.array([tuple(p) for p in edge.discretize(Deflection=deflection)], dtype=float)
    ends = [np.array(tuple(v.Point), dtype=float) for v in edge.Vertexes]
    first, last = ends if len(ends) == 2 else (ends[0], ends[0])
    if len(ends) == 2 and (np.linalg.norm(polyline[0] - last) + np.linalg.norm(polyline[-1] - first)
                           < np.linalg.norm(polyline[0] - first) + np.linalg.norm(polyline[-1] - last)):
        first, last = last, first
    polyline[0], polyline[-1] = first, last
    return polyline
