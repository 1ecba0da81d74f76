"""A catalogue of bad CAD input: each case gives a clear MeshingError (naming what is wrong) or a
valid mesh, never a crash, and the document keeps what it had."""
import pytest

import FreeCAD
import Mesh
import Part

import freecad_mesher
from conftest import add_part
from freecad_mesher.core.native_runner import EXECUTABLE_ENVIRONMENT_VARIABLE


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


def flat_pyramid():
    """A closed, valid shell whose apex lies in its base plane: a solid of zero volume."""
    corners = [FreeCAD.Vector(x, y, 0) for x, y in ((0, 0), (10, 0), (10, 10), (0, 10))]
    apex = FreeCAD.Vector(5, 5, 0)
    base = Part.Face(Part.makePolygon(corners + corners[:1]))
    sides = [Part.Face(Part.makePolygon([corners[i], corners[(i + 1) % 4], apex, corners[i]]))
             for i in range(4)]
    return Part.Solid(Part.Shell([base] + sides))


def needle_tetrahedron():
    """A valid, closed B-rep tetrahedron with one corner 1e-9 mm from the opposite edge: its faces
    are valid, but BRepMesh gives the needle face (Face1) no triangles."""
    a, b, c, d = (FreeCAD.Vector(*p) for p in ((0, 0, 0), (10, 0, 0), (5, 1e-9, 0), (5, 5, 10)))
    shape = Part.Shape()
    shape.makeShapeFromMesh(Mesh.Mesh([[a, c, b], [a, b, d], [b, c, d], [c, a, d]]).Topology, 1e-12)
    solid = Part.Solid(Part.Shell(shape.Faces))
    assert solid.isValid() and solid.Shells[0].isClosed()  # what makes the case: OCC accepts it
    return solid


def box_with_loose(extra):
    return Part.makeCompound([Part.makeBox(10, 10, 10), extra])


