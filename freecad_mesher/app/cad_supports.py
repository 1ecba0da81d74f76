"""Where the vertices and edges of the snapped mesh lie on the B-rep, and how to put a point back there.

A vertex on a CAD vertex is fixed; one on a crease can slide along that B-rep edge, one inside a
patch over that B-rep face; an interior vertex is free. An edge of a crease has its tet10
mid-node on that B-rep edge, any other edge of a boundary or interface triangle on the
triangle's face. Curving (the mid-nodes) and untangling (moving vertices, tet10_sliding.py) both
go through here, so a node that moves stays where FEM constraints look for it.
"""
import numpy as np

from .snapping import project_onto_edge, project_onto_face, refs_by_vertex

FIXED, FREE = "fixed", "free"


def edge_key(a, b):
    return (a, b) if a < b else (b, a)


class CadSupports:
    def __init__(self, native_mesh, location, inventory):
        self._inventory = inventory
        # (a, b) with a < b -> ("Edge", n) or ("Face", n): what the edge's mid-node lies on
        self.of_edge = {}
        for (a, b), crease in zip(native_mesh.edges.tolist(), native_mesh.edge_refs.tolist()):
            self.of_edge[edge_key(a, b)] = ("Edge", crease)
        for triangle, patch in zip(native_mesh.triangles.tolist(), native_mesh.triangle_refs.tolist()):
            for u, v in ((0, 1), (1, 2), (2, 0)):
                self.of_edge.setdefault(edge_key(triangle[u], triangle[v]), ("Face", patch))
        patches_of_vertex = refs_by_vertex(native_mesh.triangles, native_mesh.triangle_refs)
        self._of_vertex = {}  # vertex -> ("Edge", n) or ("Face", n) or FIXED; absent: FREE
        for vertex in np.flatnonzero(location.corner):
            self._of_vertex[int(vertex)] = FIXED
        for vertex in np.flatnonzero((location.corner == 0) & (location.crease > 0)):
            self._of_vertex[int(vertex)] = ("Edge", int(location.crease[vertex]))
        for vertex in np.flatnonzero((location.corner == 0) & (location.crease == 0) & (location.patch > 0)):
            patches = patches_of_vertex[int(vertex)]
            # On two patches off any crease (faces tangent without a shared edge): no one face to slide on.
            self._of_vertex[int(vertex)] = ("Face", next(iter(patches))) if len(patches) == 1 else FIXED

    def of_vertex(self, vertex):
        return self._of_vertex.get(vertex, FREE)

    def project(self, support, point):
        kind, number = support
        if kind == "Edge":
            return np.array(project_onto_edge(self._inventory.edge(number), point))
        return np.array(project_onto_face(self._inventory.face(number), self._inventory.surface(number), point))

    def mid_node(self, key, first, second):
        """The mid-node of CAD edge `key` between corner positions `first` and `second`."""
        return self.project(self.of_edge[key], 0.5 * (np.asarray(first) + np.asarray(second)))
