#include "locking.h"

#include <vector>

#include "tet_quality.h"

namespace fcm {

bool Locking::excellent(CellHandle c) const {
  auto [lo, hi] = dihedral_range(c);
  return lo >= interval_.min_dihedral && hi <= interval_.max_dihedral;
}

bool Locking::update(VertexHandle v) const {
  if (v->info().locked) return true;
  thread_local std::vector<CellHandle> cells;
  cells.clear();
  tr_.incident_cells(v, std::back_inserter(cells));
  for (CellHandle c : cells)
    if (!tr_.is_infinite(c) && is_mesh_cell(c) && !excellent(c)) return false;
  v->info().locked = true;
  return true;
}

}  // namespace fcm
