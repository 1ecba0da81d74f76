#pragma once
// README output: inside cells as positively oriented tetrahedra, the facets between inside and
// outside cells as outward boundary triangles with their patch, the protected crease edges, corners.
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"
#include "protecting_balls.h"
#include "restricted_delaunay.h"

namespace fcm {

MeditMesh extract_volume_mesh(const RestrictedDelaunay& rd, const CreaseProtection& protection, Statistics& statistics);

}  // namespace fcm
