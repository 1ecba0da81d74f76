"""Metric fields for the anisotropic mesher (fcm-aniso) and the measures of a mesh in a metric.

A metric M (3x3 symmetric positive definite, in mm^-2) asks for unit edges in M: an edge v is
right when sqrt(v^T M v) = 1, so M = diag(1/hx^2, 1/hy^2, 1/hz^2) asks for sizes hx, hy, hz along
the axes. `metric` as accepted by `make_mesh(..., algorithm="anisotropic", metric=...)` and
`pipeline.mesh_shape(metric=...)`:

- a 3x3 SPD tensor (nested list or numpy array): the same metric everywhere;
- a path (str or Path) to a MEDIT `.sol` file (SolAtVertices, one symmetric tensor per vertex,
  file order m11 m12 m22 m13 m23 m33, as Mmg and Gmsh write it) next to its background `.mesh`
  (same stem);
- a callable f(x, y, z) -> 3x3: sampled on a background grid over the part before the native call
  (never called from C++);
- a MetricField object (ConstantMetric, RegionMetric, CallableMetric, BackgroundMetric, or the
  field `app/adaptation.py` derives from a CalculiX result).

Every tensor is checked: finite, symmetric, positive definite, anisotropy ratio (largest over
smallest size) at most MAX_ANISOTROPY_RATIO; a failure is an InvalidParameterError naming the
tensor. The measures are DESIGN.md section 7's (UGAWG): metric edge length, share of edges in
[1/sqrt2, sqrt2], mean-ratio quality in the metric; one function computes them for every mesher.
"""
import math
import os
from dataclasses import dataclass

import numpy as np

from . import background
from .errors import InvalidParameterError

MAX_ANISOTROPY_RATIO = 1.0e4
SYMMETRY_TOLERANCE = 1e-9
EDGE_RANGE = (1.0 / math.sqrt(2.0), math.sqrt(2.0))
_REGULAR_TET_VOLUME = 1.0 / (6.0 * math.sqrt(2.0))


# ---- validation ----------------------------------------------------------------------------

def check_tensor(value, what="metric"):
    """The 3x3 float array of `value`, or InvalidParameterError saying what is wrong with it."""
    try:
        tensor = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{what} must be a 3x3 matrix of numbers, got {value!r}") from None
    if tensor.shape != (3, 3):
        raise InvalidParameterError(f"{what} must be a 3x3 matrix, got shape {tensor.shape}")
    return check_tensors(tensor[None], what)[0]


def check_tensors(tensors, what="metric"):
    """Check an (n, 3, 3) array; the message names the first bad tensor (1-based) and why."""
    tensors = np.asarray(tensors, dtype=float)
    label = (lambda i: what) if len(tensors) == 1 else (lambda i: f"{what} tensor {i + 1}")
    finite = np.all(np.isfinite(tensors), axis=(1, 2))
    if not finite.all():
        raise InvalidParameterError(f"{label(int(np.argmin(finite)))} has a non-finite entry")
    scale = np.abs(tensors).max(axis=(1, 2))
    asymmetry = np.abs(tensors - tensors.transpose(0, 2, 1)).max(axis=(1, 2))
    bad = np.flatnonzero(asymmetry > SYMMETRY_TOLERANCE * np.maximum(scale, 1e-300))
    if len(bad):
        i = int(bad[0])
        raise InvalidParameterError(f"{label(i)} is not symmetric: {tensors[i].tolist()}")
    eigenvalues = np.linalg.eigvalsh(tensors)
    bad = np.flatnonzero(eigenvalues[:, 0] <= 0.0)
    if len(bad):
        i = int(bad[0])
        raise InvalidParameterError(
            f"{label(i)} is not positive definite (eigenvalues {eigenvalues[i].tolist()}); a "
            f"metric is diag(1/h^2) in its principal axes, every h > 0")
    ratio = np.sqrt(eigenvalues[:, 2] / eigenvalues[:, 0])
    bad = np.flatnonzero(ratio > MAX_ANISOTROPY_RATIO)
    if len(bad):
        i = int(bad[0])
        raise InvalidParameterError(
            f"{label(i)} asks for an anisotropy ratio of {ratio[i]:.3g} (largest / smallest size), "
            f"more than {MAX_ANISOTROPY_RATIO:g}")
    return tensors


def tensor_from_sizes(hx, hy, hz):
    """diag(1/hx^2, 1/hy^2, 1/hz^2): sizes along the axes."""
    for name, h in (("hx", hx), ("hy", hy), ("hz", hz)):
        if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
            raise InvalidParameterError(f"size {name} must be a positive number, got {h!r}")
    return np.diag([1.0 / hx ** 2, 1.0 / hy ** 2, 1.0 / hz ** 2])


# ---- fields ----------------------------------------------------------------------------------

