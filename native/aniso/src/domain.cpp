#include "domain.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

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
  if (!t.segment_list.empty()) {
    t.segments = std::make_unique<SegmentTree>(t.segment_list.cbegin(), t.segment_list.cend());
    t.segments->accelerate_distance_queries();
  }
}

Domain::~Domain() = default;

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
