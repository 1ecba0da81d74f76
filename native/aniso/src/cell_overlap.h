#pragma once
// Whether two tetrahedra overlap in volume, exactly: their interiors are disjoint if and only if
// some plane weakly separates them, and such a plane can be taken through a face of one of them
// or through an edge of one and parallel to an edge of the other (the facet planes of their
// Minkowski difference). Cells sharing a face, an edge or a vertex only touch: no overlap.
#include <array>
#include <vector>

#include <CGAL/Bbox_3.h>

#include "metric.h"

namespace aniso {

using Corners = std::array<Vec3, 4>;

bool interiors_overlap(const Corners& a, const Corners& b);

// Cells bucketed by their bounding boxes on a uniform grid, for the overlap test of a new cell.
class CellGrid {
 public:
  CellGrid(const Vec3& low, const Vec3& high, std::size_t expected_cells);
  void add(const Corners& cell);
  bool overlaps(const Corners& cell) const;  // with an added cell, in volume

 private:
  std::vector<std::size_t> buckets_of(const CGAL::Bbox_3& box) const;
  Vec3 low_, bucket_size_;
  int n_;
  std::vector<std::vector<std::size_t>> buckets_;  // indices into cells_
  std::vector<Corners> cells_;
  std::vector<CGAL::Bbox_3> boxes_;
};

}  // namespace aniso
