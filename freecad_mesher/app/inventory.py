"""The B-rep inventory: solids, faces, edges and vertices under FreeCAD's own 1-based names.

Face3 is patch 3, Edge5 is crease 5, Vertex2 is corner 2, Solid2 is subdomain 2 everywhere
downstream, so a boundary node or a tet can always be traced back to the CAD entity a FEM
constraint or material references.

Several solids are meshed together when they share faces (CompSolid, BooleanFragments): a shared
face is one patch between two subdomains. Solids that only touch (coincident faces that are not
the same B-rep face, e.g. a compound of two stacked boxes) are made to share their faces by
OCC's general fuse (BOPAlgo, what BooleanFragments runs); the faces of that working shape are
then mapped back to the user's faces by position, so groups and checks keep the user's names.
Solids that share nothing at all, not even a vertex, fall into separate solid groups, each
meshed on its own (as Gmsh and Netgen mesh every solid): the space between them is not meshed
and no gap between them has to be resolved.
Solids that overlap are an error naming them, unless fragment_overlaps asks for the general
fuse's fragments to be meshed as the solids.
"""
from dataclasses import dataclass, field

import Part

from ..core.errors import InvalidGeometryError

# Two solids overlap when their common volume exceeds this fraction of the smaller one.
_OVERLAP_FRACTION = 1e-6


@dataclass
class BrepInventory:
    shape: object  # the shape meshed (the user's, or its general fuse when solids only touch)
    solids: list  # solids[k] is Solid{k+1}
    faces: list  # faces[i] is Face{i+1}
    edges: list
    vertices: list
    face_edges: dict = field(default_factory=dict)  # face number -> edge numbers bounding it
    face_solids: dict = field(default_factory=dict)  # face number -> solid numbers (1 or 2; 0 if loose)
    # solid numbers, ascending, of each set of solids connected by shared faces, edges or vertices
    solid_groups: list = field(default_factory=list)
    source: object = None  # the user's shape; numbers in references and groups are its own
    # entity kind -> {number in `shape` -> numbers in `source`}; absent when shape is source
    source_numbers: dict = field(default_factory=dict)
    # face number -> its Surface: FreeCAD builds that object anew on each access (about 180 us
    # for a plane, against 2 us to project a point onto it), and snapping projects every node
    _surfaces: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def face(self, number):
        return self.faces[number - 1]

    def surface(self, number):
        found = self._surfaces.get(number)
        if found is None:
            found = self._surfaces[number] = self.face(number).Surface
        return found

    def edge(self, number):
        return self.edges[number - 1]

    def vertex(self, number):
        return self.vertices[number - 1]

    @property
    def diagonal(self):
        return self.shape.BoundBox.DiagonalLength

    @property
    def interface_faces(self):
        """Numbers of the faces shared by two solids."""
        return sorted(n for n, solids in self.face_solids.items() if len(solids) == 2)

    def source_names(self, kind, number):
        """The user's entity numbers ("Face", 3 -> [3], or the faces it came from)."""
        if self.shape is self.source:
            return [number]
        return self.source_numbers[kind].get(number, [])

    def meshed_numbers(self, kind, source_number):
        """The entities of the meshed shape that come from the user's entity `source_number`."""
        if self.shape is self.source:
            return [source_number]
        return sorted(n for n, sources in self.source_numbers[kind].items() if source_number in sources)


def take_inventory(shape, fragment_overlaps=False):
    """Inventory of a shape holding valid, closed solids; InvalidGeometryError otherwise."""
    if shape is None or not hasattr(shape, "isNull"):
        raise InvalidGeometryError(f"expected a Part shape, got {type(shape).__name__}")
    if shape.isNull() or not shape.Faces:
        raise InvalidGeometryError("the shape is empty: it has no faces to mesh")
    solids = shape.Solids
    if not solids:
        kind = "a single face" if len(shape.Faces) == 1 else (
            "an open shell" if any(not s.isClosed() for s in shape.Shells) else "a shell, not a solid")
        raise InvalidGeometryError(
            f"the shape is {kind} ({len(shape.Faces)} face(s)) and encloses no volume"
            f"{_free_edges_text(shape)}; make a solid from it first (Part > Convert to solid)"
        )
    for number, solid in enumerate(solids, start=1):
        _check_solid(solid, f"Solid{number}" if len(solids) > 1 else "the solid")
    meshed, source_numbers = shape, {}
    if len(solids) > 1:
        meshed, source_numbers = _shared_face_shape(shape, fragment_overlaps)
    inventory = BrepInventory(meshed, meshed.Solids, meshed.Faces, meshed.Edges, meshed.Vertexes,
                              source=shape, source_numbers=source_numbers)
    inventory.face_edges = _face_edge_numbers(inventory)
    inventory.face_solids = _face_solid_numbers(inventory)
    inventory.solid_groups = _solid_groups(inventory)
    return inventory


