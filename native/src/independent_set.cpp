#include "independent_set.h"

namespace fcm {

bool IndependentSet::try_add(const Point& p) {
  conflicts_.clear();
  rd_.cells_in_conflict(p, conflicts_);
  if (conflicts_.empty()) return false;
  region_ = conflicts_;
  for (CellHandle c : conflicts_)
    for (int i = 0; i < 4; ++i) region_.push_back(c->neighbor(i));
  for (CellHandle c : region_)
    if (covers(c)) return false;
  for (CellHandle c : region_) covered_.insert(c->info().id);
  return true;
}

void MultipleChoice::reset(std::vector<BadCell> pool) {
  pool_ = std::move(pool);
  container_.clear();
}

}  // namespace fcm