class MetricField:
    """A metric over space; `at(points)` gives (n, 3, 3) tensors."""

    def at(self, points):
        raise NotImplementedError

    def native_arguments(self, folder, box_min, box_max):
        """fcm-aniso options for this field; may write the background files into `folder`."""
        background = self.background(box_min, box_max)
        return background.native_arguments(folder, box_min, box_max)

    def background(self, box_min, box_max, divisions=None):
        return sampled_on_grid(self, box_min, box_max, divisions)


class ConstantMetric(MetricField):
    def __init__(self, tensor):
        self.tensor = check_tensor(tensor)

    def at(self, points):
        return np.broadcast_to(self.tensor, (len(points), 3, 3)).copy()

    def native_arguments(self, folder, box_min, box_max):
        m = self.tensor
        values = (m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2])
        return ["--metric", ",".join(repr(float(v)) for v in values)]


class RegionMetric(MetricField):
    """A tensor per axis-aligned box region (first match wins), `default` elsewhere."""

    def __init__(self, regions, default):
        self.default = check_tensor(default, "default metric")
        self.regions = []
        for number, (low, high, tensor) in enumerate(regions, start=1):
            low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
            if low.shape != (3,) or high.shape != (3,) or np.any(high <= low):
                raise InvalidParameterError(
                    f"region {number} needs a box (low, high) with low < high, got {low} .. {high}")
            self.regions.append((low, high, check_tensor(tensor, f"metric of region {number}")))

    def at(self, points):
        points = np.asarray(points, dtype=float)
        result = np.broadcast_to(self.default, (len(points), 3, 3)).copy()
        assigned = np.zeros(len(points), dtype=bool)
        for low, high, tensor in self.regions:
            inside = ~assigned & np.all((points >= low) & (points <= high), axis=1)
            result[inside] = tensor
            assigned |= inside
        return result


class CallableMetric(MetricField):
    """f(x, y, z) -> 3x3, sampled on a background grid before the native call."""

    def __init__(self, function, divisions=None):
        if not callable(function):
            raise InvalidParameterError(f"metric function must be callable, got {function!r}")
        self.function = function
        self.divisions = divisions

    def at(self, points):
        def matrix(value, at):
            value = np.asarray(value, dtype=float)
            if value.shape != (3, 3):
                raise InvalidParameterError(
                    f"the metric function must return a 3x3 matrix, got shape {value.shape} at {at}")
            return value

        return np.array(background.values_of_function(self.function, points, "metric function", matrix)).reshape(-1, 3, 3)

    def background(self, box_min, box_max, divisions=None):
        return sampled_on_grid(self, box_min, box_max, divisions or self.divisions)


class BackgroundMetric(MetricField):
    """Tensors at the vertices of a background tet mesh, interpolated log-Euclidean (as
    fcm-aniso does); `at` here uses the nearest background vertex, enough for the measures."""

    def __init__(self, points, tetrahedra, tensors):
        self.points = np.asarray(points, dtype=float).reshape(-1, 3)
        self.tetrahedra = np.asarray(tetrahedra, dtype=np.int64).reshape(-1, 4)
        self.tensors = check_tensors(np.asarray(tensors, dtype=float).reshape(-1, 3, 3), "background metric")
        if len(self.tensors) != len(self.points):
            raise InvalidParameterError(
                f"the background metric has {len(self.tensors)} tensors for {len(self.points)} vertices")

    def at(self, points):
        from scipy.spatial import cKDTree  # only the measures of a background field need it
        _, nearest = cKDTree(self.points).query(np.asarray(points, dtype=float))
        return self.tensors[nearest]

    def background(self, box_min, box_max, divisions=None):
        return self

    def native_arguments(self, folder, box_min, box_max):
        mesh_path = os.path.join(folder, "metric.mesh")
        sol_path = os.path.join(folder, "metric.sol")
        self.write(mesh_path, sol_path)
        return ["--metric-sol", mesh_path, sol_path]

    def write(self, mesh_path, sol_path):
        background.write_background_mesh(mesh_path, self.points, self.tetrahedra)
        write_sol(sol_path, self.tensors)

    @classmethod
    def read(cls, sol_path, mesh_path=None):
        points, tets = background.read_background_mesh(
            mesh_path or background.background_mesh_path(sol_path, "metric"), "metric")
        return cls(points, tets, read_sol(sol_path, len(points)))


def sampled_on_grid(field, box_min, box_max, divisions=None):
    """The field sampled at the vertices of a box grid (core/background.py) slightly larger than
    [box_min, box_max]; `divisions` (nx, ny, nz) defaults to 16 per axis."""
    points, tets = background.box_grid(box_min, box_max, divisions if divisions is not None else (16, 16, 16))
    return BackgroundMetric(points, tets, field.at(points))


def metric_field_from(metric):
    """Accept the forms listed in the module docstring; InvalidParameterError otherwise."""
    if isinstance(metric, MetricField):
        return metric
    if isinstance(metric, (str, os.PathLike)):
        return BackgroundMetric.read(background.existing_sol_path(metric, "metric"))
    if callable(metric):
        return CallableMetric(metric)
    if metric is None:
        raise InvalidParameterError("the anisotropic mesher needs a metric (a 3x3 tensor, a .sol "
                                    "file, a function f(x, y, z) or a metric field)")
    return ConstantMetric(metric)


