"""B-rep -> tagged surface (the piecewise smooth complex the native mesher reads).

One BRepMesh run over the whole shape discretizes each B-rep edge once and reuses that polygon in
every adjacent face (two on a solid, up to four where solids meet), so the triangulations of the
faces, welded by position, are watertight by construction. Each face is read once, in FreeCAD's
face order, which gives the patch tags (a face shared by two solids is one patch); the borders of
each face's triangulation give the crease segments, matched to the face's B-rep edges. Which
solid lies on each side of a patch is tested on the CAD, next to one of its triangles.
"""
from dataclasses import dataclass

import numpy as np

import FreeCAD

from ..core.errors import InvalidGeometryError
from ..core.medit import MeditMesh
from .inventory import distance_to_edge, edge_parameter


@dataclass
class TaggedSurface:
    points: np.ndarray  # (n, 3)
    triangles: np.ndarray  # (m, 3) outward oriented
    patch_ids: np.ndarray  # (m,) B-rep face numbers
    crease_segments: np.ndarray  # (k, 2)
    crease_ids: np.ndarray  # (k,) B-rep edge numbers
    corner_vertices: np.ndarray  # mesh vertex of each B-rep vertex
    corner_ids: np.ndarray  # B-rep vertex numbers
    deflection: float
    # face number -> (inner, outer) solid numbers: its triangles point from inner into outer (0)
    patch_sides: dict

    @property
    def is_single_solid(self):
        return all(sides == (1, 0) for sides in self.patch_sides.values())

    def of_solids(self, solids):
        """The surface of `solids` alone (a solid group, sharing no point with the other solids),
        its solids numbered 1.. in the order given, as the native mesher wants its subdomains."""
        local = {solid: number for number, solid in enumerate(solids, start=1)}
        patch_sides = {patch: tuple(local.get(side, 0) for side in sides)
                       for patch, sides in self.patch_sides.items() if local.keys() & set(sides)}
        keep = np.isin(self.patch_ids, list(patch_sides))
        used = np.unique(self.triangles[keep])
        renumbered = np.full(len(self.points), -1, dtype=np.int64)
        renumbered[used] = np.arange(len(used))
        # Welded points are per position: a crease or corner is the group's when its points are.
        segments = np.isin(self.crease_segments, used).all(axis=1)
        corners = np.isin(self.corner_vertices, used)
        return TaggedSurface(
            points=self.points[used],
            triangles=renumbered[self.triangles[keep]],
            patch_ids=self.patch_ids[keep],
            crease_segments=renumbered[self.crease_segments[segments]].reshape(-1, 2),
            crease_ids=self.crease_ids[segments],
            corner_vertices=renumbered[self.corner_vertices[corners]],
            corner_ids=self.corner_ids[corners],
            deflection=self.deflection,
            patch_sides=patch_sides,
        )

    def to_medit(self):
        vertex_refs = np.zeros(len(self.points), dtype=np.int64)
        vertex_refs[self.corner_vertices] = self.corner_ids
        return MeditMesh(
            vertices=self.points, vertex_refs=vertex_refs,
            triangles=self.triangles, triangle_refs=self.patch_ids,
            edges=self.crease_segments, edge_refs=self.crease_ids,
            corners=self.corner_vertices,
            # Only multi-solid parts (or inward faces) need the block: other MEDIT readers stay happy.
            patch_subdomains=np.array([] if self.is_single_solid else
                                      [(p, *sides) for p, sides in sorted(self.patch_sides.items())],
                                      dtype=np.int64).reshape(-1, 3),
        )


def tessellation_deflection(max_size, diagonal):
    """Linear deflection small against the element size, bounded to keep the PSC affordable."""
    return float(np.clip(max_size / 25.0, diagonal * 2e-5, diagonal / 100.0))


