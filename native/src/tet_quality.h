#pragma once
// Dihedral angles of one tetrahedron of the triangulation (degrees), shared by the optimisers.
#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry_types.h"

namespace fcm {

// (smallest, largest) dihedral angle of the tetrahedron (a, b, c, d).
inline std::pair<double, double> dihedral_range(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Point* p[4] = {&a, &b, &c, &d};
  static const int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  double lo = 180, hi = 0;
  for (const auto& e : kEdges) {
    Vector axis = *p[e[1]] - *p[e[0]];
    Vector nc = CGAL::cross_product(axis, *p[e[2]] - *p[e[0]]);
    Vector nd = CGAL::cross_product(axis, *p[e[3]] - *p[e[0]]);
    double den = std::sqrt(nc.squared_length() * nd.squared_length());
    double angle = den > 0 ? std::acos(std::clamp(nc * nd / den, -1.0, 1.0)) * 180 / M_PI : 0;
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
  return {lo, hi};
}

inline std::pair<double, double> dihedral_range(CellHandle c) {
  return dihedral_range(position(c->vertex(0)), position(c->vertex(1)), position(c->vertex(2)), position(c->vertex(3)));
}

// A cell that is part of the output mesh.
inline bool is_mesh_cell(CellHandle c) { return c->info().inside && !c->info().has_far_vertex; }

}  // namespace fcm
