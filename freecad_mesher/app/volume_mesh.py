"""From the native output to the finite-element mesh: snapped nodes, tet4 or curved tet10, in
SMESH node order, with the boundary faces and the nodes of each CAD face.
"""
from dataclasses import dataclass, replace

import numpy as np

from ..core.boundary_caps import cap_count, caps_removed, flat_caps_removed, poor_caps_removed
from ..core.edge_removal import remove_inverting_edges
from ..core.errors import InvertedElementsError
from ..core.local_refinement import spots_at_elements
from ..core.quality import dihedral_angles, quality_report, signed_volumes
from ..core.second_order import TET10_EDGES, tet10_jacobians, tet_edges
from .cad_supports import CadSupports, edge_key
from .snap_repair import repaired_interior
from .snapping import locate_boundary_vertices, snapped_vertices
from .tet10_sliding import slide_corners, slide_mid_nodes

# SMESH wants (n2-n1)x(n3-n1).(n4-n1) < 0; the native mesher writes positive tets. Swapping
# corners 2 and 3 flips the sign; the mid-nodes follow (mid(1,2) <-> mid(3,1), mid(2,4) <-> mid(3,4)).
_TO_SMESH_TET4 = [0, 2, 1, 3]
_TO_SMESH_TET10 = [0, 2, 1, 3, 6, 5, 4, 7, 9, 8]
TO_NATIVE_TET10 = _TO_SMESH_TET10  # the permutation is its own inverse
_TRIANGLE_EDGES = ((0, 1), (1, 2), (2, 0))  # tria6 mid-node order of SMESH


@dataclass
class VolumeMesh:
    nodes: np.ndarray  # (n, 3)
    volumes: np.ndarray  # (t, 4) or (t, 10), 0-based node indices, SMESH order
    faces: np.ndarray  # (f, 3) or (f, 6), boundary and interface faces
    face_patches: np.ndarray  # (f,) B-rep face number of each face
    volume_solids: np.ndarray  # (t,) solid number (1-based) of each volume
    quality: object  # QualityReport of the straight-sided tets after snapping
    native_stats: dict
    inventory: object = None  # the BrepInventory meshed (names, solids, the user's shape)

    @property
    def order(self):
        return "2nd" if self.volumes.shape[1] == 10 else "1st"

    def nodes_of_patches(self, patches):
        return np.unique(self.faces[np.isin(self.face_patches, list(patches))])

    def volumes_of_solids(self, solids):
        """0-based indices of the volumes in the given solids."""
        return np.flatnonzero(np.isin(self.volume_solids, list(solids)))


