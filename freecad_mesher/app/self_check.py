"""Checks every mesh passes before it reaches the document: a mesh that fails one is an error
with the reason, never a silently wrong CalculiX input."""
import Fem
import numpy as np
import Part

from ..core.errors import MeshingError, NodesOffFaceError
from ..core.quality import signed_volumes
from ..core.second_order import tet10_volumes
from .sure_face_nodes import nodes_surely_found
from .volume_mesh import TO_NATIVE_TET10

# A straight-sided (1st order) mesh cuts the chords of curved faces; curved tet10 follow them.
_VOLUME_TOLERANCE = {"1st": 0.05, "2nd": 0.005}
# Nodes per getNodesByFace call in check_constraint_nodes: about 0.3 s of Python's lock each.
_NODES_PER_SEARCH = 300
# Nodes missed on a face whose distance to it is measured (a distance query each, about 1 ms):
# the error reports their span, and a new run refines at each (core/local_refinement.py).
_OFFSETS_MEASURED = 500


def check_volume_mesh(volume_mesh, inventory):
    """No orphan or duplicate nodes (so none doubled on an interface), and the volume of each
    solid's elements matches the solid's CAD volume. Returns the mesh volume per solid."""
    nodes, volumes = volume_mesh.nodes, volume_mesh.volumes
    used = np.zeros(len(nodes), dtype=bool)
    used[volumes.ravel()] = True
    if not used.all():
        raise MeshingError(f"internal error: {int((~used).sum())} mesh nodes belong to no element")
    rounded = np.round(nodes / (inventory.diagonal * 1e-9))
    if len(np.unique(rounded, axis=0)) != len(nodes):
        raise MeshingError("internal error: the mesh has duplicate nodes")
    if volume_mesh.order == "2nd":
        element_volumes = tet10_volumes(nodes[volumes[:, TO_NATIVE_TET10]])
    else:
        element_volumes = -signed_volumes(nodes, volumes)  # SMESH order is negative
    per_solid = {}
    for number, solid in enumerate(inventory.solids, start=1):
        mesh_volume = float(element_volumes[volume_mesh.volume_solids == number].sum())
        error = abs(mesh_volume - solid.Volume) / solid.Volume
        if error > _VOLUME_TOLERANCE[volume_mesh.order]:
            which = "the solid's" if len(inventory.solids) == 1 else f"Solid{number}'s"
            raise MeshingError(
                f"the mesh volume {mesh_volume:g} differs from {which} {solid.Volume:g} by "
                f"{100 * error:.2f} %: part of the solid was not meshed or the surface was misread; "
                f"try a smaller max_size"
            )
        per_solid[number] = mesh_volume
    return per_solid


def check_constraint_nodes(volume_mesh, progress=None, min_size=None, checkpoint=lambda: None):
    """FreeCAD's own getNodesByFace, the search constraints use, must find every node of each of
    the user's faces (a face split where another solid touches it has the nodes of its parts).

    Asked of FemMeshes holding a face's nodes only, a few hundred at a time: its test is per node
    (inside the face's box, then a BRepExtrema distance under the face's tolerance), so the answer
    is the full mesh's, while each call holds Python's lock for well under a second (0.07-0.4 ms
    a node, more on faces with many edges) and a GUI run's worker thread lets the panel update in
    between. The nodes that geometry alone shows to be found (on the face's vertices and edges,
    and inside a plane's wires) are not asked (sure_face_nodes.py). checkpoint() is called before
    each face, to stop a cancelled or overdue run.

    The error (NodesOffFaceError, with the nodes and their distances as its refinement spots)
    names the first face missing nodes, says how far off they are, and counts the faces after it
    that miss nodes too. Nodes off their face by more than its tolerance lie on geometry the
    surface mesh joined to the face; the error says when that is closer than min_size (the
    mesher's smallest element). A smaller min_size is no sure cure: where a face meets another at
    a tangency the gap shrinks to zero (Idflibs' EPL22 inductor at min_size 0.005 mm: nodes 8e-5
    mm off Face7, where 0.037 left them 0.01 mm off).
    """
    inventory = volume_mesh.inventory
    faces = inventory.source.Faces
    messages, spots, sizes = [], [], []
    for number, face in enumerate(faces, start=1):
        if progress is not None:
            progress("check", number - 1, len(faces), f"nodes FreeCAD finds on Face{number}")
        checkpoint()
        patches = inventory.meshed_numbers("Face", number)
        expected = volume_mesh.nodes_of_patches(patches)
        if not len(expected):
            continue
        surely = nodes_surely_found(face, volume_mesh.nodes[expected])
        found = set((expected[surely] + 1).tolist())
        searched = expected[~surely]
        for start in range(0, len(searched), _NODES_PER_SEARCH):
            chunk = searched[start:start + _NODES_PER_SEARCH]
            probe = Fem.FemMesh()
            for node, (x, y, z) in zip(chunk.tolist(), volume_mesh.nodes[chunk].tolist()):
                probe.addNode(x, y, z, node + 1)
            found.update(probe.getNodesByFace(face))
        missed = [node for node in expected.tolist() if node + 1 not in found]
        if missed:
            measured = missed[:_OFFSETS_MEASURED]
            offsets = [face.distToShape(Part.Vertex(*volume_mesh.nodes[node]))[0] for node in measured]
            spots.append(volume_mesh.nodes[measured])
            sizes += offsets
            nearest = min(offsets)
            cause = (f": the surface mesh joined Face{number} to a feature {nearest:.2g} mm from it, under "
                     f"min_size = {min_size:g} mm, the smallest size the mesher resolves"
                     if min_size is not None and nearest < min_size else "")
            messages.append(
                f"{len(missed)} of the {len(expected)} mesh nodes on Face{number} are farther from the "
                f"face than its tolerance ({face.Tolerance:g} mm), {_span(offsets)} off it, so "
                f"constraints on Face{number} would miss them{cause}")
    if messages:
        more = f" (and {len(messages) - 1} more face(s) missing nodes)" if len(messages) > 1 else ""
        raise NodesOffFaceError(messages[0] + more, np.vstack(spots), np.array(sizes))


def _span(offsets):
    low, high = min(offsets), max(offsets)
    return f"{low:.2g} mm" if f"{low:.2g}" == f"{high:.2g}" else f"{low:.2g} to {high:.2g} mm"


def small_feature_hint(shape, min_size):
    """A sentence naming the edges shorter than min_size and the faces narrower than it
    (features the mesher cannot resolve, the usual cause of a failed check: a marking embossed
    a few micrometres on a component's face makes both), or "" when there are none."""
    short = [(number, edge.Length) for number, edge in enumerate(shape.Edges, start=1)
             if not edge.Degenerated and edge.Length < min_size]
    narrow = [(number, width) for number, width in enumerate(map(_face_width, shape.Faces), start=1)
              if width < min_size]
    found = [f"{len(short)} edge(s) shorter than min_size = {min_size:g} mm: "
             + ", ".join(f"Edge{n} ({length:.3g} mm)" for n, length in short[:5])] if short else []
    found += [f"{len(narrow)} face(s) narrower than it: "
              + ", ".join(f"Face{n} (about {width:.3g} mm wide)" for n, width in narrow[:5])] if narrow else []
    if not found:
        return ""
    return (f". The part has {'; and '.join(found)};"
            f" remove such features (Part > Defeaturing) or lower min_size")


def _face_width(face):
    """2 area / perimeter: the width of a long strip, half the side of a square."""
    perimeter = sum(edge.Length for edge in face.Edges)
    return 2.0 * face.Area / perimeter if perimeter > 0 else 0.0
