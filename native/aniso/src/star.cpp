#include "star.h"

#include <algorithm>
#include <cmath>

namespace aniso {

TetKey make_key(int a, int b, int c, int d) {
  TetKey k{a, b, c, d};
  std::sort(k.begin(), k.end());
  return k;
}

FaceKey make_face_key(int a, int b, int c) {
  FaceKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

bool Star::in_conflict(const Vec3& p, const Metric& m) const {
  for (const StarCell& cell : cells)
    if (m.length(p - cell.center) < cell.radius * (1.0 - 1e-12)) return true;
  if (hull.empty()) return false;
  Vec3 q = m.stretched(p);
  for (const HullFacet& facet : hull) {
    // The plane test with a tolerance: sites on a planar patch are on it up to rounding.
    double above = (q - facet.point).dot(facet.normal), tolerance = 1e-9 * facet.radius;
    if (above > tolerance || (above > -tolerance && (q - facet.center).norm() < facet.radius)) return true;
  }
  return false;
}

HullFacet hull_facet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& apex) {
  Vec3 u = b - a, v = c - a, n = u.cross(v);
  // Circumcenter of the triangle: a + (|u|^2 (v x n) + |v|^2 (n x u)) / (2 |n|^2).
  Vec3 center = a + (u.squaredNorm() * v.cross(n) + v.squaredNorm() * n.cross(u)) / (2.0 * n.squaredNorm());
  if (n.dot(apex - a) > 0) n = -n;
  return {a, n.normalized(), center, (center - a).norm()};
}

bool metric_circumcenter(const Vec3 p[4], const Metric& m, Vec3& center, double& radius) {
  // In stretched coordinates q = F p: 2 (q_i - q_0) . x = |q_i - q_0|^2, x = c' - q_0.
  Vec3 q0 = m.stretched(p[0]);
  Mat3 a;
  Vec3 b;
  for (int i = 1; i < 4; ++i) {
    Vec3 d = m.stretched(p[i]) - q0;
    a.row(i - 1) = 2.0 * d.transpose();
    b(i - 1) = d.squaredNorm();
  }
  double scale = a.cwiseAbs().maxCoeff();
  if (!(std::abs(a.determinant()) > 1e-14 * scale * scale * scale)) return false;
  Vec3 x = a.partialPivLu().solve(b);
  radius = x.norm();
  center = m.inverse_stretch() * (x + q0);
  return std::isfinite(radius);
}

}  // namespace aniso

namespace aniso {

CellShape shape_in_metric(const Vec3 p[4], const Metric& m) {
  double shortest = 1e300, mean_square = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      double l = m.length(p[j] - p[i]);
      shortest = std::min(shortest, l);
      mean_square += l * l / 6.0;
    }
  double volume = std::abs((p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0])) / 6.0 *
                  std::sqrt(m.determinant());
  const double regular_volume = 1.0 / (6.0 * std::sqrt(2.0));
  return {shortest, std::cbrt(volume / (shortest * shortest * shortest)),
          std::pow(volume / regular_volume, 2.0 / 3.0) / mean_square};
}

}  // namespace aniso
