"""Untangling curved tet10 elements by moving their corner vertices along the CAD.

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
"""
import numpy as np

from ..core.incidence import TetsOfVertex
from ..core.quality import signed_volumes
from ..core.second_order import TET10_EDGES, tet10_jacobians
from .cad_supports import FIXED, FREE, edge_key

_STEPS = (0.4, 0.2, 0.1, 0.05, 0.025, 0.0125)  # of the shortest edge at the corner
_DIRECTIONS = np.vstack([np.eye(3), -np.eye(3)])
_ROUNDS = 20
# Corner searches per call, all rounds together: each costs a few hundred CAD projections, and
# where hundreds of elements stay inverted (the Idflibs capacitor: 228) sliding will not save
# the mesh; 3000 searches there took 175 s before the same error (about 60 ms each).
_CORNER_BUDGET = 600


def slide_corners(points, tets, edges, edge_of_tet, mids, on_cad, inverted, supports):
    """Move corners of the `inverted` elements (row indices into tets) to untangle them.
    Returns (points, mids, indices of the corners moved); the inputs are not changed."""
    points, mids = points.copy(), mids.copy()
    elements_of = TetsOfVertex(tets)
    moved = set()
    targets = np.asarray(inverted)
    budget = _CORNER_BUDGET
    for _ in range(_ROUNDS):
        corners = [corner for corner in sorted(set(tets[targets].ravel().tolist()))
                   if supports.of_vertex(corner) != FIXED][:budget]
        budget -= len(corners)
        moved_now = [corner for corner in corners
                     if _improve_corner(corner, points, mids, tets, edges, edge_of_tet, on_cad,
                                        elements_of(corner), supports)]
        moved.update(moved_now)
        if not moved_now or budget <= 0:
            break
        around = np.unique(np.concatenate([elements_of(corner) for corner in moved_now]))
        targets = around[_scaled_worst_jacobian(points, mids, tets[around], edge_of_tet[around]) <= 0.0]
        if len(targets) == 0:
            break
    return points, mids, sorted(moved)


def _improve_corner(corner, points, mids, tets, edges, edge_of_tet, on_cad, star, supports):
    """Pattern search for `corner`; updates points and mids in place; True if it moved."""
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

    best_score, best_mids = trial(start)
    best_position = start
    for step in _STEPS:
        for direction in _DIRECTIONS:
            candidate = best_position + step * shortest * direction
            if support != FREE:
                candidate = supports.project(support, candidate)
            score, candidate_mids = trial(candidate)
            if score > best_score:
                best_score, best_position, best_mids = score, candidate, candidate_mids
    if best_position is start:
        return False
    points[corner] = best_position
    mids[at_corner] = best_mids
    return True


def _scaled_worst_jacobian(points, mids, tets, edge_of_tet):
    """Per element, its smallest tet10 Jacobian over the cube of its longest edge."""
    nodes = np.concatenate([points[tets], mids[edge_of_tet]], axis=1)
    corners = points[tets]
    longest = np.max([np.linalg.norm(corners[:, i] - corners[:, j], axis=1) for i, j in TET10_EDGES], axis=0)
    return tet10_jacobians(nodes).min(axis=1) / longest ** 3
