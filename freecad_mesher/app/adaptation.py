"""Metric fields from a finite-element result (a nodal field of a CalculiX result: von Mises
stress or displacement magnitude on the analysis mesh), for the anisotropic mesher
(`make_mesh(..., algorithm="anisotropic", metric=result_object)` or `metric=ResultMetric(...)`),
and the scripted loop mesh -> solve -> metric -> remesh -> solve (`adapt_to_result`).

The metric is the classical interpolation-error one (Frey and Alauzet): for a nodal field u
(von Mises stress or displacement magnitude) with recovered Hessian H = R diag(l_i) R^T, the P1
interpolation error on an element is bounded by C_d h^T |H| h, so asking for error `target_error`
gives M = C_d / target_error * R diag(|l_i|) R^T, C_d = 9/32 in 3D, with every size clamped to
[h_min, h_max] and the size growth between neighbouring nodes bounded by `gradation`.
The Hessian is recovered per node by a least-squares quadratic fit over its two-ring.
"""
from dataclasses import dataclass

import numpy as np

from ..core.errors import InvalidParameterError
from ..core.metric import BackgroundMetric, MAX_ANISOTROPY_RATIO, unique_edges

_C_3D = 9.0 / 32.0

# The nodal fields of a FEM result object a metric can follow: property name per field name.
RESULT_FIELDS = {"von Mises stress": "vonMises", "displacement": "DisplacementLengths"}
DEFAULT_RESULT_FIELD = "von Mises stress"
DEFAULT_RELATIVE_ERROR = 0.05  # of the field's peak magnitude
# The size ratio allowed between nodes one unit of metric length apart: Mmg's default hgrad, and
# below fcm-aniso's distortion bound (gamma0, 1.5 when this was measured, now 3), which would
# otherwise refine every unit edge of a graded zone again (measured on the plate with a hole at
# gamma0 1.5: 10x too many vertices at 2.0).
DEFAULT_GRADATION = 1.3
# CalculiX's multi-threaded solve differs from run to run in the last bits (the plate with a hole:
# von Mises up to 5e-10 MPa apart), and refinement is chaotic in its input: such a change in a few
# tensors gave 9,013 instead of 9,863 nodes, or a mesh that fails. The field is rounded in log
# space to this step, which absorbs that noise (a flip needs an entry within ~1e-12 of a rounding
# boundary) and changes sizes by at most about 1e-6 relative.
LOG_METRIC_STEP = 1e-6
# A sweep carries a size demand at least one edge further, so settling takes about as many sweeps
# as the graded zone is edges wide: a spike of size 0.003 in a grid of 9 x 9 x 9 cells took 14
# sweeps (at 8, 193 of its edges still broke the bound); the plate with a hole at max_size 4
# settles within 8. Settled sweeps stop early; the cap only ends a field that never settles.
GRADATION_SWEEPS = 64


def recovered_hessians(points, tets, values):
    """(n, 3, 3) Hessians of the nodal field `values` on the tet mesh (points, tets)."""
    points, values = np.asarray(points, dtype=float), np.asarray(values, dtype=float)
    neighbours = [set() for _ in range(len(points))]
    for tet in np.asarray(tets, dtype=np.int64)[:, :4]:
        for v in tet:
            neighbours[v].update(tet)
    hessians = np.zeros((len(points), 3, 3))
    for node in range(len(points)):
        ring = set(neighbours[node])
        for other in list(ring):
            ring |= neighbours[other]
        ring = np.array(sorted(ring))
        d = points[ring] - points[node]
        x, y, z = d.T
        # u = a + g.d + 1/2 d^T H d: 10 unknowns
        design = np.column_stack([np.ones_like(x), x, y, z, 0.5 * x * x, 0.5 * y * y, 0.5 * z * z, x * y, x * z, y * z])
        if len(ring) < 10:
            continue
        coefficients, *_ = np.linalg.lstsq(design, values[ring], rcond=None)
        hxx, hyy, hzz, hxy, hxz, hyz = coefficients[4:]
        hessians[node] = [[hxx, hxy, hxz], [hxy, hyy, hyz], [hxz, hyz, hzz]]
    return hessians


