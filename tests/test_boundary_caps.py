"""Boundary caps (core/boundary_caps.py): a tet with two faces on the boundary, on one CAD face, is
taken out when flat (or, after snapping, poor) and its two interior faces become the boundary,
oriented like the others."""
import numpy as np

from freecad_mesher.core.boundary_caps import flat_caps_removed, poor_caps_removed
from freecad_mesher.core.quality import dihedral_angles, signed_volumes

# A pyramid over the unit square a b c d (z = 0) with apex p, split along the diagonal a-c, and
# under it the flat tet a b c d whose boundary faces use the other diagonal b-d.
POINTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1.0]], dtype=float)
A, B, C, D, P = range(5)
TETS = np.array([[A, B, C, P], [A, C, D, P], [A, B, C, D]])
SIDES = [[A, B, P], [B, C, P], [C, D, P], [D, A, P]]


def outward(points, triangles):
    """Whether each triangle's normal points away from the pyramid's centre."""
    centre = points.mean(axis=0)
    a, b, c = (points[triangles[:, k]] for k in range(3))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), a - centre) > 0


def test_the_flat_cap_goes_and_the_other_diagonal_becomes_the_boundary():
    triangles = np.array(SIDES + [[A, D, B], [B, D, C]])  # bottom along b-d, outward (-z)
    refs = np.array([1, 2, 3, 4, 5, 5])
    assert outward(POINTS, triangles).all()
    tets, tet_refs, new_triangles, new_refs, removed = flat_caps_removed(
        POINTS, TETS, np.array([1, 1, 1]), triangles, refs, set())
    assert removed == 1
    assert sorted(map(tuple, tets.tolist())) == sorted(map(tuple, TETS[:2].tolist()))
    bottom = new_triangles[new_refs == 5]
    assert {tuple(sorted(t)) for t in bottom.tolist()} == {(A, B, C), (A, C, D)}
    assert outward(POINTS, new_triangles).all()
    assert len(new_triangles) == 6 and len(tet_refs) == 2


def test_a_flat_tet_whose_boundary_faces_lie_on_two_cad_faces_stays():
    triangles = np.array(SIDES + [[A, D, B], [B, D, C]])
    refs = np.array([1, 2, 3, 4, 5, 6])
    tets, _, _, _, removed = flat_caps_removed(POINTS, TETS, np.array([1, 1, 1]), triangles, refs, set())
    assert removed == 0 and len(tets) == 3


def test_a_mesh_without_flat_tets_is_returned_unchanged():
    triangles = np.array(SIDES + [[A, C, B], [A, D, C]])
    tets, _, same_triangles, _, removed = flat_caps_removed(
        POINTS, TETS[:2], np.array([1, 1]), triangles, np.array([1, 2, 3, 4, 5, 5]), set())
    assert removed == 0 and tets is not None and np.array_equal(same_triangles, triangles)


def test_a_flat_cap_across_a_seam_stays():
    """Its two boundary triangles meet on the crease b-d (a seam: one CAD face on both sides)."""
    triangles = np.array(SIDES + [[A, D, B], [B, D, C]])
    tets, _, _, _, removed = flat_caps_removed(POINTS, TETS, np.array([1, 1, 1]), triangles,
                                               np.array([1, 2, 3, 4, 5, 5]), {(B, D)})
    assert removed == 0 and len(tets) == 3


# The same pyramid, its base bent: d lifted 0.05 above the plane, so the cap a b c d has a volume
# and a smallest dihedral angle of a few degrees (as snapping onto a small radius leaves it).
BENT = POINTS + np.array([[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0.05], [0, 0, 0]])


def test_a_cap_worse_than_the_mesher_made_goes_and_a_good_one_stays():
    triangles = np.array(SIDES + [[A, D, B], [B, D, C]])
    refs = np.array([1, 2, 3, 4, 5, 5])
    cap = np.array([[A, B, C, D]])
    assert signed_volumes(BENT, cap)[0] > 0
    angle = float(dihedral_angles(BENT, cap).min())
    assert 1.0 < angle < 10.0
    tets, _, new_triangles, new_refs, removed = poor_caps_removed(
        BENT, TETS, np.array([1, 1, 1]), triangles, refs, set(), smallest_angle=angle + 1)
    assert removed == 1 and len(tets) == 2
    assert {tuple(sorted(t)) for t in new_triangles[new_refs == 5].tolist()} == {(A, B, C), (A, C, D)}
    tets, _, _, _, removed = poor_caps_removed(
        BENT, TETS, np.array([1, 1, 1]), triangles, refs, set(), smallest_angle=angle - 1)
    assert removed == 0 and len(tets) == 3
