#pragma once
// What the optimizers of the merged mesh (metric_flips.h, metric_smoothing.h) share with the
// statistics: Q_M of one tetrahedron as DESIGN.md 7 and the STATS measure it, the mean-ratio
// quality in the metric of its vertex of largest determinant (the finest one), so they agree on
// what "better" means; and their sweep loop.
#include "metric.h"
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
