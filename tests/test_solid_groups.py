"""Solid groups: which solids are meshed in one native run, and how the runs' results merge."""
import FreeCAD
import Part

from freecad_mesher.app.inventory import take_inventory
from freecad_mesher.app.solid_groups import merged_native_stats, with_part_solid_names


def box(x, y=0.0, z=0.0, size=2.0):
    return Part.makeBox(size, size, size, FreeCAD.Vector(x, y, z))


def test_solids_sharing_a_face_an_edge_or_a_vertex_are_one_group():
    # Solid1 and Solid2 share a face, Solid2 and Solid3 an edge, Solid3 and Solid4 a vertex;
    # Solid5 stands 0.01 mm off Solid1.
    parts = [box(0), box(2), box(4, 2), box(6, 4, 2), box(-2.01)]
    assert take_inventory(Part.makeCompound(parts)).solid_groups == [[1, 2, 3, 4], [5]]


def test_solids_apart_are_a_group_each():
    assert take_inventory(Part.makeCompound([box(10 * k) for k in range(3)])).solid_groups == [[1], [2], [3]]


def test_merged_stats_take_extremes_where_they_are_and_add_counts():
    first = {"status": "success", "tets": 100, "vertices": 40, "time_total": 1.5, "min_dihedral": 21.0,
             "max_dihedral": 150.0, "mean_radius_ratio": 0.8, "psc_min_crease_angle": 90.0,
             "psc_min_crease_angle_edge": 4, "skipped_min_size_guard": 2}
    second = {"status": "success", "tets": 300, "vertices": 90, "time_total": 2.5, "min_dihedral": 20.5,
              "max_dihedral": 140.0, "mean_radius_ratio": 0.6, "psc_min_crease_angle": 30.0,
              "psc_min_crease_angle_edge": 17, "skipped_min_size_guard": 1}
    merged = merged_native_stats([first, second])
    assert merged["tets"] == 400 and merged["vertices"] == 130 and merged["time_total"] == 4.0
    assert merged["skipped_min_size_guard"] == 3  # a count, although its name holds "min"
    assert merged["min_dihedral"] == 20.5 and merged["max_dihedral"] == 150.0
    assert (merged["psc_min_crease_angle"], merged["psc_min_crease_angle_edge"]) == (30.0, 17)
    assert merged["mean_radius_ratio"] == 0.65  # weighted by tets: (0.8 * 100 + 0.6 * 300) / 400
    assert merged["status"] == "success" and merged["solid_group_runs"] == 2


def test_native_messages_name_the_solids_of_the_part():
    message = "Shell1 of Solid2 is not closed; Solid1 touches Solid12"
    assert with_part_solid_names(message, [4, 7]) == "Shell1 of Solid7 is not closed; Solid4 touches Solid12"
