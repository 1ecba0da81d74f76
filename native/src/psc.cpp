// Builds the PSC: patch sides and shells, the surface edge adjacency with crease tags, vertex
// kinds, and the crease polylines.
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

std::map<int, PatchSides> read_patch_sides(const MeditMesh& input) {
  std::map<int, PatchSides> sides;
  std::set<int> patches(input.triangle_refs.begin(), input.triangle_refs.end());
  if (input.patch_subdomains.empty()) {
    for (int patch : patches) sides[patch] = PatchSides{1, 0};
    return sides;
  }
  for (std::size_t e = 0; e < input.patch_subdomain_count(); ++e) {
    int patch = input.patch_subdomains[3 * e];
    PatchSides s{input.patch_subdomains[3 * e + 1], input.patch_subdomains[3 * e + 2]};
    if (s.inner == s.outer)
      geometry_error(face_name(patch) + " has subdomain " + std::to_string(s.inner) +
                     " on both sides (PatchSubdomains); a patch separates two different subdomains");
    if (!sides.emplace(patch, s).second) geometry_error(face_name(patch) + " is listed twice in PatchSubdomains");
  }
  int highest = 0;
  std::set<int> used;
  for (int patch : patches) {
    auto it = sides.find(patch);
    if (it == sides.end()) geometry_error(face_name(patch) + " has triangles but no entry in PatchSubdomains");
    for (int s : {it->second.inner, it->second.outer})
      if (s > 0) used.insert(s), highest = std::max(highest, s);
  }
  for (int s = 1; s <= highest; ++s)
    if (!used.count(s))
      geometry_error(solid_name(s) + " has no patch in PatchSubdomains (subdomains must be numbered 1.." +
                     std::to_string(highest) + ")");
  return sides;
}

std::vector<Shell> make_shells(const MeditMesh& input, const std::map<int, PatchSides>& sides) {
  int count = 0;
  for (const auto& [patch, s] : sides) count = std::max({count, s.inner, s.outer});
  std::vector<Shell> shells(count);
  for (int s = 0; s < count; ++s) shells[s].subdomain = s + 1;
  for (std::size_t t = 0; t < input.triangle_count(); ++t) {
    auto it = sides.find(input.triangle_refs[t]);
    if (it == sides.end()) continue;  // untagged: reported by validation
    const int* v = &input.triangles[3 * t];
    if (it->second.inner > 0) {
      shells[it->second.inner - 1].triangle_index.push_back(static_cast<int>(t));
      shells[it->second.inner - 1].triangles.push_back({v[0], v[1], v[2]});
    }
    if (it->second.outer > 0) {  // seen from the outer subdomain the normal points inward: flip
      shells[it->second.outer - 1].triangle_index.push_back(static_cast<int>(t));
      shells[it->second.outer - 1].triangles.push_back({v[0], v[2], v[1]});
    }
  }
  return shells;
}

Psc::Psc(const MeditMesh& input) {
  std::size_t n = input.vertex_count();
  points.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    const double* p = &input.points[3 * v];
    points.emplace_back(p[0], p[1], p[2]);
  }
  point_refs = input.point_refs;
  patch_sides = read_patch_sides(input);
  shells = make_shells(input, patch_sides);
  for (std::size_t t = 0; t < input.triangle_count(); ++t) {
    const int* tri = &input.triangles[3 * t];
    triangle_vertices.push_back({tri[0], tri[1], tri[2]});
    triangles.emplace_back(points[tri[0]], points[tri[1]], points[tri[2]]);
    triangle_patch.push_back(input.triangle_refs[t]);
    for (int k = 0; k < 3; ++k) edges_[edge_key(tri[k], tri[(k + 1) % 3])].triangles.push_back(static_cast<int>(t));
  }
  tag_creases(input);
  classify_vertices(input);
  chain_creases();
}

