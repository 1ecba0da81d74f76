#pragma once
// Moving one vertex of the restricted Delaunay triangulation (paper 2.5 "Restriction and
// Projection" and 2.6 "reprojection and validation"): the target is projected onto the vertex's
// own patch, the vertex is removed and reinserted there, and the move is undone unless the
// restricted triangulation around it stays conforming:
//   - every restricted facet of the changed cells has one surface hit and its three vertices on
//     its patch (tags never change, no topology violation);
//   - a patch vertex keeps a disk of restricted facets, an interior vertex gets none;
//   - no changed cell is a boundary cap (criteria.h), no point enters a protecting ball;
//   - the quality rule of the caller holds (NODT: no new sliver; perturbation: fewer slivers).
// Corners and crease vertices (the protecting balls) never move: the protection invariants of
// protecting_balls.cpp would have to be re-established.
#include <vector>

#include "criteria.h"
#include "geometry_types.h"
#include "restricted_delaunay.h"

namespace fcm {

enum class MoveRule {
  no_new_sliver,  // NODT: reject if the worst changed cell is a new sliver (below the bound and worse)
  fewer_slivers,  // perturbation: fewer slivers among the changed cells, or as many and a better worst
};

struct RegionQuality {
  int slivers = 0;
  int bad = 0;  // cells and restricted facets failing a refinement criterion (above the min-size guard)
  double min_dihedral = 180;
};

class VertexRelocation {
 public:
  // A move never adds elements that fail `criteria`: the optimisation creates no refinement work,
  // so Algorithm 1's alternation terminates.
  VertexRelocation(RestrictedDelaunay& rd, const Criteria& criteria, double sliver_bound)
      : rd_(rd), criteria_(criteria), sliver_bound_(sliver_bound) {}

  static bool movable(VertexHandle v);
  // Target projected onto v's feature (its patch); interior vertices are not projected.
  Point project(VertexHandle v, const Point& target) const;
  // Moves v to `target` (already projected). Returns the vertex handle afterwards (new on success,
  // the reinserted original otherwise) and whether the move was kept.
  std::pair<VertexHandle, bool> move(VertexHandle v, const Point& target, MoveRule rule);

  long accepted() const { return accepted_; }
  long rejected() const { return rejected_; }
  double sliver_bound() const { return sliver_bound_; }
  void set_sliver_bound(double degrees) { sliver_bound_ = degrees; }
  // fewer_slivers also rejects a move whose worst changed cell ends under both its worst before
  // and this floor (0: no floor, slivers may be traded freely).
  void set_quality_floor(double degrees) { quality_floor_ = degrees; }

 private:
  void add_old_cell(CellHandle c, RegionQuality& q);
  bool conforming(VertexHandle v, VertexDimension dimension, RegionQuality& after);
  bool acceptable(VertexHandle v, VertexDimension dimension, MoveRule rule, const RegionQuality& before);

  int count_bad(CellHandle c) const;
  void remember_locks(VertexHandle v);
  void restore_locks();

  RestrictedDelaunay& rd_;
  Criteria criteria_;
  double sliver_bound_;
  double quality_floor_ = 0;
  std::vector<CellHandle> star_, conflicts_, old_conflicts_, fresh_, created_;
  std::vector<RestrictedDelaunay::CellRecord> destroyed_;
  std::vector<std::pair<CellHandle, std::uint64_t>> changed_;
  std::vector<std::pair<VertexHandle, bool>> locks_;  // of the star's vertices before a move
  long accepted_ = 0, rejected_ = 0;
};

}  // namespace fcm