def _free_edges_text(shape):
    """The edges bounding a single face: where the shell is open (seams are not free)."""
    free = [edge for shell in shape.Shells for edge in shell.getFreeEdges().Edges]
    names = [f"Edge{number}" for number, edge in enumerate(shape.Edges, start=1)
             if any(edge.isSame(other) for other in free)]
    if not names:
        return ""
    listed = ", ".join(names[:8]) + (f" and {len(names) - 8} more" if len(names) > 8 else "")
    return f"; free edges (on one face only): {listed}; join the faces (Part > Shape builder)"


def _check_solid(solid, name):
    for shell_number, shell in enumerate(solid.Shells, start=1):
        if not shell.isClosed():
            raise InvalidGeometryError(f"Shell{shell_number} of {name} is open: the solid has a gap")
    if not solid.isValid():
        raise InvalidGeometryError(f"{name} is not valid (Part > Check geometry tells where)")
    if solid.Volume <= 0.0:
        raise InvalidGeometryError(
            f"{name} has volume {solid.Volume:g}: it is inverted or flat (reverse or rebuild it)"
        )


def _shared_face_shape(shape, fragment_overlaps):
    """The shape whose solids share their coincident faces, and its map back to `shape`."""
    solids = shape.Solids
    fused, pieces = solids[0].generalFuse(solids[1:])
    # generalFuse lists no pieces for a solid it left unchanged (one touching no other solid).
    pieces = [own or [solid] for own, solid in zip(pieces, solids)]
    overlaps = _overlaps(solids)
    if overlaps and not fragment_overlaps:
        (i, j, volume), more = overlaps[0], len(overlaps) - 1
        raise InvalidGeometryError(
            f"Solid{i} and Solid{j} overlap by {volume:.4g} mm^3"
            + (f" ({more} more overlapping pair(s))" if more else "")
            + "; fragment them first (Part BooleanFragments) or pass fragment_overlaps=True")
    if not overlaps and _shared_face_count(Part.makeCompound([own[0] for own in pieces])) == _shared_face_count(shape):
        return shape, {}  # the solids already share their faces (or do not touch)
    if overlaps:
        meshed = Part.makeCompound(fused.Solids)
        solid_sources = {m: [k for k, own in enumerate(pieces, start=1) if any(p.isSame(s) for p in own)]
                         for m, s in enumerate(meshed.Solids, start=1)}
    else:  # each solid is one piece: keep the user's solid order
        meshed = Part.makeCompound([own[0] for own in pieces])
        solid_sources = {k: [k] for k in range(1, len(solids) + 1)}
    tolerance = 1e-7 * shape.BoundBox.DiagonalLength
    return meshed, {
        "Solid": solid_sources,
        "Face": _coincident(meshed.Faces, shape.Faces, tolerance),
        "Edge": _coincident(meshed.Edges, shape.Edges, tolerance),
        "Vertex": _coincident(meshed.Vertexes, shape.Vertexes, tolerance),
    }


def _shared_face_count(shape):
    """Faces that belong to two solids of `shape`."""
    owners = {}
    for solid in shape.Solids:
        for face in solid.Faces:
            same = [key for key in owners.get(face.hashCode(), []) if key[0].isSame(face)]
            if same:
                same[0][1] += 1
            else:
                owners.setdefault(face.hashCode(), []).append([face, 1])
    return sum(1 for entries in owners.values() for _, count in entries if count > 1)


