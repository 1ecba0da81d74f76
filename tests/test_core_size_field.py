"""core/size_field.py: the accepted forms, the messages that name what is wrong, the scalar .sol
round trip, and how a size field moves min_size's default and the max_tets guard."""
import numpy as np
import pytest

from freecad_mesher.core import background
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.metric import write_sol as write_tensor_sol
from freecad_mesher.core.parameters import MeshParameters
from freecad_mesher.core.size_field import (BackgroundSizes, CallableSizes, cubic_divisions,
                                            size_field_from, write_size_field)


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


def test_an_mmg_background_with_other_sections_is_read(tmp_path):
    (tmp_path / "mmg.mesh").write_text(
        "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n"
        "RequiredVertices\n1\n1\nTetrahedra\n1\n1 2 3 4 0\nRidges\n0\nEnd\n")
    background.write_sol(tmp_path / "mmg.sol", [1.0, 2.0, 3.0, 4.0], background.SCALAR)
    field = size_field_from(tmp_path / "mmg.sol")
    assert field.tetrahedra.tolist() == [[0, 1, 2, 3]] and field.sizes.tolist() == [1.0, 2.0, 3.0, 4.0]


def test_a_relative_path_is_kept_absolute(tmp_path, monkeypatch):
    sizes_file(tmp_path, lambda x, y, z: 1.0)
    monkeypatch.chdir(tmp_path)
    assert size_field_from("sizes.sol").path == str(tmp_path / "sizes.sol")


def test_write_size_field_wants_a_sol_path(tmp_path):
    with pytest.raises(InvalidParameterError, match="must be a MEDIT .sol file"):
        write_size_field(lambda x, y, z: 1.0, None, tmp_path / "sizes.mesh")


def test_the_guard_weights_a_background_by_its_tets_not_its_vertices():
    """An adapted background is densest where its sizes are small: samples outside every tet
    (here 100 at 0.1 mm) must not count."""
    points, tets = background.box_grid((0, 0, 0), (10, 10, 10), (1, 1, 1))
    crowd = np.full((100, 3), 5.0)
    field = BackgroundSizes(np.vstack([points, crowd]), tets, np.r_[np.ones(len(points)), np.full(100, 0.1)])
    assert field.mean_inverse_cube(4.0) == pytest.approx(1.0)
    assert field.mean_inverse_cube(4.0, (np.full(3, -1.0), np.full(3, 11.0))) == pytest.approx(1.0)
