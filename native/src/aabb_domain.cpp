#include "aabb_domain.h"

#include <algorithm>
#include <cmath>

namespace fcm {

AabbDomain::AabbDomain(const Psc& psc, double query_length) : psc_(psc) {
  for (const CreaseChain& chain : psc.creases)
    for (std::size_t i = 1; i < chain.vertices.size(); ++i)
    {
      crease_segments_.emplace_back(psc.points[chain.vertices[i - 1]], psc.points[chain.vertices[i]]);
      crease_segment_ids_.push_back(chain.crease_id);
    }
  triangle_tree_.insert(psc.triangles.begin(), psc.triangles.end());
  triangle_tree_.accelerate_distance_queries();
  if (!crease_segments_.empty()) {
    crease_tree_.insert(crease_segments_.begin(), crease_segments_.end());
  }
  for (std::size_t t = 0; t < psc.triangles.size(); ++t) {
    std::unique_ptr<PatchPart>& part = patches_[psc.triangle_patch[t]];
    if (!part) part = std::make_unique<PatchPart>();
    part->triangles.push_back(psc.triangles[t]);
  }
  for (std::size_t s = 0; s < crease_segments_.size(); ++s) crease_parts_[crease_segment_ids_[s]].push_back(crease_segments_[s]);
  for (const Shell& shell : psc.shells) {
    auto subdomain = std::make_unique<Subdomain>();
    subdomain->surface = make_surface_mesh(psc, shell);
    subdomain->side_of = std::make_unique<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>>(subdomain->surface);
    for (const auto& tri : shell.triangles)
      for (int v : tri) subdomain->bbox += psc.points[v].bbox();
    subdomains_.push_back(std::move(subdomain));
  }
  for (const Point& p : psc.points) bbox_ += p.bbox();
  if (query_length > 0 && !psc.triangles.empty()) {
    grid_ = std::make_unique<SurfaceGrid>(psc.triangles, bbox_, query_length);
    triangle_boxes_.reserve(psc.triangles.size());
    for (const Triangle& t : psc.triangles) triangle_boxes_.push_back(t.bbox());
  }
  double diagonal = std::sqrt(CGAL::square(bbox_.xmax() - bbox_.xmin()) + CGAL::square(bbox_.ymax() - bbox_.ymin()) +
                              CGAL::square(bbox_.zmax() - bbox_.zmin()));
  for (auto& [patch, part] : patches_) {
    part->tree.insert(part->triangles.begin(), part->triangles.end());
    part->tree.accelerate_distance_queries();
    // Planar when every vertex is within 1e-7 diagonal of the plane of the largest triangle.
    const Triangle* largest = &part->triangles.front();
    for (const Triangle& t : part->triangles)
      if (t.squared_area() > largest->squared_area()) largest = &t;
    Kernel::Plane_3 plane = largest->supporting_plane();
    Vector unit = plane.orthogonal_vector() / std::sqrt(plane.orthogonal_vector().squared_length());
    for (const Triangle& t : part->triangles)
      for (int k = 0; k < 3 && !part->curved; ++k)
        part->curved = std::abs(unit * (t[k] - largest->vertex(0))) > 1e-7 * diagonal;
  }
}

Point AabbDomain::closest_point_on_patch(const Point& p, int patch) const {
  auto it = patches_.find(patch);
  if (it == patches_.end()) return closest_surface_point(p).point;
  return it->second->tree.closest_point(p);
}

Point AabbDomain::closest_point_on_crease(const Point& p, int crease) const {
  auto it = crease_parts_.find(crease);
  if (it == crease_parts_.end()) return p;
  Point best = p;
  double best2 = HUGE_VAL;
  for (const Segment& s : it->second) {
    Point q;
    Vector d = s.to_vector();
    double t = d.squared_length() > 0 ? std::clamp(((p - s.source()) * d) / d.squared_length(), 0.0, 1.0) : 0.0;
    q = s.source() + t * d;
    double d2 = CGAL::squared_distance(p, q);
    if (d2 < best2) best2 = d2, best = q;
  }
  return best;
}

bool AabbDomain::patch_is_curved(int patch) const {
  auto it = patches_.find(patch);
  return it != patches_.end() && it->second->curved;
}

int AabbDomain::subdomain_at(const Point& p) const {
  for (std::size_t s = 0; s < subdomains_.size(); ++s) {
    const Subdomain& subdomain = *subdomains_[s];
    if (CGAL::do_overlap(subdomain.bbox, p.bbox()) && (*subdomain.side_of)(p) == CGAL::ON_BOUNDED_SIDE)
      return static_cast<int>(s) + 1;
  }
  return 0;
}

namespace {
// A point hit, or both ends of a coplanar overlap.
template <class Found>
void add_hits(const Found& found, int patch, std::vector<SurfaceHit>& hits) {
  if (const Point* p = boost::get<Point>(&found)) {
    hits.push_back({*p, patch});
  } else if (const Segment* s = boost::get<Segment>(&found)) {
    hits.push_back({s->source(), patch});
    hits.push_back({s->target(), patch});
  }
}
}  // namespace

template <class Query>
void AabbDomain::collect_hits(const Query& q, std::vector<SurfaceHit>& hits) const {
  using Intersection = typename TriangleTree::Intersection_and_primitive_id<Query>::Type;
  thread_local std::vector<Intersection> found;
  found.clear();
  triangle_tree_.all_intersections(q, std::back_inserter(found));
  for (const Intersection& item : found) add_hits(item.first, psc_.triangle_patch[item.second - psc_.triangles.begin()], hits);
}

// The same construction as the tree's (the kernel's Intersect_3 on query and triangle), once per
// grid candidate whose box meets the segment's.
void AabbDomain::collect_grid_hits(const Segment& s, std::vector<std::uint32_t>& candidates,
                                   std::vector<SurfaceHit>& hits) const {
  const CGAL::Bbox_3 box = s.bbox();
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](std::uint32_t t) { return !CGAL::do_overlap(box, triangle_boxes_[t]); }),
                   candidates.end());
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  auto intersect = Kernel().intersect_3_object();
  for (std::uint32_t t : candidates)
    if (auto found = intersect(s, psc_.triangles[t])) add_hits(*found, psc_.triangle_patch[t], hits);
}

