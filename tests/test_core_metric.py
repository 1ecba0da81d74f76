"""core/metric.py: validation messages, the accepted metric forms, .sol round trip, and the
DESIGN.md section 7 measures on meshes whose answers are known by hand."""
import math

import numpy as np
import pytest

from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import (BackgroundMetric, CallableMetric, ConstantMetric, RegionMetric,
                                        check_tensor, metric_edge_lengths, metric_field_from,
                                        metric_measures, metric_tet_quality, read_sol, sampled_on_grid,
                                        tensor_from_sizes, write_sol)

REGULAR_TET = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float) / math.sqrt(8.0)


@pytest.mark.parametrize("value, message", [
    ([[1, 0], [0, 1]], "3x3"),
    ([[1, 2, 0], [0, 1, 0], [0, 0, 1]], "not symmetric"),
    ([[1, 0, 0], [0, -1, 0], [0, 0, 1]], "not positive definite"),
    ([[1, 0, 0], [0, float("nan"), 0], [0, 0, 1]], "non-finite"),
    ([[1e10, 0, 0], [0, 1e-10, 0], [0, 0, 1]], "anisotropy ratio"),
    ("abc", "MEDIT .sol"),
])
def test_bad_tensors_name_what_is_wrong(value, message):
    with pytest.raises(InvalidParameterError, match=message):
        metric_field_from(value)


def test_bad_tensor_in_a_field_is_named_by_number():
    tensors = np.array([np.eye(3), np.eye(3), -np.eye(3)])
    with pytest.raises(InvalidParameterError, match="tensor 3 is not positive definite"):
        BackgroundMetric(np.zeros((3, 3)), np.zeros((0, 4)), tensors)


def test_accepted_forms(tmp_path):
    assert isinstance(metric_field_from(np.eye(3)), ConstantMetric)
    assert isinstance(metric_field_from([[1, 0, 0], [0, 1, 0], [0, 0, 1]]), ConstantMetric)
    assert isinstance(metric_field_from(lambda x, y, z: np.eye(3)), CallableMetric)
    grid = sampled_on_grid(ConstantMetric(np.eye(3)), (0, 0, 0), (1, 1, 1), (2, 2, 2))
    grid.write(str(tmp_path / "m.mesh"), str(tmp_path / "m.sol"))
    read = metric_field_from(str(tmp_path / "m.sol"))
    assert isinstance(read, BackgroundMetric) and len(read.points) == 27 and len(read.tetrahedra) == 48
    field = RegionMetric([((0, 0, 0), (1, 1, 1), 4 * np.eye(3))], np.eye(3))
    assert metric_field_from(field) is field
    np.testing.assert_allclose(field.at([[0.5, 0.5, 0.5], [2, 2, 2]])[:, 0, 0], [4, 1])


def test_sol_round_trip_keeps_off_diagonal_terms(tmp_path):
    tensors = np.array([[[4, 1, 2], [1, 5, 3], [2, 3, 6]], np.diag([1.0, 2.0, 3.0])], dtype=float)
    write_sol(tmp_path / "a.sol", tensors)
    np.testing.assert_array_equal(read_sol(tmp_path / "a.sol", 2), tensors)
    with pytest.raises(InvalidParameterError, match="holds 2 tensors but its background mesh has 3"):
        read_sol(tmp_path / "a.sol", 3)


def test_sol_needs_its_mesh(tmp_path):
    write_sol(tmp_path / "lonely.sol", np.eye(3)[None])
    with pytest.raises(InvalidParameterError, match="needs its background mesh"):
        metric_field_from(tmp_path / "lonely.sol")


def test_callable_errors_name_the_point():
    with pytest.raises(InvalidParameterError, match=r"must return a 3x3 matrix.*\(0, 0, 0\)"):
        CallableMetric(lambda x, y, z: np.eye(2)).at([[0, 0, 0]])


def test_grid_tets_are_positive_and_fill_the_box():
    grid = sampled_on_grid(ConstantMetric(np.eye(3)), (0, 0, 0), (2, 1, 1), (3, 2, 2))
    p, t = grid.points, grid.tetrahedra
    volumes = np.einsum("ij,ij->i", np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]),
                        p[t[:, 3]] - p[t[:, 0]]) / 6.0
    assert np.all(volumes > 0) and volumes.sum() == pytest.approx(2.0, rel=1e-4)


def test_edge_length_ugawg_formula():
    points = np.array([[0.0, 0, 0], [1.0, 0, 0]])
    edges = np.array([[0, 1]])
    same = np.array([np.eye(3), np.eye(3)])
    assert metric_edge_lengths(points, edges, same)[0] == pytest.approx(1.0)
    # l_a = 1, l_b = 2: (1 - 2) / ln(1 / 2) = 1 / ln 2
    varying = np.array([np.eye(3), 4 * np.eye(3)])
    assert metric_edge_lengths(points, edges, varying)[0] == pytest.approx(1.0 / math.log(2.0))


def test_regular_tet_in_its_metric_has_quality_one_and_unit_edges():
    # Stretch the unit regular tet by S; in M = S^-T S^-1 it is regular again.
    stretch = np.diag([0.1, 0.1, 0.001])
    points = REGULAR_TET @ stretch.T
    metric = np.linalg.inv(stretch @ stretch.T)
    tensors = np.array([metric] * 4)
    measures = metric_measures(points, np.array([[0, 1, 2, 3]]), tensors)
    assert measures.share_in_range == 1.0
    assert measures.length_min == pytest.approx(1.0) and measures.length_max == pytest.approx(1.0)
    assert measures.quality_min == pytest.approx(1.0)
    # The same tet measured isotropically is a flat one.
    assert metric_tet_quality(points, np.array([[0, 1, 2, 3]]), np.array([np.eye(3)] * 4))[0] < 0.1


def test_sizes_helper():
    np.testing.assert_allclose(tensor_from_sizes(0.1, 0.2, 0.5), np.diag([100, 25, 4]))
    with pytest.raises(InvalidParameterError, match="hz"):
        tensor_from_sizes(1, 1, 0)
    check_tensor(tensor_from_sizes(1, 1, 1e-3))  # ratio 1000 is allowed