def tessellate(inventory, max_size):
    deflection = tessellation_deflection(max_size, inventory.diagonal)
    inventory.shape.tessellate(deflection)  # the one BRepMesh run; faces below reuse it
    welded = _Welder(inventory.diagonal)
    triangles, patch_ids = [], []
    crease_of_segment = {}
    edge_boxes = _grown_edge_boxes(inventory, 2 * deflection + 1e-3 * inventory.diagonal)
    for face_number, face in enumerate(inventory.faces, start=1):
        local_points, local_triangles = face.tessellate(deflection)
        if not local_triangles:
            raise InvalidGeometryError(f"Face{face_number} could not be tessellated")
        local_to_global = np.array([welded.index(p) for p in local_points], dtype=np.int64)
        face_triangles = local_to_global[np.array(local_triangles, dtype=np.int64).reshape(-1, 3)]
        triangles.append(face_triangles)
        patch_ids.append(np.full(len(face_triangles), face_number, dtype=np.int64))
        tagged = [(segment, _crease_of(segment, welded.points, inventory, face_number, deflection, edge_boxes))
                  for segment in _border_segments(local_triangles, local_to_global)]
        tagged += _seam_segments(face_number, face_triangles, welded.points, inventory)
        for segment, crease in tagged:
            if crease_of_segment.setdefault(segment, crease) != crease:
                raise InvalidGeometryError(
                    f"a border segment of Face{face_number} lies on both Edge"
                    f"{crease_of_segment[segment]} and Edge{crease}"
                )
    points = np.array(welded.points, dtype=float)
    triangles, patch_ids = np.vstack(triangles), np.concatenate(patch_ids)
    keep = triangles[:, 0] != triangles[:, 1]
    keep &= (triangles[:, 1] != triangles[:, 2]) & (triangles[:, 2] != triangles[:, 0])
    triangles, patch_ids = triangles[keep], patch_ids[keep]
    corner_vertices, corner_ids = _corners(points, inventory, deflection)
    segments = np.array(sorted(crease_of_segment), dtype=np.int64).reshape(-1, 2)
    return TaggedSurface(
        points=points,
        triangles=triangles,
        patch_ids=patch_ids,
        crease_segments=segments,
        crease_ids=np.array([crease_of_segment[tuple(s)] for s in segments], dtype=np.int64),
        corner_vertices=corner_vertices,
        corner_ids=corner_ids,
        deflection=deflection,
        patch_sides=_patch_sides(inventory, points, triangles, patch_ids),
    )


class _Welder:
    """One index per position: the faces' triangulations repeat the nodes of shared edges
    (bit-identical, both come from the edge's one discretization)."""

    def __init__(self, diagonal):
        self.quantum = diagonal * 1e-9
        self.points, self._index = [], {}

    def index(self, vector):
        key = (round(vector.x / self.quantum), round(vector.y / self.quantum), round(vector.z / self.quantum))
        found = self._index.get(key)
        if found is None:
            found = self._index[key] = len(self.points)
            self.points.append((vector.x, vector.y, vector.z))
        return found


def _patch_sides(inventory, points, triangles, patch_ids):
    """(inner, outer) per face. A face of one solid is tessellated outward of it (its B-rep
    orientation in the solid); a face shared by two is oriented as in the first solid FreeCAD
    found it in, so a point just behind one of its triangles tells which solid that is."""
    step = 1e-5 * inventory.diagonal
    sides = {}
    for face_number, solids in inventory.face_solids.items():
        if not solids:
            raise InvalidGeometryError(f"Face{face_number} belongs to no solid: loose faces cannot be meshed")
        if len(solids) == 1:
            sides[face_number] = (solids[0], 0)
            continue
        corners = points[triangles[patch_ids == face_number]]
        normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        largest = int(np.argmax(np.linalg.norm(normals, axis=1)))
        normal = normals[largest] / np.linalg.norm(normals[largest])
        on_face = _on_face(inventory.face(face_number), corners[largest].mean(axis=0))
        behind = FreeCAD.Vector(*(on_face - step * normal))
        first, second = solids
        inside_first = inventory.solids[first - 1].isInside(behind, 0.01 * step, False)
        sides[face_number] = (first, second) if inside_first else (second, first)
    return sides


def _on_face(face, point):
    """The point of the face's surface nearest `point` (a triangle centroid is a chord away)."""
    u, v = face.Surface.parameter(FreeCAD.Vector(*point))
    value = face.Surface.value(u, v)
    return np.array([value.x, value.y, value.z])


def _border_segments(local_triangles, local_to_global):
    """Global vertex pairs of the edges used by one triangle of the face's own triangulation."""
    uses = {}
    for a, b, c in local_triangles:
        for u, v in ((a, b), (b, c), (c, a)):
            key = (min(u, v), max(u, v))
            uses[key] = uses.get(key, 0) + 1
    segments = set()
    for (u, v), count in uses.items():
        g, h = int(local_to_global[u]), int(local_to_global[v])
        if count == 1 and g != h:  # g == h on degenerate edges (sphere poles, cone apex)
            segments.add((min(g, h), max(g, h)))
    return segments


