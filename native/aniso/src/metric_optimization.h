#pragma once
// What the optimizers of the merged mesh (metric_collapse.h, metric_flips.h, metric_smoothing.h)
// share with the statistics: Q_M of one tetrahedron as DESIGN.md 7 and the STATS measure it, the
// mean-ratio quality in the metric of its vertex of largest determinant (the finest one), so they
// agree on what "better" means; the mesh's points and tets with their metric; and their sweep loop.
#include <array>
#include <vector>

#include "fcm/medit_mesh.h"
#include "metric.h"
#include "metric_field.h"
#include "star.h"

namespace aniso {

// The quality the optimizers aim every cell at and never push a cell under: the UGAWG bound 0.49
// plus a margin, since they measure in the field they are given (interpolated from a background
// mesh) while a benchmark may measure in the analytic metric (cube-linear: 0.4897 at 0.49).
constexpr double kGoodQuality = 0.5;

inline double quality_in_metric(const Vec3 p[4], const Metric* const m[4]) {
  const Metric* finest = m[0];
  for (int i = 1; i < 4; ++i)
    if (m[i]->determinant() > finest->determinant()) finest = m[i];
  return shape_in_metric(p, *finest).mean_ratio;
}

inline Vec3 point_of(const fcm::MeditMesh& mesh, int i) {
  auto k = 3 * std::size_t(i);
  return {mesh.points[k], mesh.points[k + 1], mesh.points[k + 2]};
}

// Six times the signed volume of (a, b, c, d).
inline double orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}

// The merged mesh as the flips and collapses edit it: its points with their metric, and its tets.
struct MeshInMetric {
  using Tet = std::array<int, 4>;
  std::vector<Vec3> points;
  std::vector<Metric> metrics;
  std::vector<Tet> tets;

  MeshInMetric(const fcm::MeditMesh& mesh, const MetricField& field) {
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
      points.push_back(point_of(mesh, int(i)));
      metrics.push_back(field.at(points.back()));
    }
    for (std::size_t t = 0; t < mesh.tetrahedron_count(); ++t)
      tets.push_back({mesh.tetrahedra[4 * t], mesh.tetrahedra[4 * t + 1], mesh.tetrahedra[4 * t + 2], mesh.tetrahedra[4 * t + 3]});
  }

  double orientation_of(const Tet& t) const {
    return orientation(points[std::size_t(t[0])], points[std::size_t(t[1])], points[std::size_t(t[2])],
                       points[std::size_t(t[3])]);
  }

  double quality(const Tet& t) const {
    Vec3 p[4];
    const Metric* m[4];
    for (int i = 0; i < 4; ++i) p[i] = points[std::size_t(t[i])], m[i] = &metrics[std::size_t(t[i])];
    return quality_in_metric(p, m);
  }
};

// Calls `sweep` (which returns how many changes it made) at most `passes` times, stopping at the
// first that changes nothing; returns the total.
template <typename Sweep>
long sweep_until_settled(int passes, Sweep sweep) {
  long changes = 0;
  for (int pass = 0; pass < passes; ++pass) {
    long made = sweep();
    changes += made;
    if (made == 0) break;
  }
  return changes;
}

}  // namespace aniso
