"""Real STEP parts of FreeCAD's Idflibs library (freecad-common ships them) that once failed,
meshed end to end through make_mesh at the size bench/step_library.py uses (bounding-box
diagonal / 15), with the node check FEM constraints rely on."""
import json

import pytest

import Part

import freecad_mesher
from conftest import FREECAD_SHARE, add_part

IDFLIBS = f"{FREECAD_SHARE}/Mod/Idf/Idflibs"


def mesh_step(doc, name, element_order):
    shape = Part.read(f"{IDFLIBS}/{name}.stp")
    part = add_part(doc, shape, name)
    mesh = freecad_mesher.make_mesh(doc, part, max_size=shape.BoundBox.DiagonalLength / 15,
                                    element_order=element_order)
    return shape, mesh, json.loads(mesh.MeshStatistics)["native"]


def test_an_inductor_whose_terminals_stand_off_its_body_meshes_solid_by_solid(doc):
    """RLF_12545: its three solids share no point (0.01 mm gaps), so each is meshed on its own;
    meshed together they refined on for 16 minutes, and then were refused for the gap."""
    shape, mesh, stats = mesh_step(doc, "RLF_12545", "1st")
    assert stats["solid_group_runs"] == 3
    for number, solid in enumerate(shape.Solids, start=1):
        assert stats["mesh_volume_per_solid"][str(number)] == pytest.approx(solid.Volume, rel=0.01)


def test_a_package_with_leads_bent_on_small_radii_meshes_in_tet10(doc):
    """MSOP_10: caps whose four corners lie on a lead's 0.127 mm bend inverted once curved (12
    elements); their two boundary triangles now swap diagonals first."""
    _, mesh, stats = mesh_step(doc, "MSOP_10", "2nd")  # make_mesh raises for any inverted tet10
    assert stats["curved_caps_removed"] > 0
    assert mesh.FemMesh.VolumeCount > 10000
    assert len(mesh.FemMesh.getElementNodes(mesh.FemMesh.Volumes[0])) == 10
