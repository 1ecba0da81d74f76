"""Quality of the tetrahedra of any Fem.FemMesh (ours, Gmsh's, Netgen's), on their corner nodes,
so meshes from different meshers are measured the same way (core.quality)."""
import numpy as np

from ..core.quality import quality_report


def femmesh_tets(femmesh):
    """(points, corner rows of each tet into points, FemMesh element ids); None without tets."""
    element_ids, element_nodes = [], []
    for volume in femmesh.Volumes:
        nodes = femmesh.getElementNodes(volume)
        if len(nodes) in (4, 10):
            element_ids.append(volume)
            element_nodes.append(nodes)
    if not element_ids:
        return None
    coordinates = femmesh.Nodes
    position = {node_id: row for row, node_id in enumerate(coordinates)}
    points = np.array([tuple(vector) for vector in coordinates.values()], dtype=float)
    tets = np.array([[position[n] for n in nodes[:4]] for nodes in element_nodes], dtype=np.int64)
    return points, tets, np.array(element_ids, dtype=np.int64)


def femmesh_quality(femmesh):
    tets = femmesh_tets(femmesh)
    return None if tets is None else quality_report(tets[0], tets[1])
