"""From the native output to the finite-element mesh: snapped nodes, tet4 or curved tet10, in
SMESH node order, with the boundary faces and the nodes of each CAD face.
"""
from dataclasses import dataclass

import numpy as np

from ..core.errors import MeshingError
from ..core.quality import quality_report, signed_volumes
from ..core.second_order import tet10_jacobians, tet_edges
from .snapping import locate_boundary_vertices, project_onto_edge, project_onto_face, snapped_vertices

# SMESH wants (n2-n1)x(n3-n1).(n4-n1) < 0; the native mesher writes positive tets.
_TO_SMESH_CORNERS = [0, 2, 1, 3]
_TRIANGLE_EDGES = ((0, 1), (1, 2), (2, 0))  # tria6 mid-node order of SMESH


@dataclass
class VolumeMesh:
    nodes: np.ndarray  # (n, 3)
    volumes: np.ndarray  # (t, 4) or (t, 10), 0-based node indices, SMESH order
    faces: np.ndarray  # (f, 3) or (f, 6), boundary faces
    face_patches: np.ndarray  # (f,) B-rep face number of each boundary face
    solid_number: int
    quality: object  # QualityReport of the straight-sided tets after snapping
    native_stats: dict

    @property
    def order(self):
        return "2nd" if self.volumes.shape[1] == 10 else "1st"

    def nodes_of_patch(self, patch):
        return np.unique(self.faces[self.face_patches == patch])


def build_volume_mesh(native_mesh, inventory, element_order, native_stats):
    location = locate_boundary_vertices(native_mesh)
    points = snapped_vertices(native_mesh, location, inventory)
    tets = native_mesh.tetrahedra
    volumes = signed_volumes(points, tets)
    if np.any(volumes <= 0.0):
        raise MeshingError(
            f"{int((volumes <= 0).sum())} tetrahedra turned inside out when their boundary nodes "
            f"were snapped onto {_faces_touching(native_mesh, tets[volumes <= 0])}; "
            f"choose a smaller max_size there"
        )
    quality = quality_report(points, tets)
    corners = tets[:, _TO_SMESH_CORNERS]
    faces = native_mesh.triangles
    if element_order == "1st":
        return VolumeMesh(points, corners, faces, native_mesh.triangle_refs, 1, quality, native_stats)

    edges, edge_of_tet = tet_edges(corners)
    mid_nodes = _curved_mid_nodes(points, edges, native_mesh, inventory)
    nodes = np.vstack([points, mid_nodes])
    tet10 = np.hstack([corners, len(points) + edge_of_tet])
    _check_jacobians(nodes, tet10, native_mesh)
    edge_index = {tuple(e): i for i, e in enumerate(edges.tolist())}
    face_mids = np.array([[edge_index[tuple(sorted((int(f[i]), int(f[j]))))] for i, j in _TRIANGLE_EDGES]
                          for f in faces], dtype=np.int64).reshape(-1, 3)
    faces6 = np.hstack([faces, len(points) + face_mids])
    return VolumeMesh(nodes, tet10, faces6, native_mesh.triangle_refs, 1, quality, native_stats)


def _curved_mid_nodes(points, edges, native_mesh, inventory):
    """Edge midpoints; those of crease and boundary edges projected onto their CAD edge or face."""
    mids = 0.5 * (points[edges[:, 0]] + points[edges[:, 1]])
    index = {tuple(e): i for i, e in enumerate(edges.tolist())}
    projected = set()
    for (a, b), crease in zip(native_mesh.edges.tolist(), native_mesh.edge_refs.tolist()):
        i = index.get((min(a, b), max(a, b)))
        if i is not None:
            mids[i] = project_onto_edge(inventory.edge(crease), mids[i])
            projected.add(i)
    for triangle, patch in zip(native_mesh.triangles.tolist(), native_mesh.triangle_refs.tolist()):
        for u, v in _TRIANGLE_EDGES:
            i = index[(min(triangle[u], triangle[v]), max(triangle[u], triangle[v]))]
            if i not in projected:
                mids[i] = project_onto_face(inventory.face(patch), mids[i])
                projected.add(i)  # once, although two triangles share the edge
    return mids


def _check_jacobians(nodes, tet10, native_mesh):
    determinants = tet10_jacobians(nodes[tet10])
    inverted = determinants.min(axis=1) <= 0.0
    if np.any(inverted):
        raise MeshingError(
            f"{int(inverted.sum())} second-order elements have a non-positive Jacobian after their "
            f"mid-nodes were curved onto {_faces_touching(native_mesh, tet10[inverted, :4])}; "
            f"choose a smaller max_size near those faces, or element_order='1st'"
        )


def _faces_touching(native_mesh, tets):
    vertices = set(np.unique(tets).tolist())
    patches = sorted({int(ref) for tri, ref in zip(native_mesh.triangles.tolist(), native_mesh.triangle_refs)
                      if vertices.intersection(tri)})
    return ", ".join(f"Face{p}" for p in patches) or "the boundary"
