#pragma once
// README output: inside cells as positively oriented tetrahedra with their subdomain, the facets
// between cells of different subdomains (boundary: outward; interface: once, out of the lower
// subdomain) with their patch, the protected crease edges, corners. Which cells are inside, and
// the triangles' patches, come from boundary_conformity.h (sliver_bound: no cell under it joins).
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"
#include "protecting_balls.h"
#include "restricted_delaunay.h"

namespace fcm {

MeditMesh extract_volume_mesh(const RestrictedDelaunay& rd, const CreaseProtection& protection, double sliver_bound,
                              Statistics& statistics);

}  // namespace fcm
