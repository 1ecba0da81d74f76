"""make_mesh on real parts: a FemMesh FreeCAD FEM can use as is."""
import json

import numpy as np
import pytest

import FreeCAD
import ObjectsFem
import Part

import freecad_mesher
import parts
from conftest import add_part
from freecad_mesher.core.second_order import tet10_jacobians


def femmesh_arrays(femmesh):
    coordinates = femmesh.Nodes  # builds a new dict on every access: read it once
    node_ids = sorted(coordinates)
    position = {node_id: i for i, node_id in enumerate(node_ids)}
    nodes = np.array([tuple(coordinates[n]) for n in node_ids])
    volumes = np.array([[position[n] for n in femmesh.getElementNodes(v)] for v in femmesh.Volumes])
    return nodes, volumes


def smesh_orientation(nodes, volumes):
    a, b, c, d = (nodes[volumes[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


@pytest.fixture(scope="module")
def meshed_plate():
    doc = FreeCAD.newDocument("MeshedPlate")
    part = add_part(doc, parts.plate_with_fillets_and_holes(), "Plate")
    mesh = freecad_mesher.make_mesh(doc, part, max_size=1.5, element_order="2nd")
    yield part, mesh
    FreeCAD.closeDocument(doc.Name)


def test_mesh_object_is_a_fem_mesh_with_tet10(meshed_plate):
    part, mesh = meshed_plate
    assert mesh.isDerivedFrom("Fem::FemMeshObject")
    assert mesh.Shape == part
    femmesh = mesh.FemMesh
    assert femmesh.VolumeCount > 100
    assert all(len(femmesh.getElementNodes(v)) == 10 for v in femmesh.Volumes)


def test_every_tet_follows_smesh_orientation_and_every_curved_tet_is_valid(meshed_plate):
    _, mesh = meshed_plate
    nodes, volumes = femmesh_arrays(mesh.FemMesh)
    assert np.all(smesh_orientation(nodes, volumes) < 0)
    # Back to positive corner order for the Jacobian: swap corners 2 and 3 and the mid-nodes with them.
    positive = volumes[:, [0, 2, 1, 3, 6, 5, 4, 7, 9, 8]]
    assert tet10_jacobians(nodes[positive]).min() > 0


def test_mesh_volume_matches_the_cad_volume(meshed_plate):
    part, mesh = meshed_plate
    nodes, volumes = femmesh_arrays(mesh.FemMesh)
    straight_volume = -smesh_orientation(nodes, volumes).sum() / 6.0
    assert straight_volume == pytest.approx(part.Shape.Volume, rel=0.01)


def test_freecad_finds_every_boundary_node_of_every_face(meshed_plate):
    part, mesh = meshed_plate
    femmesh = mesh.FemMesh
    node_groups = {femmesh.getGroupName(g): set(femmesh.getGroupElements(g))
                   for g in femmesh.Groups if femmesh.getGroupElementType(g) == "Node"}
    assert set(node_groups) == {f"Face{i}" for i in range(1, len(part.Shape.Faces) + 1)}
    for name, expected in node_groups.items():
        found = set(femmesh.getNodesByFace(part.Shape.getElement(name)))
        assert expected <= found, f"{name}: {len(expected - found)} of {len(expected)} nodes missed"


def test_groups_per_face_and_per_solid(meshed_plate):
    part, mesh = meshed_plate
    femmesh = mesh.FemMesh
    by_type = {}
    for g in femmesh.Groups:
        by_type.setdefault(femmesh.getGroupElementType(g), {})[femmesh.getGroupName(g)] = g
    assert set(by_type["Face"]) == {f"Face{i}" for i in range(1, len(part.Shape.Faces) + 1)}
    assert list(by_type["Volume"]) == ["Solid1"]
    assert len(femmesh.getGroupElements(by_type["Volume"]["Solid1"])) == femmesh.VolumeCount
    assert sum(len(femmesh.getGroupElements(g)) for g in by_type["Face"].values()) == femmesh.FaceCount


def test_no_orphan_and_no_duplicate_nodes(meshed_plate):
    _, mesh = meshed_plate
    nodes, volumes = femmesh_arrays(mesh.FemMesh)
    assert len(np.unique(volumes)) == len(nodes)
    assert len(np.unique(nodes.round(9), axis=0)) == len(nodes)


def test_statistics_are_stored_on_the_object(meshed_plate):
    _, mesh = meshed_plate
    statistics = json.loads(mesh.MeshStatistics)
    assert statistics["quality"]["tets"] == mesh.FemMesh.VolumeCount
    assert statistics["quality"]["min_dihedral"] > 0


def test_first_order_mesh_and_analysis_replacement(doc):
    part = add_part(doc, parts.box(), "Box")
    analysis = ObjectsFem.makeAnalysis(doc, "Analysis")
    material = ObjectsFem.makeMaterialSolid(doc, "Steel")
    analysis.addObject(material)
    first = freecad_mesher.make_mesh(doc, part, max_size=3.0, element_order="1st", analysis=analysis)
    second = freecad_mesher.make_mesh(doc, part, max_size="2.5 mm", element_order="1st", analysis=analysis)
    meshes = [m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")]
    assert meshes == [second] and first.Name in [o.Name for o in doc.Objects]
    femmesh = second.FemMesh
    assert all(len(femmesh.getElementNodes(v)) == 4 for v in femmesh.Volumes)
    volume_groups = [femmesh.getGroupName(g) for g in femmesh.Groups
                     if femmesh.getGroupElementType(g) == "Volume"]
    assert volume_groups == ["Steel_Solid1"]  # the analysis's only material names it
    assert second.MaxSize.Value == pytest.approx(2.5)
    assert second.MinSize.Value == 0.0 and second.FacetDistance.Value == 0.0  # auto: follow MaxSize
    second.MaxSize = 3.5
    assert freecad_mesher.parameters_of(second).min_size == pytest.approx(3.5 / 50)
    assert second.LocalRefinementRetries == 2  # the default, kept for remesh
    second.LocalRefinementRetries = 0
    assert freecad_mesher.parameters_of(second).local_refinement_retries == 0


def test_half_cylinder_whose_flat_face_crosses_the_circle_centres(doc):
    """A border point of the flat face at a semicircle's centre has no single nearest point on
    that semicircle (OCC's projection raises there); the crease search must still place it."""
    half = Part.makeCylinder(3, 20, FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 0, 0), 180)
    mesh = freecad_mesher.make_mesh(doc, add_part(doc, half), max_size=2.0, element_order="1st")
    assert json.loads(mesh.MeshStatistics)["native"]["mesh_volume"] == pytest.approx(half.Volume, rel=0.02)


def test_same_seed_gives_the_same_mesh(doc):
    part = add_part(doc, parts.cylinder(), "Cylinder")
    meshes = [freecad_mesher.make_mesh(doc, part, max_size=1.5, element_order="1st", seed=3)
              for _ in range(2)]
    first, second = (femmesh_arrays(m.FemMesh) for m in meshes)
    assert np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])


BAD_SHAPES = {
    "open shell": (lambda: Part.Shell(Part.makeBox(1, 1, 1).Faces[:5]), "open shell"),
    "single face": (lambda: Part.makePlane(10, 10), "single face"),
    "empty shape": (lambda: Part.Shape(), "empty"),
}


@pytest.mark.parametrize("case", sorted(BAD_SHAPES))
def test_bad_shapes_raise_a_clear_error_and_leave_the_document_unchanged(doc, case):
    make, message = BAD_SHAPES[case]
    part = add_part(doc, make(), "Bad")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.MeshingError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=1.0)
    assert [o.Name for o in doc.Objects] == before


