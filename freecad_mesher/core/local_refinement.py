"""Local refinement where a mesh fails its checks at known places: a graded size field there.

Snapping boundary nodes onto the CAD, or curving tet10 mid-nodes onto it, can turn an element
inside out where the mesh is coarse for the geometry it sits on (a marking microns high on a
resistor's face, a fillet at a zero-angle corner); removing edges and sliding nodes cure most such
elements (app/volume_mesh.py). And where the surface mesh joins a face to a feature closer to it
than the local size, nodes of the face lie off it, where constraints on the face would miss them
(app/self_check.py). For what is left the pipeline meshes the part again with the size field
here: at each inverted element a size of half its longest edge, at each node off its face the
distance it is off, growing by GRADATION mm per mm away from them up to max_size, and the
smaller of it and the user's own size field everywhere.
"""
import numpy as np

from .size_field import BackgroundSizes

# The new size at an inverted element, as a fraction of its longest edge.
SHRINK = 0.5
# A spot asks for at least min_size times this: finer features (a face 0.1 um wide where min_size
# is 40 um) are for the user to remove (Part > Defeaturing) or to resolve with a smaller min_size.
FINEST_FRACTION_OF_MIN_SIZE = 0.1
# Growth of the size per mm away from an inverted element (Gmsh's and our size fields' usual
# gradation is 0.2-0.3: a size doubles within a few elements).
GRADATION = 0.3
# Rays from each spot along which the graded size is sampled: the axes and the cube diagonals.
_RAYS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
                 + [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
_RAYS /= np.linalg.norm(_RAYS, axis=1)[:, None]
_TET_EDGES = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


def spots_at_elements(corners):
    """(centers, sizes) for the elements whose corner coordinates are `corners` ((n, 4, 3), mm)."""
    corners = np.asarray(corners, dtype=float).reshape(-1, 4, 3)
    longest = np.max([np.linalg.norm(corners[:, i] - corners[:, j], axis=1) for i, j in _TET_EDGES], axis=0)
    return corners.mean(axis=1), SHRINK * longest


class RefinementSpots:
    """The places refined so far, a center and a size each, kept across rounds so that a place
    that fails again keeps its size while its new, smaller defects get theirs."""

    def __init__(self, centers=np.zeros((0, 3)), sizes=np.zeros(0), rounds=0):
        self.centers, self.sizes, self.rounds = centers, sizes, rounds

    def with_spots(self, centers, sizes, min_size):
        """These spots and one round more, at `centers` ((n, 3), mm) with `sizes` ((n,), mm), but
        for sizes under FINEST_FRACTION_OF_MIN_SIZE x min_size; None when no spot is left."""
        centers = np.asarray(centers, dtype=float).reshape(-1, 3)
        sizes = np.asarray(sizes, dtype=float).reshape(-1)
        kept = np.isfinite(sizes) & (sizes >= FINEST_FRACTION_OF_MIN_SIZE * min_size)
        if not kept.any():
            return None
        return RefinementSpots(np.vstack([self.centers, centers[kept]]),
                               np.concatenate([self.sizes, sizes[kept]]), self.rounds + 1)

    def sizes_at(self, points):
        """The graded size at each of `points` ((m, 3)): the smallest over the spots."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        sizes = np.full(len(points), np.inf)
        for center, size in zip(self.centers, self.sizes):
            sizes = np.minimum(sizes, size + GRADATION * np.linalg.norm(points - center, axis=1))
        return sizes

    def size_field(self, max_size, box, base=None):
        """BackgroundSizes of the graded sizes under max_size over `box` ((low, high) corners), and
        under the `base` BackgroundSizes where there is one. Samples: the spots, rings along _RAYS
        at radii doubling from each spot's size until the size reaches max_size, the corners of
        the box grown by max_size (and the base's own vertices)."""
        low, high = (np.asarray(corner, dtype=float) for corner in box)
        samples = [np.array([[x, y, z] for x in (low[0] - max_size, high[0] + max_size)
                             for y in (low[1] - max_size, high[1] + max_size)
                             for z in (low[2] - max_size, high[2] + max_size)])]
        for center, size in zip(self.centers, self.sizes):
            samples.append(center[None])
            radius = size
            while True:
                samples.append(center + radius * _RAYS)
                if size + GRADATION * radius >= max_size:
                    break
                radius *= 2
        points = np.vstack(samples)
        sizes = np.minimum(self.sizes_at(points), max_size)
        if base is not None:
            sizes = np.minimum(sizes, interpolated(base, points))
            points = np.vstack([base.points, points])
            sizes = np.concatenate([np.minimum(base.sizes, self.sizes_at(base.points)), sizes])
        from scipy.spatial import Delaunay  # the max_tets estimate weighs sizes by cell volume
        # The guard at the finest spot / 50 over the whole part: it resolves the features like the
        # one refined everywhere, and a guard local to the spots left them half resolved at the
        # edge of the refined zone (Idflibs TSM_104: 5 tet10 inverted there after one round where
        # the global guard meshed it; 2512: 69 tets inverted at snapping against 12). Where this
        # makes a refined run explode (SOD_523) the refined run's time limit stops it.
        return BackgroundSizes(points, Delaunay(points).simplices, sizes, "local refinement size field",
                               local_min_size_guard=False)

    def describe(self):
        return (f"{self.rounds} round{'s' if self.rounds != 1 else ''} of local refinement at "
                f"{len(self.sizes)} place{'s' if len(self.sizes) != 1 else ''} "
                f"(sizes down to {self.sizes.min():.3g} mm)")


def interpolated(field, points):
    """`field`'s sizes at `points` as fcm-tet reads them: linear in the Delaunay cells of its
    vertices, the nearest vertex's size outside them."""
    from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator
    linear = LinearNDInterpolator(field.points, field.sizes)(points)
    outside = ~np.isfinite(linear)
    if outside.any():
        linear[outside] = NearestNDInterpolator(field.points, field.sizes)(points[outside])
    return linear
