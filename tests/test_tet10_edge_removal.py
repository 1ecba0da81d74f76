"""Tet10 elements that curving turns inside out are mended by edge removal, not reported as errors.

Before fcm-tet stopped making vertex clusters on fillet blends (the cap rule, steiner_points.cpp),
bench/robustness.py met three such hinges (fillets_holes at 9.49 and 5.04, torus at 9.15, all
failing in tet10); since then none of its runs that mesh needs a removal, so the case is built here.
"""
import numpy as np
import pytest

from freecad_mesher.core.edge_removal import remove_inverting_edges
from freecad_mesher.core.quality import signed_volumes
from freecad_mesher.core.second_order import TET10_EDGES, tet10_jacobians

# An octahedron: the chord a-b with four tets around it; the ring r0..r3 is on its surface.
A, B, R0, R1, R2, R3 = range(6)
POINTS = np.array([[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], dtype=float)
AROUND_CHORD = np.array([[A, B, R1, R0], [A, B, R2, R1], [A, B, R3, R2], [A, B, R0, R3]])


def curved_mid(a, b):
    """The surface edges r0-a and r0-b bulge away from the centre so much that their tangents at
    r0 open to more than 180 degrees: a hinge at r0, as on a coarsely meshed fillet."""
    mid = 0.5 * (POINTS[a] + POINTS[b])
    if {a, b} in ({R0, A}, {R0, B}):
        mid += 0.45 * np.array([1.0, 0.0, 0.0])
    return mid


def is_surface_edge(a, b):
    return {a, b} != {A, B}


def tet10_ratios(tets):
    nodes = np.array([[POINTS[v] for v in t] + [curved_mid(t[i], t[j]) for i, j in TET10_EDGES] for t in tets])
    return tet10_jacobians(nodes).min(axis=1) / (6 * signed_volumes(POINTS, tets))


def test_a_hinge_inverts_a_tet10_whatever_the_chord_mid_node():
    assert np.all(signed_volumes(POINTS, AROUND_CHORD) > 0)
    assert tet10_ratios(AROUND_CHORD).min() <= 0


def test_removing_the_chord_gives_valid_tet10_filling_the_same_octahedron():
    inverted = np.flatnonzero(tet10_ratios(AROUND_CHORD) <= 0)
    refs = np.full(4, 7)
    tets, solids, removed = remove_inverting_edges(POINTS, AROUND_CHORD, refs, inverted, curved_mid,
                                                   is_surface_edge)
    assert removed == 1
    assert len(tets) == 4 and not any({A, B} <= set(t) for t in tets.tolist())
    assert np.all(signed_volumes(POINTS, tets) > 0)
    assert signed_volumes(POINTS, tets).sum() == pytest.approx(4 / 3)  # the octahedron's volume
    assert tet10_ratios(tets).min() > 0
    assert solids.tolist() == [7] * 4


def test_an_edge_on_the_surface_is_never_removed():
    inverted = np.flatnonzero(tet10_ratios(AROUND_CHORD) <= 0)
    tets, _, removed = remove_inverting_edges(POINTS, AROUND_CHORD, np.ones(4), inverted, curved_mid,
                                              lambda a, b: True)
    assert removed == 0 and tets.tolist() == AROUND_CHORD.tolist()