@pytest.mark.parametrize("size, message", [(-1.0, "max_size must be positive"),
                                           (float("nan"), "max_size must be finite"),
                                           ("abc", "max_size must be a length")])
def test_bad_sizes_raise_a_clear_error_and_leave_the_document_unchanged(doc, size, message):
    part = add_part(doc, parts.box(), "Box")
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.InvalidParameterError, match=message):
        freecad_mesher.make_mesh(doc, part, max_size=size)
    assert [o.Name for o in doc.Objects] == before


def test_object_first_then_mesh_in_a_worker_thread_as_the_task_panel_does(doc):
    import threading
    part = add_part(doc, parts.box(), "Box")
    analysis = ObjectsFem.makeAnalysis(doc, "Analysis")
    mesh = freecad_mesher.make_mesh_object(doc, part, max_size="3 mm", element_order="1st")
    assert mesh.FemMesh.VolumeCount == 0
    freecad_mesher.add_to_analysis(analysis, mesh)
    request = freecad_mesher.prepare_mesh(mesh)  # main thread: parameters and a shape copy
    results = []
    worker = threading.Thread(target=lambda: results.append(request.run()))
    worker.start()
    worker.join(timeout=300)
    freecad_mesher.store_mesh(mesh, results[0])
    report = freecad_mesher.quality_of(mesh)
    assert report.tets == mesh.FemMesh.VolumeCount > 0
    assert [m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")] == [mesh]
