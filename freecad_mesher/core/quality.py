"""Standard tetrahedron quality measures: dihedral angles and radius ratio.

Radius ratio is 3 r_in / R_circ, 1 for the regular tetrahedron and 0 for a degenerate one.
"""
from dataclasses import dataclass, asdict

import numpy as np

# The six edges of a tet as (i, j), each with the opposite edge (k, l); the dihedral angle at
# edge (i, j) is the angle between the faces (i, j, k) and (i, j, l).
_EDGE_AND_OPPOSITE = ((0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1))


def signed_volumes(points, tets):
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0


def dihedral_angles(points, tets):
    """(n_tets, 6) dihedral angles in degrees."""
    angles = np.empty((len(tets), 6))
    for column, (i, j, k, l) in enumerate(_EDGE_AND_OPPOSITE):
        p_i, p_j, p_k, p_l = (points[tets[:, m]] for m in (i, j, k, l))
        axis = p_j - p_i
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        # Components of the two other edges orthogonal to the shared edge.
        u = p_k - p_i
        v = p_l - p_i
        u -= np.einsum("ij,ij->i", u, axis)[:, None] * axis
        v -= np.einsum("ij,ij->i", v, axis)[:, None] * axis
        cosine = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        angles[:, column] = np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))
    return angles


def radius_ratios(points, tets):
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    volume = np.abs(signed_volumes(points, tets))
    face_area_sum = sum(
        0.5 * np.linalg.norm(np.cross(q - p, r - p), axis=1)
        for p, q, r in ((a, b, c), (a, b, d), (a, c, d), (b, c, d))
    )
    inradius = 3.0 * volume / face_area_sum
    # Circumcenter offset x from a solves 2 [b-a; c-a; d-a] x = [|b-a|^2; |c-a|^2; |d-a|^2].
    rows = np.stack([b - a, c - a, d - a], axis=1)
    rhs = 0.5 * np.einsum("nij,nij->ni", rows, rows)
    with np.errstate(all="ignore"):
        offset = np.linalg.solve(rows + 0.0, rhs[..., None])[..., 0]
    circumradius = np.linalg.norm(offset, axis=1)
    return 3.0 * inradius / circumradius


@dataclass
class QualityReport:
    tets: int
    vertices: int
    min_dihedral: float
    max_dihedral: float
    tets_under_5: int
    tets_under_10: int
    tets_under_15: int
    min_radius_ratio: float
    mean_radius_ratio: float
    dihedral_histogram: list  # counts of dihedral angles per 5-degree bin over [0, 180]

    def as_dict(self):
        return asdict(self)

    def summary(self):
        return (
            f"{self.vertices} vertices, {self.tets} tets, dihedral angles "
            f"[{self.min_dihedral:.2f}, {self.max_dihedral:.2f}] deg, under 5/10/15 deg: "
            f"{self.tets_under_5}/{self.tets_under_10}/{self.tets_under_15}, radius ratio "
            f"min {self.min_radius_ratio:.3f} mean {self.mean_radius_ratio:.3f}"
        )


def quality_report(points, tets, angles=None):
    """angles: dihedral_angles(points, tets) if the caller has them already."""
    points = np.asarray(points, dtype=float)
    tets = np.asarray(tets, dtype=np.int64)
    if angles is None:
        angles = dihedral_angles(points, tets)
    smallest = angles.min(axis=1)
    ratios = radius_ratios(points, tets)
    histogram, _ = np.histogram(angles, bins=36, range=(0.0, 180.0))
    return QualityReport(
        tets=len(tets),
        vertices=len(np.unique(tets)),
        min_dihedral=float(angles.min()),
        max_dihedral=float(angles.max()),
        tets_under_5=int((smallest < 5).sum()),
        tets_under_10=int((smallest < 10).sum()),
        tets_under_15=int((smallest < 15).sum()),
        min_radius_ratio=float(ratios.min()),
        mean_radius_ratio=float(ratios.mean()),
        dihedral_histogram=histogram.tolist(),
    )
