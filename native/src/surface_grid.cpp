#include "surface_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fcm {
namespace {
// Beyond this many cell-long pieces per query the tree is faster (long dual edges of the far
// cells). With a limit of 64 cells per query box instead, the large torus (max size 1.157) spent
// 12 % of its run in the tree's segment queries.
constexpr double kMaxQueryPieces = 64;
constexpr double kMaxGridCells = double(1 << 21);
// How much cell_box grows a cell, as a fraction of the cell size.
constexpr double kCellMargin = 1e-3;
// What may_meet_cell adds to that, far above the rounding of its slab test.
constexpr double kSlabSlack = 1e-6;
// Cells are halved while a query next to the surface would get more candidates than this (a
// tessellation much finer than the mesh size somewhere, as the 0.1 mm slot of the step capacitor
// at max size 1.8: 26 % of its run went to filtering candidates).
constexpr double kMaxMeanCandidates = 16;
}  // namespace

SurfaceGrid::SurfaceGrid(const std::vector<Triangle>& triangles, const CGAL::Bbox_3& box, double cell_size) {
  double extent[3];
  for (int axis = 0; axis < 3; ++axis) extent[axis] = box.max(axis) - box.min(axis);
  auto cells_for = [&](double size) {
    double total = 1;
    for (int axis = 0; axis < 3; ++axis) total *= std::floor(extent[axis] / size) + 2;
    return total;
  };
  double size = cell_size;
  while (cells_for(size) > kMaxGridCells) size *= 1.25;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> memberships = build(triangles, box, size);
  while (cells_for(size / 2) <= kMaxGridCells && mean_candidates(memberships) > kMaxMeanCandidates) {
    size /= 2;
    memberships = build(triangles, box, size);
  }
  const std::size_t cell_count = std::size_t(counts_[0]) * counts_[1] * counts_[2];
  cell_start_.assign(cell_count + 1, 0);
  triangle_ids_.reserve(memberships.size());
  for (const auto& [cell, t] : memberships) {
    ++cell_start_[cell + 1];
    triangle_ids_.push_back(t);
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> SurfaceGrid::build(const std::vector<Triangle>& triangles,
                                                                        const CGAL::Bbox_3& box, double cell_size) {
  // Half a cell of border on each side: no triangle lies in a border cell's outer half.
  cell_size_ = cell_size;
  for (int axis = 0; axis < 3; ++axis) {
    origin_[axis] = box.min(axis) - 0.5 * cell_size_;
    counts_[axis] = static_cast<int>(std::floor((box.max(axis) - box.min(axis)) / cell_size_)) + 2;
  }
  const double margin = kCellMargin * cell_size_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> memberships;  // (cell, triangle)
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const CGAL::Bbox_3 b = triangles[t].bbox();
    int first[3], last[3];
    for (int axis = 0; axis < 3; ++axis) cell_range(b.min(axis) - margin, b.max(axis) + margin, axis, first[axis], last[axis]);
    const bool single = first[0] == last[0] && first[1] == last[1] && first[2] == last[2];
    for (int i = first[0]; i <= last[0]; ++i)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int k = first[2]; k <= last[2]; ++k) {
          if (single || CGAL::do_intersect(triangles[t], cell_box(i, j, k)))
            memberships.emplace_back(static_cast<std::uint32_t>(cell_index(i, j, k)), static_cast<std::uint32_t>(t));
        }
  }
  std::sort(memberships.begin(), memberships.end());
  return memberships;
}

double SurfaceGrid::mean_candidates(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& memberships) {
  // Sum over cells of count^2 / sum of counts: the candidates of a cell picked at a random triangle.
  double squares = 0;
  for (std::size_t begin = 0, end; begin < memberships.size(); begin = end) {
    for (end = begin; end < memberships.size() && memberships[end].first == memberships[begin].first; ++end) {
    }
    squares += double(end - begin) * double(end - begin);
  }
  return memberships.empty() ? 0 : squares / double(memberships.size());
}

void SurfaceGrid::cell_range(double lo, double hi, int axis, int& first, int& last) const {
  // Clamped: beyond the grid there are no triangles, so the border cells stand for everything outside.
  double a = std::floor((lo - origin_[axis]) / cell_size_), b = std::floor((hi - origin_[axis]) / cell_size_);
  const double top = counts_[axis] - 1;
  first = static_cast<int>(std::clamp(a, 0.0, top));
  last = static_cast<int>(std::clamp(b, 0.0, top));
}

