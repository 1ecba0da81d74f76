"""Repair of what snapping costs: moving boundary nodes onto the CAD (sub-micrometre moves, the
chord sagitta of the tessellation) can turn a tet the native mesher left at its 20-degree bound
into one a little under it. Here the interior vertices of such tets are moved, by a seeded local
search, until no tet is worse than the worst one the mesher itself made (or the budget ends).

Interior vertices carry no tag and no CAD location, so moving them changes nothing a FEM
constraint or a group sees; every accepted move keeps all tets of the vertex positively oriented.
"""
import numpy as np

from ..core.incidence import TetsHolding
from ..core.quality import dihedral_angles, signed_volumes

_STEPS = (0.2, 0.1, 0.05, 0.025)  # of the shortest edge at the vertex
_TRIES_PER_STEP = 12
_ROUNDS = 4


def repaired_interior(points, tets, movable, target, seed=0, angles=None):
    """`points` with interior vertices moved so that, where possible, every tet's smallest
    dihedral angle is at least `target` (degrees: the smallest one before snapping).

    movable: boolean mask of the vertices that may move (interior ones). angles: the dihedral
    angles of `points` if the caller has them. Returns the new points, the number of vertices
    moved and the dihedral angles of the new points (for the quality report)."""
    if angles is None:
        angles = dihedral_angles(points, tets)
    bad = np.flatnonzero(angles.min(axis=1) < target)
    if len(bad) == 0:  # the usual case: nothing to repair, nothing more to compute
        return points, 0, angles
    points, angles = points.copy(), angles.copy()
    tets_of = TetsHolding(tets)
    rng = np.random.default_rng(seed)
    moved = set()
    for _ in range(_ROUNDS):
        moved_now = [vertex for vertex in sorted({int(v) for v in tets[bad].ravel() if movable[v]})
                     if _improve_vertex(points, vertex, tets[tets_of(vertex)], rng)]
        moved.update(moved_now)
        if moved_now:  # only the tets around the moved vertices changed
            touched = np.unique(np.concatenate([tets_of(vertex) for vertex in moved_now]))
            angles[touched] = dihedral_angles(points, tets[touched])
        bad = np.flatnonzero(angles.min(axis=1) < target)
        if len(bad) == 0:
            break
    return points, len(moved), angles


def _improve_vertex(points, vertex, star, rng):
    """Best of random moves of `vertex` raising its star's smallest dihedral angle; in place.
    True if it moved. The tries of one step are evaluated together, on a copy of the star per
    try, and the first best one is kept, as trying them one by one would."""
    original = points[vertex].copy()
    best_angle = float(dihedral_angles(points, star).min())
    best_position = None
    others = np.unique(star[star != vertex])
    shortest = float(np.min(np.linalg.norm(points[others] - original, axis=1)))
    star_vertices, local_star = np.unique(star, return_inverse=True)
    local_star = local_star.reshape(star.shape)
    local_vertex = int(np.searchsorted(star_vertices, vertex))
    stacked_star = (local_star[None, :, :] + len(star_vertices) * np.arange(_TRIES_PER_STEP)[:, None, None]).reshape(-1, 4)
    for step in _STEPS:
        tries = [original + step * shortest * direction / np.linalg.norm(direction)
                 for direction in rng.normal(size=(_TRIES_PER_STEP, 3))]
        stacked_points = np.repeat(points[star_vertices][None, :, :], _TRIES_PER_STEP, axis=0)
        stacked_points[:, local_vertex] = tries
        stacked_points = stacked_points.reshape(-1, 3)
        inverted = (signed_volumes(stacked_points, stacked_star) <= 0.0).reshape(_TRIES_PER_STEP, -1).any(axis=1)
        worst = dihedral_angles(stacked_points, stacked_star).reshape(_TRIES_PER_STEP, -1).min(axis=1)
        for position, skip, angle in zip(tries, inverted, worst):
            if not skip and float(angle) > best_angle:
                best_angle, best_position = float(angle), position.copy()
    points[vertex] = original if best_position is None else best_position
    return best_position is not None
