"""The graded size field the pipeline refines with around elements that turned inside out on the
CAD (core/local_refinement.py)."""
import numpy as np
import pytest

from freecad_mesher.core.local_refinement import (FINEST_FRACTION_OF_MIN_SIZE, GRADATION, SHRINK, RefinementSpots,
                                                  interpolated, spots_at_elements)
from freecad_mesher.core.size_field import BackgroundSizes

MIN_SIZE = 0.08
BOX = (np.zeros(3), np.array([10.0, 10.0, 10.0]))
# A tet with its longest edge 1 mm long, centred at (5.25, 5.25, 5.25).
TET = np.array([[5.0, 5.0, 5.0], [6.0, 5.0, 5.0], [5.0, 6.0, 5.0], [5.0, 5.0, 6.0]]) * 0.5 + 2.5


def test_a_spot_asks_for_half_the_longest_edge_of_its_element_and_grows_away_from_it():
    spots = RefinementSpots().with_spots(*spots_at_elements([TET]), MIN_SIZE)
    longest = np.sqrt(2) * 0.5
    assert spots.rounds == 1 and spots.sizes == pytest.approx([SHRINK * longest])
    center = TET.mean(axis=0)
    assert spots.sizes_at([center, center + [2.0, 0, 0]]) == pytest.approx(
        [SHRINK * longest, SHRINK * longest + 2.0 * GRADATION])


def test_the_field_samples_the_graded_size_up_to_max_size_over_the_whole_box():
    spots = RefinementSpots().with_spots(*spots_at_elements([TET]), MIN_SIZE).with_spots(*spots_at_elements([TET + 3.0]), MIN_SIZE)
    field = spots.size_field(4.0, BOX)
    assert spots.rounds == 2 and len(spots.sizes) == 2
    assert field.sizes.max() == pytest.approx(4.0) and field.smallest == pytest.approx(spots.sizes.min())
    assert np.all(field.points.min(axis=0) < BOX[0]) and np.all(field.points.max(axis=0) > BOX[1])
    assert field.sizes == pytest.approx(np.minimum(spots.sizes_at(field.points), 4.0))
    assert len(field.tetrahedra) > 0  # volume-weighted max_tets estimate


def test_a_users_size_field_stays_in_force_where_it_is_finer():
    grid = np.array([[x, y, z] for x in (0, 10) for y in (0, 10) for z in (0, 10)], dtype=float)
    user = BackgroundSizes(grid, np.zeros((0, 4)), np.where(grid[:, 0] == 0, 0.1, 3.0))
    spots = RefinementSpots().with_spots(*spots_at_elements([TET]), MIN_SIZE)
    field = spots.size_field(4.0, BOX, base=user)
    # The user's vertices keep their sizes unless a spot is finer there.
    assert field.sizes[:len(grid)] == pytest.approx(np.minimum(user.sizes, spots.sizes_at(grid)))
    ours = field.points[len(grid):]
    assert field.sizes[len(grid):] == pytest.approx(
        np.minimum(np.minimum(spots.sizes_at(ours), 4.0), interpolated(user, ours)))
    # Linear across the cube in x (0.1 at x = 0, 3 at x = 10), the nearest vertex's size outside.
    assert interpolated(user, np.array([[5.0, 5.0, 5.0], [-50.0, 0, 0]])) == pytest.approx([1.55, 0.1])


def test_a_defect_far_under_min_size_is_no_spot():
    """A node off its face by no measurable distance, or by a feature a thousandth of min_size
    (a step 0.0001 mm high at min_size 0.04 mm), is not chased."""
    finest = FINEST_FRACTION_OF_MIN_SIZE * MIN_SIZE
    spots = RefinementSpots().with_spots([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]],
                                         [finest, 0.0, 0.99 * finest], MIN_SIZE)
    assert spots.rounds == 1 and spots.sizes.tolist() == [finest]
    assert spots.centers.tolist() == [[1.0, 2.0, 3.0]]
    assert RefinementSpots().with_spots([[4.0, 5.0, 6.0]], [1e-4], MIN_SIZE) is None


def _refined_cube(defect, **parameters):
    """The next run's parameters for a 10 mm cube that failed with `defect`."""
    import Part
    from freecad_mesher.app.inventory import take_inventory
    from freecad_mesher.app.pipeline import _refined_at
    from freecad_mesher.core.parameters import MeshParameters
    return _refined_at(defect, RefinementSpots(), MeshParameters.from_kwargs(**parameters),
                       take_inventory(Part.makeBox(10, 10, 10)), [])


