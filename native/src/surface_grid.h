#pragma once
// A uniform grid over the PSC triangles, for the short segment queries of the restricted Delaunay
// triangulation (the dual power edges, about one mesh size long). Each grid cell lists the
// triangles that meet it, so a segment deep inside the domain finds empty cells at once and one
// near the surface gets the few triangles around it, where the AABB tree walks a dozen levels of
// boxes per query. The grid only selects candidates: the intersections themselves are computed as
// the tree computes them, so both give the same hits.
#include <cstdint>
#include <utility>
#include <vector>

#include "geometry_types.h"

namespace fcm {

class SurfaceGrid {
 public:
  // Cells of about `cell_size` over `box` (grown when the grid would be too large, halved where
  // the triangles are so much finer that a cell would list too many of them).
  SurfaceGrid(const std::vector<Triangle>& triangles, const CGAL::Bbox_3& box, double cell_size);

  // Indices of the triangles that may meet `s`, a triangle once per cell it shares with `s` (the
  // caller filters first and removes repeats from the few left); false, leaving `candidates`
  // empty, when the part of `s` inside the grid is too many cells long for the grid to pay off.
  bool candidates(const Segment& s, std::vector<std::uint32_t>& candidates) const;

 private:
  // Sets the grid's frame for `cell_size` and returns the sorted (cell, triangle) memberships.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> build(const std::vector<Triangle>& triangles,
                                                             const CGAL::Bbox_3& box, double cell_size);
  static double mean_candidates(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& memberships);
  // Index range [first, last] of the cells along one axis that `lo`..`hi` can touch.
  void cell_range(double lo, double hi, int axis, int& first, int& last) const;
  std::size_t cell_index(int i, int j, int k) const;
  // Whether the segment source + [0, 1] direction may meet cell (i, j, k) grown as in cell_box:
  // never false when it does.
  bool may_meet_cell(const Point& source, const Vector& direction, int i, int j, int k) const;
  // The cell grown by a small margin: a triangle is listed in every cell whose grown box it
  // meets, which covers the rounding of the cell bounds and of the cell indices many times over.
  CGAL::Bbox_3 cell_box(int i, int j, int k) const;

  double origin_[3];
  double cell_size_;
  int counts_[3];
  // Compressed rows: the triangles of cell c are triangle_ids_[cell_start_[c] .. cell_start_[c+1]).
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> triangle_ids_;
};

}  // namespace fcm