std::vector<int> Psc::subdomains_of_patches(const std::vector<int>& patches) const {
  std::vector<int> result;
  for (int patch : patches) {
    auto it = patch_sides.find(patch);
    if (it == patch_sides.end()) continue;
    for (int s : {it->second.inner, it->second.outer})
      if (s > 0) result.push_back(s);
  }
  std::sort(result.begin(), result.end());
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

void Psc::tag_creases(const MeditMesh& input) {
  crease_neighbours_.assign(points.size(), {});
  for (std::size_t e = 0; e < input.edge_count(); ++e) {
    int a = input.edges[2 * e], b = input.edges[2 * e + 1];
    int id = input.edge_refs[e];
    if (id <= 0) geometry_error("crease segment " + std::to_string(e + 1) + " has no edge tag (ref " + std::to_string(id) + ")");
    auto it = edges_.find(edge_key(a, b));
    if (a == b || it == edges_.end())
      geometry_error(edge_name(id) + " segment (" + std::to_string(a + 1) + " " + std::to_string(b + 1) +
                     ") is not an edge of the surface");
    int& tag = it->second.crease;
    if (tag == id) continue;  // listed twice
    if (tag != 0)
      geometry_error("surface edge (" + std::to_string(a + 1) + " " + std::to_string(b + 1) + ") is tagged both " +
                     edge_name(tag) + " and " + edge_name(id));
    tag = id;
    crease_neighbours_[a].emplace_back(b, id);
    crease_neighbours_[b].emplace_back(a, id);
    std::vector<int>& patches = crease_patches_[id];
    for (int t : it->second.triangles) patches.push_back(triangle_patch[t]);
  }
  for (auto& [id, patches] : crease_patches_) {
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  }
}

void Psc::classify_vertices(const MeditMesh& input) {
  std::set<int> corner_set(input.corners.begin(), input.corners.end());
  vertex_patches_.assign(points.size(), {});
  for (std::size_t t = 0; t < triangle_vertices.size(); ++t)
    for (int v : triangle_vertices[t]) vertex_patches_[v].push_back(triangle_patch[t]);
  vertex_kind.assign(points.size(), PscVertexKind::patch);
  for (std::size_t v = 0; v < points.size(); ++v) {
    std::set<int> incident_creases;
    for (auto [other, id] : crease_neighbours_[v]) incident_creases.insert(id);
    std::size_t crease_edges = crease_neighbours_[v].size();
    // Dart, corner and junction vertices are derived from the tags too, as in paper 2.1.
    bool corner = corner_set.count(static_cast<int>(v)) || (crease_edges != 0 && crease_edges != 2) ||
                  incident_creases.size() > 1;
    vertex_kind[v] = corner ? PscVertexKind::corner : crease_edges ? PscVertexKind::crease : PscVertexKind::patch;
    if (corner) corner_set.insert(static_cast<int>(v));
    std::vector<int>& patches = vertex_patches_[v];
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  }
  corners.assign(corner_set.begin(), corner_set.end());
}

void Psc::chain_creases() {
  std::set<EdgeKey> visited;
  auto walk = [&](int start, int first, int id) {
    CreaseChain chain;
    chain.crease_id = id;
    chain.vertices.push_back(start);
    chain.arc_length.push_back(0.0);
    int from = start, to = first;
    while (to >= 0) {
      visited.insert(edge_key(from, to));
      chain.arc_length.push_back(chain.arc_length.back() + std::sqrt(CGAL::squared_distance(points[from], points[to])));
      chain.vertices.push_back(to);
      int next = -1;
      if (vertex_kind[to] != PscVertexKind::corner)
        for (auto [w, crease] : crease_neighbours_[to])
          if (crease == id && !visited.count(edge_key(to, w))) next = w;
      from = to;
      to = next;
    }
    return chain;
  };
  for (int c : corners)
    for (auto [w, id] : crease_neighbours_[c])
      if (!visited.count(edge_key(c, w))) creases.push_back(walk(c, w, id));
  // What remains are closed creases without a corner; start each at its lowest vertex index.
  for (std::size_t v = 0; v < points.size(); ++v)
    for (auto [w, id] : crease_neighbours_[v])
      if (!visited.count(edge_key(static_cast<int>(v), w))) {
        CreaseChain chain = walk(static_cast<int>(v), w, id);
        chain.has_corner_ends = false;
        creases.push_back(std::move(chain));
      }
}

SurfaceMesh make_surface_mesh(const Psc& psc, const Shell& shell) {
  SurfaceMesh surface;
  std::vector<SurfaceMesh::Vertex_index> vertices(psc.points.size());
  std::vector<char> used(psc.points.size(), 0);
  for (const auto& tri : shell.triangles)
    for (int v : tri)
      if (!used[v]) used[v] = 1, vertices[v] = surface.add_vertex(psc.points[v]);
  for (const auto& tri : shell.triangles) surface.add_face(vertices[tri[0]], vertices[tri[1]], vertices[tri[2]]);
  return surface;
}

}  // namespace fcm