void AabbDomain::intersect(const Segment& s, std::vector<SurfaceHit>& hits) const {
  if (s.is_degenerate()) return;
  thread_local std::vector<std::uint32_t> candidates;
  if (grid_ && grid_->candidates(s, candidates))
    collect_grid_hits(s, candidates, hits);
  else
    collect_hits(s, hits);
}

void AabbDomain::intersect(const Ray& r, std::vector<SurfaceHit>& hits) const {
  if (r.is_degenerate()) return;
  collect_hits(r, hits);
}

SurfaceHit AabbDomain::closest_surface_point(const Point& p) const {
  auto [point, primitive] = triangle_tree_.closest_point_and_primitive(p);
  return {point, psc_.triangle_patch[primitive - psc_.triangles.begin()]};
}

namespace {
// Nearest primitive of `tree` within `radius` of `center` whose feature id (looked up by
// `feature_of`) is not in the sorted list `own`.
template <class Tree, class FeatureOf>
double distance_to_foreign_primitive(const Tree& tree, const Point& center, double radius, const std::vector<int>& own,
                                     FeatureOf feature_of) {
  CGAL::Bbox_3 box(center.x() - radius, center.y() - radius, center.z() - radius, center.x() + radius,
                   center.y() + radius, center.z() + radius);
  std::vector<typename Tree::Primitive_id> nearby;
  tree.all_intersected_primitives(box, std::back_inserter(nearby));
  double nearest = radius;
  for (auto primitive : nearby) {
    if (std::binary_search(own.begin(), own.end(), feature_of(primitive))) continue;
    nearest = std::min(nearest, std::sqrt(CGAL::squared_distance(center, *primitive)));
  }
  return nearest;
}
}  // namespace

double AabbDomain::distance_to_other_patches(const Point& center, double radius, const std::vector<int>& own_patches) const {
  return distance_to_foreign_primitive(triangle_tree_, center, radius, own_patches, [this](TriangleIterator t) {
    return psc_.triangle_patch[t - psc_.triangles.begin()];
  });
}

double AabbDomain::distance_to_other_creases(const Point& center, double radius, const std::vector<int>& own_creases) const {
  if (crease_segments_.empty()) return radius;
  return distance_to_foreign_primitive(crease_tree_, center, radius, own_creases, [this](SegmentIterator s) {
    return crease_segment_ids_[s - crease_segments_.begin()];
  });
}

}  // namespace fcm
