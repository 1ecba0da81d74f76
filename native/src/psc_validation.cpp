// PSC validation (README "PSC validation"): every check names the faces or edges at fault so the
// user can find them in FreeCAD. Combinatorial checks run on the raw arrays first, because
// OpenMesh cannot even represent a non-manifold or inconsistently oriented surface.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "fcm/input_error.h"
#include "fcm/mesher.h"
#include "psc.h"

namespace fcm {
namespace {

[[noreturn]] void geometry_error(const std::string& message) {
  throw InputError(InputErrorKind::geometry, message);
}

std::string triangle_name(const MeditMesh& in, int t) {
  return "triangle " + std::to_string(t + 1) + " of " + face_name(in.triangle_refs[t]);
}

std::string vertex_pair(int a, int b) { return "(" + std::to_string(a + 1) + " " + std::to_string(b + 1) + ")"; }

struct EdgeUse {
  int triangle;
  bool forward;  // used as (min -> max)
};

using EdgeKey = std::uint64_t;
EdgeKey edge_key(int a, int b) {
  return (static_cast<EdgeKey>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

std::unordered_map<EdgeKey, std::vector<EdgeUse>> collect_edge_uses(const MeditMesh& in) {
  std::unordered_map<EdgeKey, std::vector<EdgeUse>> uses;
  uses.reserve(3 * in.triangle_count());
  for (std::size_t t = 0; t < in.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = in.triangles[3 * t + k], b = in.triangles[3 * t + (k + 1) % 3];
      uses[edge_key(a, b)].push_back({static_cast<int>(t), a < b});
    }
  return uses;
}

void check_tags_and_indices(const MeditMesh& in) {
  if (in.triangle_count() == 0) geometry_error("the input has no triangles");
  for (std::size_t t = 0; t < in.triangle_count(); ++t) {
    const int* v = &in.triangles[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
      geometry_error(triangle_name(in, static_cast<int>(t)) + " repeats a vertex");
  }
}

void check_untagged(const MeditMesh& in, const std::unordered_map<EdgeKey, std::vector<EdgeUse>>& uses) {
  for (std::size_t t = 0; t < in.triangle_count(); ++t) {
    if (in.triangle_refs[t] > 0) continue;
    std::string neighbours;
    for (int k = 0; k < 3; ++k)
      for (const EdgeUse& use : uses.at(edge_key(in.triangles[3 * t + k], in.triangles[3 * t + (k + 1) % 3])))
        if (use.triangle != static_cast<int>(t) && in.triangle_refs[use.triangle] > 0 &&
            neighbours.find(face_name(in.triangle_refs[use.triangle])) == std::string::npos)
          neighbours += " " + face_name(in.triangle_refs[use.triangle]);
    geometry_error("triangle " + std::to_string(t + 1) + " has no patch tag (ref " + std::to_string(in.triangle_refs[t]) +
                   ")" + (neighbours.empty() ? "" : "; it borders" + neighbours));
  }
}

void check_edges_closed_manifold_oriented(const MeditMesh& in,
                                          const std::unordered_map<EdgeKey, std::vector<EdgeUse>>& uses) {
  std::vector<int> inconsistent_edges(in.triangle_count(), 0);
  std::vector<EdgeKey> keys;
  keys.reserve(uses.size());
  for (const auto& entry : uses) keys.push_back(entry.first);
  std::sort(keys.begin(), keys.end());  // report the same edge on every run
  for (EdgeKey key : keys) {
    const std::vector<EdgeUse>& list = uses.at(key);
    int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (list.size() == 1)
      geometry_error("the surface is open: edge " + vertex_pair(a, b) + " of " + triangle_name(in, list[0].triangle) +
                     " has no neighbouring triangle");
    if (list.size() > 2) {
      std::string faces;
      for (const EdgeUse& use : list) faces += " " + face_name(in.triangle_refs[use.triangle]);
      geometry_error("non-manifold edge " + vertex_pair(a, b) + " shared by " + std::to_string(list.size()) +
                     " triangles, on" + faces);
    }
    if (list[0].forward == list[1].forward) {
      ++inconsistent_edges[list[0].triangle];
      ++inconsistent_edges[list[1].triangle];
    }
  }
  auto worst = std::max_element(inconsistent_edges.begin(), inconsistent_edges.end());
  if (*worst > 0)
    geometry_error("inconsistent orientation: " + triangle_name(in, static_cast<int>(worst - inconsistent_edges.begin())) +
                   " is flipped relative to " + std::to_string(*worst) + " of its neighbours");
}

// Around a manifold vertex the incident triangles form one fan; more than one fan means the
// surface pinches there (two sheets touching at a point).
void check_manifold_vertices(const MeditMesh& in) {
  std::size_t n = in.vertex_count();
  std::vector<std::vector<int>> incident(n);
  for (std::size_t t = 0; t < in.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) incident[in.triangles[3 * t + k]].push_back(static_cast<int>(t));
  for (std::size_t v = 0; v < n; ++v) {
    const std::vector<int>& fan = incident[v];
    if (fan.empty()) continue;
    // Union-find over the fan: triangles sharing an edge (v, w) are joined.
    std::vector<int> parent(fan.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::unordered_map<int, int> first_with_neighbour;
    for (std::size_t i = 0; i < fan.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        int w = in.triangles[3 * fan[i] + k];
        if (w == static_cast<int>(v)) continue;
        auto [it, inserted] = first_with_neighbour.emplace(w, static_cast<int>(i));
        if (!inserted) parent[find(static_cast<int>(i))] = find(it->second);
      }
    int roots = 0;
    for (std::size_t i = 0; i < fan.size(); ++i) roots += find(static_cast<int>(i)) == static_cast<int>(i);
    if (roots > 1)
      geometry_error("non-manifold vertex " + std::to_string(v + 1) + ": " + std::to_string(roots) +
                     " separate surface sheets meet there (" + triangle_name(in, fan[0]) + ")");
  }
}

void check_geometry(const Psc& psc) {
  CGAL::Bbox_3 box;
  for (const Point& p : psc.points) box += p.bbox();
  double diagonal2 = CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                     CGAL::square(box.zmax() - box.zmin());
  double volume6 = 0;
  for (std::size_t t = 0; t < psc.triangles.size(); ++t) {
    const Triangle& tri = psc.triangles[t];
    if (tri.squared_area() <= 1e-24 * diagonal2 * diagonal2)
      geometry_error("degenerate (zero-area) triangle " + std::to_string(t + 1) + " of " + face_name(psc.triangle_patch[t]));
    volume6 += CGAL::scalar_product(tri[0] - CGAL::ORIGIN, CGAL::cross_product(tri[1] - CGAL::ORIGIN, tri[2] - CGAL::ORIGIN));
  }
  if (!(volume6 > 0))
    geometry_error("the surface encloses a negative volume (" + std::to_string(volume6 / 6) +
                   "): its triangles must be oriented with outward normals");

  SurfaceMesh surface = make_surface_mesh(psc);
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(surface, std::back_inserter(pairs));
  if (!pairs.empty()) {
    auto [f, g] = *std::min_element(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
      return std::minmax(std::size_t(x.first), std::size_t(x.second)) < std::minmax(std::size_t(y.first), std::size_t(y.second));
    });
    geometry_error("self-intersection: triangle " + std::to_string(std::size_t(f) + 1) + " of " +
                   face_name(psc.triangle_patch[f]) + " intersects triangle " + std::to_string(std::size_t(g) + 1) + " of " +
                   face_name(psc.triangle_patch[g]) + " (" + std::to_string(pairs.size()) + " intersecting pairs)");
  }

  for (auto e : psc.mesh.edges()) {
    int left = psc.mesh.property(psc.patch_id, psc.mesh.face_handle(psc.mesh.halfedge_handle(e, 0)));
    int right = psc.mesh.property(psc.patch_id, psc.mesh.face_handle(psc.mesh.halfedge_handle(e, 1)));
    if (left != right && psc.mesh.property(psc.crease_id, e) == 0) {
      auto h = psc.mesh.halfedge_handle(e, 0);
      geometry_error("the edge " + vertex_pair(psc.mesh.from_vertex_handle(h).idx(), psc.mesh.to_vertex_handle(h).idx()) +
                     " between " + face_name(left) + " and " + face_name(right) + " is not tagged as a crease (Edges section)");
    }
  }
}

}  // namespace

Psc build_validated_psc(const MeditMesh& input) {
  check_tags_and_indices(input);
  auto uses = collect_edge_uses(input);
  check_untagged(input, uses);
  check_edges_closed_manifold_oriented(input, uses);
  check_manifold_vertices(input);
  Psc psc(input);
  check_geometry(psc);
  return psc;
}

void validate_psc(const MeditMesh& surface) { build_validated_psc(surface); }

}  // namespace fcm
