"""Mesh regions and mesh groups: FreeCAD FEM's own MeshRegion / MeshGroup objects on our mesh
object, and make_mesh(local_sizes=...)."""
import sys

import numpy as np
import pytest

import FreeCAD
import ObjectsFem
import Part

import freecad_mesher
from conftest import FREECAD_SHARE, add_part

sys.path.append(f"{FREECAD_SHARE}/Mod/Part")
from BOPTools import SplitAPI  # noqa: E402


def stacked_boxes():
    """Two 10 x 10 x 5 boxes, one on the other, sharing their 10 x 10 face (a CompSolid)."""
    return SplitAPI.booleanFragments([Part.makeBox(10, 10, 5), Part.makeBox(10, 10, 5, FreeCAD.Vector(0, 0, 5))],
                                     "CompSolid")


def group_elements(femmesh, name, kind):
    return next(set(femmesh.getGroupElements(g)) for g in femmesh.Groups
                if femmesh.getGroupName(g) == name and femmesh.getGroupElementType(g) == kind)


def edge_lengths(femmesh, volumes):
    lengths, nodes = [], femmesh.Nodes  # the property builds a dict on every access
    for volume in volumes:
        corners = [nodes[n] for n in femmesh.getElementNodes(volume)[:4]]
        lengths += [(corners[a] - corners[b]).Length for a in range(4) for b in range(a + 1, 4)]
    return np.array(lengths)


def with_region_properties(mesh_obj):
    """The two PropertyLinkList ObjectsFem.makeMeshRegion/makeMeshGroup append to (the GUI's mesh
    object carries them; added here when it does not yet)."""
    for name in ("MeshRegionList", "MeshGroupList"):
        if not hasattr(mesh_obj, name):
            mesh_obj.addProperty("App::PropertyLinkList", name, "Base", "FEM mesh regions / groups")
    return mesh_obj


def test_a_mesh_region_refines_one_solid_and_a_mesh_group_names_it(doc):
    shape = stacked_boxes()
    part = add_part(doc, shape)
    top_face = next(n for n, f in enumerate(shape.Faces, start=1) if abs(f.CenterOfMass.z - 10) < 1e-9)
    mesh = with_region_properties(freecad_mesher.make_mesh_object(doc, part, max_size=4.0, element_order="1st"))
    region = ObjectsFem.makeMeshRegion(doc, mesh, 1.5)
    region.References = [(part, ("Solid2",))]
    group = ObjectsFem.makeMeshGroup(doc, mesh, True)
    group.Label = "UpperBlock"
    group.References = [(part, ("Solid2", f"Face{top_face}", "Vertex1"))]
    freecad_mesher.remesh(mesh)
    femmesh = mesh.FemMesh
    lower, upper = group_elements(femmesh, "Solid1", "Volume"), group_elements(femmesh, "Solid2", "Volume")
    assert edge_lengths(femmesh, upper).max() <= 1.5 + 1e-9
    assert edge_lengths(femmesh, lower).mean() > 1.9  # max_size 4 there (edges come out at 0.5-0.7 h)
    assert group_elements(femmesh, "UpperBlock", "Volume") == upper
    assert group_elements(femmesh, "UpperBlock", "Face") == group_elements(femmesh, f"Face{top_face}", "Face")
    nodes = group_elements(femmesh, "UpperBlock", "Node")
    assert group_elements(femmesh, f"Face{top_face}", "Node") <= nodes
    assert set(femmesh.getNodesByVertex(shape.Vertexes[0])) <= nodes


def test_make_mesh_local_size_on_a_face(doc):
    box = Part.makeBox(10, 10, 10)
    part = add_part(doc, box)
    mesh = freecad_mesher.make_mesh(doc, part, max_size=4.0, element_order="1st",
                                    local_sizes=[("Face", 6, "1 mm")])
    femmesh = mesh.FemMesh
    top = group_elements(femmesh, "Face6", "Face")
    lengths, nodes = [], femmesh.Nodes
    for face in top:
        corners = [nodes[n] for n in femmesh.getElementNodes(face)[:3]]
        lengths += [(corners[a] - corners[b]).Length for a, b in ((0, 1), (1, 2), (2, 0))]
    bottom = group_elements(femmesh, "Face5", "Face")
    assert max(lengths) <= 1.0 + 1e-9
    assert len(bottom) < len(top) / 4


def test_a_local_size_on_a_missing_solid_is_named(doc):
    part = add_part(doc, stacked_boxes())
    before = [o.Name for o in doc.Objects]
    with pytest.raises(freecad_mesher.InvalidParameterError, match=r"local size for Solid3: the part has 2 solid"):
        freecad_mesher.make_mesh(doc, part, max_size=3.0, local_sizes=[("Solid", 3, 1.0)])
    with pytest.raises(freecad_mesher.InvalidParameterError, match="local size kind must be one of"):
        freecad_mesher.make_mesh(doc, part, max_size=3.0, local_sizes=[("Body", 1, 1.0)])
    assert [o.Name for o in doc.Objects] == before


def test_a_fine_region_counts_in_the_tet_estimate(doc):
    part = add_part(doc, stacked_boxes())
    with pytest.raises(freecad_mesher.InvalidParameterError,
                       match=r"max_size 3, Solid2 at 0.05 on a volume of 1000 would give about"):
        freecad_mesher.make_mesh(doc, part, max_size=3.0, local_sizes=[("Solid", 2, 0.05)], max_tets=100000)
