"""A catalogue of bad CAD input: each case gives a clear MeshingError (naming what is wrong) or a
valid mesh, never a crash, and the document keeps what it had."""
import pytest

import FreeCAD
import Mesh
import Part

import freecad_mesher
from conftest import add_part


def closed_shell_not_solid():
    return Part.Shell(Part.makeBox(1, 1, 1).Faces)


def inverted_solid():
    box = Part.makeBox(10, 10, 10)
    box.reverse()
    return box


def overlapping_solids():
    return Part.makeCompound([Part.makeBox(10, 10, 10), Part.makeBox(10, 10, 10, FreeCAD.Vector(5, 5, 5))])


def self_intersecting_solid():
    """A triangulated cube with one corner pulled through the opposite face."""
    points, triangles = Part.makeBox(10, 10, 10).tessellate(0.1)
    corner = FreeCAD.Vector(10, 10, 10)
    points = [FreeCAD.Vector(5, 5, -5) if (p - corner).Length < 1e-9 else p for p in points]
    shell = Part.Shape()
    shell.makeShapeFromMesh(Mesh.Mesh([[points[i] for i in t] for t in triangles]).Topology, 0.01)
    return Part.Solid(Part.Shell(shell.Faces))


def sliver_step():
    """A 10 mm box with a 1e-4 mm step on top: two edges 1e-5 of the part size."""
    return Part.makeBox(10, 10, 10).fuse(Part.makeBox(5, 10, 10 + 1e-4)).removeSplitter()


ERRORS = {
    "closed shell, not a solid": (closed_shell_not_solid, "a shell, not a solid"),
    "inverted solid": (inverted_solid, "inverted or flat"),
    "overlapping solids": (overlapping_solids, r"Solid1 and Solid2 overlap by 125 mm\^3; fragment them first"),
    "self-intersecting solid": (self_intersecting_solid, r"self-intersection: .*Face\d+ intersects .*Face\d+"),
    "edges far shorter than the elements": (sliver_step, r"shorter than min_size = 0.04 mm: Edge\d+ \(0.0001 mm\)"),
}


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_bad_geometry_is_named_and_the_document_is_kept(doc, case):
    make, message = ERRORS[case]
    part = add_part(doc, make(), "Bad")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.MeshingError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")
    assert [o.Name for o in doc.Objects] == before


@pytest.mark.parametrize("make", [lambda: Part.makeSphere(5), lambda: Part.makeCone(3, 0, 5)],
                         ids=["sphere poles", "cone apex"])
def test_degenerate_edges_mesh_validly(doc, make):
    part = add_part(doc, make(), "Degenerate")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=1.0, element_order="1st")
    assert mesh.FemMesh.VolumeCount > 100  # and the self-checks (volume, nodes on faces) passed


def test_a_size_asking_for_billions_of_tets_is_refused_with_an_estimate(doc):
    part = add_part(doc, Part.makeBox(100, 100, 100), "Box")
    with pytest.raises(freecad_mesher.InvalidParameterError, match=r"would give about 1\.\d+e\+19 tetrahedra"):
        freecad_mesher.make_mesh(doc, part, max_size=1e-4)
