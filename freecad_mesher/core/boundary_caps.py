"""Removal of boundary caps: tets with two faces on the boundary, on one CAD face.

Such a tet only fills the space between the two triangulations of a quad of the boundary (its
two boundary triangles and its two interior faces, which share the other diagonal). Taking it
out and making its interior faces the boundary triangles (same CAD face) is a diagonal swap on
the surface: no node moves, no other tet changes, no crease is crossed (the old diagonal is none).

- Flat caps, before snapping. Where two creases run parallel closer than min_size (the walls of a
  marking embossed a few micrometres on a face), the mesher can leave a cap whose four vertices
  lie on the two creases, of zero volume to rounding; snapping would turn it inside out.
- Caps that invert as tet10 once curved (the caller decides, is_candidate), the same way.
- Poor caps, after snapping. Snapping the four vertices of a cap onto a curved face (a lead bent
  around a 0.127 mm radius) can flatten it to a few degrees, or invert it, where no interior
  vertex can repair it; curving it for tet10 then inverts it for good.
"""
import numpy as np

from .quality import dihedral_angles, signed_volumes

# A tet this flat against its longest edge (a regular one has 0.118) is a rounding artefact:
# its smallest dihedral angle is under 1e-5 degrees.
_FLATNESS = 1e-9
_FACES = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))  # face i is opposite corner i


def flat_caps_removed(points, tets, tet_refs, triangles, triangle_refs, crease_edges):
    """(tets, tet_refs, triangles, triangle_refs, number removed) without the flat caps.
    crease_edges: the (a, b) vertex pairs, a < b, of the crease segments."""
    return caps_removed(points, tets, tet_refs, triangles, triangle_refs, crease_edges, _is_flat)


def poor_caps_removed(points, tets, tet_refs, triangles, triangle_refs, crease_edges, smallest_angle):
    """The same without the caps that are inverted or have a dihedral angle under
    `smallest_angle` (degrees) at `points`."""
    def is_poor(points, tets):
        return (signed_volumes(points, tets) <= 0.0) | (dihedral_angles(points, tets).min(axis=1) < smallest_angle)
    return caps_removed(points, tets, tet_refs, triangles, triangle_refs, crease_edges, is_poor)


def caps_removed(points, tets, tet_refs, triangles, triangle_refs, crease_edges, is_candidate):
    """Caps removed in rounds (a removal can make a neighbour a cap) while a round removes one.
    is_candidate(points, tets) -> bool per tet, asked only of the tets with four boundary vertices."""
    removed_total = 0
    while True:
        on_boundary = np.zeros(len(points), dtype=bool)
        on_boundary[triangles.ravel()] = True
        near = np.flatnonzero(on_boundary[tets].all(axis=1))
        candidates = near[is_candidate(points, tets[near])]
        if not len(candidates):
            break
        tets, tet_refs, triangles, triangle_refs, removed = _remove_caps(
            points, tets, tet_refs, triangles, triangle_refs, candidates, crease_edges)
        removed_total += removed
        if not removed:
            break
    return tets, tet_refs, triangles, triangle_refs, removed_total


def _is_flat(points, tets):
    corners = points[tets]
    longest = np.max([np.linalg.norm(corners[:, i] - corners[:, j], axis=1)
                      for i in range(4) for j in range(i + 1, 4)], axis=0)
    return np.abs(signed_volumes(points, tets)) <= _FLATNESS * longest ** 3


def cap_count(tets, triangles, triangle_refs, patches):
    """The tets with two boundary triangles on one of `patches`: caps as the native mesher counts
    them in boundary_caps on its curved patches (it counts pairs of patches meeting flat too)."""
    on_boundary = np.zeros(int(max(tets.max(), triangles.max())) + 1, dtype=bool)
    on_boundary[triangles.ravel()] = True
    patch_of = {tuple(sorted(tri)): ref for tri, ref in zip(triangles.tolist(), triangle_refs.tolist())}
    count = 0
    for tet in tets[on_boundary[tets].all(axis=1)].tolist():
        refs = [patch_of.get(_key(tet, face)) for face in _FACES]
        refs = [ref for ref in refs if ref in patches]
        count += len(refs) != len(set(refs))
    return count


def _remove_caps(points, tets, tet_refs, triangles, triangle_refs, candidates, crease_edges):
    near = np.flatnonzero(np.isin(tets, tets[candidates]).any(axis=1))
    owners = {}  # sorted face -> tets near the candidates holding it
    for t in near.tolist():
        for face in _FACES:
            owners.setdefault(_key(tets[t], face), []).append(t)
    boundary = {tuple(sorted(tri)): k for k, tri in enumerate(triangles.tolist())}
    boundary_edges = {tuple(sorted(edge)) for a, b, c in triangles.tolist() for edge in ((a, b), (b, c), (c, a))}
    drop_tets, drop_triangles, new_triangles, new_refs = set(), set(), [], []
    for t in candidates.tolist():
        faces = [_key(tets[t], face) for face in _FACES]
        on_boundary = [f for f in faces if f in boundary]
        inner = [f for f in faces if f not in boundary]
        if len(on_boundary) != 2 or any(len(owners[f]) != 1 for f in on_boundary):
            continue  # not a cap with two outer faces (an interface triangle has two tets)
        if triangle_refs[boundary[on_boundary[0]]] != triangle_refs[boundary[on_boundary[1]]]:
            continue
        if tuple(sorted(set(on_boundary[0]) & set(on_boundary[1]))) in crease_edges:
            continue  # a seam: the two triangles meet on a crease, which must stay
        if any(len(owners[f]) != 2 or set(owners[f]) & drop_tets for f in inner):
            continue
        new_diagonal = tuple(sorted(set(inner[0]) & set(inner[1])))
        if new_diagonal in boundary_edges:
            continue  # the surface would pinch there
        drop_tets.add(t)
        drop_triangles.update(boundary[f] for f in on_boundary)
        for f in inner:
            neighbour = next(n for n in owners[f] if n != t)
            new_triangles.append(_outward(points, f, tets[neighbour]))
            new_refs.append(triangle_refs[boundary[on_boundary[0]]])
    if not drop_tets:
        return tets, tet_refs, triangles, triangle_refs, 0
    keep_tets = np.setdiff1d(np.arange(len(tets)), sorted(drop_tets))
    keep_triangles = np.setdiff1d(np.arange(len(triangles)), sorted(drop_triangles))
    triangles = np.vstack([triangles[keep_triangles], np.array(new_triangles, dtype=triangles.dtype)])
    triangle_refs = np.concatenate([triangle_refs[keep_triangles], np.array(new_refs, dtype=triangle_refs.dtype)])
    return tets[keep_tets], tet_refs[keep_tets], triangles, triangle_refs, len(drop_tets)


def _key(tet, face):
    return tuple(sorted(int(tet[i]) for i in face))


def _side(points, triangle, apex):
    a, b, c = (points[i] for i in triangle)
    return np.dot(np.cross(b - a, c - a), points[apex] - a)


def _outward(points, face, neighbour):
    """`face` ordered so that its normal points away from the tet it is left on: boundary
    triangles of the native output are outward (native/README.md)."""
    apex = next(int(v) for v in neighbour if v not in face)
    triangle = list(face)
    if _side(points, triangle, apex) > 0:
        triangle[1], triangle[2] = triangle[2], triangle[1]
    return triangle
