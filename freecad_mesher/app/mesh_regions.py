"""FreeCAD FEM's own mesh regions and mesh groups, and the material volume groups, for our mesh.

- A MeshRegion object (ObjectsFem.makeMeshRegion) in the mesh object's MeshRegionList gives a
  CharacteristicLength to the part's entities it references ("Solid2", "Face3", ...): these are
  the local sizes passed to the mesher.
- A MeshGroup object (ObjectsFem.makeMeshGroup) in MeshGroupList names a set of the part's
  entities: the FemMesh gets groups of that name (its Label if UseLabel, else its Name): the
  volumes of its solids ("Volume"), the faces of its faces ("Face"), and the nodes of its faces,
  edges and vertices ("Node").
- Each material of the analysis gets one volume group "<MaterialObject.Name>_Solid<k>[_...]"
  with every solid it is assigned to (femmesh_writer.py says how FreeCAD's CalculiX writer uses
  it). A material references solids of the meshed part, or of other objects (FreeCAD's
  material_multiple_bendingbeam_fiveboxes references the boxes a CompSolid was made of): a
  meshed solid belongs to a referenced solid when at least 99 % of its volume lies inside it.
  A material without references takes the solids no other material has.

Mesh objects without MeshRegionList / MeshGroupList (older ones) simply have no regions or groups.
"""
import re

from ..core.errors import InvalidParameterError
from .femmesh_writer import GroupPlan

_ELEMENT = re.compile(r"^(Solid|Face|Edge|Vertex)(\d+)$")
_INSIDE_FRACTION = 0.99


def local_sizes_of(mesh_obj):
    """(kind, index, size_mm) of every entity referenced by the object's mesh regions."""
    sizes = []
    for region in getattr(mesh_obj, "MeshRegionList", None) or []:
        size = region.CharacteristicLength.getValueAs("mm").Value
        if size <= 0:
            raise InvalidParameterError(
                f"mesh region {region.Label} has CharacteristicLength {size:g} mm; it must be positive")
        sizes += [(kind, index, size) for kind, index in _references(region, mesh_obj.Shape)]
    return sizes


def named_groups_of(mesh_obj):
    """{group name: [(kind, index), ...]} of the object's mesh groups."""
    groups = {}
    for group in getattr(mesh_obj, "MeshGroupList", None) or []:
        name = group.Label if group.UseLabel else group.Name
        groups.setdefault(name, []).extend(_references(group, mesh_obj.Shape))
    return groups


def _references(fem_obj, part_obj):
    found = []
    for referenced, elements in fem_obj.References:
        if referenced != part_obj:
            raise InvalidParameterError(
                f"{fem_obj.Label} references {referenced.Label}, but the mesh is of {part_obj.Label}; "
                f"reference the meshed part's solids, faces, edges or vertices")
        for element in elements:
            match = _ELEMENT.match(element)
            if not match:
                raise InvalidParameterError(f"{fem_obj.Label} references {element!r}, which is not a "
                                            f"Solid, Face, Edge or Vertex of {part_obj.Label}")
            found.append((match.group(1), int(match.group(2))))
    return found


def group_plan(volume_mesh, analysis=None, part_obj=None, named_groups=None):
    """The groups of the FemMesh: FaceN, the materials' volume groups, SolidK for each solid no
    material has, and the named Face/Solid groups."""
    inventory = volume_mesh.inventory
    source = inventory.source
    plan = GroupPlan()
    for number in range(1, len(source.Faces) + 1):
        plan.faces[f"Face{number}"] = inventory.meshed_numbers("Face", number)
    with_material = set()
    for material, solids in material_solids(analysis, part_obj, inventory).items():
        plan.volumes[material + "".join(f"_Solid{k}" for k in _source_solids(inventory, solids))] = solids
        with_material.update(solids)
    for number in range(1, len(source.Solids) + 1):
        solids = inventory.meshed_numbers("Solid", number)
        if not with_material.issuperset(solids):
            plan.volumes[f"Solid{number}"] = solids
    for name, references in (named_groups or {}).items():
        for kind, index in references:
            meshed = inventory.meshed_numbers(kind, index)
            if kind == "Face":
                plan.faces.setdefault(name, []).extend(meshed)
            elif kind == "Solid":
                plan.volumes.setdefault(name, []).extend(meshed)
    return plan


def add_edge_and_vertex_groups(femmesh, volume_mesh, named_groups):
    """The nodes of the named groups' edges and vertices, found as FreeCAD's constraints find them,
    added to the group's node group (made for its faces, or new)."""
    source = volume_mesh.inventory.source
    for name, references in (named_groups or {}).items():
        nodes = set()
        for kind, index in references:
            if kind == "Edge":
                nodes.update(femmesh.getNodesByEdge(source.Edges[index - 1]))
            elif kind == "Vertex":
                nodes.update(femmesh.getNodesByVertex(source.Vertexes[index - 1]))
        if not nodes:
            continue
        existing = [g for g in femmesh.Groups
                    if femmesh.getGroupName(g) == name and femmesh.getGroupElementType(g) == "Node"]
        femmesh.addGroupElements(existing[0] if existing else femmesh.addGroup(name, "Node"), sorted(nodes))


def material_solids(analysis, part_obj, inventory):
    """{material name: meshed solid numbers}, only for materials that get at least one solid and
    where no solid is claimed by two materials (then FreeCAD's own search reports the conflict)."""
    if analysis is None:
        return {}
    materials = [m for m in analysis.Group if m.isDerivedFrom("App::MaterialObjectPython")]
    claimed, unreferenced = {}, []
    for material in materials:
        references = getattr(material, "References", None) or []
        if not references:
            unreferenced.append(material)
            continue
        claimed[material.Name] = sorted({n for ref in references
                                         for n in _referenced_solids(ref, part_obj, inventory)})
    taken = [n for solids in claimed.values() for n in solids]
    if len(taken) != len(set(taken)):
        return {}
    if len(unreferenced) == 1:
        claimed[unreferenced[0].Name] = [n for n in range(1, len(inventory.solids) + 1) if n not in taken]
    return {name: solids for name, solids in claimed.items() if solids}


def _referenced_solids(reference, part_obj, inventory):
    referenced, elements = reference
    numbers = []
    for element in elements:
        match = _ELEMENT.match(element)
        if not match or match.group(1) != "Solid":
            continue
        if referenced == part_obj:
            numbers += inventory.meshed_numbers("Solid", int(match.group(2)))
            continue
        solid = referenced.Shape.Solids[int(match.group(2)) - 1]
        numbers += [n for n, meshed in enumerate(inventory.solids, start=1)
                    if meshed.BoundBox.intersect(solid.BoundBox)
                    and meshed.common(solid).Volume >= _INSIDE_FRACTION * meshed.Volume]
    return numbers


def _source_solids(inventory, meshed_solids):
    return sorted({k for n in meshed_solids for k in inventory.source_names("Solid", n)})