CGAL::Bbox_3 SurfaceGrid::cell_box(int i, int j, int k) const {
  const double margin = kCellMargin * cell_size_;
  return CGAL::Bbox_3(origin_[0] + i * cell_size_ - margin, origin_[1] + j * cell_size_ - margin,
                      origin_[2] + k * cell_size_ - margin, origin_[0] + (i + 1) * cell_size_ + margin,
                      origin_[1] + (j + 1) * cell_size_ + margin, origin_[2] + (k + 1) * cell_size_ + margin);
}

std::size_t SurfaceGrid::cell_index(int i, int j, int k) const {
  return (std::size_t(k) * counts_[1] + j) * counts_[0] + i;
}

namespace {
// The parameters [t_first, t_last] of [0, 1] where source + t direction is in the box [lo, hi]
// (slab test in double precision); false when the segment misses the box.
bool clip_segment(const Point& source, const Vector& direction, const double lo[3], const double hi[3],
                  double& t_first, double& t_last) {
  t_first = 0, t_last = 1;
  for (int axis = 0; axis < 3; ++axis) {
    const double p = source[axis], d = direction[axis];
    if (d == 0) {
      if (p < lo[axis] || p > hi[axis]) return false;
      continue;
    }
    double a = (lo[axis] - p) / d, b = (hi[axis] - p) / d;
    if (a > b) std::swap(a, b);
    t_first = std::max(t_first, a);
    t_last = std::min(t_last, b);
    if (t_first > t_last) return false;
  }
  return true;
}
}  // namespace

bool SurfaceGrid::may_meet_cell(const Point& source, const Vector& direction, int i, int j, int k) const {
  // cell_box grown by kSlabSlack more: rounding cannot make the slab test miss a cell the segment
  // meets (it may keep one it misses by less than the slack), and it needs no interval
  // arithmetic, whose rounding-mode switches made CGAL's exact test the grid's hottest line.
  const int index[3] = {i, j, k};
  const double grow = (kCellMargin + kSlabSlack) * cell_size_;
  double lo[3], hi[3], t_first, t_last;
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = origin_[axis] + index[axis] * cell_size_ - grow;
    hi[axis] = lo[axis] + cell_size_ + 2 * grow;
  }
  return clip_segment(source, direction, lo, hi, t_first, t_last);
}

bool SurfaceGrid::candidates(const Segment& s, std::vector<std::uint32_t>& candidates) const {
  candidates.clear();
  // Only the part of s inside the grid (grown by a cell) can meet a triangle.
  const Point source = s.source();
  const Vector direction = s.to_vector();
  double lo[3], hi[3], t0, t1;
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = origin_[axis] - cell_size_;
    hi[axis] = origin_[axis] + (counts_[axis] + 1) * cell_size_;
  }
  if (!clip_segment(source, direction, lo, hi, t0, t1)) return true;
  // Walked in pieces of at most a cell: a long dual edge along the surface crosses a thin layer
  // of cells, its box a much larger block of them.
  const double length = (t1 - t0) * std::sqrt(direction.squared_length());
  const double piece_count = std::max(1.0, std::ceil(length / cell_size_));
  if (piece_count > kMaxQueryPieces) return false;
  const int pieces = static_cast<int>(piece_count);
  // The piece boxes are grown by far more than their rounding; may_meet_cell decides.
  const double margin = kCellMargin * cell_size_;
  thread_local std::vector<std::size_t> previous, current;
  previous.clear();
  for (int piece = 0; piece < pieces; ++piece) {
    const Point a = source + (t0 + (t1 - t0) * piece / pieces) * direction;
    const Point b = source + (t0 + (t1 - t0) * (piece + 1) / pieces) * direction;
    int first[3], last[3];
    std::size_t cells = 1;
    for (int axis = 0; axis < 3; ++axis) {
      cell_range(std::min(a[axis], b[axis]) - margin, std::max(a[axis], b[axis]) + margin, axis, first[axis], last[axis]);
      cells *= std::size_t(last[axis] - first[axis] + 1);
    }
    const bool single = pieces == 1 && cells == 1;
    current.clear();
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i = first[0]; i <= last[0]; ++i) {
          const std::size_t c = cell_index(i, j, k);
          if (cell_start_[c] == cell_start_[c + 1]) continue;
          current.push_back(c);
          if (std::find(previous.begin(), previous.end(), c) != previous.end()) continue;  // seen by the last piece
          // A segment across several cells misses most of its box's other cells.
          if (!single && !may_meet_cell(source, direction, i, j, k)) continue;
          candidates.insert(candidates.end(), triangle_ids_.begin() + cell_start_[c],
                            triangle_ids_.begin() + cell_start_[c + 1]);
        }
    std::swap(previous, current);
  }
  return true;
}

}  // namespace fcm