def build_volume_mesh(native_mesh, inventory, element_order, native_stats, checkpoint=lambda: None):
    """checkpoint() is called between the stages, to stop a cancelled or overdue run."""
    crease_edges = {edge_key(a, b) for a, b in native_mesh.edges.tolist()}
    curved_patches = {n for n in set(native_mesh.triangle_refs.tolist())
                      if inventory.surface(n).__class__.__name__ != "Plane"}
    native_caps = cap_count(native_mesh.tetrahedra, native_mesh.triangles, native_mesh.triangle_refs, curved_patches)
    native_mesh = _without_caps(native_mesh, native_stats, "flat_caps_removed", flat_caps_removed,
                                native_mesh.vertices, crease_edges)
    location = locate_boundary_vertices(native_mesh)
    points = snapped_vertices(native_mesh, location, inventory)
    checkpoint()
    smallest_native_angle = float(dihedral_angles(np.asarray(native_mesh.vertices, dtype=float),
                                                  native_mesh.tetrahedra).min())
    native_mesh = _without_caps(native_mesh, native_stats, "poor_caps_removed", poor_caps_removed,
                                points, crease_edges, smallest_native_angle)
    tets = native_mesh.tetrahedra
    volumes = signed_volumes(points, tets)
    if np.any(volumes <= 0.0):
        raise InvertedElementsError(
            f"{int((volumes <= 0).sum())} tetrahedra turned inside out when their boundary nodes "
            f"were snapped onto {_faces_touching(native_mesh, tets[volumes <= 0])}; "
            f"choose a smaller max_size there", *spots_at_elements(points[tets[volumes <= 0]]))
    interior = (location.corner == 0) & (location.crease == 0) & (location.patch == 0)
    points, repaired, angles = repaired_interior(points, tets, interior, smallest_native_angle)
    native_stats["snap_repair_vertices"] = repaired
    checkpoint()
    if element_order == "1st":
        volume_mesh = VolumeMesh(points, tets[:, _TO_SMESH_TET4], native_mesh.triangles, native_mesh.triangle_refs,
                                 native_mesh.tetrahedron_refs, quality_report(points, tets, angles), native_stats)
    else:
        volume_mesh = _second_order_mesh(points, angles, native_mesh, location, inventory, crease_edges, native_stats,
                                         checkpoint)
    if "boundary_caps" in native_stats:  # the caps left: the mesher's count, as the swaps changed it
        left = cap_count(volume_mesh.volumes[:, :4], volume_mesh.faces[:, :3], volume_mesh.face_patches, curved_patches)
        native_stats["boundary_caps_left"] = max(0, int(native_stats["boundary_caps"]) - native_caps + left)
    return volume_mesh


def _second_order_mesh(points, angles, native_mesh, location, inventory, crease_edges, native_stats, checkpoint):
    """The curved tet10 mesh: first without the caps that would invert once curved (their two
    boundary triangles swap diagonals, core/boundary_caps.py), then _valid_tet10."""
    supports = CadSupports(native_mesh, location, inventory)
    curved_of_edge = _curved_mid_nodes(points, supports, {})
    checkpoint()
    without_caps = _without_caps(native_mesh, native_stats, "curved_caps_removed", caps_removed, points,
                                 crease_edges, _inverts_when_curved(curved_of_edge))
    if without_caps is not native_mesh:
        native_mesh, angles = without_caps, None
        supports = CadSupports(native_mesh, location, inventory)
        curved_of_edge = _curved_mid_nodes(points, supports, curved_of_edge)
        checkpoint()
    points, tets, solids, tet10, mid_nodes, edge_index, removals, corners_slid, mids_slid = _valid_tet10(
        points, native_mesh.tetrahedra, native_mesh.tetrahedron_refs, supports, curved_of_edge, native_mesh, checkpoint)
    native_stats["tet10_edge_removals"] = removals
    native_stats["tet10_corners_slid"] = corners_slid
    native_stats["tet10_mid_nodes_slid"] = mids_slid
    quality = quality_report(points, tets, None if removals or corners_slid else angles)
    nodes = np.vstack([points, mid_nodes])
    faces = native_mesh.triangles
    face_mids = np.array([[edge_index[edge_key(int(f[i]), int(f[j]))] for i, j in _TRIANGLE_EDGES]
                          for f in faces], dtype=np.int64).reshape(-1, 3)
    faces6 = np.hstack([faces, len(points) + face_mids])
    return VolumeMesh(nodes, tet10[:, _TO_SMESH_TET10], faces6, native_mesh.triangle_refs, solids, quality,
                      native_stats)


def _curved_mid_nodes(points, supports, known):
    """{(a, b) with a < b: mid-node on the CAD} for the CAD edges of `supports`, from `known` where
    it has them."""
    return {key: known[key] if key in known else supports.mid_node(key, points[key[0]], points[key[1]])
            for key in supports.of_edge}


