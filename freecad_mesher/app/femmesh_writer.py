"""VolumeMesh -> Fem.FemMesh: nodes, volumes, boundary faces and the groups FEM users rely on.

Element ids: volumes 1..t, then boundary faces (volumes, faces and edges share one id space).
Groups: per CAD face a node group and a face group named "Face<n>"; per solid a volume group,
named "<MaterialName>_Solid<n>" when the caller knows the material (CalculiX writing then uses
it instead of searching the elements of the solid geometrically).
"""
import Fem


def build_femmesh(volume_mesh, volume_group_name=None):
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
    for patch in sorted(face_ids):
        name = f"Face{patch}"
        femmesh.addGroupElements(femmesh.addGroup(name, "Face"), face_ids[patch])
        nodes = (volume_mesh.nodes_of_patch(patch) + 1).tolist()
        femmesh.addGroupElements(femmesh.addGroup(name, "Node"), nodes)
    solid = f"Solid{volume_mesh.solid_number}"
    group = femmesh.addGroup(f"{volume_group_name}_{solid}" if volume_group_name else solid, "Volume")
    femmesh.addGroupElements(group, list(range(1, len(volume_mesh.volumes) + 1)))
    return femmesh
