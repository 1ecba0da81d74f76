#pragma once
// One star S_v (paper section 3.1): the tetrahedra incident to v in the Delaunay triangulation of
// the points near v stretched by F_v (M_v = F_v^T F_v), i.e. Del_v(V) around v. Each cell keeps
// its M_v-circumcenter (in the original space) and M_v-circumradius, and whether it lies in the
// domain (the restriction of the star to Omega).
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "metric.h"

namespace aniso {

using TetKey = std::array<int, 4>;  // sorted vertex ids

// FNV-1a over the ids of a sorted cell or face key.
struct IdArrayHash {
  template <std::size_t N>
  std::size_t operator()(const std::array<int, N>& k) const {
    std::size_t h = 1469598103934665603ull;
    for (int v : k) h = (h ^ std::size_t(unsigned(v))) * 1099511628211ull;
    return h;
  }
};

TetKey make_key(int a, int b, int c, int d);

struct StarCell {
  TetKey key;
  Vec3 center;      // M_v-circumcenter c_v(tau)
  double radius;    // M_v-circumradius r_v(tau)
  bool in_domain;   // restricted to Omega (centroid inside)
};

struct Star {
  std::vector<StarCell> cells;   // every finite cell incident to the center
  std::vector<int> link;         // the other vertices of those cells
  bool exact = true;             // false when the neighbourhood search hit its cap
  double reach = 0;              // max over restricted cells of d_v(v, c) + r (M_v units)
  double hull_extent = 0;        // max d_v(v, u) over hull facets (v, u, w) off the surface

  // True when p lies strictly inside the M_v-circumball of one of the cells.
  bool in_conflict(const Vec3& p, const Metric& m) const;
};

// The M-circumcenter of four points (solves the stretched circumsphere); false if degenerate.
bool metric_circumcenter(const Vec3 p[4], const Metric& m, Vec3& center, double& radius);

}  // namespace aniso

namespace aniso {

// Section 3.2 measures of a tetrahedron in metric M: shortest edge e_M and sliverity ratio
// sigma_M = (Vol_M / e_M^3)^(1/3) (0.49 for the regular tetrahedron); and the mean-ratio quality
// of DESIGN.md 7, Q_M = (Vol_M / V_regular)^(2/3) / mean(l^2) (1 for the regular tetrahedron).
struct CellShape {
  double shortest_edge;
  double sliverity;
  double mean_ratio;
};
CellShape shape_in_metric(const Vec3 p[4], const Metric& m);

}  // namespace aniso