def _without_caps(native_mesh, native_stats, stat, removal, points, *criteria):
    """native_mesh without the boundary caps `removal` (core/boundary_caps.py) finds at `points`."""
    tets, tet_refs, triangles, triangle_refs, removed = removal(
        np.asarray(points, dtype=float), native_mesh.tetrahedra, native_mesh.tetrahedron_refs,
        native_mesh.triangles, native_mesh.triangle_refs, *criteria)
    native_stats[stat] = removed
    if not removed:
        return native_mesh
    return replace(native_mesh, tetrahedra=tets, tetrahedron_refs=tet_refs, triangles=triangles,
                   triangle_refs=triangle_refs)


_REMOVAL_ROUNDS = 3


def _mid_node(curved_of_edge, points, a, b):
    """The mid-node of edge ab: on the CAD if it is a CAD edge, else its chord's midpoint."""
    key = edge_key(a, b)
    return curved_of_edge[key] if key in curved_of_edge else 0.5 * (points[a] + points[b])


def _inverts_when_curved(curved_of_edge):
    """is_candidate for caps_removed: the tets whose tet10, CAD mid-nodes curved and the others
    on their chords, has a non-positive Jacobian."""
    def inverts(points, tets):
        nodes = np.empty((len(tets), 10, 3))
        nodes[:, :4] = points[tets]
        for k, (i, j) in enumerate(TET10_EDGES):
            for row, (a, b) in enumerate(tets[:, [i, j]].tolist()):
                nodes[row, 4 + k] = _mid_node(curved_of_edge, points, a, b)
        return tet10_jacobians(nodes).min(axis=1) <= 0.0
    return inverts


def _valid_tet10(points, tets, solids, supports, curved_of_edge, native_mesh, checkpoint):
    """Mid-nodes for the tets such that no tet10 inverts: CAD mid-nodes curved, free ones
    untangled, where that is not enough the interior edges under the inverted elements removed,
    then corners and at last CAD mid-nodes slid along the CAD (tet10_sliding.py), each slide
    followed by removal again. Returns (points, tets, solids, the tet10 in native order with
    mid-nodes numbered after the points, mid-nodes, {edge: mid-node index}, edges removed,
    corners slid, mid-nodes slid); raises InvertedElementsError for elements that stay inverted."""
    curved_of_edge = dict(curved_of_edge)

    def mid_of_edge(a, b):
        return _mid_node(curved_of_edge, points, a, b)

    def is_fixed_edge(a, b):
        return edge_key(a, b) in curved_of_edge

    slides = {"corners": slide_corners, "mid-nodes": slide_mid_nodes}
    slid = {}
    removals, removal_rounds = 0, 0
    while True:
        checkpoint()
        edges, edge_of_tet = tet_edges(tets)
        edge_index = {edge: i for i, edge in enumerate(map(tuple, edges.tolist()))}
        curved = 0.5 * (points[edges[:, 0]] + points[edges[:, 1]])
        on_cad = np.zeros(len(edges), dtype=bool)
        for key, mid in curved_of_edge.items():
            i = edge_index.get(key)
            if i is not None:
                curved[i], on_cad[i] = mid, True
        tet10 = np.hstack([tets, len(points) + edge_of_tet])
        mid_nodes, inverted = _untangle_interior_mid_nodes(points, tet10, curved, on_cad, edge_of_tet)
        if len(inverted) == 0:
            break
        removed = 0
        if removal_rounds < _REMOVAL_ROUNDS:
            tets, solids, removed = remove_inverting_edges(points, tets, solids, inverted, mid_of_edge,
                                                           is_fixed_edge)
            removal_rounds += 1
            removals += removed
        if removed:
            continue
        stage = next((name for name in slides if name not in slid), None)
        if stage is None:
            break
        # Connectivity changes are spent: slide (corners, then CAD mid-nodes) once each, then
        # give removal its rounds again.
        points, slid_mids, slid[stage] = slides[stage](points, tets, edges, edge_of_tet, mid_nodes, on_cad,
                                                       inverted, supports)
        for i in np.flatnonzero(on_cad & np.any(slid_mids != mid_nodes, axis=1)):  # placed by the slide
            curved_of_edge[tuple(edges[i].tolist())] = slid_mids[i]
        removal_rounds = 0
    _report_inverted(inverted, tet10, points, native_mesh)
    return (points, tets, solids, tet10, mid_nodes, edge_index, removals, len(slid.get("corners", [])),
            len(slid.get("mid-nodes", [])))


