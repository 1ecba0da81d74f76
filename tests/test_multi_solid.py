"""Multi-solid parts: one conforming mesh over solids that share faces, every tet tagged with its
solid, a volume group per material as FreeCAD's CalculiX writer looks it up, and CalculiX run on it.
"""
import json
import sys

import numpy as np
import pytest

import FreeCAD
import ObjectsFem
import Part
from femmesh import meshtools

import freecad_mesher
from conftest import FREECAD_SHARE, add_part
from freecad_mesher.app.calculix import run_static_analysis
from freecad_mesher.app.fem_compat import make_ccx_solver, set_quantity
from freecad_mesher.core.second_order import tet10_volumes
from freecad_mesher.app.volume_mesh import TO_NATIVE_TET10

sys.path.append(f"{FREECAD_SHARE}/Mod/Part")
from BOPTools import SplitFeatures  # noqa: E402


def volume_groups(femmesh):
    return {femmesh.getGroupName(g): set(femmesh.getGroupElements(g)) for g in femmesh.Groups
            if femmesh.getGroupElementType(g) == "Volume"}


def node_group(femmesh, name):
    return next(set(femmesh.getGroupElements(g)) for g in femmesh.Groups
                if femmesh.getGroupName(g) == name and femmesh.getGroupElementType(g) == "Node")


def tet10_volume(femmesh, volume_ids):
    nodes = femmesh.Nodes
    corners = np.array([[tuple(nodes[n]) for n in femmesh.getElementNodes(v)] for v in volume_ids])
    return float(tet10_volumes(corners[:, TO_NATIVE_TET10]).sum())


def face_at(shape, **where):
    """Number of the planar face whose centre has the given coordinates (x=0, z=15, ...)."""
    for number, face in enumerate(shape.Faces, start=1):
        centre = face.CenterOfMass
        if isinstance(face.Surface, Part.Plane) and all(abs(getattr(centre, k) - v) < 1e-6
                                                         for k, v in where.items()):
            return number
    raise LookupError(where)


@pytest.fixture(scope="module")
def cylinder_through_plate(tmp_path_factory):
    """BooleanFragments of an R2 cylinder through a 10 x 10 x 2 plate: 4 solids (3 cylinder
    pieces, the plate with its hole), steel plate, aluminium cylinder, plate sides fixed, 1 MPa
    on the cylinder's top."""
    doc = FreeCAD.newDocument("CylinderThroughPlate")
    cylinder = doc.addObject("Part::Cylinder", "Cylinder")
    cylinder.Radius, cylinder.Height = 2, 20
    cylinder.Placement.Base = FreeCAD.Vector(5, 5, -5)
    plate = doc.addObject("Part::Box", "Plate")
    plate.Length, plate.Width, plate.Height = 10, 10, 2
    fragments = SplitFeatures.makeBooleanFragments(name="BooleanFragments")
    fragments.Objects = [cylinder, plate]
    doc.recompute()
    shape = fragments.Shape
    plate_solid = 1 + max(range(4), key=lambda k: shape.Solids[k].BoundBox.XLength)
    analysis = ObjectsFem.makeAnalysis(doc, "Analysis")
    analysis.addObject(make_ccx_solver(doc))
    materials = {}
    for name, solids, modulus in (("Steel", [plate_solid], "210000 MPa"),
                                  ("Aluminium", [k for k in range(1, 5) if k != plate_solid], "70000 MPa")):
        material = analysis.addObject(ObjectsFem.makeMaterialSolid(doc, name))[0]
        material.Material = {"Name": name, "YoungsModulus": modulus, "PoissonRatio": "0.3"}
        material.References = [(fragments, tuple(f"Solid{k}" for k in solids))]
        materials[name] = solids
    fixed = analysis.addObject(ObjectsFem.makeConstraintFixed(doc, "Fixed"))[0]
    fixed.References = [(fragments, tuple(f"Face{face_at(shape, **w)}" for w in
                                          ({"x": 0}, {"x": 10}, {"y": 0}, {"y": 10})))]
    pressure = analysis.addObject(ObjectsFem.makeConstraintPressure(doc, "Pressure"))[0]
    pressure.References = [(fragments, f"Face{face_at(shape, z=15)}")]
    set_quantity(pressure, "Pressure", 1.0, "MPa")
    doc.recompute()
    mesh = freecad_mesher.make_mesh(doc, fragments, max_size=1.5, element_order="2nd", analysis=analysis)
    result = run_static_analysis(analysis, str(tmp_path_factory.mktemp("cylinder_plate")))
    yield doc, fragments, mesh, materials, result
    FreeCAD.closeDocument(doc.Name)


