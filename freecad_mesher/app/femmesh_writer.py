"""VolumeMesh -> Fem.FemMesh: nodes, volumes, boundary and interface faces, and the groups FEM
users rely on.

Element ids: volumes 1..t, then faces (volumes, faces and edges share one id space). Groups:
- per CAD face a node group and a face group named "Face<n>" (interface faces included);
- per solid that no material of the analysis is assigned to, a volume group "Solid<k>";
- per material a volume group "<MaterialObject.Name>_Solid<k>[_Solid<j>...]" holding every solid
  the material is assigned to. FreeCAD's CalculiX writer (femmesh/meshtools.py,
  get_femmesh_groupdata_sets_by_name) takes, for each material, the first "Volume" group whose
  name starts with "<MaterialObject.Name>_", and uses the groups only if they hold every volume
  of the mesh between them; then it skips its slow geometric search of each solid's elements.
- the named groups of FreeCAD's MeshGroup objects (app/mesh_regions.py).
"""
from dataclasses import dataclass, field

import Fem


@dataclass
class GroupPlan:
    faces: dict = field(default_factory=dict)  # name -> patch numbers: face group + node group
    volumes: dict = field(default_factory=dict)  # name -> solid numbers: volume group
    nodes: dict = field(default_factory=dict)  # name -> 0-based node indices: node group only


def build_femmesh(volume_mesh, groups):
    femmesh = Fem.FemMesh()
    for node_id, (x, y, z) in enumerate(volume_mesh.nodes.tolist(), start=1):
        femmesh.addNode(x, y, z, node_id)
    element_id = 0
    # FreeCAD 0.20 accepts Python lists only (not tuples, not numpy arrays) in these calls.
    for volume in (volume_mesh.volumes + 1).tolist():
        element_id += 1
        femmesh.addVolume(volume, element_id)
    face_ids = {}
    for face, patch in zip((volume_mesh.faces + 1).tolist(), volume_mesh.face_patches.tolist()):
        element_id += 1
        femmesh.addFace(face, element_id)
        face_ids.setdefault(int(patch), []).append(element_id)
    for name, patches in groups.faces.items():
        elements = sorted(e for patch in patches for e in face_ids.get(patch, ()))
        if not elements:
            continue
        femmesh.addGroupElements(femmesh.addGroup(name, "Face"), elements)
        _add_node_group(femmesh, name, volume_mesh.nodes_of_patches(patches))
    for name, solids in groups.volumes.items():
        volumes = volume_mesh.volumes_of_solids(solids)
        if len(volumes):
            femmesh.addGroupElements(femmesh.addGroup(name, "Volume"), (volumes + 1).tolist())
    for name, nodes in groups.nodes.items():
        _add_node_group(femmesh, name, nodes)
    return femmesh


def _add_node_group(femmesh, name, nodes):
    femmesh.addGroupElements(femmesh.addGroup(name, "Node"), (nodes + 1).tolist())
