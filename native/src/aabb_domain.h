#pragma once
// Geometric queries on the PSC (paper 2.7): AABB trees over the surface triangles and the crease
// segments, the inside test, and closest-point projection.
#include <memory>
#include <vector>

#include <CGAL/Side_of_triangle_mesh.h>

#include "geometry_types.h"
#include "psc.h"

namespace fcm {

struct SurfaceHit {
  Point point;
  int patch;
};

class AabbDomain {
 public:
  explicit AabbDomain(const Psc& psc);

  bool is_inside(const Point& p) const;  // strictly inside the closed surface
  // All intersections of a dual (power) edge with the surface; coplanar overlaps give both ends.
  void intersect(const Segment& s, std::vector<SurfaceHit>& hits) const;
  void intersect(const Ray& r, std::vector<SurfaceHit>& hits) const;

  SurfaceHit closest_surface_point(const Point& p) const;
  // Distance from `center` to the nearest triangle whose patch is not in `own_patches` (sorted),
  // looking only within `radius`; returns `radius` when there is none closer.
  double distance_to_other_patches(const Point& center, double radius, const std::vector<int>& own_patches) const;
  // The same for crease segments whose crease id is not in `own_creases` (sorted).
  double distance_to_other_creases(const Point& center, double radius, const std::vector<int>& own_creases) const;

  const CGAL::Bbox_3& bbox() const { return bbox_; }
  const Psc& psc() const { return psc_; }

 private:
  template <class Query>
  void collect_hits(const Query& q, std::vector<SurfaceHit>& hits) const;

  const Psc& psc_;
  std::vector<Segment> crease_segments_;
  std::vector<int> crease_segment_ids_;
  TriangleTree triangle_tree_;
  SegmentTree crease_tree_;
  SurfaceMesh surface_;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>> side_of_;
  CGAL::Bbox_3 bbox_;
};

}  // namespace fcm