def test_every_tet_is_in_the_volume_group_of_its_material(cylinder_through_plate):
    doc, fragments, mesh, materials, _ = cylinder_through_plate
    groups = volume_groups(mesh.FemMesh)
    steel = "Steel" + "".join(f"_Solid{k}" for k in materials["Steel"])
    aluminium = "Aluminium" + "".join(f"_Solid{k}" for k in materials["Aluminium"])
    assert set(groups) == {steel, aluminium}
    assert not groups[steel] & groups[aluminium]
    assert groups[steel] | groups[aluminium] == set(mesh.FemMesh.Volumes)
    for name, solids in materials.items():
        group = steel if name == "Steel" else aluminium
        cad = sum(fragments.Shape.Solids[k - 1].Volume for k in solids)
        assert tet10_volume(mesh.FemMesh, groups[group]) == pytest.approx(cad, rel=0.005)


def test_freecads_ccx_writer_takes_the_material_groups(cylinder_through_plate):
    doc, _, mesh, _, _ = cylinder_through_plate
    material_objects = [{"Object": doc.getObject(name)} for name in ("Steel", "Aluminium")]
    assert meshtools.get_femelement_sets_from_group_data(mesh.FemMesh, material_objects) is True
    assert sum(len(m["FEMElements"]) for m in material_objects) == mesh.FemMesh.VolumeCount


def test_interfaces_are_conforming_without_duplicate_nodes(cylinder_through_plate):
    doc, fragments, mesh, _, _ = cylinder_through_plate
    femmesh, solids = mesh.FemMesh, fragments.Shape.Solids
    coordinates = np.array([tuple(point) for point in femmesh.Nodes.values()])
    assert len(np.unique(np.round(coordinates, 9), axis=0)) == len(coordinates)
    interfaces = json.loads(mesh.MeshStatistics)["native"]["interface_faces"]
    assert len(interfaces) == 3  # the two discs and the cylinder wall inside the plate
    # The same part meshed without an analysis has a Solid<k> group per solid (tet4: the same
    # corner mesh, the mesher is deterministic); each interface node is in tets of both solids.
    plain = freecad_mesher.make_mesh(doc, fragments, max_size=1.5, element_order="1st").FemMesh
    solids_of_node = {}
    for group, volumes in volume_groups(plain).items():
        for volume in volumes:
            for node in plain.getElementNodes(volume):
                solids_of_node.setdefault(node, set()).add(int(group[len("Solid"):]))
    for name in interfaces:
        face = fragments.Shape.Faces[int(name[4:]) - 1]
        sides = {k for k, s in enumerate(solids, start=1) if any(face.isSame(f) for f in s.Faces)}
        nodes = node_group(plain, name)
        assert len(sides) == 2 and nodes, name
        # One node, the elements of both solids around it: nothing is doubled on the interface.
        assert all(solids_of_node[n] >= sides for n in nodes), name


def test_calculix_solves_the_two_material_part(cylinder_through_plate):
    _, _, mesh, _, result = cylinder_through_plate
    displacements = result.DisplacementLengths
    assert len(displacements) == mesh.FemMesh.NodeCount
    assert 0 < max(displacements) < 0.01  # mm; 1 MPa on a 2 mm radius aluminium post


def test_touching_solids_are_made_to_share_their_faces(doc):
    """A compound of two boxes that touch (the small one on the big one's top) shares no B-rep face:
    the general fuse splits the big box's top; groups keep the compound's own face names."""
    compound = Part.makeCompound([Part.makeBox(10, 10, 5), Part.makeBox(6, 6, 5, FreeCAD.Vector(2, 2, 5))])
    part = add_part(doc, compound)
    mesh = freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st")
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert stats["interface_faces"] == ["Face6", "Face11"]  # the big box's top, the small one's bottom
    for number, solid in enumerate(compound.Solids, start=1):
        assert stats["mesh_volume_per_solid"][str(number)] == pytest.approx(solid.Volume, rel=1e-6)
    femmesh = mesh.FemMesh
    # The big top face holds the interface and the ring around it; FreeCAD finds all its nodes.
    assert node_group(femmesh, "Face6") == set(femmesh.getNodesByFace(compound.Faces[5]))
    assert node_group(femmesh, "Face11") <= node_group(femmesh, "Face6")
    assert set(volume_groups(femmesh)) == {"Solid1", "Solid2"}


