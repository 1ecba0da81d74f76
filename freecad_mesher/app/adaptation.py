"""Metric fields from a finite-element result (a nodal field of a CalculiX result: von Mises
stress or displacement magnitude on the analysis mesh), for the anisotropic mesher
(`make_mesh(..., algorithm="anisotropic", metric=...)`).
Not written yet: the scripted loop mesh -> solve -> metric -> remesh -> solve around
app/calculix.run_static_analysis (README, "Anisotropic meshing").

The metric is the classical interpolation-error one (Frey and Alauzet): for a nodal field u
(von Mises stress or displacement magnitude) with recovered Hessian H = R diag(l_i) R^T, the P1
interpolation error on an element is bounded by C_d h^T |H| h, so asking for error `target_error`
gives M = C_d / target_error * R diag(|l_i|) R^T, C_d = 9/32 in 3D, with every size clamped to
[h_min, h_max] and the size growth between neighbouring nodes bounded by `gradation`.
The Hessian is recovered per node by a least-squares quadratic fit over its two-ring.
"""
import numpy as np

from ..core.errors import InvalidParameterError
from ..core.metric import BackgroundMetric, MAX_ANISOTROPY_RATIO

_C_3D = 9.0 / 32.0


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
    return np.einsum("nij,nj,nkj->nik", vectors, sizes, vectors)


def graded(points, tets, metrics, gradation):
    """Bound the size ratio between two mesh neighbours at distance d to (1 + (gradation - 1) d / h),
    by intersecting each node's metric with its neighbours' grown ones (a few sweeps)."""
    if not gradation > 1.0:
        raise InvalidParameterError(f"gradation must exceed 1, got {gradation!r}")
    edges = np.unique(np.sort(np.asarray(tets)[:, [0, 1, 0, 2, 0, 3, 1, 2, 1, 3, 2, 3]].reshape(-1, 2), axis=1), axis=0)
    metrics = metrics.copy()
    for _ in range(4):
        for a, b in ((0, 1), (1, 0)):
            i, j = edges[:, a], edges[:, b]
            v = points[j] - points[i]
            length = np.sqrt(np.einsum("ni,nij,nj->n", v, metrics[i], v))
            grown = metrics[i] / (1.0 + np.log(gradation) * length)[:, None, None] ** 2
            # Keep, per principal direction of node j, the larger of its own and the grown size demand.
            values, vectors = np.linalg.eigh(metrics[j])
            demand = np.einsum("nji,njk,nki->ni", vectors, grown, vectors)
            raised = np.maximum(values, demand)
            metrics[j] = np.einsum("nij,nj,nkj->nik", vectors, raised, vectors)
    return metrics


def metric_from_result(points, tets, values, target_error, h_min, h_max, gradation=2.0):
    """The adapted metric field (a BackgroundMetric on the analysis mesh) for the nodal field."""
    points = np.asarray(points, dtype=float)
    tets = np.asarray(tets, dtype=np.int64)[:, :4]
    metrics = metric_from_hessians(recovered_hessians(points, tets, values), target_error, h_min, h_max)
    return BackgroundMetric(points, tets, graded(points, tets, metrics, gradation))
