#pragma once
// Natural ODT (paper 2.5). Interior vertex: the volume-weighted average of the circumcenters of
// its incident mesh cells (Eq. 5). Boundary vertex (incomplete 1-ring): the same average plus the
// boundary term with lambda = -1/2,
//   x* = [ sum |T| c_T  -  1/2 B ] / sum |T|,   B = 1/6 sum_{(p,q,r) on the boundary} N_pqr (|pq|^2 + |pr|^2),
// N_pqr the area-weighted normal pointing into the domain; then projected onto the vertex's patch.
#include <vector>

#include "locking.h"
#include "vertex_relocation.h"

namespace fcm {

// Optimal position of v for its current connectivity (not projected); false if v has no mesh cell.
bool nodt_position(const RegularTriangulation& tr, VertexHandle v, Point& result);

struct NodtReport {
  long moved = 0, rejected = 0, locked = 0, visited = 0;
};

// One pass over the movable, unlocked vertices in insertion order. A rejected full step is
// retried once at half length.
NodtReport nodt_pass(RestrictedDelaunay& rd, VertexRelocation& relocation, const Locking& locking);

}  // namespace fcm