# ---- MEDIT .sol ------------------------------------------------------------------------------

_FILE_ORDER = ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2))  # m11 m12 m22 m13 m23 m33


def write_sol(path, tensors):
    tensors = np.asarray(tensors, dtype=float).reshape(-1, 3, 3)
    background.write_sol(path, np.stack([tensors[:, i, j] for i, j in _FILE_ORDER], axis=1),
                         background.SYMMETRIC_TENSOR)


def read_sol(path, vertex_count=None):
    """(n, 3, 3) tensors of a SolAtVertices file; InvalidParameterError names what is wrong."""
    rows = background.read_sol(path, background.SYMMETRIC_TENSOR, vertex_count, "metric")
    tensors = np.empty((len(rows), 3, 3))
    for column, (i, j) in enumerate(_FILE_ORDER):
        tensors[:, i, j] = tensors[:, j, i] = rows[:, column]
    return check_tensors(tensors, f"metric file {path}:")


# ---- measures (DESIGN.md section 7) ----------------------------------------------------------

def unique_edges(tets):
    tets = np.asarray(tets, dtype=np.int64)
    pairs = np.concatenate([tets[:, [i, j]] for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))])
    return np.unique(np.sort(pairs, axis=1), axis=0)


def metric_edge_lengths(points, edges, tensors):
    """UGAWG length: (la - lb) / ln(la / lb) from the endpoint metrics, mean when within 1e-3."""
    v = points[edges[:, 1]] - points[edges[:, 0]]
    la = np.sqrt(np.einsum("ni,nij,nj->n", v, tensors[edges[:, 0]], v))
    lb = np.sqrt(np.einsum("ni,nij,nj->n", v, tensors[edges[:, 1]], v))
    differ = np.abs(la - lb) > 1e-3
    lengths = 0.5 * (la + lb)
    lengths[differ] = (la[differ] - lb[differ]) / np.log(la[differ] / lb[differ])
    return lengths


def metric_tet_quality(points, tets, tensors):
    """Q = ((V sqrt(det M)) / V_regular)^(2/3) / mean(l_i^2 in M), M the corner metric of
    largest determinant; 1 for the regular tetrahedron of the metric."""
    tets = np.asarray(tets, dtype=np.int64)
    determinants = np.linalg.det(tensors)
    chosen = tets[np.arange(len(tets)), np.argmax(determinants[tets], axis=1)]
    m = tensors[chosen]
    p = points[tets]
    volume = np.abs(np.einsum("ni,ni->n", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                              p[:, 3] - p[:, 0])) / 6.0 * np.sqrt(determinants[chosen])
    squares = np.zeros(len(tets))
    for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        v = p[:, j] - p[:, i]
        squares += np.einsum("ni,nij,nj->n", v, m, v)
    return (volume / _REGULAR_TET_VOLUME) ** (2.0 / 3.0) / (squares / 6.0)


@dataclass
class MetricMeasures:
    tets: int
    edges: int
    share_in_range: float  # of edges with metric length in [1/sqrt2, sqrt2]
    length_min: float
    length_max: float
    length_mean: float
    quality_min: float
    quality_mean: float
    length_histogram: tuple  # (counts, bin edges)
    quality_histogram: tuple

    def as_dict(self):
        result = dict(self.__dict__)
        result["length_histogram"] = [h.tolist() for h in self.length_histogram]
        result["quality_histogram"] = [h.tolist() for h in self.quality_histogram]
        return result

    def summary(self):
        return (f"{self.tets} tets, {100 * self.share_in_range:.1f} % of {self.edges} edges in "
                f"[0.71, 1.41] (length {self.length_min:.3f}..{self.length_max:.3f}, mean "
                f"{self.length_mean:.3f}), quality min {self.quality_min:.3f} mean {self.quality_mean:.3f}")


def metric_measures(points, tets, tensors_at_vertices):
    """DESIGN.md 7 measures of a tet mesh whose vertex metrics are `tensors_at_vertices`."""
    points = np.asarray(points, dtype=float)
    tensors = np.asarray(tensors_at_vertices, dtype=float)
    edges = unique_edges(tets)
    lengths = metric_edge_lengths(points, edges, tensors)
    quality = metric_tet_quality(points, tets, tensors)
    low, high = EDGE_RANGE
    return MetricMeasures(
        tets=len(tets), edges=len(edges),
        share_in_range=float(np.mean((lengths >= low) & (lengths <= high))),
        length_min=float(lengths.min()), length_max=float(lengths.max()),
        length_mean=float(lengths.mean()),
        quality_min=float(quality.min()), quality_mean=float(quality.mean()),
        length_histogram=np.histogram(lengths, bins=np.linspace(0.0, 3.0, 31)),
        quality_histogram=np.histogram(quality, bins=np.linspace(0.0, 1.0, 21)),
    )
