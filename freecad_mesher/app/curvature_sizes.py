"""Sizes from curvature: a curved face of smallest curvature radius R gets at most 2 pi R / N,
N = size_from_curvature elements per 2 pi radians (Gmsh's Mesh.MeshSizeFromCurvature, 12 in
FreeCAD's Gmsh mesh objects). The chordal bound (facet_distance) alone lets a hole of radius
R < max_size go with 3-6 segments around; stresses at holes and fillets need about 12.

One size per face, from its largest principal curvature at a grid of parameter samples inside
the face: exact on cylinders, spheres and tori (most curved faces of machined parts), the
tightest sampled bend on a B-spline face. A cone gets the size of its narrow end over all of it.
"""
import math

# Samples per parameter direction. Analytic faces need one inside the face; this many find the
# tight part of a variable-radius fillet.
_SAMPLES = 7
# Curvature never asks for less than this fraction of max_size (a 0.2 mm edge fillet on a part
# meshed at 10 would otherwise put 0.1 mm elements along it); a mesh region goes finer.
_SMALLEST_FRACTION = 0.1


def curvature_local_sizes(faces, parameters):
    """[("Face", number, size)] for the `faces` (of the meshed shape, number = position + 1, as
    FreeCAD names them) whose curvature asks for less than max_size; [] when
    parameters.size_from_curvature is 0."""
    per_circle = parameters.size_from_curvature
    if not per_circle:
        return []
    smallest = _SMALLEST_FRACTION * parameters.max_size
    sizes = []
    for number, face in enumerate(faces, start=1):
        curvature = largest_curvature(face)
        if curvature <= 0.0:
            continue
        size = max(2.0 * math.pi / (per_circle * curvature), smallest)
        if size < parameters.max_size:
            sizes.append(("Face", number, size))
    return sizes


def largest_curvature(face):
    """The largest |principal curvature| (1/mm) found on `face`; 0 for a plane."""
    if face.Surface.__class__.__name__ == "Plane":
        return 0.0
    u0, u1, v0, v1 = face.ParameterRange
    samples = []  # (curvature, u, v) over the parameter box, the face's trimmed part or not
    for i in range(_SAMPLES):
        for j in range(_SAMPLES):
            u, v = u0 + (u1 - u0) * (i + 0.5) / _SAMPLES, v0 + (v1 - v0) * (j + 0.5) / _SAMPLES
            curvature = _curvature_at(face, u, v)
            if curvature is not None:
                samples.append((curvature, u, v))
    # The largest sample inside the face, asking from the largest down: the domain test is what
    # costs (a few ms per B-spline face; the curvature a few us).
    for curvature, u, v in sorted(samples, reverse=True):
        if face.isPartOfDomain(u, v):
            return curvature
    # A narrow trimmed face between the samples: its centre at least.
    return _curvature_at(face, *face.Surface.parameter(face.CenterOfMass)) or 0.0


def _curvature_at(face, u, v):
    try:
        curvature = max(abs(k) for k in face.curvatureAt(u, v))
    except RuntimeError:  # Part.OCCError: no curvature there (a singular point, as a cone's apex)
        return None
    return curvature if math.isfinite(curvature) else None
