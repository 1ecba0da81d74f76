#pragma once
// Geometric queries on the PSC (paper 2.7): AABB trees over the surface triangles and the crease
// segments, the inside test, and closest-point projection.
#include <map>
#include <memory>
#include <vector>

#include <CGAL/Side_of_triangle_mesh.h>

#include "geometry_types.h"
#include "psc.h"
#include "surface_grid.h"

namespace fcm {

struct SurfaceHit {
  Point point;
  int patch;
};

class AabbDomain {
 public:
  // `query_length`: the typical length of the dual edges intersected (the mesh size); > 0 builds
  // a surface grid of that cell size for them, 0 leaves every query to the AABB tree.
  explicit AabbDomain(const Psc& psc, double query_length = 0);

  // The subdomain (solid index, 1-based) strictly containing p, 0 outside every solid.
  int subdomain_at(const Point& p) const;
  bool is_inside(const Point& p) const { return subdomain_at(p) > 0; }
  // All intersections of a dual (power) edge with the surface; coplanar overlaps give both ends.
  void intersect(const Segment& s, std::vector<SurfaceHit>& hits) const;
  void intersect(const Ray& r, std::vector<SurfaceHit>& hits) const;

  SurfaceHit closest_surface_point(const Point& p) const;
  // Closest point on the triangles of one patch / the segments of one crease (paper 2.5,
  // "Restriction and Projection", restricted to the vertex's own feature so tags never change).
  Point closest_point_on_patch(const Point& p, int patch) const;
  Point closest_point_on_crease(const Point& p, int crease) const;
  // A patch is curved unless all its triangles lie in one plane; only curved patches move the
  // mid-nodes of second-order elements.
  bool patch_is_curved(int patch) const;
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
  void collect_grid_hits(const Segment& s, std::vector<std::uint32_t>& candidates, std::vector<SurfaceHit>& hits) const;

  const Psc& psc_;
  std::vector<Segment> crease_segments_;
  std::vector<int> crease_segment_ids_;
  TriangleTree triangle_tree_;
  std::vector<CGAL::Bbox_3> triangle_boxes_;
  std::unique_ptr<SurfaceGrid> grid_;
  SegmentTree crease_tree_;
  // One inside test per subdomain, over its own closed shell.
  struct Subdomain {
    SurfaceMesh surface;
    std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>> side_of;
    CGAL::Bbox_3 bbox;
  };
  std::vector<std::unique_ptr<Subdomain>> subdomains_;
  CGAL::Bbox_3 bbox_;
  struct PatchPart {
    std::vector<Triangle> triangles;
    TriangleTree tree;
    bool curved = false;
  };
  std::map<int, std::unique_ptr<PatchPart>> patches_;
  std::map<int, std::vector<Segment>> crease_parts_;
};

}  // namespace fcm
