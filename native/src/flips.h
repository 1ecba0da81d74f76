#pragma once
// Topological improvement of the output mesh: 3-2 flips (beyond the paper, which keeps the
// Delaunay connectivity). An interior edge with three tetrahedra around it is replaced by the
// triangle of its ring and two tetrahedra when that raises the worst quality of the three. This is
// how Gmsh and TetGen lift the tetrahedra that vertex moves cannot: on the 8000 x 1000 x 1000
// beam at max_size 900 it removes 20 of 367 tetrahedra (796 -> 776 tet10 nodes) and narrows the
// dihedral angles from [20.5, 149.3] to [22.5, 137.0] degrees; 2-4 % fewer on the bench parts.
#include <functional>

#include "fcm/medit_mesh.h"

namespace fcm {

// Flips in place and returns how many. Boundary and interface triangles (mesh.triangles), crease
// edges and subdomains stay as they are; a flip is taken only if the smallest sine of the
// dihedral angles of its tetrahedra grows (so neither the smallest nor the largest angle of the
// mesh gets worse) and no new tetrahedron has two boundary triangles one of which is on a curved
// patch (a cap, which tet10 curving cannot follow; criteria.h).
long improve_by_flips(MeditMesh& mesh, const std::function<bool(int patch)>& patch_is_curved);

}  // namespace fcm
