#pragma once
// One star S_v (paper section 3.1): the tetrahedra incident to v in the Delaunay triangulation of
// the points near v stretched by F_v (M_v = F_v^T F_v), i.e. Del_v(V) around v. Each cell keeps
// its M_v-circumcenter (in the original space) and M_v-circumradius, and whether it lies in the
// domain (the restriction of the star to Omega: its M_v-circumcenter is inside, as Del|Omega).
// The star's restricted boundary facets are its facets through v whose dual Voronoi edge in M_v
// (a segment between two M_v-circumcenters, or a ray off the hull; F_v is linear, so it is a
// segment or ray in real space too) crosses the surface, each with its surface Delaunay ball.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "metric.h"

namespace aniso {

using TetKey = std::array<int, 4>;   // sorted vertex ids
using FaceKey = std::array<int, 3>;  // sorted vertex ids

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
FaceKey make_face_key(int a, int b, int c);

struct StarCell {
  TetKey key;
  Vec3 center;      // M_v-circumcenter c_v(tau)
  double radius;    // M_v-circumradius r_v(tau)
  bool in_domain;   // restricted to Omega (centroid inside)
};

struct StarFacet {
  FaceKey key;
  Vec3 surface_point;  // the crossing farthest from the facet: center of its surface Delaunay ball
  double radius;       // M_v distance from surface_point to the facet's vertices (the ball's radius)
  int patch;           // the patch crossed at surface_point
};

// A facet through the center on the hull of the star's local triangulation, in M_v-stretched
// coordinates: a point beyond it (or on its plane, inside its circumcircle) is in conflict with
// the infinite cell behind it, as Bowyer-Watson sees the outside of the hull.
struct HullFacet {
  Vec3 point;    // a vertex
  Vec3 normal;   // unit, outward
  Vec3 center;   // circumcenter of the facet
  double radius; // circumradius of the facet
};

struct Star {
  std::vector<StarCell> cells;   // every finite cell incident to the center
  std::vector<StarFacet> facets; // the restricted boundary facets through the center
  std::vector<HullFacet> hull;   // the hull facets through the center
  std::vector<int> link;         // the other vertices of those cells
  bool exact = true;             // false when the neighbourhood search hit its cap
  double reach = 0;              // max over restricted cells of d_v(v, c) + r (M_v units)
  double hull_extent = 0;        // max d_v(v, u) over hull facets (v, u, w) off the surface

  // True when p lies strictly inside the M_v-circumball of one of the cells or beyond a hull facet.
  bool in_conflict(const Vec3& p, const Metric& m) const;
};

// The hull facet (a, b, c) (stretched coordinates) of a cell whose fourth vertex is `apex`.
HullFacet hull_facet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& apex);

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