def _refusal(defect, **parameters):
    """Why the pipeline would not mesh a 10 mm cube again refined at `defect`'s spots."""
    from freecad_mesher.app.pipeline import _NotRefined
    with pytest.raises(_NotRefined) as caught:
        _refined_cube(defect, **parameters)
    return str(caught.value)


def test_a_default_min_size_follows_the_refined_field_over_the_whole_part_and_a_users_stays():
    """A refined run's default min_size is the finest spot / 50, and the native guard is that
    everywhere (RefinementSpots.size_field says why); a user's min_size stays."""
    from freecad_mesher import InvertedElementsError
    defect = InvertedElementsError("1 element inside out", spots=[[5.0, 5.0, 10.0]], sizes=[0.01])
    parameters, spots = _refined_cube(defect, max_size=2.0)
    assert parameters.sampled_size_field.smallest == pytest.approx(0.01) and spots.rounds == 1
    assert parameters.min_size == pytest.approx(0.01 / 50)
    assert _guard_arguments(parameters) == ["--min-size", repr(parameters.min_size)]
    users = _refined_cube(defect, max_size=2.0, min_size=0.02)[0]
    assert users.min_size == 0.02 and _guard_arguments(users) == ["--min-size", "0.02"]


def test_a_default_min_size_follows_a_users_field_where_it_is_finer():
    """With a user's size field, the native guard is a fiftieth of the field at the element where
    that is under max_size / 50 (fcm-tet's --min-size-field-fraction), so a field fine at one
    place does not let refinement run on at every sharp corner of the part."""
    from freecad_mesher.core.parameters import MeshParameters
    grid = np.array([[x, y, z] for x in (0, 10) for y in (0, 10) for z in (0, 10)], dtype=float)
    field = BackgroundSizes(grid, np.zeros((0, 4)), np.where(grid[:, 0] == 0, 0.1, 3.0))
    parameters = MeshParameters.from_kwargs(max_size=2.0, size_field=field)
    assert parameters.min_size == pytest.approx(0.1 / 50)
    assert _guard_arguments(parameters) == ["--min-size", repr(2.0 / 50), "--min-size-field-fraction", repr(1 / 50)]
    users = MeshParameters.from_kwargs(max_size=2.0, size_field=field, min_size=0.01)
    assert _guard_arguments(users) == ["--min-size", "0.01"]


def _guard_arguments(parameters):
    arguments = parameters.native_arguments()
    start = arguments.index("--min-size")
    end = arguments.index("--facet-distance")
    return arguments[start:end]


def test_a_defect_not_refined_says_why():
    """The error the user gets ends with why the mesh was not refined (again) there: spots far
    under min_size, or a refined mesh over max_tets (a 10 mm cube at max_size 2 is about 1,600
    tets, about 12,000 refined to 0.01 mm at one spot)."""
    from freecad_mesher import NodesOffFaceError
    off = NodesOffFaceError("1 node off Face1", spots=[[5.0, 5.0, 10.0]], sizes=[2e-5])
    assert _refusal(off, max_size=2.0) == (
        "the place asks for sizes of at most 2e-05 mm, under min_size / 10 = 0.004 mm")
    fine = NodesOffFaceError("1 node off Face1", spots=[[5.0, 5.0, 10.0]], sizes=[0.01])
    refusal = _refusal(fine, max_size=2.0, min_size=0.001, max_tets=5000)
    assert refusal.startswith("the refined mesh: max_size 2, the size field (down to 0.01)")
    assert refusal.endswith("more than max_tets = 5000; choose larger sizes or raise max_tets")


def test_a_refined_run_has_a_time_limit_of_its_own_unless_the_user_set_one():
    """A refined run may explode (a default min_size follows the finest spot / 50 over the whole
    part), so it gets REFINED_RUN_TIME_FACTOR times the first run's time; a user's time_limit_s,
    longer or shorter, holds instead (the error at the own limit says to set it to wait longer:
    session 18's code kept the own limit under a longer user's, and Idflibs I22 stopped at 60 s
    with time_limit_s = 1500)."""
    from freecad_mesher.app.pipeline import _with_own_time_limit
    from freecad_mesher.core.parameters import MeshParameters
    assert _with_own_time_limit(MeshParameters.from_kwargs(max_size=2.0), 300.0).time_limit_s == 300.0
    assert _with_own_time_limit(MeshParameters.from_kwargs(max_size=2.0, time_limit_s=900), 300.0).time_limit_s == 900.0
    assert _with_own_time_limit(MeshParameters.from_kwargs(max_size=2.0, time_limit_s=200), 300.0).time_limit_s == 200.0