def metric_from_hessians(hessians, target_error, h_min, h_max):
    """C_d / target_error |H|, eigenvalues clamped to [1/h_max^2, 1/h_min^2]."""
    for name, value in (("target_error", target_error), ("h_min", h_min), ("h_max", h_max)):
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise InvalidParameterError(f"{name} must be a positive number, got {value!r}")
    if h_min >= h_max:
        raise InvalidParameterError(f"h_min ({h_min:g}) must be below h_max ({h_max:g})")
    if h_max / h_min > MAX_ANISOTROPY_RATIO:
        raise InvalidParameterError(f"h_max / h_min = {h_max / h_min:g} exceeds {MAX_ANISOTROPY_RATIO:g}")
    eigenvalues, vectors = np.linalg.eigh(hessians)
    sizes = np.clip(_C_3D / target_error * np.abs(eigenvalues), 1.0 / h_max ** 2, 1.0 / h_min ** 2)
    return _with_spectrum(vectors, sizes)


def _with_spectrum(vectors, values):
    """V diag(values) V^T, batched."""
    return np.einsum("nij,nj,nkj->nik", vectors, values, vectors)


def _symmetric(m):
    return 0.5 * (m + np.swapaxes(m, -1, -2))


def intersected(m, n):
    """The intersection of the metrics m and n (batched): the metric whose unit ball is inscribed in
    both, by simultaneous reduction (m = P P^T, n = P diag(mu) P^T, result P diag(max(1, mu)) P^T).
    Unlike comparing sizes in m's eigenbasis, it does not depend on which eigenvectors an
    isotropic or degenerate m happens to get, so a last-bit change of the input changes the
    result by as little."""
    cholesky = np.linalg.cholesky(m)
    inverse = np.linalg.inv(cholesky)
    mu, q = np.linalg.eigh(_symmetric(inverse @ n @ np.swapaxes(inverse, -1, -2)))
    return _symmetric(_with_spectrum(cholesky @ q, np.maximum(mu, 1.0)))


def graded(points, tets, metrics, gradation, max_sweeps=GRADATION_SWEEPS):
    """Bound the size ratio between two mesh neighbours at metric distance d to 1 + (gradation - 1) d:
    each node's metric is intersected with its neighbours' metrics grown by that factor, sweeping
    until no metric changes (or `max_sweeps`, after which the bound may not hold everywhere)."""
    if not gradation > 1.0:
        raise InvalidParameterError(f"gradation must exceed 1, got {gradation!r}")
    edges = unique_edges(tets)
    source = np.concatenate([edges[:, 0], edges[:, 1]])
    target = np.concatenate([edges[:, 1], edges[:, 0]])
    # Layers of edges with distinct targets, so each layer updates a node once (deterministic order).
    order = np.lexsort((source, target))
    source, target = source[order], target[order]
    first_of_target = np.searchsorted(target, target)
    rank = np.arange(len(target)) - first_of_target
    layers = [np.flatnonzero(rank == r) for r in range(rank.max() + 1)] if len(rank) else []
    metrics = metrics.copy()
    for _ in range(max_sweeps):
        changed = 0.0
        for layer in layers:
            i, j = source[layer], target[layer]
            v = points[j] - points[i]
            length = np.sqrt(np.einsum("ni,nij,nj->n", v, metrics[i], v))
            grown = metrics[i] / (1.0 + (gradation - 1.0) * length)[:, None, None] ** 2
            updated = intersected(metrics[j], grown)
            scale = np.abs(metrics[j]).reshape(len(j), -1).max(axis=1)
            changed = max(changed, float((np.abs(updated - metrics[j]).reshape(len(j), -1).max(axis=1) / scale).max()))
            metrics[j] = updated
        if changed < 1e-9:
            break
    return metrics


def rounded_in_log(metrics, step=LOG_METRIC_STEP):
    """exp(round(log M / step) step): SPD like M, and the same for inputs a last bit apart."""
    values, vectors = np.linalg.eigh(metrics)
    log_metrics = np.round(_with_spectrum(vectors, np.log(values)) / step) * step
    values, vectors = np.linalg.eigh(log_metrics)
    return _symmetric(_with_spectrum(vectors, np.exp(values)))


