// Builds the OpenMesh representation of the PSC and chains tagged edges into crease polylines.
#include "psc.h"

#include <algorithm>
#include <set>

#include "fcm/input_error.h"

namespace fcm {

Point CreaseChain::point_at(double s, const std::vector<Point>& pts) const {
  auto upper = std::upper_bound(arc_length.begin(), arc_length.end(), s);
  std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(upper - arc_length.begin(), 1), vertices.size() - 1);
  double span = arc_length[i] - arc_length[i - 1];
  double t = span > 0 ? std::clamp((s - arc_length[i - 1]) / span, 0.0, 1.0) : 0.0;
  const Point& a = pts[vertices[i - 1]];
  const Point& b = pts[vertices[i]];
  return a + t * (b - a);
}

namespace {
[[noreturn]] void geometry_error(const std::string& message) {
  throw InputError(InputErrorKind::geometry, message);
}
}  // namespace

Psc::Psc(const MeditMesh& input) {
  mesh.add_property(patch_id);
  mesh.add_property(crease_id);
  mesh.add_property(vertex_kind);
  std::size_t n = input.vertex_count();
  points.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    const double* p = &input.points[3 * v];
    points.emplace_back(p[0], p[1], p[2]);
    mesh.add_vertex(PscMesh::Point(p[0], p[1], p[2]));
  }
  point_refs = input.point_refs;
  for (std::size_t t = 0; t < input.triangle_count(); ++t) {
    const int* tri = &input.triangles[3 * t];
    auto face = mesh.add_face(mesh.vertex_handle(tri[0]), mesh.vertex_handle(tri[1]), mesh.vertex_handle(tri[2]));
    if (!face.is_valid())
      geometry_error("triangle " + std::to_string(t + 1) + " of " + face_name(input.triangle_refs[t]) +
                     " makes the surface non-manifold");
    mesh.property(patch_id, face) = input.triangle_refs[t];
    triangles.emplace_back(points[tri[0]], points[tri[1]], points[tri[2]]);
    triangle_patch.push_back(input.triangle_refs[t]);
  }
  tag_creases(input);
  classify_vertices(input);
  chain_creases();
}

void Psc::tag_creases(const MeditMesh& input) {
  for (auto e : mesh.edges()) mesh.property(crease_id, e) = 0;
  for (std::size_t e = 0; e < input.edge_count(); ++e) {
    int a = input.edges[2 * e], b = input.edges[2 * e + 1];
    int id = input.edge_refs[e];
    if (id <= 0) geometry_error("crease segment " + std::to_string(e + 1) + " has no edge tag (ref " + std::to_string(id) + ")");
    auto h = mesh.find_halfedge(mesh.vertex_handle(a), mesh.vertex_handle(b));
    if (!h.is_valid())
      geometry_error(edge_name(id) + " segment (" + std::to_string(a + 1) + " " + std::to_string(b + 1) +
                     ") is not an edge of the surface");
    int& tag = mesh.property(crease_id, mesh.edge_handle(h));
    if (tag != 0 && tag != id)
      geometry_error("surface edge (" + std::to_string(a + 1) + " " + std::to_string(b + 1) + ") is tagged both " +
                     edge_name(tag) + " and " + edge_name(id));
    tag = id;
    std::vector<int>& patches = crease_patches_[id];
    for (auto side : {h, mesh.opposite_halfedge_handle(h)})
      patches.push_back(mesh.property(patch_id, mesh.face_handle(side)));
  }
  for (auto& [id, patches] : crease_patches_) {
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  }
}

void Psc::classify_vertices(const MeditMesh& input) {
  std::set<int> corner_set(input.corners.begin(), input.corners.end());
  vertex_patches_.assign(points.size(), {});
  for (auto v : mesh.vertices()) {
    std::set<int> incident_creases;
    int crease_edges = 0;
    for (auto e : mesh.ve_range(v)) {
      int id = mesh.property(crease_id, e);
      if (id != 0) {
        ++crease_edges;
        incident_creases.insert(id);
      }
    }
    // Dart, corner and junction vertices are derived from the tags too, as in paper 2.1.
    bool corner = corner_set.count(v.idx()) || (crease_edges != 0 && crease_edges != 2) || incident_creases.size() > 1;
    PscVertexKind kind = corner ? PscVertexKind::corner : crease_edges ? PscVertexKind::crease : PscVertexKind::patch;
    mesh.property(vertex_kind, v) = kind;
    if (corner) corner_set.insert(v.idx());
    std::vector<int>& patches = vertex_patches_[v.idx()];
    for (auto f : mesh.vf_range(v)) patches.push_back(mesh.property(patch_id, f));
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  }
  corners.assign(corner_set.begin(), corner_set.end());
}

void Psc::chain_creases() {
  std::vector<char> visited(mesh.n_edges(), 0);
  auto walk = [&](OpenMesh::VertexHandle start, OpenMesh::HalfedgeHandle first) {
    CreaseChain chain;
    chain.crease_id = mesh.property(crease_id, mesh.edge_handle(first));
    chain.vertices.push_back(start.idx());
    chain.arc_length.push_back(0.0);
    OpenMesh::HalfedgeHandle h = first;
    while (h.is_valid()) {
      visited[mesh.edge_handle(h).idx()] = 1;
      auto to = mesh.to_vertex_handle(h);
      chain.arc_length.push_back(chain.arc_length.back() +
                                 std::sqrt(CGAL::squared_distance(points[chain.vertices.back()], points[to.idx()])));
      chain.vertices.push_back(to.idx());
      OpenMesh::HalfedgeHandle next;
      if (mesh.property(vertex_kind, to) != PscVertexKind::corner)
        for (auto out : mesh.voh_range(to))
          if (!visited[mesh.edge_handle(out).idx()] && mesh.property(crease_id, mesh.edge_handle(out)) == chain.crease_id)
            next = out;
      h = next;
    }
    return chain;
  };
  for (int c : corners)
    for (auto out : mesh.voh_range(mesh.vertex_handle(c)))
      if (!visited[mesh.edge_handle(out).idx()] && mesh.property(crease_id, mesh.edge_handle(out)) != 0)
        creases.push_back(walk(mesh.vertex_handle(c), out));
  // What remains are closed creases without a corner; start each at its lowest vertex index.
  for (auto v : mesh.vertices())
    for (auto out : mesh.voh_range(v))
      if (!visited[mesh.edge_handle(out).idx()] && mesh.property(crease_id, mesh.edge_handle(out)) != 0) {
        CreaseChain chain = walk(v, out);
        chain.has_corner_ends = false;
        creases.push_back(std::move(chain));
      }
}

SurfaceMesh make_surface_mesh(const Psc& psc) {
  SurfaceMesh surface;
  std::vector<SurfaceMesh::Vertex_index> vertices;
  vertices.reserve(psc.points.size());
  for (const Point& p : psc.points) vertices.push_back(surface.add_vertex(p));
  for (auto f : psc.mesh.faces()) {
    std::array<SurfaceMesh::Vertex_index, 3> corners;
    int k = 0;
    for (auto v : psc.mesh.fv_range(f)) corners[k++] = vertices[v.idx()];
    surface.add_face(corners[0], corners[1], corners[2]);
  }
  return surface;
}

}  // namespace fcm
