"""B-rep -> tagged surface, on real FreeCAD shapes: watertight, oriented, every tag present."""
from collections import Counter

import numpy as np
import pytest

import parts
from freecad_mesher.app.inventory import take_inventory
from freecad_mesher.app.tessellation import tessellate

SHAPES = {
    "box": (parts.box, 2.0),
    "cylinder": (parts.cylinder, 1.0),
    "plate_with_fillets_and_holes": (parts.plate_with_fillets_and_holes, 1.0),
    "bracket": (parts.bracket, 4.0),
}


@pytest.fixture(params=sorted(SHAPES), scope="module")
def tagged(request):
    make, size = SHAPES[request.param]
    shape = make()
    inventory = take_inventory(shape)
    return shape, inventory, tessellate(inventory, size)


def test_every_mesh_edge_has_exactly_two_triangles(tagged):
    _, _, surface = tagged
    uses = Counter(tuple(sorted(pair)) for t in surface.triangles.tolist()
                   for pair in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])))
    assert set(uses.values()) == {2}


def test_outward_orientation_encloses_the_cad_volume(tagged):
    shape, _, surface = tagged
    p = surface.points[surface.triangles]
    volume = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0
    assert volume == pytest.approx(shape.Volume, rel=0.01)


def test_every_face_is_a_patch_every_edge_a_crease_every_vertex_a_corner(tagged):
    shape, _, surface = tagged
    assert set(surface.patch_ids.tolist()) == set(range(1, len(shape.Faces) + 1))
    non_degenerate = {i for i, e in enumerate(shape.Edges, start=1) if not e.Degenerated}
    assert set(surface.crease_ids.tolist()) == non_degenerate
    assert sorted(surface.corner_ids.tolist()) == list(range(1, len(shape.Vertexes) + 1))


def test_crease_segments_separate_patches_and_lie_on_their_edge(tagged):
    shape, _, surface = tagged
    patches_of_edge = {}
    for triangle, patch in zip(surface.triangles.tolist(), surface.patch_ids.tolist()):
        for pair in ((triangle[0], triangle[1]), (triangle[1], triangle[2]), (triangle[2], triangle[0])):
            patches_of_edge.setdefault(tuple(sorted(pair)), set()).add(patch)
    creases = {tuple(s) for s in surface.crease_segments.tolist()}
    between_patches = {e for e, patches in patches_of_edge.items() if len(patches) == 2}
    assert between_patches <= creases  # every patch border is a crease (seams are creases too)
    import Part
    for (a, b), edge_number in zip(surface.crease_segments.tolist(), surface.crease_ids.tolist()):
        edge = shape.Edges[edge_number - 1]
        for index in (a, b):
            assert edge.distToShape(Part.Vertex(*surface.points[index]))[0] < 1e-6


def test_deflection_is_small_against_the_element_size():
    surface = tessellate(take_inventory(parts.cylinder()), 1.0)
    assert surface.deflection <= 1.0 / 20
