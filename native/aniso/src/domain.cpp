#include "domain.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <map>
#include <set>

namespace aniso {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using TrianglePrimitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, TrianglePrimitive>>;
using SegmentList = std::vector<Kernel::Segment_3>;
using SegmentPrimitive = CGAL::AABB_segment_primitive<Kernel, SegmentList::const_iterator>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SegmentPrimitive>>;

Point to_point(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
Vec3 to_vec(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }
}  // namespace

struct Domain::Trees {
  Mesh mesh;
  std::vector<int> patch_of_face;
  std::unique_ptr<TriangleTree> triangles;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, Kernel>> side;
  SegmentList segment_list;
  std::vector<int> crease_of_segment;
  std::unique_ptr<SegmentTree> segments;
};

Domain::Domain(const fcm::MeditMesh& psc) : trees_(std::make_unique<Trees>()) {
  Trees& t = *trees_;
  std::vector<Mesh::Vertex_index> vertex;
  box_min_ = Vec3::Constant(1e300);
  box_max_ = Vec3::Constant(-1e300);
  for (std::size_t i = 0; i < psc.vertex_count(); ++i) {
    Vec3 p(psc.points[3 * i], psc.points[3 * i + 1], psc.points[3 * i + 2]);
    box_min_ = box_min_.cwiseMin(p);
    box_max_ = box_max_.cwiseMax(p);
    vertex.push_back(t.mesh.add_vertex(to_point(p)));
  }
  for (std::size_t f = 0; f < psc.triangle_count(); ++f) {
    t.mesh.add_face(vertex[psc.triangles[3 * f]], vertex[psc.triangles[3 * f + 1]], vertex[psc.triangles[3 * f + 2]]);
    t.patch_of_face.push_back(psc.triangle_refs[f]);
  }
  t.triangles = std::make_unique<TriangleTree>(faces(t.mesh).first, faces(t.mesh).second, t.mesh);
  t.triangles->accelerate_distance_queries();
  t.side = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, Kernel>>(*t.triangles);

  auto point_of = [&](int i) { return Vec3(psc.points[3 * i], psc.points[3 * i + 1], psc.points[3 * i + 2]); };
  std::set<int> corner_set(psc.corners.begin(), psc.corners.end());
  for (int c : psc.corners) corners_.push_back({point_of(c), psc.point_refs[c]});
  std::map<int, int> crease_of_vertex;
  for (std::size_t e = 0; e < psc.edge_count(); ++e) {
    int a = psc.edges[2 * e], b = psc.edges[2 * e + 1], crease = psc.edge_refs[e];
    segments_.push_back({point_of(a), point_of(b), crease});
    t.segment_list.emplace_back(to_point(point_of(a)), to_point(point_of(b)));
    t.crease_of_segment.push_back(crease);
    for (int v : {a, b})
      if (!corner_set.count(v)) crease_of_vertex[v] = crease;
  }
  for (const auto& [v, crease] : crease_of_vertex) crease_vertices_.push_back({point_of(v), crease, 0.0});
  add_patch_incidence(psc);
  if (!t.segment_list.empty()) {
    t.segments = std::make_unique<SegmentTree>(t.segment_list.cbegin(), t.segment_list.cend());
    t.segments->accelerate_distance_queries();
  }
}

Domain::~Domain() = default;

void Domain::add_patch_incidence(const fcm::MeditMesh& psc) {
  std::map<int, int> corner_of_vertex;
  for (int c : psc.corners) corner_of_vertex[c] = psc.point_refs[std::size_t(c)];
  std::map<std::pair<int, int>, int> crease_of_edge;
  for (std::size_t e = 0; e < psc.edge_count(); ++e) {
    int a = psc.edges[2 * e], b = psc.edges[2 * e + 1];
    crease_of_edge[{std::min(a, b), std::max(a, b)}] = psc.edge_refs[e];
  }
  std::map<int, std::set<int>> of_crease, of_corner;
  for (std::size_t f = 0; f < psc.triangle_count(); ++f) {
    int patch = psc.triangle_refs[f];
    for (int i = 0; i < 3; ++i) {
      int a = psc.triangles[3 * f + i], b = psc.triangles[3 * f + (i + 1) % 3];
      auto corner = corner_of_vertex.find(a);
      if (corner != corner_of_vertex.end()) of_corner[corner->second].insert(patch);
      auto crease = crease_of_edge.find({std::min(a, b), std::max(a, b)});
      if (crease != crease_of_edge.end()) of_crease[crease->second].insert(patch);
    }
  }
  for (const auto& [crease, patches] : of_crease) patches_of_crease_[crease].assign(patches.begin(), patches.end());
  for (const auto& [corner, patches] : of_corner) patches_of_corner_[corner].assign(patches.begin(), patches.end());
}

bool Domain::feature_on_patch(SiteKind kind, int feature, int patch) const {
  if (kind == SiteKind::patch) return feature == patch;
  if (kind == SiteKind::interior) return false;
  const auto& table = kind == SiteKind::corner ? patches_of_corner_ : patches_of_crease_;
  auto it = table.find(feature);
  return it != table.end() && std::binary_search(it->second.begin(), it->second.end(), patch);
}

namespace {
template <class Query, class Tree>
void collect_crossings(const Tree& tree, const std::vector<int>& patch_of_face, const Query& query,
                       std::vector<SurfacePoint>& hits) {
  using Intersection = typename Tree::template Intersection_and_primitive_id<Query>::Type;
  thread_local std::vector<Intersection> found;
  found.clear();
  tree.all_intersections(query, std::back_inserter(found));
  for (const Intersection& item : found) {
    int patch = patch_of_face[std::size_t(item.second)];
    if (const Point* p = boost::get<Point>(&item.first)) hits.push_back({to_vec(*p), patch, 0.0});
    else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&item.first)) {
      hits.push_back({to_vec(s->source()), patch, 0.0});
      hits.push_back({to_vec(s->target()), patch, 0.0});
    }
  }
}
}  // namespace

void Domain::crossings(const Vec3& a, const Vec3& b, std::vector<SurfacePoint>& hits) const {
  if (a == b) return;
  collect_crossings(*trees_->triangles, trees_->patch_of_face, Kernel::Segment_3(to_point(a), to_point(b)), hits);
}

void Domain::ray_crossings(const Vec3& origin, const Vec3& direction, std::vector<SurfacePoint>& hits) const {
  if (direction.squaredNorm() == 0) return;
  collect_crossings(*trees_->triangles, trees_->patch_of_face,
                    Kernel::Ray_3(to_point(origin), Kernel::Vector_3(direction.x(), direction.y(), direction.z())), hits);
}

bool Domain::inside(const Vec3& p) const {
  return (*trees_->side)(to_point(p)) == CGAL::ON_BOUNDED_SIDE;
}

SurfacePoint Domain::nearest_on_patches(const Vec3& p) const {
  auto [closest, face] = trees_->triangles->closest_point_and_primitive(to_point(p));
  Vec3 q = to_vec(closest);
  return {q, trees_->patch_of_face[std::size_t(face)], (q - p).norm()};
}

bool Domain::has_creases() const { return trees_->segments != nullptr; }

SurfacePoint Domain::nearest_on_creases(const Vec3& p) const {
  auto [closest, segment] = trees_->segments->closest_point_and_primitive(to_point(p));
  Vec3 q = to_vec(closest);
  std::size_t index = std::size_t(segment - trees_->segment_list.cbegin());
  return {q, trees_->crease_of_segment[index], (q - p).norm()};
}

}  // namespace aniso
