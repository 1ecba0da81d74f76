#pragma once
// The size field of --size-field (paper 2.2's "spatially varying field"): sizes at background
// points, linear in the cells of their 3D Delaunay triangulation, the nearest point's size outside
// the convex hull (or everywhere when the points are coplanar).
#include <CGAL/Bbox_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include "fcm/mesher.h"
#include "geometry_types.h"

namespace fcm {

class BackgroundSizes {
 public:
  explicit BackgroundSizes(const SizeSamples& samples);

  double at(const Point& x) const;
  double smallest() const { return smallest_; }
  // Mean of 1 / min(size, cap)^3 over the samples inside `box` (the field at its center when none
  // is): vertices per volume, up to a constant, for the progress estimate.
  double mean_inverse_cube(const CGAL::Bbox_3& box, double cap) const;

 private:
  using Delaunay = CGAL::Delaunay_triangulation_3<
      Kernel, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>>>;

  Delaunay triangulation_;
  std::vector<double> sizes_;
  double smallest_ = HUGE_VAL;
  // Queries come from neighbouring elements in turn: starting the walk at the last cell is short.
  mutable Delaunay::Cell_handle hint_;
};

}  // namespace fcm
