"""Quadratic (tet10) elements: their edges, and the Jacobian check after curving.

Local order is SMESH's for mid-nodes: 5=mid(1,2) 6=mid(2,3) 7=mid(3,1) 8=mid(1,4) 9=mid(2,4)
10=mid(3,4) (0-based pairs below), applied to whatever corner order the caller passes.
"""
import numpy as np

TET10_EDGES = ((0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3))

# Barycentric sample points for the Jacobian sign: corners, edge midpoints, face centres, the
# centroid and the 4-point Gauss rule CalculiX integrates C3D10 with.
_GAUSS_A, _GAUSS_B = 0.5854101966249685, 0.1381966011250105
_GAUSS_POINTS = np.array([np.where(np.arange(4) == k, _GAUSS_A, _GAUSS_B) for k in range(4)])
_SAMPLES = np.array(
    [np.eye(4)[i] for i in range(4)]
    + [(np.eye(4)[i] + np.eye(4)[j]) / 2 for i, j in TET10_EDGES]
    + [np.where(np.arange(4) == k, 0.0, 1 / 3) for k in range(4)]
    + [np.full(4, 0.25)]
    + list(_GAUSS_POINTS)
)
_GRADIENTS_OF_L = np.array([[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def tet_edges(tets):
    """Unique edges of the tets and, per tet, the index of each of its 6 edges (TET10_EDGES order)."""
    pairs = np.concatenate([tets[:, [i, j]] for i, j in TET10_EDGES])
    pairs.sort(axis=1)
    edges, inverse = np.unique(pairs, axis=0, return_inverse=True)
    return edges, inverse.reshape(len(TET10_EDGES), len(tets)).T


def _shape_gradients(samples):
    """(n_samples, 10, 3): gradients of the 10 shape functions in the reference coordinates."""
    gradients = np.empty((len(samples), 10, 3))
    for row, l in enumerate(samples):
        gradients[row, :4] = [(4.0 * l[i] - 1.0) * _GRADIENTS_OF_L[i] for i in range(4)]
        gradients[row, 4:] = [4.0 * (l[j] * _GRADIENTS_OF_L[i] + l[i] * _GRADIENTS_OF_L[j]) for i, j in TET10_EDGES]
    return gradients


_SAMPLE_GRADIENTS = _shape_gradients(_SAMPLES)
_CHUNK = 20000


def tet10_jacobians(nodes, samples=None):
    """Jacobian determinants at barycentric sample points: (n_tets, n_samples) for nodes (n_tets, 10, 3)."""
    gradients = _SAMPLE_GRADIENTS if samples is None else _shape_gradients(samples)
    determinants = np.empty((len(nodes), len(gradients)))
    for start in range(0, len(nodes), _CHUNK):  # (chunk, samples, 3, 3) Jacobians at a time
        chunk = nodes[start:start + _CHUNK]
        # J[n, s, k, l] = sum over nodes a of x[n, a, k] dN_a/dxi_l at sample s: one BLAS product
        # (einsum's plain loop took 3 times as long on the bracket).
        jacobians = np.tensordot(chunk, gradients, axes=([1], [1])).transpose(0, 2, 1, 3)
        determinants[start:start + len(chunk)] = np.linalg.det(jacobians)
    return determinants


def tet10_volumes(nodes):
    """Volumes of curved tet10 elements by CalculiX's 4-point rule (weights 1/4 of the reference 1/6)."""
    return tet10_jacobians(nodes, _GAUSS_POINTS).sum(axis=1) / 24.0
