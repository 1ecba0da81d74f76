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

  // The cell the walk to x starts from: the one holding the center of x's bucket.
  Delaunay::Cell_handle start_cell(const Point& x) const;

  Delaunay triangulation_;
  std::vector<double> sizes_;
  double smallest_ = HUGE_VAL;
  // A grid of about one bucket per sample over the samples' box, each with the cell holding its
  // center: a walk from there crosses a few cells. Walking from the previous query's cell cost a
  // quarter of the meshing time, the refinement jumping across the part between elements.
  CGAL::Bbox_3 box_;
  int buckets_per_axis_ = 1;
  std::vector<Delaunay::Cell_handle> bucket_cells_;
};

}  // namespace fcm
