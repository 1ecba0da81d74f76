"""Sizes from curvature (app/curvature_sizes.py): 2 pi R / size_from_curvature on curved faces,
through the real mesher: the segments around a hole, a torus's volume, the parameter's checks
and its mesh-object property."""
import math

import numpy as np
import pytest

import FreeCAD
import Part

from conftest import add_part, bench_part
from freecad_mesher import make_mesh
from freecad_mesher.app.curvature_sizes import curvature_local_sizes
from freecad_mesher.app.pipeline import mesh_shape
from freecad_mesher.core.errors import InvalidParameterError
from freecad_mesher.core.parameters import MeshParameters

HOLE_RADIUS = 3.0


def plate_with_hole():
    plate = Part.makeBox(40, 20, 10)
    return plate.cut(Part.makeCylinder(HOLE_RADIUS, 10, FreeCAD.Vector(10, 10, 0)))


def hole_segments(volume_mesh):
    """Boundary nodes on the hole's bottom circle: its segments, the circle being closed."""
    nodes = np.asarray(volume_mesh.nodes)
    on_circle = np.abs(np.hypot(nodes[:, 0] - 10, nodes[:, 1] - 10) - HOLE_RADIUS) < 1e-6
    return int(np.sum(on_circle & (np.abs(nodes[:, 2]) < 1e-9)))


@pytest.mark.parametrize("per_circle, segments", [(0, 8), (12, 12), (24, 24)])
def test_segments_around_a_hole(per_circle, segments):
    # max_size 5 on a hole of radius 3: the chordal bound alone (facet_distance 0.5) gives 8.
    volume_mesh = mesh_shape(plate_with_hole(), MeshParameters(
        max_size=5, element_order="1st", size_from_curvature=per_circle))
    assert hole_segments(volume_mesh) == segments
    assert volume_mesh.quality.min_dihedral >= 20.0


def test_the_default_is_twelve_per_circle_as_freecads_gmsh():
    assert MeshParameters(max_size=5).size_from_curvature == 12


def test_face_sizes():
    shape = plate_with_hole()
    front_top = [edge for edge in shape.Edges if edge.BoundBox.XLength > 39
                 and edge.BoundBox.ZMin > 9.99 and edge.BoundBox.YMax < 0.01]
    shape = shape.makeFillet(0.2, front_top)

    def sizes(max_size, per_circle=12):
        entries = curvature_local_sizes(shape.Faces, MeshParameters(max_size=max_size,
                                                                    size_from_curvature=per_circle))
        return sorted((round(size, 9), shape.Faces[number - 1].Surface.Radius) for _, number, size in entries)

    # The hole 2 pi 3 / 12; the 0.2 mm fillet's 0.105 held at max_size / 10.
    assert sizes(5) == [(0.5, 0.2), (round(2 * math.pi * HOLE_RADIUS / 12, 9), HOLE_RADIUS)]
    # The hole's 1.571 is over max_size 1.5: no local size; the fillet at 1.5 / 10.
    assert sizes(1.5) == [(0.15, 0.2)]
    assert sizes(5, per_circle=0) == []


def test_torus_at_its_tubes_diameter_keeps_its_volume_in_first_order():
    # The bench torus (tube radius 5) at max_size 9.147: 7.84 % of its volume was lost to chords
    # without curvature sizes, over make_mesh's 5 % check.
    torus = bench_part("torus")
    volume_mesh = mesh_shape(torus, MeshParameters(max_size=9.147, element_order="1st"))
    nodes = np.asarray(volume_mesh.nodes)
    tets = np.asarray(volume_mesh.volumes)
    a, b, c, d = (nodes[tets[:, k]] for k in range(4))
    volume = np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6
    assert abs(volume - torus.Volume) / torus.Volume < 0.02


@pytest.mark.parametrize("value", [2, -1, "many", float("nan")])
def test_a_bad_value_is_refused_by_name(value):
    with pytest.raises(InvalidParameterError, match="size_from_curvature"):
        MeshParameters(max_size=5, size_from_curvature=value)


def test_make_mesh_stores_it_and_the_object_meshes_with_it(doc):
    part = add_part(doc, plate_with_hole())
    mesh = make_mesh(doc, part, max_size=5, element_order="1st", size_from_curvature=24)
    assert mesh.SizeFromCurvature == 24
    from freecad_mesher.app.api import compute_mesh
    assert hole_segments(compute_mesh(mesh)) == 24
    mesh.SizeFromCurvature = 0
    assert hole_segments(compute_mesh(mesh)) == 8
