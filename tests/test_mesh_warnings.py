"""A mesh with defects the mesher could not remove comes with a warning saying what to change."""
import json

import freecad_mesher
from conftest import add_part, bench_part
from freecad_mesher.core.mesh_warnings import mesh_warnings


def test_no_warning_without_caps():
    assert mesh_warnings({}) == []
    assert mesh_warnings({"boundary_caps": 0, "min_radius_ratio": 0.3}) == []


def test_caps_are_counted_with_their_worst_radius_ratio_and_the_remedy():
    (warning,) = mesh_warnings({"boundary_caps": 3, "min_radius_ratio": 0.0219908})
    assert warning.startswith("3 boundary caps")
    assert "radius ratio down to 0.022" in warning and "min_size" in warning


def test_caps_on_a_small_fillet_are_reported_and_the_suggested_min_size_removes_them(doc):
    # The block with R6 and R2 fillets at h = 5.931, built in memory: its tessellation leaves 3
    # caps on the R2 blend around the R6 corner (Face18) at the default min_size (max_size / 50).
    # If the mesher learns to remove them, this test's first half has to find another case.
    part = add_part(doc, bench_part("fillets_holes"))
    default = freecad_mesher.make_mesh(doc, part, 5.931, "1st")
    statistics = json.loads(default.MeshStatistics)
    assert statistics["native"]["boundary_caps"] == 3
    assert statistics["warnings"] == mesh_warnings(statistics["native"]) and len(statistics["warnings"]) == 1
    halved = freecad_mesher.make_mesh(doc, part, 5.931, "1st", min_size=5.931 / 100)
    statistics = json.loads(halved.MeshStatistics)
    assert statistics["native"]["boundary_caps"] == 0 and statistics["warnings"] == []
