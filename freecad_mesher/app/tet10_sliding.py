"""Untangling curved tet10 elements by moving their corner vertices, then their CAD mid-nodes,
along the CAD.

When the mid-nodes of an element's boundary edges are curved onto a small radius, moving the
interior mid-nodes (volume_mesh) or removing interior edges (edge_removal) is sometimes not
enough: the element is flat against the boundary (all four corners on the CAD after snapping
made it so) or its curved edges meet at too sharp an angle. Then its corners move: an interior
corner anywhere, a crease corner along its B-rep edge, a patch corner over its B-rep face (both
re-projected, so each stays where constraints look for it), and the mid-nodes of the edges at a
moved corner follow: CAD ones are projected again, free ones keep their offset from the chord.
Corners on CAD vertices never move. A move is kept when it raises the worst Jacobian (over the
cube of the element's longest edge, so that elements of any size compare) of the elements
around the corner and keeps every straight tet positively oriented.

Where that is not enough (corners on CAD vertices, as at the tip of a lead or around a marking
embossed on a face), the CAD mid-nodes of the elements still inverted slide along their B-rep
edge or face, off their edge's arc midpoint: that turns the curved edge's tangents at its ends,
which is what inverts such an element, and keeps the node where constraints look for it.
"""
import numpy as np

from ..core.incidence import TetsHolding
from ..core.quality import signed_volumes
from ..core.second_order import TET10_EDGES, tet10_jacobians
from .cad_supports import FIXED, FREE, edge_key

_STEPS = (0.4, 0.2, 0.1, 0.05, 0.025, 0.0125)  # of the shortest edge at the corner
_DIRECTIONS = np.vstack([np.eye(3), -np.eye(3)])
_CLEARANCE = 0.1  # of a corner's shortest edge before it slides: how near it may come to a node
_ROUNDS = 20
# Corner searches per call, all rounds together: each costs a few hundred CAD projections, and
# where hundreds of elements stay inverted (the Idflibs capacitor: 228) sliding will not save
# the mesh; 3000 searches there took 175 s before the same error (about 60 ms each).
_CORNER_BUDGET = 600


def slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, inverted, supports):
    """Move corners of the `inverted` elements (row indices into tets) to untangle them.
    Returns (points, mids, indices of the corners moved); the inputs are not changed."""
    points, mids = points.copy(), mids.copy()
    elements_of = TetsHolding(tets)
    moved, clearances = set(), {}
    targets = np.asarray(inverted)
    budget = _CORNER_BUDGET
    for _ in range(_ROUNDS):
        corners = [corner for corner in sorted(set(tets[targets].ravel().tolist()))
                   if supports.of_vertex(corner) != FIXED][:budget]
        budget -= len(corners)
        moved_now = [corner for corner in corners
                     if _improve_corner(corner, points, mids, tets, edges, edge_of_tet, on_cad,
                                        elements_of(corner), supports, clearances)]
        moved.update(moved_now)
        if not moved_now or budget <= 0:
            break
        around = np.unique(np.concatenate([elements_of(corner) for corner in moved_now]))
        targets = around[_scaled_worst_jacobian(points, mids, tets[around], edge_of_tet[around]) <= 0.0]
        if len(targets) == 0:
            break
    return points, mids, sorted(moved)


# Mid-nodes slide at most this far (of their edge's length) from where curving put them: far
# enough to turn the curved edge's end tangents, not so far that the element's mapping crowds
# one end of the edge.
_MID_NODE_REACH = 0.25
_MID_NODE_STEPS = (0.2, 0.1, 0.05, 0.025, 0.0125)  # of the edge's length


def slide_mid_nodes(points, tets, edges, edge_of_tet, mids, on_cad, inverted, supports):
    """Move the CAD mid-nodes of the `inverted` elements (row indices into tets) along their
    B-rep edge or face to untangle them. Returns (points, mids, indices of the mid-nodes moved)
    as slide_corners does, points as given; the inputs are not changed."""
    curved, mids = mids, mids.copy()
    elements_of = TetsHolding(edge_of_tet)
    moved = set()
    targets = np.asarray(inverted)
    for _ in range(_ROUNDS):
        candidates = sorted({int(m) for m in edge_of_tet[targets].ravel() if on_cad[m]})
        moved_now = [mid for mid in candidates
                     if _improve_mid_node(mid, curved[mid], points, mids, tets, edges, edge_of_tet,
                                          elements_of(mid), supports)]
        moved.update(moved_now)
        if not moved_now:
            break
        around = np.flatnonzero(np.isin(edge_of_tet, moved_now).any(axis=1))
        targets = around[_scaled_worst_jacobian(points, mids, tets[around], edge_of_tet[around]) <= 0.0]
        if len(targets) == 0:
            break
    return points, mids, sorted(moved)


