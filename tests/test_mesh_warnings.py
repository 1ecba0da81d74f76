"""A mesh with defects the mesher could not remove comes with a warning saying what to change."""

import Part

from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.core.mesh_warnings import mesh_warnings
from freecad_mesher.core.parameters import MeshParameters

CAPACITOR = "/usr/share/freecad/Mod/Idf/Idflibs/CAP_50SGV_8_10.stp"  # freecad-common


def test_no_warning_without_caps():
    assert mesh_warnings({}) == []
    assert mesh_warnings({"boundary_caps": 0, "min_radius_ratio": 0.3}) == []


def test_caps_are_counted_with_their_worst_radius_ratio_and_the_remedy():
    (warning,) = mesh_warnings({"boundary_caps": 3, "min_radius_ratio": 0.0219908})
    assert warning.startswith("3 boundary caps")
    assert "radius ratio down to 0.022" in warning and "min_size" in warning


def test_caps_swapped_out_after_the_mesher_are_not_warned_about():
    assert mesh_warnings({"boundary_caps": 3, "boundary_caps_left": 0}) == []
    (warning,) = mesh_warnings({"boundary_caps": 5, "boundary_caps_left": 2, "min_radius_ratio": 0.1})
    assert warning.startswith("2 boundary caps")


def test_caps_the_mesher_leaves_are_counted_in_its_statistics():
    # The bench's STEP capacitor: its can (a cylinder) is tangent to the seat's flat sides, zero
    # angles no refinement removes, and at max_size 3.96 caps remain there (161 of them). Through
    # make_mesh it stops earlier: FreeCAD would miss some of its nodes on Face3 (README).
    mesh = mesh_shape(Part.read(CAPACITOR).Solids[0], MeshParameters(max_size=3.96, element_order="1st"))
    (warning,) = mesh_warnings(mesh.native_stats)
    assert warning.startswith(f"{mesh.native_stats['boundary_caps_left']} boundary caps")