ERRORS = {
    "closed shell, not a solid": (closed_shell_not_solid, "a shell, not a solid"),
    "inverted solid": (inverted_solid, "inverted or flat"),
    "overlapping solids": (overlapping_solids, r"Solid1 and Solid2 overlap by 125 mm\^3; fragment them first"),
    "self-intersecting solid": (self_intersecting_solid, r"self-intersection: .*Face\d+ intersects .*Face\d+"),
    "edges far shorter than the elements": (sliver_step, r"shorter than min_size = 0.04 mm: Edge\d+ \(0.0001 mm\)"),
    "zero-volume solid": (flat_pyramid, "has volume 0: it is inverted or flat"),
    "valid faces, open tessellation": (needle_tetrahedron,
                                       "Face1 could not be tessellated"),
    "solid and a loose face": (lambda: box_with_loose(Part.makePlane(5, 5, FreeCAD.Vector(20, 0, 0))),
                               "holds Face7 outside its solid"),
    "solid and a loose edge": (lambda: box_with_loose(Part.makeLine((20, 0, 0), (25, 0, 0))),
                               "holds Edge13 outside its solid"),
    "solid and a loose vertex": (lambda: box_with_loose(Part.Vertex(20, 0, 0)),
                                 "holds Vertex9 outside its solid"),
    # Two boxes 0.01 mm apart, both glued to a plate on top: one solid group, so the gap is in it.
    "solids 0.01 mm apart that touch elsewhere": (
        lambda: Part.makeCompound([Part.makeBox(10, 10, 5), Part.makeBox(4, 10, 5, FreeCAD.Vector(10.01, 0, 0)),
                                   Part.makeBox(14.01, 10, 2, FreeCAD.Vector(0, 0, 5))]),
        r"Face\d+ and Face\d+ face each other 0.01 mm apart \(a gap 0.01 mm thick between "
        r"Solid1 and Solid2\)( \(\d+ more face pair\(s\) like it\))?, less than min_size = 0.04 mm"
        r".*make the solids touch"),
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


def box_with_pocket_behind_a_wall(thickness):
    """10 mm cube with a 5 x 6 mm pocket open at the top, `thickness` from the x = 0 face."""
    return Part.makeBox(10, 10, 10).cut(Part.makeBox(5, 6, 10, FreeCAD.Vector(thickness, 2, 2)))


def box_with_slit(width):
    return Part.makeBox(10, 10, 10).cut(Part.makeBox(width, 6, 10, FreeCAD.Vector(5, 2, 2)))


THIN_FEATURES = {
    # Without the check the 1e-3 wall ran the mesher for 114 s and then failed the self-check
    # (429 of 2107 nodes of Face1 off the face); the check refuses it in 0.2 s.
    "1e-3 mm wall": (box_with_pocket_behind_a_wall(1e-3), r"Face1 and Face10 face each other 0.001 mm "
                     r"apart \(a wall 0.001 mm thick\), less than min_size = 0.04 mm.* min_size below "
                     r"0.001 mm \(with the default min_size, max_size below 0.05 mm\)"),
    "1e-3 mm slit": (box_with_slit(1e-3), r"Face\d+ and Face\d+ face each other 0.001 mm apart "
                     r"\(a slit 0.001 mm thick\)"),
    "5e-4 mm tube wall": (Part.makeCylinder(5.0005, 10).cut(Part.makeCylinder(5, 10)),
                          r"face each other 0.0005 mm apart \(a wall"),
}


@pytest.mark.parametrize("case", sorted(THIN_FEATURES))
def test_features_thinner_than_min_size_are_refused_before_the_mesher_starts(doc, monkeypatch, case):
    shape, message = THIN_FEATURES[case]
    part = add_part(doc, shape, "Thin")
    before = [o.Name for o in doc.Objects]
    # Had the mesher been started, this would be a MesherExecutableError instead.
    monkeypatch.setenv(EXECUTABLE_ENVIRONMENT_VARIABLE, "/nonexistent/fcm-tet")
    with pytest.raises(freecad_mesher.InvalidGeometryError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")
    assert [o.Name for o in doc.Objects] == before


def test_a_thin_wall_above_min_size_is_meshed(doc):
    part = add_part(doc, box_with_pocket_behind_a_wall(0.5), "Wall")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")
    assert mesh.FemMesh.VolumeCount > 100  # and the self-checks (volume, nodes on faces) passed


def assert_freecad_finds_every_boundary_node(mesh, shape):
    """getNodesByFace, the search FEM constraints use, finds every node of each face's group."""
    femmesh = mesh.FemMesh
    for group in femmesh.Groups:
        if femmesh.getGroupElementType(group) == "Node":
            name = femmesh.getGroupName(group)
            expected = set(femmesh.getGroupElements(group))
            missed = expected - set(femmesh.getNodesByFace(shape.getElement(name)))
            assert expected and not missed, f"{name}: {len(missed)} of {len(expected)} nodes missed"


def test_faces_with_a_large_tolerance_mesh_and_keep_every_boundary_node(doc):
    shape = Part.makeBox(10, 10, 10).cut(Part.makeCylinder(2, 10, FreeCAD.Vector(5, 5, 0)))
    shape.fixTolerance(1e-3)  # as an imported STEP file may carry
    assert {face.Tolerance for face in shape.Faces} == {1e-3}
    part = add_part(doc, shape, "Tolerant")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="2nd")
    assert_freecad_finds_every_boundary_node(mesh, part.Shape)


# A diode package written by another CAD tool (shipped with FreeCAD): face tolerances 1e-7, edge and
# vertex tolerances up to 4.4e-3.
STEP_WITH_LOOSE_EDGE_TOLERANCES = "/usr/share/freecad/Mod/Idf/Idflibs/SMB_DO_214AA.stp"


# This was a strict xfail until the crease protection stopped cascading splits along whole creases
# (2x grading) and began splitting segments whose curve bows out: 4 nodes then lay in facets of
# Face22 and Face23 without the tag of their common Edge81 (tolerance 4.8e-4) and snapping left
# them 1.5e-2 mm off one face. It now passes at max_size 1.0, 1.2, 1.5 and 2.0.
@pytest.mark.parametrize("max_size", [1.0, 1.5, 2.0])
def test_a_step_file_with_loose_edge_tolerances_meshes_with_every_boundary_node_found(doc, max_size):
    part = add_part(doc, Part.read(STEP_WITH_LOOSE_EDGE_TOLERANCES), "Diode")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=max_size, element_order="1st")
    assert_freecad_finds_every_boundary_node(mesh, part.Shape)


