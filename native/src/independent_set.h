#pragma once
// Paper 2.4.3, Algorithm 2: a refinement batch is an independent set of conflict regions. The
// conflict region of a Steiner point p is U_c, the cells whose orthosphere p conflicts with (those
// its insertion destroys), plus U_n, the cells sharing a facet with U_c. A point joins the set
// only if its region overlaps no region already in it, so the insertions of one batch do not
// interact and no Steiner point is wasted on an element that another one of the batch destroys.
// Bad cells are offered by multiple choice (after Wu and Kobbelt 2002): the worst of N_mc = 20
// random bad cells not yet covered by the set, instead of a global priority queue.
#include <cstdint>
#include <random>
#include <unordered_set>
#include <vector>

#include "restricted_delaunay.h"

namespace fcm {

class IndependentSet {
 public:
  explicit IndependentSet(const RestrictedDelaunay& rd) : rd_(rd) {}

  void clear() { covered_.clear(); }
  // Adds p with its conflict region if that region overlaps none in the set; false otherwise,
  // and when p conflicts with nothing (it is a vertex already).
  bool try_add(const Point& p);
  // Is c in a conflict region of the set?
  bool covers(CellHandle c) const { return covered_.count(c->info().id) > 0; }

 private:
  const RestrictedDelaunay& rd_;
  std::unordered_set<std::uint64_t> covered_;  // cell ids: CGAL reuses the memory of dead cells
  std::vector<CellHandle> conflicts_, region_;
};

struct BadCell {
  CellHandle cell;
  std::uint64_t id;  // the cell is dead when its id changed
  double priority;   // larger is worse
};

class MultipleChoice {
 public:
  static constexpr std::size_t kChoices = 20;  // N_mc of the paper

  explicit MultipleChoice(std::uint32_t seed) : rng_(seed) {}

  // The bad cells to choose from, in a deterministic order (the draws are seeded).
  void reset(std::vector<BadCell> pool);
  // Fills the container with random cells of the pool, drops those `usable` rejects, and hands
  // out the worst; false when no usable cell is left.
  template <class Usable>
  bool next(const Usable& usable, BadCell& worst) {
    while (true) {
      while (container_.size() < kChoices && !pool_.empty()) {
        std::size_t k = rng_() % pool_.size();
        container_.push_back(pool_[k]);
        pool_[k] = pool_.back();
        pool_.pop_back();
      }
      std::size_t kept = 0;
      for (const BadCell& b : container_)
        if (usable(b)) container_[kept++] = b;
      container_.resize(kept);
      if (!container_.empty()) break;
      if (pool_.empty()) return false;
    }
    std::size_t best = 0;
    for (std::size_t k = 1; k < container_.size(); ++k)
      if (container_[k].priority > container_[best].priority ||
          (container_[k].priority == container_[best].priority && container_[k].id < container_[best].id))
        best = k;
    worst = container_[best];
    container_[best] = container_.back();
    container_.pop_back();
    return true;
  }

 private:
  std::mt19937 rng_;
  std::vector<BadCell> pool_, container_;
};

}  // namespace fcm