def test_solids_that_touch_nowhere_mesh_each_on_its_own(doc):
    """Two rings apart (FreeCAD's constraint_centrif example has such a compound): the general
    fuse leaves both unchanged, and each gets its own mesh volume."""
    def ring(z):
        return Part.makeCylinder(10, 3, FreeCAD.Vector(0, 0, z)).cut(Part.makeCylinder(6, 3, FreeCAD.Vector(0, 0, z)))
    compound = Part.makeCompound([ring(0), ring(5)])
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, compound), max_size=2.0, element_order="1st")
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert stats["interface_faces"] == []
    assert stats["solid_group_runs"] == 2
    for number, solid in enumerate(compound.Solids, start=1):
        assert stats["mesh_volume_per_solid"][str(number)] == pytest.approx(solid.Volume, rel=0.01)
    assert set(volume_groups(mesh.FemMesh)) == {"Solid1", "Solid2"}


def tets_per_solid(mesh):
    return {name: len(ids) for name, ids in volume_groups(mesh.FemMesh).items()}


def test_a_gap_far_under_min_size_between_solids_that_touch_nowhere_is_not_meshed(doc):
    """Two boxes 0.01 mm apart (as FreeCAD's Idflibs inductor RLF_12545, whose terminals stand
    0.01 mm off its body): meshed apart, each gets as many tets as when meshed on its own, where
    one run over both had to resolve the gap (and went on refining for minutes)."""
    boxes = [Part.makeBox(10, 10, 5), Part.makeBox(4, 10, 5, FreeCAD.Vector(10.01, 0, 0))]
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, Part.makeCompound(boxes), "Both"), max_size=2.0,
                                    element_order="1st")
    alone = [freecad_mesher.make_mesh(doc, add_part(doc, box, f"Alone{n}"), max_size=2.0, element_order="1st")
             for n, box in enumerate(boxes, start=1)]
    counts = tets_per_solid(mesh)
    for number, single in enumerate(alone, start=1):
        assert counts[f"Solid{number}"] == pytest.approx(single.FemMesh.VolumeCount, rel=0.15)
    solid_nodes = [{n for v in ids for n in mesh.FemMesh.getElementNodes(v)}
                   for _, ids in sorted(volume_groups(mesh.FemMesh).items())]
    assert not solid_nodes[0] & solid_nodes[1]


def test_local_sizes_reach_the_solid_group_they_name(doc):
    """Three boxes apart, one run each: Solid3 and a face of Solid2 get their own sizes although
    in its run Solid3 is subdomain 1."""
    boxes = Part.makeCompound([Part.makeBox(6, 6, 6, FreeCAD.Vector(10 * k, 0, 0)) for k in range(3)])
    part = add_part(doc, boxes)
    face_of_solid2 = next(n for n, face in enumerate(boxes.Faces, start=1)
                          if abs(face.CenterOfMass.x - 10.0) < 1e-9)  # its x = 10 side
    mesh = freecad_mesher.make_mesh(doc, part, max_size=2.0, element_order="1st",
                                    local_sizes=[("Solid", 3, 0.7), ("Face", face_of_solid2, 0.7)])
    counts = tets_per_solid(mesh)
    assert counts["Solid3"] > 8 * counts["Solid1"]
    assert counts["Solid1"] * 1.5 < counts["Solid2"] < counts["Solid3"]


def test_overlapping_solids_are_fragmented_on_request(doc):
    boxes = Part.makeCompound([Part.makeBox(10, 10, 10), Part.makeBox(10, 10, 10, FreeCAD.Vector(5, 0, 0))])
    part = add_part(doc, boxes)
    with pytest.raises(freecad_mesher.MeshingError, match=r"Solid1 and Solid2 overlap by 500 mm\^3"):
        freecad_mesher.make_mesh(doc, part, max_size=3.0, element_order="1st")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=3.0, element_order="1st", fragment_overlaps=True)
    stats = json.loads(mesh.MeshStatistics)["native"]
    assert len(stats["mesh_volume_per_solid"]) == 3  # the two ends and the common part
    assert stats["mesh_volume"] == pytest.approx(1500.0, rel=1e-6)


def test_patch_subdomains_round_trip_through_medit(tmp_path):
    from freecad_mesher.core.medit import MeditMesh, read_mesh, write_mesh
    mesh = MeditMesh(vertices=np.eye(3), vertex_refs=np.zeros(3, dtype=np.int64),
                     triangles=np.array([[0, 1, 2]]), triangle_refs=np.array([4]),
                     patch_subdomains=np.array([[4, 1, 2]]))
    write_mesh(tmp_path / "two.mesh", mesh)
    assert read_mesh(tmp_path / "two.mesh").patch_subdomains.tolist() == [[4, 1, 2]]