def step_file_with_a_gap(folder):
    """The six faces of a box, the top one shrunk by 0.1 mm on every side, written without sewing
    (as a tool that exports faces does) and read back."""
    faces = Part.makeBox(10, 10, 10).Faces[:5] + [Part.makePlane(9.8, 9.8, FreeCAD.Vector(0.1, 0.1, 10))]
    path = str(folder / "gap.step")
    Part.makeCompound(faces).exportStep(path)
    return Part.read(path)


def test_a_step_file_with_a_gap_is_refused_and_the_document_kept(doc, tmp_path):
    part = add_part(doc, step_file_with_a_gap(tmp_path), "Gap")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.InvalidGeometryError, match=r"open shell \(6 face\(s\)\)"):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")
    assert [o.Name for o in doc.Objects] == before


def test_a_step_file_with_a_gap_names_the_free_edges(doc, tmp_path):
    part = add_part(doc, step_file_with_a_gap(tmp_path), "Gap")
    with pytest.raises(freecad_mesher.InvalidGeometryError, match=r"free edges?.*Edge\d+"):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")


OUT_OF_RANGE_CRITERIA = [
    ("facet_radius_edge", 0.9, "facet_radius_edge must be at least 1.0, got 0.9"),
    ("radius_edge_ratio", 0.99, "radius_edge_ratio must be at least 1.0, got 0.99"),
    ("min_size", 3.0, r"min_size \(3\) must not exceed max_size \(2\)"),
    ("facet_distance", 0.0, "facet_distance must be positive, got 0.0"),
    ("facet_distance", -0.1, "facet_distance must be positive, got -0.1"),
    ("seed", -1, "seed must be a non-negative integer, got -1"),
    ("seed", 1.5, "seed must be a non-negative integer, got 1.5"),
    ("seed", "7", "seed must be a non-negative integer, got '7'"),
    ("max_tets", -5, "max_tets must be a positive integer, got -5"),
    ("max_tets", 0, "max_tets must be a positive integer, got 0"),
    ("time_limit_s", 0, "time_limit_s must be positive, got 0"),
    ("time_limit_s", -1.0, "time_limit_s must be positive, got -1.0"),
    ("memory_limit_mb", 16, "memory_limit_mb must be an integer of at least 64, got 16"),
    ("memory_limit_mb", 100.5, "memory_limit_mb must be an integer of at least 64, got 100.5"),
]


@pytest.mark.parametrize("name, value, message", OUT_OF_RANGE_CRITERIA)
def test_criteria_out_of_range_are_named_by_make_mesh_and_the_document_kept(doc, name, value, message):
    part = add_part(doc, Part.makeBox(10, 10, 10), "Box")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.InvalidParameterError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st", **{name: value})
    assert [o.Name for o in doc.Objects] == before


@pytest.mark.parametrize("max_size, message", [
    (0.0, "max_size must be positive, got 0.0"),
    (float("inf"), "max_size must be finite, got inf"),
    ("0 mm", "max_size must be positive"),
    (1.7e-8, r"max_size 1.7e-08 on a volume of 1000 would give about 2.59e\+27 tetrahedra, more than "
             r"max_tets = 5000000; choose a larger max_size or raise max_tets"),  # 1e-9 of the part
])
def test_max_size_out_of_range_is_named_by_make_mesh_and_the_document_kept(doc, max_size, message):
    part = add_part(doc, Part.makeBox(10, 10, 10), "Box")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.InvalidParameterError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=max_size)
    assert [o.Name for o in doc.Objects] == before
