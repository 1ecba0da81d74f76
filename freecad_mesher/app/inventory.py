"""The B-rep inventory: solids, faces, edges and vertices under FreeCAD's own 1-based names.

Face3 is patch 3, Edge5 is crease 5, Vertex2 is corner 2 everywhere downstream, so a boundary
node can always be traced back to the CAD entity a FEM constraint references.
"""
from dataclasses import dataclass, field


from ..core.errors import InvalidGeometryError


@dataclass
class BrepInventory:
    shape: object
    solids: list
    faces: list  # faces[i] is Face{i+1}
    edges: list
    vertices: list
    face_edges: dict = field(default_factory=dict)  # face number -> edge numbers bounding it

    def face(self, number):
        return self.faces[number - 1]

    def edge(self, number):
        return self.edges[number - 1]

    def vertex(self, number):
        return self.vertices[number - 1]

    @property
    def diagonal(self):
        return self.shape.BoundBox.DiagonalLength


def take_inventory(shape):
    """Inventory of a shape holding exactly one valid, closed solid; InvalidGeometryError otherwise."""
    if shape is None or not hasattr(shape, "isNull"):
        raise InvalidGeometryError(f"expected a Part shape, got {type(shape).__name__}")
    if shape.isNull() or not shape.Faces:
        raise InvalidGeometryError("the shape is empty: it has no faces to mesh")
    solids = shape.Solids
    if not solids:
        kind = "a single face" if len(shape.Faces) == 1 else (
            "an open shell" if any(not s.isClosed() for s in shape.Shells) else "a shell, not a solid")
        raise InvalidGeometryError(
            f"the shape is {kind} ({len(shape.Faces)} face(s)) and encloses no volume; "
            f"make a solid from it first (Part > Convert to solid)"
        )
    if len(solids) > 1:
        raise InvalidGeometryError(
            f"the shape holds {len(solids)} solids; this version meshes one solid at a time"
        )
    solid = solids[0]
    for shell_number, shell in enumerate(solid.Shells, start=1):
        if not shell.isClosed():
            raise InvalidGeometryError(f"Shell{shell_number} of the solid is open: the solid has a gap")
    if not solid.isValid():
        raise InvalidGeometryError("the solid is not valid (Part > Check geometry tells where)")
    if solid.Volume <= 0.0:
        raise InvalidGeometryError(
            f"the solid has volume {solid.Volume:g}: it is inverted or flat (reverse or rebuild it)"
        )
    inventory = BrepInventory(shape, solids, shape.Faces, shape.Edges, shape.Vertexes)
    inventory.face_edges = _face_edge_numbers(inventory)
    return inventory


def _face_edge_numbers(inventory):
    numbers_by_hash = {}
    for number, edge in enumerate(inventory.edges, start=1):
        numbers_by_hash.setdefault(edge.hashCode(), []).append(number)
    face_edges = {}
    for face_number, face in enumerate(inventory.faces, start=1):
        found = []
        for edge in face.Edges:
            matches = [n for n in numbers_by_hash.get(edge.hashCode(), ())
                       if inventory.edge(n).isSame(edge)]
            if not matches:
                raise InvalidGeometryError(f"an edge of Face{face_number} is not an edge of the solid")
            found.append(matches[0])
        face_edges[face_number] = found
    return face_edges


def edge_parameter(edge, point):
    """Parameter on `edge` of the point of its bounded curve closest to `point`."""
    first, last = edge.ParameterRange
    curve = edge.Curve
    parameter = curve.parameter(point)
    if curve.isPeriodic():
        period = curve.period()
        while parameter < first - 1e-12:
            parameter += period
        while parameter > first + period:
            parameter -= period
    if first <= parameter <= last:
        return parameter
    # Outside the bounded edge: the nearer end is the closest point.
    return first if (edge.valueAt(first) - point).Length <= (edge.valueAt(last) - point).Length else last


def distance_to_edge(edge, point):
    return (edge.valueAt(edge_parameter(edge, point)) - point).Length
