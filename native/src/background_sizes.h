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
  // A size at most at(x), without a walk: the smallest sample size of the cells that may meet x's
  // bucket where that bucket lies inside the hull, 0 elsewhere. Lets edges well below the field
  // skip the walk.
  double lower_bound(const Point& x) const;
  double smallest() const { return smallest_; }
  // Mean of 1 / min(size, cap)^3 over the samples inside `box` (the field at its center when none
  // is): vertices per volume, up to a constant, for the progress estimate.
  double mean_inverse_cube(const CGAL::Bbox_3& box, double cap) const;

 private:
  using Delaunay = CGAL::Delaunay_triangulation_3<
      Kernel, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>>>;

  // x's bucket (clamped into the box) and the cell its walk starts from: the one at the bucket's center.
  int axis_index(int axis, double coordinate) const;
  std::size_t bucket(const Point& x) const;
  Delaunay::Cell_handle start_cell(const Point& x) const { return bucket_cells_[bucket(x)]; }
  void bound_buckets();

  Delaunay triangulation_;
  std::vector<double> sizes_;
  double smallest_ = HUGE_VAL;
  // A grid of about 27 buckets per sample over the samples' box, each with the cell holding its
  // center: a walk from there crosses a few cells. Walking from the previous query's cell cost a
  // quarter of the meshing time, the refinement jumping across the part between elements. One
  // bucket per sample left long walks where samples crowd (a local refinement's spots): Idflibs
  // EPL22's refined run took 8 % more CPU time (77 s against 71, the same mesh).
  CGAL::Bbox_3 box_;
  int buckets_per_axis_ = 1;
  std::vector<Delaunay::Cell_handle> bucket_cells_;
  std::vector<double> bucket_lower_bounds_;
};

}  // namespace fcm
