"""Edge removal (a 3-2, 4-4, ... flip) under tet10 elements that curving turns inside out.

A hinge is an interior triangle (v, a, b) whose edges va and vb both lie on one smooth curved
face, a and b not neighbours around v on it (so the triangle passes under the surface). Once
the mid-nodes of va and vb are curved onto the face, their tangents at v both lie in its tangent
plane, about opposite, and one of the two tets on the hinge has a Jacobian <= 0 at v whatever
the free mid-nodes do. Only the connectivity can change that: removing the chord ab replaces the
tets around it by two cones, from a and from b, over a triangulation of the ring of ab's other
vertices, and the best such triangulation usually has no hinge at all.
"""
import numpy as np

from .quality import dihedral_angles, signed_volumes
from .second_order import TET10_EDGES, tet10_jacobians

_LARGEST_RING = 7  # 42 triangulations of a heptagon; rings of inverted elements are 3-6
_SAFE_RATIO = 0.1  # a Jacobian ratio above this leaves the mid-node untangling an easy job


def remove_inverting_edges(points, tets, refs, inverted, mid_of_edge, is_fixed_edge):
    """Removes interior edges of the `inverted` tets (row indices) where that makes every new
    tet10 valid. Returns (tets, refs, number of edges removed); the new tets are appended.

    mid_of_edge(a, b): the mid-node position of edge ab after curving (an edge that does not
    exist yet is interior: its midpoint). is_fixed_edge(a, b): on a boundary or interface
    triangle or a crease, which must stay. Among the edges of an element and the triangulations
    of each edge's ring, the one chosen gives every new tet a Jacobian ratio (smallest tet10
    Jacobian over the straight tet's) above 0, preferring above _SAFE_RATIO, then the largest
    smallest dihedral angle.
    """
    tets = np.asarray(tets)
    refs = np.asarray(refs)
    alive = np.ones(len(tets), dtype=bool)
    new_tets, new_refs = [], []
    removed = 0
    for element in inverted:
        if not alive[element]:
            continue  # replaced by an earlier removal
        corners = tets[element].tolist()
        best = None
        for i, j in TET10_EDGES:
            a, b = corners[i], corners[j]
            if is_fixed_edge(a, b):
                continue
            around = np.flatnonzero(alive & (tets == a).any(axis=1) & (tets == b).any(axis=1))
            ring = _ring(tets[around], a, b, points)
            if ring is None or len(ring) > _LARGEST_RING:
                continue
            for replacement in _cones(ring, a, b):
                score = _score(points, replacement, mid_of_edge)
                if score is not None and (best is None or score > best[0]):
                    best = (score, around, replacement)
        if best is None:
            continue
        _, around, replacement = best
        if _score(points, tets[around], mid_of_edge, require_valid=False)[0] >= best[0][0]:
            continue  # the tets around the edge were no worse
        alive[around] = False
        new_tets.append(replacement)
        new_refs.append(np.full(len(replacement), refs[around[0]]))
        removed += 1
    if not removed:
        return tets, refs, 0
    return (np.vstack([tets[alive]] + new_tets), np.concatenate([refs[alive]] + new_refs), removed)


def _ring(around, a, b, points):
    """The other vertices of the tets around edge ab, in the cyclic order in which each tet
    (a, b, ring[k], ring[k + 1]) is positive; None if they do not close a ring (a boundary edge)."""
    links = [[v for v in tet if v != a and v != b] for tet in around.tolist()]
    if len(links) < 3:
        return None
    ring = list(links.pop(0))
    while links:
        following = [link for link in links if ring[-1] in link]
        if len(following) != 1:
            return None
        link = following[0]
        links.remove(link)
        ring.append(link[0] if link[1] == ring[-1] else link[1])
    if ring[-1] != ring[0]:
        return None
    ring.pop()
    if signed_volumes(points, np.array([[a, b, ring[0], ring[1]]]))[0] < 0:
        ring.reverse()
    return ring


def _cones(ring, a, b):
    """For each triangulation of the ring polygon, the tets (a, p, q, r) and (b, q, p, r) over
    its triangles: the same region as the tets around ab when all of them are positive."""
    for triangles in _triangulations(ring):
        yield np.array([tet for p, q, r in triangles for tet in ((a, p, q, r), (b, q, p, r))])


def _triangulations(polygon):
    """Every triangulation of the polygon taken as convex (the cones' signs sort out the rest),
    each triangle's vertices in the polygon's order."""
    if len(polygon) == 3:
        yield [tuple(polygon)]
        return
    first, last = polygon[0], polygon[-1]
    for k in range(1, len(polygon) - 1):
        lefts = list(_triangulations(polygon[:k + 1])) if k >= 2 else [[]]
        rights = list(_triangulations(polygon[k:])) if len(polygon) - k >= 3 else [[]]
        for left in lefts:
            for right in rights:
                yield left + right + [(first, polygon[k], last)]


def _score(points, tets, mid_of_edge, require_valid=True):
    """(min(ratio, _SAFE_RATIO), smallest dihedral angle) of the tets, or None if one of them is
    flat or inverted (when require_valid)."""
    volumes = signed_volumes(points, tets)
    scale = np.abs(volumes).max()
    if require_valid and not np.all(volumes > 1e-9 * scale):
        return None
    nodes = np.empty((len(tets), 10, 3))
    nodes[:, :4] = points[tets]
    for column, (i, j) in enumerate(TET10_EDGES, start=4):
        nodes[:, column] = [mid_of_edge(int(t[i]), int(t[j])) for t in tets]
    ratio = (tet10_jacobians(nodes).min(axis=1) / (6.0 * volumes)).min()
    if require_valid and ratio <= 0:
        return None
    return (min(ratio, _SAFE_RATIO), float(dihedral_angles(points, tets).min()))
