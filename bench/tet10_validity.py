"""The check our pipeline applies to its own tet10 elements, for a peer's: how many have a
Jacobian <= 0 at one of the sample points of core/second_order.py (corners, edge midpoints, face
centres, centroid, CalculiX's 4 Gauss points). CalculiX stops on such an element.

Each peer orders its mid-nodes its own way. That order is found from the mesh: the edge whose
chord midpoint is nearest to each mid-node, taken from the elements where this gives one mid-node
per edge, and the order most of them share applied to every element (a strongly curved element's
mid-nodes can lie nearer another edge's midpoint). The mesh's orientation is that of most of its
straight tets.
"""
import numpy as np

from freecad_mesher.core.second_order import TET10_EDGES, tet10_jacobians


def inverted_tet10(nodes):
    """How many of the tet10 elements `nodes` (n, 10, 3: 4 corners, then the 6 mid-nodes in the
    peer's order) have a Jacobian <= 0 at a sample point."""
    nodes = np.asarray(nodes, dtype=float)
    corners, mids = nodes[:, :4], nodes[:, 4:]
    edge_of_mid = _peer_edge_order(corners, mids)
    ordered = nodes.copy()
    ordered[:, 4 + edge_of_mid] = mids
    straight = np.linalg.det(np.stack([corners[:, k] - corners[:, 0] for k in (1, 2, 3)], axis=1))
    orientation = 1.0 if np.sum(straight > 0) >= np.sum(straight < 0) else -1.0
    worst = (tet10_jacobians(ordered) * orientation).min(axis=1)
    return int(np.sum(worst <= 0))


def _peer_edge_order(corners, mids):
    """The TET10_EDGES index of each of the peer's 6 mid-node places."""
    chord_midpoints = np.stack([(corners[:, i] + corners[:, j]) / 2 for i, j in TET10_EDGES], axis=1)
    distances = np.linalg.norm(mids[:, :, None, :] - chord_midpoints[:, None, :, :], axis=3)
    nearest = distances.argmin(axis=2)
    one_per_edge = nearest[np.all(np.sort(nearest, axis=1) == np.arange(6), axis=1)]
    orders, counts = np.unique(one_per_edge, axis=0, return_counts=True)
    if len(counts) == 0 or counts.max() < 0.9 * len(nearest):
        raise ValueError("the mesh's mid-nodes follow no one edge order")
    return orders[counts.argmax()]