def _seam_segments(face_number, face_triangles, points, inventory):
    """Segments on the seams of a periodic face: inside the face's triangulation, not on its border."""
    face = inventory.face(face_number)
    tolerance = 1e-6 * inventory.diagonal
    # Only the face's nodes near the seam's box are measured against it (a FreeCAD call each);
    # the box is the edge's, grown far beyond the tolerance.
    margin = 1e-3 * inventory.diagonal
    face_vertices = np.unique(face_triangles)
    face_points = None
    mesh_edges = None
    tagged = []
    for edge_number in inventory.face_edges[face_number]:
        edge = inventory.edge(edge_number)
        if edge.Degenerated or not edge.isSeam(face):
            continue
        if face_points is None:
            face_points = np.array(points, dtype=float)[face_vertices]
        box = edge.BoundBox
        low = np.array([box.XMin, box.YMin, box.ZMin]) - margin
        high = np.array([box.XMax, box.YMax, box.ZMax]) + margin
        near = face_vertices[np.all((face_points >= low) & (face_points <= high), axis=1)]
        on_seam = [(edge_parameter(edge, FreeCAD.Vector(*points[v])), int(v))
                   for v in near
                   if distance_to_edge(edge, FreeCAD.Vector(*points[v])) <= tolerance]
        chain = [v for _, v in sorted(on_seam)]
        if mesh_edges is None:
            mesh_edges = {tuple(sorted(pair)) for t in face_triangles for pair in
                          ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
        for a, b in zip(chain, chain[1:]):
            segment = (min(a, b), max(a, b))
            if segment not in mesh_edges:
                raise InvalidGeometryError(
                    f"the seam Edge{edge_number} of Face{face_number} is not followed by the tessellation"
                )
            tagged.append((segment, edge_number))
    return tagged


def _grown_edge_boxes(inventory, margin):
    """Edge number -> (low, high) corners of its bounding box grown by `margin`."""
    boxes = {}
    for edge_numbers in inventory.face_edges.values():
        for number in edge_numbers:
            if number not in boxes:
                box = inventory.edge(number).BoundBox
                boxes[number] = ((box.XMin - margin, box.YMin - margin, box.ZMin - margin),
                                 (box.XMax + margin, box.YMax + margin, box.ZMax + margin))
    return boxes


def _crease_of(segment, points, inventory, face_number, deflection, edge_boxes):
    """The B-rep edge of the face on which the segment lies: both ends on it, chord within deflection.
    An edge whose grown box misses an end is too far for that (and costs no FreeCAD call)."""
    ends = [FreeCAD.Vector(*points[i]) for i in segment]
    middle = (ends[0] + ends[1]) * 0.5
    best, best_score = None, None
    for edge_number in inventory.face_edges[face_number]:
        edge = inventory.edge(edge_number)
        low, high = edge_boxes[edge_number]
        if edge.Degenerated or not all(low[k] <= points[i][k] <= high[k] for i in segment for k in range(3)):
            continue
        end_distance = max(distance_to_edge(edge, p) for p in ends)
        score = end_distance + distance_to_edge(edge, middle)
        if end_distance <= deflection and (best_score is None or score < best_score):
            best, best_score = edge_number, score
    if best is None:
        raise InvalidGeometryError(
            f"a border segment of Face{face_number} near ({middle.x:g}, {middle.y:g}, {middle.z:g}) "
            f"lies on none of its edges; the face may be broken (Part > Check geometry)"
        )
    return best


def _corners(points, inventory, deflection):
    corner_vertices, corner_ids = [], []
    for number, vertex in enumerate(inventory.vertices, start=1):
        point = np.array([vertex.X, vertex.Y, vertex.Z])
        distances = np.linalg.norm(points - point, axis=1)
        nearest = int(distances.argmin())
        if distances[nearest] > deflection:
            raise InvalidGeometryError(
                f"Vertex{number} at ({point[0]:g}, {point[1]:g}, {point[2]:g}) is not on the "
                f"tessellation (nearest point {distances[nearest]:g} away)"
            )
        corner_vertices.append(nearest)
        corner_ids.append(number)
    return np.array(corner_vertices, dtype=np.int64), np.array(corner_ids, dtype=np.int64)
