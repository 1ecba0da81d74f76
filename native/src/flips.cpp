#include "flips.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include "geometry_types.h"
#include "psc.h"
#include "tet_quality.h"

namespace fcm {
namespace {

using Tet = std::array<int, 4>;

// A triangle by its sorted vertices; the hash reuses psc.h's edge key.
struct TriangleKey {
  std::array<int, 3> v;
  explicit TriangleKey(int a, int b, int c) : v{a, b, c} { std::sort(v.begin(), v.end()); }
  bool operator==(const TriangleKey& o) const { return v == o.v; }
};
struct TriangleKeyHash {
  std::size_t operator()(const TriangleKey& k) const {
    return std::hash<EdgeKey>()(edge_key(k.v[0], k.v[1])) ^ (static_cast<std::size_t>(k.v[2]) * 0x9E3779B97F4A7C15ull);
  }
};

class Flipper {
 public:
  Flipper(MeditMesh& mesh, const std::function<bool(int)>& patch_is_curved) : mesh_(mesh) {
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const int* f = &mesh.triangles[3 * t];
      fixed_triangles_.emplace(TriangleKey(f[0], f[1], f[2]), patch_is_curved(mesh.triangle_refs[t]));
      for (int k = 0; k < 3; ++k) fixed_edges_.insert(edge_key(f[k], f[(k + 1) % 3]));
    }
    for (std::size_t t = 0; t < mesh.tetrahedron_count(); ++t) {
      const int* v = &mesh.tetrahedra[4 * t];
      add({v[0], v[1], v[2], v[3]}, mesh.tetrahedron_refs[t]);
    }
  }

  long run() {
    std::deque<EdgeKey> work;
    for (const auto& [edge, around] : tets_of_edge_)
      if (around.size() == 3) work.push_back(edge);
    std::sort(work.begin(), work.end());  // the hash order must not decide the result
    long flips = 0;  // each flip removes a tet, so the loop ends
    while (!work.empty()) {
      EdgeKey edge = work.front();
      work.pop_front();
      auto it = tets_of_edge_.find(edge);
      if (it == tets_of_edge_.end() || it->second.size() != 3 || fixed_edges_.count(edge)) continue;
      std::array<int, 3> removed;
      std::copy(it->second.begin(), it->second.end(), removed.begin());
      if (!flip_3_2(edge, removed)) continue;
      ++flips;
      // The edges of the new tetrahedra lost or gained a tetrahedron: look at them again.
      for (int t : {static_cast<int>(tets_.size()) - 2, static_cast<int>(tets_.size()) - 1})
        for (const auto& e : kTetEdges) work.push_back(edge_key(tets_[t][e[0]], tets_[t][e[1]]));
    }
    write_back();
    return flips;
  }

 private:
  Point point(int v) const { return Point(mesh_.points[3 * v], mesh_.points[3 * v + 1], mesh_.points[3 * v + 2]); }

  // Smallest sine of the six dihedral angles: 0 for a flat tetrahedron, small for a sliver, a
  // needle or a cap alike.
  double quality(const Tet& t) const {
    auto [smallest, largest] = dihedral_range(point(t[0]), point(t[1]), point(t[2]), point(t[3]));
    return std::min(std::sin(smallest * M_PI / 180), std::sin(largest * M_PI / 180));
  }

  // Two boundary triangles, one of them curved: its tet10 mid-nodes would all move onto the CAD.
  bool is_cap(const Tet& t) const {
    int boundary = 0;
    bool curved = false;
    for (int k = 0; k < 4; ++k) {
      auto it = fixed_triangles_.find(TriangleKey(t[(k + 1) % 4], t[(k + 2) % 4], t[(k + 3) % 4]));
      if (it == fixed_triangles_.end()) continue;
      ++boundary;
      curved = curved || it->second;
    }
    return boundary >= 2 && curved;
  }

  void add(const Tet& t, int ref) {
    int id = static_cast<int>(tets_.size());
    tets_.push_back(t);
    refs_.push_back(ref);
    alive_.push_back(true);
    for (const auto& e : kTetEdges) tets_of_edge_[edge_key(t[e[0]], t[e[1]])].push_back(id);
  }

  void remove(int id) {
    alive_[id] = false;
    for (const auto& e : kTetEdges) {
      EdgeKey key = edge_key(tets_[id][e[0]], tets_[id][e[1]]);
      std::vector<int>& around = tets_of_edge_[key];
      around.erase(std::find(around.begin(), around.end(), id));
      if (around.empty()) tets_of_edge_.erase(key);
    }
  }

  // Replaces the three tetrahedra around the interior edge ab by two sharing the triangle of
  // the ring, if they fill the same space, keep one subdomain and are better.
  bool flip_3_2(EdgeKey edge, const std::array<int, 3>& removed) {
    const int a = static_cast<int>(edge >> 32), b = static_cast<int>(edge & 0xffffffffu);
    const int ref = refs_[removed[0]];
    std::vector<int> ring;
    for (int id : removed) {
      if (refs_[id] != ref) return false;
      for (int v : tets_[id])
        if (v != a && v != b && std::find(ring.begin(), ring.end(), v) == ring.end()) ring.push_back(v);
    }
    if (ring.size() != 3) return false;
    const Point pa = point(a), pb = point(b), c = point(ring[0]), d = point(ring[1]), e = point(ring[2]);
    CGAL::Orientation side_a = CGAL::orientation(c, d, e, pa), side_b = CGAL::orientation(c, d, e, pb);
    // ab must pierce the ring's triangle: a and b on opposite sides of its plane.
    if (side_a == CGAL::COPLANAR || side_b == CGAL::COPLANAR || side_a == side_b) return false;
    Tet upper = {ring[0], ring[1], ring[2], a}, lower = {ring[0], ring[1], ring[2], b};
    (side_a == CGAL::POSITIVE ? lower : upper)[0] = ring[1];
    (side_a == CGAL::POSITIVE ? lower : upper)[1] = ring[0];
    double before = HUGE_VAL;
    for (int id : removed) before = std::min(before, quality(tets_[id]));
    if (std::min(quality(upper), quality(lower)) <= before * (1 + 1e-9)) return false;
    if (is_cap(upper) || is_cap(lower)) return false;
    for (int id : removed) remove(id);
    add(upper, ref);
    add(lower, ref);
    return true;
  }

  void write_back() {
    mesh_.tetrahedra.clear();
    mesh_.tetrahedron_refs.clear();
    for (std::size_t id = 0; id < tets_.size(); ++id) {
      if (!alive_[id]) continue;
      mesh_.tetrahedra.insert(mesh_.tetrahedra.end(), tets_[id].begin(), tets_[id].end());
      mesh_.tetrahedron_refs.push_back(refs_[id]);
    }
  }

  MeditMesh& mesh_;
  std::unordered_map<TriangleKey, bool, TriangleKeyHash> fixed_triangles_;  // boundary and interface: curved?
  std::unordered_set<EdgeKey> fixed_edges_;
  std::vector<Tet> tets_;
  std::vector<int> refs_;
  std::vector<bool> alive_;
  std::unordered_map<EdgeKey, std::vector<int>> tets_of_edge_;
};

}  // namespace

long improve_by_flips(MeditMesh& mesh, const std::function<bool(int)>& patch_is_curved) {
  return Flipper(mesh, patch_is_curved).run();
}

}  // namespace fcm