_UNTANGLE_ROUNDS = 20
_SEARCH_STEPS = (4.0, 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625)


def _untangle_interior_mid_nodes(points, tet10, curved, on_cad, edge_of_tet):
    """Move free mid-nodes so that no element inverts after its CAD mid-nodes were curved.

    A flat element touching a curved face inverts when its boundary mid-nodes move onto the CAD
    and its interior ones stay on their chords. Interior mid-nodes are free (no constraint looks
    for them), so around each inverted element a pattern search moves them, one at a time, to
    the position that most raises the smallest Jacobian of the elements sharing them. The CAD
    mid-nodes never move. Returns the mid-nodes and the elements that stay inverted.
    """
    mids = curved.copy()
    inverted = np.flatnonzero(tet10_jacobians(np.vstack([points, mids])[tet10]).min(axis=1) <= 0.0)
    if len(inverted) == 0:
        return mids, inverted
    elements_of_mid = {}
    for element, row in enumerate(edge_of_tet.tolist()):
        for mid in row:
            elements_of_mid.setdefault(mid, []).append(element)
    directions = np.vstack([np.eye(3), -np.eye(3)])
    corner_count = len(points)

    def worst_jacobian(elements, mid, position):
        local = tet10[elements]
        nodes = np.where(local[..., None] < corner_count, points[np.minimum(local, corner_count - 1)],
                         mids[np.maximum(local - corner_count, 0)])
        nodes[local == corner_count + mid] = position
        return tet10_jacobians(nodes).min()

    deficit = np.inf
    for _ in range(_UNTANGLE_ROUNDS):
        touched = set(inverted.tolist())
        for element in inverted:
            corners = points[tet10[element, :4]]
            scale = 0.25 * np.linalg.norm(corners.max(axis=0) - corners.min(axis=0))
            for mid in edge_of_tet[element]:
                if on_cad[mid]:
                    continue
                elements = elements_of_mid[mid]
                best_position = mids[mid].copy()
                best_value = worst_jacobian(elements, mid, best_position)
                for step in _SEARCH_STEPS:
                    for direction in directions:
                        trial = best_position + step * scale * direction
                        value = worst_jacobian(elements, mid, trial)
                        if value > best_value:
                            best_value, best_position = value, trial
                mids[mid] = best_position
                touched.update(elements)
        touched = np.array(sorted(touched))  # the only elements whose nodes moved
        worst = tet10_jacobians(np.vstack([points, mids])[tet10[touched]]).min(axis=1)
        inverted = touched[worst <= 0.0]
        if len(inverted) == 0 or -worst[worst <= 0.0].sum() > 0.99 * deficit:
            break  # untangled, or stalled: only a change of connectivity can help then
        deficit = -worst[worst <= 0.0].sum()
    return mids, inverted


def _report_inverted(inverted, tet10, points, native_mesh):
    if len(inverted):
        raise InvertedElementsError(
            f"{len(inverted)} second-order elements have a non-positive Jacobian after their "
            f"mid-nodes were curved onto {_faces_touching(native_mesh, tet10[inverted, :4])}; "
            f"choose a smaller max_size near those faces, or element_order='1st'",
            *spots_at_elements(points[tet10[inverted, :4]]))


def _faces_touching(native_mesh, tets):
    vertices = set(np.unique(tets).tolist())
    patches = sorted({int(ref) for tri, ref in zip(native_mesh.triangles.tolist(), native_mesh.triangle_refs)
                      if vertices.intersection(tri)})
    return ", ".join(f"Face{p}" for p in patches) or "the boundary"
