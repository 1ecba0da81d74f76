"""Snapping: every boundary node onto its exact CAD vertex, edge or face.

FreeCAD constraints find their nodes geometrically, within the face tolerance (1e-7 mm on native
geometry), so a node left on the tessellation is a node a constraint silently misses.
"""
from dataclasses import dataclass

import numpy as np

import FreeCAD
import Part

from .inventory import edge_parameter


@dataclass
class BoundaryLocation:
    """Where each mesh vertex lies on the B-rep: 0 = not on it, else the 1-based entity number."""
    corner: np.ndarray
    crease: np.ndarray
    patch: np.ndarray


def locate_boundary_vertices(mesh):
    """Classify the vertices of the native output from its tagged corners, creases and facets."""
    count = len(mesh.vertices)
    corner = np.where(mesh.vertex_refs > 0, mesh.vertex_refs, 0)
    crease = np.zeros(count, dtype=np.int64)
    crease[mesh.edges.ravel()] = np.repeat(mesh.edge_refs, 2)
    patch = np.zeros(count, dtype=np.int64)
    patch[mesh.triangles.ravel()] = np.repeat(mesh.triangle_refs, 3)
    return BoundaryLocation(corner=corner, crease=crease, patch=patch)


def snapped_vertices(mesh, location, inventory):
    """Vertex coordinates with corners, crease and patch vertices moved onto the CAD."""
    points = np.array(mesh.vertices, dtype=float)
    patches_of_vertex = refs_by_vertex(mesh.triangles, mesh.triangle_refs)
    creases_of_vertex = refs_by_vertex(mesh.edges, mesh.edge_refs)
    for index in np.flatnonzero(location.corner):
        points[index] = _vector_tuple(inventory.vertex(int(location.corner[index])).Point)
    for index in np.flatnonzero((location.corner == 0) & (location.crease > 0)):
        points[index] = _closest(
            [project_onto_edge(inventory.edge(e), points[index]) for e in creases_of_vertex[index]],
            points[index])
    for index in np.flatnonzero((location.corner == 0) & (location.crease == 0) & (location.patch > 0)):
        points[index] = _closest(
            [project_onto_face(inventory.face(f), inventory.surface(f), points[index])
             for f in patches_of_vertex[index]],
            points[index])
    return points


def project_onto_edge(edge, point):
    vector = FreeCAD.Vector(*point)
    return _vector_tuple(edge.valueAt(edge_parameter(edge, vector)))


def project_onto_face(face, surface, point):
    """The point of `face`'s `surface` (its Surface, fetched once) nearest `point`."""
    vector = FreeCAD.Vector(*point)
    try:
        u, v = surface.parameter(vector)
        return _vector_tuple(surface.value(u, v))
    except Part.OCCError:
        # Projection onto the underlying surface failed (rare, e.g. degenerate patches):
        # the exact distance computation to the bounded face still gives the foot point.
        return _vector_tuple(face.distToShape(Part.Vertex(vector))[1][0][0])


def refs_by_vertex(elements, refs):
    """For each vertex, the set of refs (patch or crease ids) of the elements around it."""
    by_vertex = {}
    for element, ref in zip(elements.tolist(), refs.tolist()):
        for vertex in element:
            by_vertex.setdefault(vertex, set()).add(ref)
    return by_vertex


def _closest(candidates, point):
    """Of the projections onto the entities a vertex touches, the one nearest the vertex."""
    return min(candidates, key=lambda c: float(np.sum((np.array(c) - point) ** 2)))


def _vector_tuple(vector):
    return (vector.x, vector.y, vector.z)
