import math

import pytest

from freecad_mesher.core.errors import InvalidParameterError, MeshingError
from freecad_mesher.core.parameters import MeshParameters


@pytest.mark.parametrize("bad", [-1.0, 0.0, math.nan, math.inf, "five", None])
def test_bad_max_size_is_refused_with_its_name_and_value(bad):
    with pytest.raises(InvalidParameterError, match="max_size") as error:
        MeshParameters(max_size=bad)
    assert isinstance(error.value, MeshingError)


def test_defaults_follow_max_size():
    parameters = MeshParameters(max_size=10.0)
    assert parameters.min_size == pytest.approx(0.2)
    assert parameters.facet_distance == pytest.approx(1.0)
    assert parameters.element_order == "2nd"


@pytest.mark.parametrize("name, value, message", [
    ("radius_edge_ratio", 0.5, "radius_edge_ratio must be at least 1.0"),
    ("facet_radius_edge", math.nan, "facet_radius_edge must be finite"),
    ("min_size", 20.0, "min_size .* must not exceed max_size"),
    ("seed", -3, "seed must be a non-negative integer"),
    ("local_refinement_retries", -1, "local_refinement_retries must be a non-negative integer, got -1"),
    ("local_refinement_retries", 1.0, "local_refinement_retries must be a non-negative integer, got 1.0"),
    ("element_order", "3rd", "element_order must be one of"),
])
def test_out_of_range_criteria_are_named(name, value, message):
    with pytest.raises(InvalidParameterError, match=message):
        MeshParameters(max_size=10.0, **{name: value})


def test_unknown_criteria_are_named():
    with pytest.raises(InvalidParameterError, match="unknown meshing parameter.*max_sise"):
        MeshParameters.from_kwargs(10.0, max_sise=3)


def test_a_size_asking_for_too_many_tets_is_refused_before_meshing():
    parameters = MeshParameters(max_size=1e-3)
    with pytest.raises(InvalidParameterError, match=r"would give about .* tetrahedra"):
        parameters.check_size_for(volume=1000.0)


def test_native_arguments_carry_every_criterion():
    arguments = MeshParameters(max_size=2.0, seed=7).native_arguments()
    for option in ("--max-size", "--min-size", "--facet-distance", "--facet-radius-edge",
                   "--radius-edge-ratio", "--seed", "--max-vertices"):
        assert option in arguments
    assert arguments[arguments.index("--seed") + 1] == "7"