def metric_from_result(points, tets, values, target_error, h_min, h_max, gradation=DEFAULT_GRADATION):
    """The adapted metric field (a BackgroundMetric on the analysis mesh) for the nodal field."""
    points = np.asarray(points, dtype=float)
    tets = np.asarray(tets, dtype=np.int64)[:, :4]
    metrics = metric_from_hessians(recovered_hessians(points, tets, values), target_error, h_min, h_max)
    return BackgroundMetric(points, tets, rounded_in_log(graded(points, tets, metrics, gradation)))


@dataclass
class ResultMetric:
    """The metric derived from a nodal field of a FEM result object: `make_mesh`'s
    `metric=ResultMetric(result, relative_error=0.03)`; a bare result object means the defaults.

    The target interpolation error is `relative_error` times the field's peak magnitude; sizes
    lie in [h_min, h_max], which the mesh's min_size and max_size give."""
    result: object
    relative_error: float = DEFAULT_RELATIVE_ERROR
    field: str = DEFAULT_RESULT_FIELD
    gradation: float = DEFAULT_GRADATION

    def __post_init__(self):
        if not (hasattr(self.result, "isDerivedFrom") and self.result.isDerivedFrom("Fem::FemResultObject")):
            raise InvalidParameterError(f"ResultMetric needs a FEM result object, got {self.result!r}")
        if self.field not in RESULT_FIELDS:
            raise InvalidParameterError(f"the result field must be one of {', '.join(RESULT_FIELDS)}, "
                                        f"got {self.field!r}")
        if not (isinstance(self.relative_error, (int, float)) and 0 < self.relative_error < 1):
            raise InvalidParameterError(
                f"relative_error must lie in (0, 1) (a fraction of the field's peak), got {self.relative_error!r}")
        if not (isinstance(self.gradation, (int, float)) and self.gradation > 1):
            raise InvalidParameterError(f"gradation must exceed 1, got {self.gradation!r}")

    def metric_field(self, h_max, h_min):
        """The BackgroundMetric on the result's mesh for sizes in [h_min, h_max] (mm)."""
        points, tets, values = nodal_field(self.result, self.field)
        peak = float(np.max(np.abs(values)))
        if not np.isfinite(peak) or peak == 0.0:
            raise InvalidParameterError(
                f"the {self.field} of {self.result.Label} is {peak:g} everywhere: no metric can follow it")
        return metric_from_result(points, tets, values, self.relative_error * peak,
                                  h_min, h_max, self.gradation)


def result_metric(metric):
    """`metric` as a ResultMetric when it names a FEM result (a result object or a ResultMetric),
    else None."""
    if isinstance(metric, ResultMetric):
        return metric
    if hasattr(metric, "isDerivedFrom") and metric.isDerivedFrom("Fem::FemResultObject"):
        return ResultMetric(metric)
    return None


def nodal_field(result, field=DEFAULT_RESULT_FIELD):
    """(points, tets, values) of a FEM result on the corner nodes of its mesh's tetrahedra.

    tet10 mid-nodes are left out: the Hessian fit works on the linear tets' two-rings."""
    mesh = getattr(result, "Mesh", None)
    femmesh = getattr(mesh, "FemMesh", None)
    if femmesh is None or femmesh.VolumeCount == 0:
        raise InvalidParameterError(f"{result.Label} has no volume mesh to derive a metric from")
    node_ids = list(result.NodeNumbers)
    values = list(getattr(result, RESULT_FIELDS[field]))
    if len(values) != len(node_ids):
        raise InvalidParameterError(f"{result.Label} holds {len(values)} {field} values for "
                                    f"{len(node_ids)} nodes: run the analysis again")
    value_of = dict(zip(node_ids, values))
    corners = np.array([femmesh.getElementNodes(volume)[:4] for volume in femmesh.Volumes], dtype=np.int64)
    used, tets = np.unique(corners, return_inverse=True)
    missing = [int(node) for node in used if int(node) not in value_of]
    if missing:
        raise InvalidParameterError(f"{result.Label} has no {field} at {len(missing)} mesh nodes "
                                    f"(node {missing[0]} first): the result does not belong to its mesh")
    nodes = femmesh.Nodes
    points = np.array([tuple(nodes[int(node)]) for node in used], dtype=float)
    return points, tets.reshape(-1, 4), np.array([value_of[int(node)] for node in used], dtype=float)