def _overlaps(solids):
    """(i, j, common volume) of each pair of solids that overlap."""
    found = []
    for i, a in enumerate(solids, start=1):
        for j, b in enumerate(solids[i:], start=i + 1):
            if not a.BoundBox.intersect(b.BoundBox):
                continue
            volume = a.common(b).Volume
            if volume > _OVERLAP_FRACTION * min(a.Volume, b.Volume):
                found.append((i, j, volume))
    return found


def _coincident(pieces, originals, tolerance):
    """piece number -> numbers of the originals it lies on (an interior point of it within tolerance)."""
    mapping = {}
    for number, piece in enumerate(pieces, start=1):
        point = _interior_point(piece)
        mapping[number] = [k for k, original in enumerate(originals, start=1)
                           if _near_box(original, point, tolerance)
                           and original.distToShape(Part.Vertex(point))[0] <= tolerance]
    return mapping


def _near_box(shape, point, tolerance):
    box = shape.BoundBox
    box.enlarge(tolerance)
    return box.isInside(point)


def _interior_point(shape):
    if shape.ShapeType == "Vertex":
        return shape.Point
    if shape.ShapeType == "Edge":
        first, last = shape.ParameterRange
        return shape.valueAt(0.5 * (first + last))
    points, triangles = shape.tessellate(0.1 * shape.BoundBox.DiagonalLength)
    a, b, c = (points[i] for i in max(triangles, key=lambda t: _area(points, t)))
    u, v = shape.Surface.parameter((a + b + c) * (1.0 / 3.0))
    return shape.Surface.value(u, v)


def _area(points, triangle):
    a, b, c = (points[i] for i in triangle)
    return (b - a).cross(c - a).Length


def _face_solid_numbers(inventory):
    numbers_by_hash = {}
    for number, face in enumerate(inventory.faces, start=1):
        numbers_by_hash.setdefault(face.hashCode(), []).append(number)
    face_solids = {number: [] for number in range(1, len(inventory.faces) + 1)}
    for solid_number, solid in enumerate(inventory.solids, start=1):
        for face in solid.Faces:
            for number in numbers_by_hash.get(face.hashCode(), ()):
                if inventory.face(number).isSame(face) and solid_number not in face_solids[number]:
                    face_solids[number].append(solid_number)
    for number, solids in face_solids.items():
        if len(solids) > 2:
            raise InvalidGeometryError(
                f"Face{number} is shared by {len(solids)} solids "
                f"({', '.join(f'Solid{s}' for s in solids)}); a face can separate two solids only")
    return face_solids


def _solid_groups(inventory):
    """The solids connected through shared B-rep vertices (a shared face or edge has them too)."""
    group_of = list(range(len(inventory.solids) + 1))  # union-find over solid numbers

    def root(solid):
        while group_of[solid] != solid:
            group_of[solid] = group_of[group_of[solid]]
            solid = group_of[solid]
        return solid

    owners = {}  # vertex hash -> [(vertex, solid number)]
    for number, solid in enumerate(inventory.solids, start=1):
        for vertex in solid.Vertexes:
            entries = owners.setdefault(vertex.hashCode(), [])
            for other_vertex, other in entries:
                if other_vertex.isSame(vertex):
                    group_of[root(number)] = root(other)
            entries.append((vertex, number))
    groups = {}
    for number in range(1, len(inventory.solids) + 1):
        groups.setdefault(root(number), []).append(number)
    return sorted(groups.values())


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
    try:
        parameter = curve.parameter(point)
    except Part.OCCError:  # no one nearest point on the whole curve: the centre of a circle
        return _nearest_parameter(edge, point)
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


def _nearest_parameter(edge, point):
    """edge_parameter by the bounded edge's own distance search (one of several nearest points)."""
    _, _, supports = edge.distToShape(Part.Vertex(point))
    kind, index, parameter = supports[0][:3]
    if kind == "Edge":
        return parameter
    first, last = edge.ParameterRange
    end = edge.Vertexes[index].Point
    return first if (edge.valueAt(first) - end).Length <= (edge.valueAt(last) - end).Length else last


def distance_to_edge(edge, point):
    return (edge.valueAt(edge_parameter(edge, point)) - point).Length
