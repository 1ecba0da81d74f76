#pragma once
// Protection of corners and creases by weighted points (balls), so that the regular triangulation
// keeps every crease segment between consecutive balls as an edge (the DelPSC approach that the
// paper lists as future work, and that CGAL Mesh_3 uses for features).
#include <optional>
#include <utility>
#include <vector>

#include "aabb_domain.h"
#include "criteria.h"
#include "geometry_types.h"
#include "psc.h"

namespace fcm {

struct ProtectingBall {
  Point center;
  double radius = 0;
  VertexDimension dimension = VertexDimension::crease;  // corner or crease
  int feature = 0;                 // corner: PSC vertex index; crease: crease id
  VertexHandle vertex;             // its vertex in the triangulation, once inserted
};

class CreaseProtection {
 public:
  // Segments are at most sizes.crease(id) long, sizes.corner(v) next to a corner v, and the
  // background field's size at their ends and midpoint.
  CreaseProtection(const Psc& psc, const AabbDomain& domain, const SizeField& sizes, const MinSizeGuard& min_size,
                   double max_chord_error);

  const std::vector<ProtectingBall>& balls() const { return balls_; }
  void set_vertex(int ball, VertexHandle v) { balls_[ball].vertex = v; }

  // Consecutive balls of each crease chain (a closed chain ends with its first ball).
  struct Chain {
    int crease_id;
    std::vector<int> balls;
    std::vector<double> arc;  // arc length of each ball along the chain
  };
  const std::vector<Chain>& chains() const { return chains_; }

  // Halves the spacing on the crease segments next to `ball`. Returns the balls whose center or
  // radius changed or that are new, which must be (re)inserted; empty if the min_size guard forbids.
  std::vector<int> refine_around(int ball);
  // Splits one segment (between chains()[chain].balls[k] and [k+1]); same return convention.
  std::vector<int> split_segment(int chain, int k);
  // The segment (chain, k) joining balls a and b, if they are consecutive on a chain.
  std::optional<std::pair<int, int>> segment_between(int a, int b) const;

  // Pairs of consecutive balls that still do not overlap or non-adjacent balls that still
  // intersect after the guard stopped the splitting.
  int unresolved_conflicts() const { return unresolved_conflicts_; }

 private:
  std::vector<int> own_creases(int ball) const;  // the creases it lies on, sorted
  double own_size(int ball) const;
  // `radius`, or less where the room rule (see protecting_balls.cpp) asks for less.
  double roomy_radius(int ball, double radius) const;
  int add_crease_ball(int chain, double arc);
  bool can_split(int chain, int k) const;
  void insert_split(int chain, int k);
  // Radii from spacing and clearance, then the splits they call for, until stable.
  void settle();
  void compute_radii();
  void grow_to_overlap();
  bool fits(int ball, double radius) const;  // no conflict with non-adjacent balls or foreign features
  // Segments (chain, k) to split: too long, too far from the polyline, or whose balls no longer overlap.
  std::vector<std::pair<int, int>> splits_needed();
  std::vector<int> apply_splits(std::vector<std::pair<int, int>> splits);
  double chord_error(int chain, int k) const;
  double segment_size(int chain, int k) const;  // the longest segment k of `chain` may be
  bool adjacent(int a, int b) const;

  const Psc& psc_;
  const AabbDomain& domain_;
  const SizeField& sizes_;
  MinSizeGuard min_size_;
  double max_chord_error_;
  std::vector<ProtectingBall> balls_;
  std::vector<Chain> chains_;
  std::vector<int> corner_ball_of_vertex_;           // PSC vertex -> ball, -1 if not a corner
  std::vector<std::vector<int>> corner_creases_;     // PSC vertex -> crease ids ending there, sorted
  std::vector<std::vector<int>> neighbours_;         // consecutive balls of each ball
  int unresolved_conflicts_ = 0;
};

}  // namespace fcm
