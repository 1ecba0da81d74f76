// PSC validation (README "PSC validation"): every check names the faces, edges or solids at fault
// so the user can find them in FreeCAD. The combinatorial checks run on each subdomain's shell
// (its patches, oriented outward of it): a shell must be closed, 2-manifold and consistently
// oriented even where the whole surface is not (creases shared by 3 or 4 patches of several
// solids). OpenMesh then holds each shell as a TriMesh, which refuses any remaining complex edge.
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

// "" for a single solid, so its messages read as before; " of Solid2" otherwise.
std::string of_solid(const Shell& shell, std::size_t shell_count) {
  return shell_count > 1 ? " of " + solid_name(shell.subdomain) : "";
}

struct EdgeUse {
  int triangle;  // shell triangle
  bool forward;  // used as (min -> max)
};

std::unordered_map<EdgeKey, std::vector<EdgeUse>> collect_edge_uses(const Shell& shell) {
  std::unordered_map<EdgeKey, std::vector<EdgeUse>> uses;
  uses.reserve(3 * shell.triangles.size());
  for (std::size_t t = 0; t < shell.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = shell.triangles[t][k], b = shell.triangles[t][(k + 1) % 3];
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

void check_untagged(const MeditMesh& in) {
  std::unordered_map<EdgeKey, std::vector<int>> triangles_of_edge;
  for (std::size_t t = 0; t < in.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k)
      triangles_of_edge[edge_key(in.triangles[3 * t + k], in.triangles[3 * t + (k + 1) % 3])].push_back(static_cast<int>(t));
  for (std::size_t t = 0; t < in.triangle_count(); ++t) {
    if (in.triangle_refs[t] > 0) continue;
    std::string neighbours;
    for (int k = 0; k < 3; ++k)
      for (int other : triangles_of_edge.at(edge_key(in.triangles[3 * t + k], in.triangles[3 * t + (k + 1) % 3])))
        if (other != static_cast<int>(t) && in.triangle_refs[other] > 0 &&
            neighbours.find(face_name(in.triangle_refs[other])) == std::string::npos)
          neighbours += " " + face_name(in.triangle_refs[other]);
    geometry_error("triangle " + std::to_string(t + 1) + " has no patch tag (ref " + std::to_string(in.triangle_refs[t]) +
                   ")" + (neighbours.empty() ? "" : "; it borders" + neighbours));
  }
}

void check_shell_edges(const MeditMesh& in, const Shell& shell, const std::string& solid) {
  auto uses = collect_edge_uses(shell);
  auto name = [&](int shell_triangle) { return triangle_name(in, shell.triangle_index[shell_triangle]); };
  std::vector<int> inconsistent_edges(shell.triangles.size(), 0);
  std::vector<EdgeKey> keys;
  keys.reserve(uses.size());
  for (const auto& entry : uses) keys.push_back(entry.first);
  std::sort(keys.begin(), keys.end());  // report the same edge on every run
  for (EdgeKey key : keys) {
    const std::vector<EdgeUse>& list = uses.at(key);
    int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (list.size() == 1)
      geometry_error("the surface" + solid + " is open: edge " + vertex_pair(a, b) + " of " + name(list[0].triangle) +
                     " has no neighbouring triangle");
    if (list.size() > 2) {
      std::string faces;
      for (const EdgeUse& use : list) faces += " " + face_name(in.triangle_refs[shell.triangle_index[use.triangle]]);
      geometry_error("non-manifold edge " + vertex_pair(a, b) + solid + " shared by " + std::to_string(list.size()) +
                     " triangles, on" + faces);
    }
    if (list[0].forward == list[1].forward) {
      ++inconsistent_edges[list[0].triangle];
      ++inconsistent_edges[list[1].triangle];
    }
  }
  auto worst = std::max_element(inconsistent_edges.begin(), inconsistent_edges.end());
  if (*worst > 0)
    geometry_error("inconsistent orientation" + solid + ": " + name(static_cast<int>(worst - inconsistent_edges.begin())) +
                   " is flipped relative to " + std::to_string(*worst) + " of its neighbours");
}

// Around a manifold vertex the incident triangles form one fan; more than one fan means the
// shell pinches there (two sheets touching at a point).
void check_shell_vertices(const MeditMesh& in, const Shell& shell, const std::string& solid) {
  std::unordered_map<int, std::vector<int>> incident;
  for (std::size_t t = 0; t < shell.triangles.size(); ++t)
    for (int v : shell.triangles[t]) incident[v].push_back(static_cast<int>(t));
  std::vector<int> vertices;
  for (const auto& entry : incident) vertices.push_back(entry.first);
  std::sort(vertices.begin(), vertices.end());
  for (int v : vertices) {
    const std::vector<int>& fan = incident[v];
    // Union-find over the fan: triangles sharing an edge (v, w) are joined.
    std::vector<int> parent(fan.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::unordered_map<int, int> first_with_neighbour;
    for (std::size_t i = 0; i < fan.size(); ++i)
      for (int w : shell.triangles[fan[i]]) {
        if (w == v) continue;
        auto [it, inserted] = first_with_neighbour.emplace(w, static_cast<int>(i));
        if (!inserted) parent[find(static_cast<int>(i))] = find(it->second);
      }
    int roots = 0;
    for (std::size_t i = 0; i < fan.size(); ++i) roots += find(static_cast<int>(i)) == static_cast<int>(i);
    if (roots > 1)
      geometry_error("non-manifold vertex " + std::to_string(v + 1) + solid + ": " + std::to_string(roots) +
                     " separate surface sheets meet there (" + triangle_name(in, shell.triangle_index[fan[0]]) + ")");
  }
}

// The checks above leave a valid 2-manifold shell; OpenMesh holding it is the proof.
void check_shell_in_openmesh(const MeditMesh& in, const Shell& shell, const std::string& solid) {
  PscMesh mesh;
  std::unordered_map<int, PscMesh::VertexHandle> handle;
  for (const auto& tri : shell.triangles)
    for (int v : tri)
      if (!handle.count(v)) handle[v] = mesh.add_vertex(PscMesh::Point(in.points[3 * v], in.points[3 * v + 1], in.points[3 * v + 2]));
  for (std::size_t t = 0; t < shell.triangles.size(); ++t) {
    const auto& tri = shell.triangles[t];
    if (!mesh.add_face(handle[tri[0]], handle[tri[1]], handle[tri[2]]).is_valid())
      geometry_error(triangle_name(in, shell.triangle_index[t]) + " makes the surface" + solid + " non-manifold");
  }
}

void check_geometry(const Psc& psc) {
  CGAL::Bbox_3 box;
  for (const Point& p : psc.points) box += p.bbox();
  double diagonal2 = CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                     CGAL::square(box.zmax() - box.zmin());
  for (std::size_t t = 0; t < psc.triangles.size(); ++t)
    if (psc.triangles[t].squared_area() <= 1e-24 * diagonal2 * diagonal2)
      geometry_error("degenerate (zero-area) triangle " + std::to_string(t + 1) + " of " + face_name(psc.triangle_patch[t]));

  for (const Shell& shell : psc.shells) {
    std::string solid = of_solid(shell, psc.shells.size());
    double volume6 = 0;
    for (const auto& tri : shell.triangles)
      volume6 += CGAL::scalar_product(psc.points[tri[0]] - CGAL::ORIGIN,
                                      CGAL::cross_product(psc.points[tri[1]] - CGAL::ORIGIN, psc.points[tri[2]] - CGAL::ORIGIN));
    if (!(volume6 > 0))
      geometry_error("the surface" + solid + " encloses a negative volume (" + std::to_string(volume6 / 6) +
                     "): its triangles must be oriented with outward normals");

    SurfaceMesh surface = make_surface_mesh(psc, shell);
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(surface, std::back_inserter(pairs));
    if (!pairs.empty()) {
      auto [f, g] = *std::min_element(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
        return std::minmax(std::size_t(x.first), std::size_t(x.second)) < std::minmax(std::size_t(y.first), std::size_t(y.second));
      });
      int tf = shell.triangle_index[std::size_t(f)], tg = shell.triangle_index[std::size_t(g)];
      geometry_error("self-intersection" + solid + ": triangle " + std::to_string(tf + 1) + " of " +
                     face_name(psc.triangle_patch[tf]) + " intersects triangle " + std::to_string(tg + 1) + " of " +
                     face_name(psc.triangle_patch[tg]) + " (" + std::to_string(pairs.size()) + " intersecting pairs)");
    }
  }

  std::vector<EdgeKey> keys;
  for (const auto& entry : psc.edges()) keys.push_back(entry.first);
  std::sort(keys.begin(), keys.end());
  for (EdgeKey key : keys) {
    const Psc::SurfaceEdge& edge = psc.edges().at(key);
    if (edge.crease != 0) continue;
    int first = psc.triangle_patch[edge.triangles.front()];
    for (int t : edge.triangles)
      if (psc.triangle_patch[t] != first)
        geometry_error("the edge " + vertex_pair(static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)) +
                       " between " + face_name(first) + " and " + face_name(psc.triangle_patch[t]) +
                       " is not tagged as a crease (Edges section)");
  }
}

}  // namespace

Psc build_validated_psc(const MeditMesh& input) {
  check_tags_and_indices(input);
  check_untagged(input);
  std::vector<Shell> shells = make_shells(input, read_patch_sides(input));
  for (const Shell& shell : shells) {
    std::string solid = of_solid(shell, shells.size());
    check_shell_edges(input, shell, solid);
    check_shell_vertices(input, shell, solid);
    check_shell_in_openmesh(input, shell, solid);
  }
  Psc psc(input);
  check_geometry(psc);
  return psc;
}

void validate_psc(const MeditMesh& surface) { build_validated_psc(surface); }

}  // namespace fcm
