#pragma once
// Locking (paper 2.7): a vertex whose incident mesh cells are all excellent (every dihedral angle
// within [min, max], default [45, 95]) is not optimised. Vertices of cells created by refinement
// or by a relocation are unlocked again by RestrictedDelaunay (VertexInfo::locked).
#include "geometry_types.h"

namespace fcm {

struct ExcellentInterval {
  double min_dihedral = 45;
  double max_dihedral = 95;
};

class Locking {
 public:
  Locking(const RegularTriangulation& tr, ExcellentInterval interval) : tr_(tr), interval_(interval) {}
  bool excellent(CellHandle c) const;
  // Locks v if all its incident mesh cells are excellent; returns whether v is locked.
  bool update(VertexHandle v) const;

 private:
  const RegularTriangulation& tr_;
  ExcellentInterval interval_;
};

}  // namespace fcm
