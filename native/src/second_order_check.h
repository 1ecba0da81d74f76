#pragma once
// What FreeCAD will do to the output: curve the boundary mid-nodes of tet10 elements onto the
// surface (here the PSC, the CAD's tessellation) and require positive Jacobians. Counts the
// elements that would invert and the boundary caps (two facets curving onto one curved region).
#include "aabb_domain.h"
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"

namespace fcm {

void add_second_order_statistics(const MeditMesh& mesh, const AabbDomain& domain, Statistics& statistics);

}  // namespace fcm
