"""core/size_field.py: the accepted forms, the messages that name what is wrong, the scalar .sol
round trip, and how a size field moves min_size's default and the max_tets guard."""
import numpy as np
import pytest

from freecad_mesher.core import background
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import write_sol as write_tensor_sol
from freecad_mesher.core.parameters import MeshParameters
from freecad_mesher.core.size_field import (BackgroundSizes, CallableSizes, cubic_divisions,
                                            size_field_from)


def sizes_file(tmp_path, size_at, divisions=(2, 2, 2), name="sizes"):
    points, tets = background.box_grid((0, 0, 0), (10, 10, 10), divisions)
    field = BackgroundSizes(points, tets, [size_at(*p) for p in points])
    path = tmp_path / f"{name}.sol"
    field.write(str(path))
    return path


def test_scalar_sol_round_trip(tmp_path):
    path = sizes_file(tmp_path, lambda x, y, z: 1.0 + x / 10)
    field = size_field_from(path)
    assert isinstance(field, BackgroundSizes) and field.path == str(path)
    assert len(field.points) == 27 and len(field.tetrahedra) == 48
    np.testing.assert_allclose(field.sizes, 1.0 + field.points[:, 0] / 10)
    assert field.smallest == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("value, message", [
    (2.5, "for one size everywhere, use max_size"),
    ("sizes.txt", "must be a MEDIT .sol file"),
    ("missing.sol", "does not exist"),
])
def test_bad_forms_are_named(tmp_path, value, message):
    if isinstance(value, str):
        value = tmp_path / value
        if value.suffix == ".txt":
            value.write_text("")
    with pytest.raises(InvalidParameterError, match=message):
        size_field_from(value)


def test_a_metric_file_is_not_a_size_field(tmp_path):
    points, tets = background.box_grid((0, 0, 0), (1, 1, 1), (1, 1, 1))
    BackgroundSizes(points, tets, np.ones(len(points))).write(str(tmp_path / "m.sol"))
    write_tensor_sol(tmp_path / "m.sol", np.broadcast_to(np.eye(3), (len(points), 3, 3)))
    with pytest.raises(InvalidParameterError, match=r"one scalar per vertex \(\"1 1\"\), got \"1 3\""):
        size_field_from(tmp_path / "m.sol")


def test_bad_sizes_name_the_vertex_or_the_point(tmp_path):
    with pytest.raises(InvalidParameterError, match=r"size -1.0 at vertex 2 \(1, 0, 0\)"):
        BackgroundSizes([[0, 0, 0], [1, 0, 0]], np.zeros((0, 4)), [1.0, -1.0])
    with pytest.raises(InvalidParameterError, match=r"positive length in mm, got nan at \(0, 0, 0\)"):
        CallableSizes(lambda x, y, z: float("nan")).at([[0, 0, 0]])
    with pytest.raises(InvalidParameterError, match=r"failed at \(1, 2, 3\): boom"):
        CallableSizes(lambda x, y, z: (_ for _ in ()).throw(ValueError("boom"))).at([[1, 2, 3]])


def test_a_function_is_sampled_on_near_cubic_cells():
    assert cubic_divisions((0, 0, 0), (8, 1, 1)) == (128, 16, 16)
    field = CallableSizes(lambda x, y, z: 2.0 + x, divisions=(4, 1, 1)).sampled((0, 0, 0), (4, 1, 1))
    assert len(field.points) == 5 * 2 * 2
    np.testing.assert_allclose(field.sizes, 2.0 + field.points[:, 0])


def test_min_size_default_follows_the_field_and_the_guard_counts_it(tmp_path):
    path = sizes_file(tmp_path, lambda x, y, z: 0.5 if x < 1 else 4.0)
    parameters = MeshParameters(max_size=4.0, size_field=path)
    assert parameters.finest_size == pytest.approx(0.5)
    assert parameters.min_size == pytest.approx(0.5 / 50)
    assert MeshParameters(max_size=4.0).estimated_tets(1000.0) < parameters.estimated_tets(1000.0)
    fine = sizes_file(tmp_path, lambda x, y, z: 1e-3, name="fine")
    with pytest.raises(InvalidParameterError, match=r"the size field \(down to 0.001\).*choose larger sizes"):
        MeshParameters(max_size=4.0, size_field=fine).check_size_for(1000.0)
