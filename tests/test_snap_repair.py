"""app/snap_repair.py on a real part: snapping the boundary of the torus (R 20, r 5, max_size 2.9)
onto the CAD pushes a few tets under the native mesher's worst angle (20.019 -> 19.902 since the
output flips; at 3.2, used before them, it no longer does: the first assert checks that this still
happens, since a mesher change moves it); the
repair moves interior vertices only and gives that angle back."""
import numpy as np
import Part

from freecad_mesher.app.inventory import take_inventory
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.app.snapping import locate_boundary_vertices, snapped_vertices
from freecad_mesher.core.medit import read_mesh
from freecad_mesher.core.parameters import MeshParameters
from freecad_mesher.core.quality import dihedral_angles


def test_snapping_costs_no_dihedral_angle_after_the_repair(tmp_path):
    shape = Part.makeTorus(20, 5)
    volume_mesh = mesh_shape(shape, MeshParameters(max_size=2.9, element_order="1st"), work_dir=str(tmp_path))
    native = read_mesh(str(tmp_path / "output.mesh"))
    native_worst = dihedral_angles(native.vertices, native.tetrahedra).min()
    location = locate_boundary_vertices(native)
    plain_snap = snapped_vertices(native, location, take_inventory(shape))
    assert dihedral_angles(plain_snap, native.tetrahedra).min() < native_worst  # what snapping costs
    assert volume_mesh.native_stats["snap_repair_vertices"] > 0
    assert volume_mesh.quality.min_dihedral >= native_worst
    boundary = (location.corner > 0) | (location.crease > 0) | (location.patch > 0)
    np.testing.assert_array_equal(volume_mesh.nodes[boundary], plain_snap[boundary])  # on the CAD still
