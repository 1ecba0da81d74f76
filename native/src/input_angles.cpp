#include "input_angles.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace fcm {
namespace {

double angle_degrees(const Vector& u, const Vector& v) {
  double denominator = std::sqrt(u.squared_length() * v.squared_length());
  if (denominator <= 0) return 0;
  return std::acos(std::clamp(u * v / denominator, -1.0, 1.0)) * 180 / M_PI;
}

// Interior dihedral angle at edge (a, b) of a closed outward shell, between triangle t, which
// runs a -> b, and triangle s on the other side.
double interior_angle(const std::vector<Point>& points, const std::array<int, 3>& t, const std::array<int, 3>& s, int a,
                      int b) {
  const int apex = s[0] + s[1] + s[2] - a - b;
  auto normal = [&](const std::array<int, 3>& tri) {
    return CGAL::cross_product(points[tri[1]] - points[tri[0]], points[tri[2]] - points[tri[0]]);
  };
  Vector nt = normal(t), ns = normal(s);
  double turn = angle_degrees(nt, ns);
  bool convex = nt * (points[apex] - points[a]) < 0;  // s bends away from t's outside
  return convex ? 180 - turn : 180 + turn;
}

void smallest_crease_angles(const Psc& psc, InputAngles& result) {
  for (const Shell& shell : psc.shells) {
    // Directed edge -> the shell triangle that runs along it.
    std::unordered_map<EdgeKey, int> along;
    auto directed = [](int a, int b) { return (static_cast<EdgeKey>(a) << 32) | static_cast<std::uint32_t>(b); };
    for (std::size_t t = 0; t < shell.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) along[directed(shell.triangles[t][k], shell.triangles[t][(k + 1) % 3])] = static_cast<int>(t);
    for (const auto& [a_b, t] : along) {
      int a = static_cast<int>(a_b >> 32), b = static_cast<int>(a_b & 0xffffffffu);
      if (a > b) continue;  // each edge once
      auto edge = psc.edges().find(edge_key(a, b));
      auto other = along.find(directed(b, a));
      if (edge == psc.edges().end() || edge->second.crease == 0 || other == along.end()) continue;
      double angle = interior_angle(psc.points, shell.triangles[t], shell.triangles[other->second], a, b);
      const int crease = edge->second.crease;
      if (static_cast<int>(result.crease_angles.size()) <= crease) result.crease_angles.resize(crease + 1, 180);
      double& sharpest = result.crease_angles[crease];
      if (std::abs(angle - 180) > std::abs(sharpest - 180)) sharpest = angle;
      if (angle < result.crease_angle) {
        result.crease_angle = angle;
        result.crease = edge->second.crease;
      }
    }
  }
}

// Triangles of one patch around a corner fall into sectors separated by creases; a sector's angle
// is the sum of its triangles' angles at the corner.
void smallest_corner_angles(const Psc& psc, InputAngles& result) {
  std::vector<std::vector<int>> triangles_at(psc.points.size());
  std::vector<bool> is_corner(psc.points.size(), false);
  for (int c : psc.corners) is_corner[c] = true;
  for (std::size_t t = 0; t < psc.triangle_vertices.size(); ++t)
    for (int v : psc.triangle_vertices[t])
      if (is_corner[v]) triangles_at[v].push_back(static_cast<int>(t));
  for (int c : psc.corners) {
    const std::vector<int>& around = triangles_at[c];
    std::vector<int> sector(around.size());
    std::iota(sector.begin(), sector.end(), 0);
    auto root = [&](int i) {
      while (sector[i] != i) i = sector[i] = sector[sector[i]];
      return i;
    };
    // Two triangles of one patch sharing a non-crease edge at c are in the same sector.
    for (std::size_t i = 0; i < around.size(); ++i)
      for (std::size_t j = i + 1; j < around.size(); ++j) {
        if (psc.triangle_patch[around[i]] != psc.triangle_patch[around[j]]) continue;
        for (int v : psc.triangle_vertices[around[i]]) {
          if (v == c) continue;
          const auto& other = psc.triangle_vertices[around[j]];
          if (std::find(other.begin(), other.end(), v) == other.end()) continue;
          if (psc.edges().at(edge_key(c, v)).crease == 0) sector[root(static_cast<int>(i))] = root(static_cast<int>(j));
        }
      }
    std::unordered_map<int, double> sector_angle;
    for (std::size_t i = 0; i < around.size(); ++i) {
      const auto& tri = psc.triangle_vertices[around[i]];
      int k = tri[0] == c ? 0 : tri[1] == c ? 1 : 2;
      sector_angle[root(static_cast<int>(i))] +=
          angle_degrees(psc.points[tri[(k + 1) % 3]] - psc.points[c], psc.points[tri[(k + 2) % 3]] - psc.points[c]);
    }
    for (const auto& [s, angle] : sector_angle)
      if (angle < result.corner_angle) {
        result.corner_angle = angle;
        result.corner = psc.point_refs[c];
      }
  }
}

}  // namespace

InputAngles smallest_input_angles(const Psc& psc) {
  InputAngles result;
  smallest_crease_angles(psc, result);
  smallest_corner_angles(psc, result);
  return result;
}

}  // namespace fcm
