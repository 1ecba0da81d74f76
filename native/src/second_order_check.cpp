#include "second_order_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace fcm {
namespace {

constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

struct TriangleHash {
  std::size_t operator()(const std::array<int, 3>& f) const {
    std::uint64_t h = std::uint32_t(f[0]);
    h = h * 0x9E3779B97F4A7C15ull ^ std::uint32_t(f[1]);
    h = h * 0x9E3779B97F4A7C15ull ^ std::uint32_t(f[2]);
    return std::size_t(h ^ (h >> 29));
  }
};

Point point_of(const MeditMesh& mesh, int v) {
  const double* x = &mesh.points[3 * v];
  return Point(x[0], x[1], x[2]);
}

// Barycentric sample points of the Jacobian check: the corners, face centres, 4 Gauss points,
// edge midpoints and centroid.
std::vector<std::array<double, 4>> jacobian_samples() {
  std::vector<std::array<double, 4>> samples;
  for (int i = 0; i < 4; ++i) {
    std::array<double, 4> l{0, 0, 0, 0};
    l[i] = 1;
    samples.push_back(l);
    std::array<double, 4> f{1.0 / 3, 1.0 / 3, 1.0 / 3, 1.0 / 3};
    f[i] = 0;
    samples.push_back(f);
    std::array<double, 4> gauss{0.1381966011250105, 0.1381966011250105, 0.1381966011250105, 0.1381966011250105};
    gauss[i] = 0.5854101966249685;
    samples.push_back(gauss);
  }
  for (const auto& e : kEdges) {
    std::array<double, 4> l{0, 0, 0, 0};
    l[e[0]] = l[e[1]] = 0.5;
    samples.push_back(l);
  }
  samples.push_back({0.25, 0.25, 0.25, 0.25});
  return samples;
}

// Smallest Jacobian determinant of a tet10 (corners p, mid-nodes m in kEdges order) over the
// samples, divided by the straight element's determinant (1 when nothing is curved).
double min_jacobian_ratio(const std::array<Point, 4>& p, const std::array<Point, 6>& m) {
  static const double g[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  static const std::vector<std::array<double, 4>> samples = jacobian_samples();
  double straight = CGAL::determinant(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
  double worst = HUGE_VAL;
  for (const auto& l : samples) {
    double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    auto add = [&](const Point& x, const double grad[3]) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) J[r][c] += x[r] * grad[c];
    };
    for (int i = 0; i < 4; ++i) {
      double grad[3] = {(4 * l[i] - 1) * g[i][0], (4 * l[i] - 1) * g[i][1], (4 * l[i] - 1) * g[i][2]};
      add(p[i], grad);
    }
    for (int k = 0; k < 6; ++k) {
      int i = kEdges[k][0], j = kEdges[k][1];
      double grad[3];
      for (int c = 0; c < 3; ++c) grad[c] = 4 * (l[j] * g[i][c] + l[i] * g[j][c]);
      add(m[k], grad);
    }
    double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                 J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    worst = std::min(worst, det / straight);
  }
  return worst;
}

double facet_angle(const Point& a, const Point& b, const Point& c, const Point& d) {
  // Interior dihedral at edge (a, b) between faces (a, b, c) and (a, b, d).
  Vector axis = b - a;
  Vector nc = CGAL::cross_product(axis, c - a), nd = CGAL::cross_product(axis, d - a);
  double den = std::sqrt(nc.squared_length() * nd.squared_length());
  return den > 0 ? std::acos(std::clamp(nc * nd / den, -1.0, 1.0)) * 180 / M_PI : 180;
}

}  // namespace

void add_second_order_statistics(const MeditMesh& mesh, const AabbDomain& domain, Statistics& statistics) {
  auto key = [](int a, int b) {
    return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
  };
  // The mid-nodes that curving moves: those of crease edges and of edges on curved patches (on a
  // plane the projection is the midpoint). A tet with none keeps a constant Jacobian.
  std::unordered_map<std::uint64_t, Point> curved_mid;
  for (std::size_t e = 0; e < mesh.edge_count(); ++e) {
    int a = mesh.edges[2 * e], b = mesh.edges[2 * e + 1];
    Point mid = CGAL::midpoint(point_of(mesh, a), point_of(mesh, b));
    curved_mid.emplace(key(a, b), domain.closest_point_on_crease(mid, mesh.edge_refs[e]));
  }
  std::unordered_map<std::array<int, 3>, int, TriangleHash> boundary_patch;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    std::array<int, 3> f = {mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]};
    int patch = mesh.triangle_refs[t];
    for (int k = 0; k < 3 && domain.patch_is_curved(patch); ++k) {
      int a = f[k], b = f[(k + 1) % 3];
      if (curved_mid.count(key(a, b))) continue;
      Point mid = CGAL::midpoint(point_of(mesh, a), point_of(mesh, b));
      curved_mid.emplace(key(a, b), domain.closest_point_on_patch(mid, patch));
    }
    std::sort(f.begin(), f.end());
    boundary_patch[f] = patch;
  }
  long inverted = 0, caps = 0;
  double worst = HUGE_VAL;
  for (std::size_t t = 0; t < mesh.tetrahedron_count(); ++t) {
    std::array<int, 4> v;
    std::array<Point, 4> p;
    for (int k = 0; k < 4; ++k) v[k] = mesh.tetrahedra[4 * t + k], p[k] = point_of(mesh, v[k]);
    std::array<Point, 6> m;
    bool curved = false;
    for (int k = 0; k < 6; ++k) {
      auto it = curved_mid.find(key(v[kEdges[k][0]], v[kEdges[k][1]]));
      curved |= it != curved_mid.end();
      m[k] = it != curved_mid.end() ? it->second : CGAL::midpoint(p[kEdges[k][0]], p[kEdges[k][1]]);
    }
    double ratio = curved ? min_jacobian_ratio(p, m) : 1.0;
    worst = std::min(worst, ratio);
    inverted += ratio <= 0;
    // Boundary faces of this tet: face opposite k.
    int patch_of[4];
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f = {v[(k + 1) % 4], v[(k + 2) % 4], v[(k + 3) % 4]};
      std::sort(f.begin(), f.end());
      auto it = boundary_patch.find(f);
      patch_of[k] = it == boundary_patch.end() ? 0 : it->second;
    }
    bool cap = false;
    for (int i = 0; i < 4 && !cap; ++i)
      for (int j = i + 1; j < 4 && !cap; ++j) {
        if (!patch_of[i] || !patch_of[j]) continue;
        if (!domain.patch_is_curved(patch_of[i]) && !domain.patch_is_curved(patch_of[j])) continue;
        int k = 0;
        while (k == i || k == j) ++k;
        int l = 6 - i - j - k;
        cap = patch_of[i] == patch_of[j] || facet_angle(p[k], p[l], p[j], p[i]) > 135;
      }
    caps += cap;
  }
  statistics.set("boundary_caps", static_cast<double>(caps));
  statistics.set("tet10_inverted", static_cast<double>(inverted));
  statistics.set("tet10_min_jacobian_ratio", mesh.tetrahedron_count() ? worst : 0);
}

}  // namespace fcm
