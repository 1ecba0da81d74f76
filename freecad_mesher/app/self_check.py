"""Checks every mesh passes before it reaches the document: a mesh that fails one is an error
with the reason, never a silently wrong CalculiX input."""
import numpy as np

from ..core.errors import MeshingError
from ..core.quality import signed_volumes
from ..core.second_order import tet10_volumes
from .volume_mesh import TO_NATIVE_TET10

# A straight-sided (1st order) mesh cuts the chords of curved faces; curved tet10 follow them.
_VOLUME_TOLERANCE = {"1st": 0.05, "2nd": 0.005}


def check_volume_mesh(volume_mesh, cad_volume, diagonal):
    """No orphan or duplicate nodes, and the mesh volume matches the CAD volume."""
    nodes, volumes = volume_mesh.nodes, volume_mesh.volumes
    used = np.zeros(len(nodes), dtype=bool)
    used[volumes.ravel()] = True
    if not used.all():
        raise MeshingError(f"internal error: {int((~used).sum())} mesh nodes belong to no element")
    rounded = np.round(nodes / (diagonal * 1e-9))
    if len(np.unique(rounded, axis=0)) != len(nodes):
        raise MeshingError("internal error: the mesh has duplicate nodes")
    if volume_mesh.order == "2nd":
        mesh_volume = tet10_volumes(nodes[volumes[:, TO_NATIVE_TET10]]).sum()
    else:
        mesh_volume = -signed_volumes(nodes, volumes).sum()  # SMESH order is negative
    error = abs(mesh_volume - cad_volume) / cad_volume
    if error > _VOLUME_TOLERANCE[volume_mesh.order]:
        raise MeshingError(
            f"the mesh volume {mesh_volume:g} differs from the solid's {cad_volume:g} by "
            f"{100 * error:.2f} %: part of the solid was not meshed or the surface was misread; "
            f"try a smaller max_size"
        )
    return mesh_volume


def check_constraint_nodes(femmesh, shape, volume_mesh):
    """FreeCAD's own getNodesByFace, the search constraints use, must find every node of each face."""
    for patch in np.unique(volume_mesh.face_patches):
        expected = set((volume_mesh.nodes_of_patch(patch) + 1).tolist())
        found = set(femmesh.getNodesByFace(shape.Faces[patch - 1]))
        missed = expected - found
        if missed:
            raise MeshingError(
                f"{len(missed)} of the {len(expected)} mesh nodes on Face{patch} are farther from the "
                f"face than its tolerance, so constraints on Face{patch} would miss them"
            )


def small_feature_hint(edges, min_size):
    """A sentence naming the edges shorter than min_size (features the mesher cannot resolve,
    the usual cause of a failed check), or "" when there are none."""
    short = [(number, edge.Length) for number, edge in enumerate(edges, start=1)
             if not edge.Degenerated and edge.Length < min_size]
    if not short:
        return ""
    listed = ", ".join(f"Edge{n} ({length:.3g} mm)" for n, length in short[:5])
    return (f". The part has {len(short)} edge(s) shorter than min_size = {min_size:g} mm: {listed};"
            f" remove such slivers (Part > Defeaturing) or lower min_size")
