"""app/adaptation.py: Hessian recovery is exact on quadratics, and the metric follows it."""
import numpy as np
import pytest

from freecad_mesher.app.adaptation import metric_from_result, recovered_hessians
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import ConstantMetric, sampled_on_grid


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
