"""bench/tet10_validity.py, the Jacobian check the Idflibs bench applies to Gmsh's and Netgen's
tet10 meshes: it finds a peer's mid-node order from the mesh and counts the inverted elements."""
import sys

import numpy as np

from conftest import REPOSITORY

sys.path.insert(0, str(REPOSITORY / "bench"))
from tet10_validity import inverted_tet10  # noqa: E402

# Netgen's order of the mid-nodes (edges 01 02 03 12 13 23), not ours (01 12 20 03 13 23).
PEER_EDGES = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


def _straight_tet10(count, seed=0):
    """`count` well-shaped straight tet10 elements, positively oriented, mid-nodes in PEER_EDGES order."""
    rng = np.random.default_rng(seed)
    regular = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.87, 0.0], [0.5, 0.29, 0.82]])
    corners = regular[None] + 0.05 * rng.standard_normal((count, 4, 3)) + 3.0 * rng.standard_normal((count, 1, 3))
    mids = np.stack([(corners[:, i] + corners[:, j]) / 2 for i, j in PEER_EDGES], axis=1)
    return np.concatenate([corners, mids], axis=1)


def test_straight_elements_in_a_peers_order_are_valid_whatever_the_orientation():
    nodes = _straight_tet10(50)
    assert inverted_tet10(nodes) == 0
    mirrored = nodes * np.array([1.0, 1.0, -1.0])  # every tet negatively oriented
    assert inverted_tet10(mirrored) == 0


def test_a_mid_node_pushed_past_its_corner_inverts_its_element_only():
    nodes = _straight_tet10(50)
    corner0, corner1 = nodes[7, 0], nodes[7, 1]
    nodes[7, 4] = corner1 + 0.2 * (corner1 - corner0)  # the (0, 1) mid-node beyond corner 1
    assert inverted_tet10(nodes) == 1