def _improve_corner(corner, points, mids, tets, edges, edge_of_tet, on_cad, star, supports, clearances):
    """Pattern search for `corner`; updates points and mids in place; True if it moved.
    clearances: {corner: the distance it keeps from every other node}, set at its first search."""
    support = supports.of_vertex(corner)
    star_tets, star_edges = tets[star], edge_of_tet[star]
    at_corner = np.unique(star_edges[(star_tets[:, [i for i, _ in TET10_EDGES]] == corner)
                                     | (star_tets[:, [j for _, j in TET10_EDGES]] == corner)])
    others = np.where(edges[at_corner, 0] == corner, edges[at_corner, 1], edges[at_corner, 0])
    start = points[corner].copy()
    shortest = float(np.min(np.linalg.norm(points[others] - start, axis=1)))

    def trial(position):
        """(score, mids of the edges at the corner) with the corner at `position`; evaluated
        in points and mids themselves, which are restored before it returns."""
        points[corner] = position
        saved_mids = mids[at_corner].copy()
        trial_mids = saved_mids.copy()
        for k, (edge, other) in enumerate(zip(at_corner, others)):
            if on_cad[edge]:
                trial_mids[k] = supports.mid_node(edge_key(corner, int(other)), position, points[other])
            else:
                trial_mids[k] = saved_mids[k] + 0.5 * (position - start)
        mids[at_corner] = trial_mids
        if np.any(signed_volumes(points, star_tets) <= 0.0):
            score = (-np.inf, -np.inf)
        else:  # fewer inverted elements first, so that no valid one is given up for another
            worst = _scaled_worst_jacobian(points, mids, star_tets, star_edges)
            score = (-int(np.count_nonzero(worst <= 0.0)), float(worst.min()))
        mids[at_corner] = saved_mids
        points[corner] = start
        return score, trial_mids

    # A corner must not run into another node, which the search's rounds would let it approach
    # without end where collapsing an edge scores better (Idflibs' 0603 resistor got two corners
    # in one place so), nor land on one its star does not hold (the CAD vertex at the end of its
    # B-rep edge, where projecting clamps). So it stays within the search's reach and keeps
    # _CLEARANCE of its first shortest edge from every node there (or what it had, if less).
    reach = 2.0 * sum(_STEPS) * shortest
    others_near = _nodes_near(points, start, reach, corner)
    gap = clearances.setdefault(corner, min(_CLEARANCE * shortest, _clearance(others_near, start)))
    best_score, best_mids = trial(start)
    best_position = start
    for step in _STEPS:
        for direction in _DIRECTIONS:
            candidate = best_position + step * shortest * direction
            if support != FREE:
                candidate = supports.project(support, candidate)
            if np.linalg.norm(candidate - start) > reach or not _clear_of(others_near, candidate, gap):
                continue
            score, candidate_mids = trial(candidate)
            if score > best_score:
                best_score, best_position, best_mids = score, candidate, candidate_mids
    if best_position is start:
        return False
    points[corner] = best_position
    mids[at_corner] = best_mids
    return True


def _improve_mid_node(mid, curved, points, mids, tets, edges, edge_of_tet, around, supports):
    """Pattern search for CAD mid-node `mid` within _MID_NODE_REACH of `curved`, where curving put
    it; updates mids in place; True if it moved."""
    a, b = edges[mid].tolist()
    support = supports.of_edge[edge_key(a, b)]
    length = float(np.linalg.norm(points[a] - points[b]))
    start = mids[mid].copy()
    around_tets, around_edges = tets[around], edge_of_tet[around]

    def score(position):
        mids[mid] = position
        worst = _scaled_worst_jacobian(points, mids, around_tets, around_edges)
        mids[mid] = start
        return -int(np.count_nonzero(worst <= 0.0)), float(worst.min())

    reach = _MID_NODE_REACH * length
    corners_near = _nodes_near(points, curved, reach)
    mids_near = _nodes_near(mids, curved, reach, mid)
    gap = _MID_NODE_STEPS[-1] * length
    best_score, best_position = score(start), start
    for step in _MID_NODE_STEPS:
        for direction in _DIRECTIONS:
            candidate = supports.project(support, best_position + step * length * direction)
            if (np.linalg.norm(candidate - curved) > reach or not _clear_of(corners_near, candidate, gap)
                    or not _clear_of(mids_near, candidate, gap)):
                continue
            candidate_score = score(candidate)
            if candidate_score > best_score:
                best_score, best_position = candidate_score, candidate
    if best_position is start:
        return False
    mids[mid] = best_position
    return True


def _nodes_near(nodes, center, radius, itself=None):
    """The rows of `nodes` within `radius` of `center`, but row `itself`."""
    near = np.flatnonzero(np.linalg.norm(nodes - center, axis=1) <= radius)
    return nodes[near[near != itself]]


def _clearance(nodes, point):
    """The distance from `point` to the nearest of `nodes` (infinite if there are none)."""
    return float(np.min(np.linalg.norm(nodes - point, axis=1))) if len(nodes) else np.inf


def _clear_of(nodes, point, gap):
    """True if `point` is at least `gap` from every one of `nodes`."""
    return _clearance(nodes, point) >= gap


def _scaled_worst_jacobian(points, mids, tets, edge_of_tet):
    """Per element, its smallest tet10 Jacobian over the cube of its longest edge."""
    nodes = np.concatenate([points[tets], mids[edge_of_tet]], axis=1)
    corners = points[tets]
    longest = np.max([np.linalg.norm(corners[:, i] - corners[:, j], axis=1) for i, j in TET10_EDGES], axis=0)
    return tet10_jacobians(nodes).min(axis=1) / longest ** 3
