"""app/adaptation.py: Hessian recovery is exact on quadratics, and the metric follows it."""
import numpy as np
import pytest

from freecad_mesher.app.adaptation import graded, metric_from_result, recovered_hessians
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import ConstantMetric, sampled_on_grid, unique_edges


@pytest.fixture(scope="module")
def grid():
    background = sampled_on_grid(ConstantMetric(np.eye(3)), (0, 0, 0), (1, 1, 1), (5, 5, 5))
    return background.points, background.tetrahedra


def test_hessian_of_a_quadratic_is_recovered_exactly(grid):
    points, tets = grid
    x, y, z = points.T
    values = 2.0 * x * x + 3.0 * y * z - z + 1.0
    hessians = recovered_hessians(points, tets, values)
    expected = np.array([[4.0, 0, 0], [0, 0, 3.0], [0, 3.0, 0]])
    np.testing.assert_allclose(hessians, np.broadcast_to(expected, hessians.shape), atol=1e-8)


def test_metric_is_anisotropic_where_the_field_curves_in_one_direction(grid):
    points, tets = grid
    values = 50.0 * points[:, 0] ** 2  # curvature along x only
    field = metric_from_result(points, tets, values, target_error=0.1, h_min=0.01, h_max=1.0)
    sizes = 1.0 / np.sqrt(np.linalg.eigvalsh(field.tensors))  # largest size first
    # along x: h = sqrt(e / (9/32 * 100)) = 0.060 everywhere; along y and z: h_max
    np.testing.assert_allclose(sizes[:, 2], np.sqrt(0.1 / (9 / 32 * 100)), rtol=1e-6)
    np.testing.assert_allclose(sizes[:, :2], 1.0, rtol=1e-6)
    small_axis = np.linalg.eigh(field.tensors)[1][:, :, 2]
    np.testing.assert_allclose(np.abs(small_axis[:, 0]), 1.0, atol=1e-6)


def test_bad_adaptation_parameters_are_named(grid):
    points, tets = grid
    with pytest.raises(InvalidParameterError, match="h_min"):
        metric_from_result(points, tets, points[:, 0], target_error=0.1, h_min=2.0, h_max=1.0)
    with pytest.raises(InvalidParameterError, match="gradation"):
        metric_from_result(points, tets, points[:, 0], target_error=0.1, h_min=0.1, h_max=1.0, gradation=1.0)


def _spiked_metrics(points, size=0.05):
    """Isotropic size 1 everywhere but an anisotropic spike (`size` along x, 4 `size` along y) at one node."""
    metrics = np.broadcast_to(np.eye(3), (len(points), 3, 3)).copy()
    metrics[len(points) // 2] = np.diag([1 / size ** 2, 1 / (4 * size) ** 2, 1.0])
    return metrics


def test_gradation_bounds_the_size_growth_to_every_neighbour():
    """A sharp spike in a finer grid: the sweeps must go on until the bound holds (14 here; 8 were
    not enough)."""
    background = sampled_on_grid(ConstantMetric(np.eye(3)), (0, 0, 0), (1, 1, 1), (9, 9, 9))
    points, tets = background.points, background.tetrahedra
    gradation = 1.3
    metrics = graded(points, tets, _spiked_metrics(points, size=0.003), gradation)
    edges = unique_edges(tets)
    for i, j in np.concatenate([edges, edges[:, ::-1]]):
        v = points[j] - points[i]
        grown = metrics[i] / (1 + (gradation - 1) * np.sqrt(v @ metrics[i] @ v)) ** 2
        # metric j asks at least what i's grown metric asks, in every direction
        assert np.linalg.eigvalsh(metrics[j] - grown).min() > -1e-9 * np.abs(metrics[j]).max()


def test_gradation_does_not_depend_on_the_last_bits_of_isotropic_metrics(grid):
    """An isotropic metric has no preferred eigenvectors: a 1e-12 perturbation (as BLAS threading
    makes in a CalculiX result) must not move the graded field by more than about as much."""
    points, tets = grid
    metrics = _spiked_metrics(points)
    noise = np.random.default_rng(0).normal(scale=1e-12, size=metrics.shape)
    perturbed = metrics + 0.5 * (noise + np.swapaxes(noise, 1, 2))
    difference = graded(points, tets, perturbed, 1.3) - graded(points, tets, metrics, 1.3)
    assert np.abs(difference).max() < 1e-8


def test_the_metric_of_a_result_is_the_same_for_values_a_last_bit_apart(grid):
    """CalculiX's threaded solve changes a result in its last bits from run to run; the remesh
    must not change with it."""
    points, tets = grid
    x, y, z = points.T
    values = 30.0 * x * x + 5.0 * y * z
    noisy = values * (1 + np.random.default_rng(1).normal(scale=1e-13, size=values.shape))
    one = metric_from_result(points, tets, values, target_error=0.1, h_min=0.05, h_max=1.0).tensors
    other = metric_from_result(points, tets, noisy, target_error=0.1, h_min=0.05, h_max=1.0).tensors
    assert np.array_equal(one, other)
