"""Coarse sizes (a few elements across a fillet, a tube or a flange) keep the 20-degree bound.

Cases of bench/robustness.py's sweep, each a bench part built in memory at a size the bench
itself does not use; each failed before the change its test names.
"""
import pytest

from conftest import bench_part
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.core.parameters import MeshParameters


def mesh(part, max_size):
    # tet10, the default; without sizes from curvature, which would refine the very fillets and
    # tubes these cases need coarse (the sweep found them before that default existed).
    return mesh_shape(bench_part(part), MeshParameters(max_size=max_size, size_from_curvature=0))


@pytest.mark.parametrize("part, max_size, vertices_at_most", [("fillets_holes", 5.931, 3000), ("torus", 9.147, 1000)])
def test_a_cap_hanging_on_a_large_crease_ball_refines_the_crease_not_the_surface(part, max_size, vertices_at_most):
    # Before: each cap between a crease vertex with a large protecting ball and the surface got a
    # point just outside the ball, which only made the next, smaller cap, down to min_size: a
    # cluster of vertices (3 caps and 15.6 degrees on the block's R2 blend; 72 caps, 17.3 degrees
    # and 2,815 vertices on the torus at nearly its tube's diameter).
    result = mesh(part, max_size)
    assert result.native_stats["boundary_caps"] == 0
    assert result.native_stats["skipped_min_size_guard"] == 0
    assert result.quality.min_dihedral >= 20.0
    assert result.native_stats["vertices"] <= vertices_at_most  # the torus now makes 459


@pytest.mark.parametrize("part, max_size, min_dihedral_before", [("flange", 15.268, 16.66), ("step_dpak", 1.5228, 15.89)])
def test_six_sliver_refinement_rounds_lift_coarse_meshes_to_20_degrees(part, max_size, min_dihedral_before):
    result = mesh(part, max_size)
    assert result.quality.min_dihedral >= 20.0 > min_dihedral_before
