#pragma once
// Dihedral angles of one tetrahedron of the triangulation (degrees), shared by the optimisers.
#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry_types.h"

namespace fcm {

// The six edges of a tetrahedron (two corners), each with the two opposite corners.
inline constexpr int kTetEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};

// (smallest, largest) dihedral angle of the tetrahedron (a, b, c, d). The angle falls as its cosine
// rises, so only the extreme cosines go through acos (the hottest call of the optimisers); a
// degenerate edge counts as angle 0 (cosine 1).
inline std::pair<double, double> dihedral_range(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Point* p[4] = {&a, &b, &c, &d};
  double largest_cosine = -1, smallest_cosine = 1;
  for (const auto& e : kTetEdges) {
    Vector axis = *p[e[1]] - *p[e[0]];
    Vector nc = CGAL::cross_product(axis, *p[e[2]] - *p[e[0]]);
    Vector nd = CGAL::cross_product(axis, *p[e[3]] - *p[e[0]]);
    double den = std::sqrt(nc.squared_length() * nd.squared_length());
    double cosine = den > 0 ? std::clamp(nc * nd / den, -1.0, 1.0) : 1.0;
    largest_cosine = std::max(largest_cosine, cosine);
    smallest_cosine = std::min(smallest_cosine, cosine);
  }
  return {std::acos(largest_cosine) * 180 / M_PI, std::acos(smallest_cosine) * 180 / M_PI};
}

// Dihedral angle (degrees) of the tetrahedron (a, b, c, d) at its edge ab.
inline double dihedral_at_edge(const Point& a, const Point& b, const Point& c, const Point& d) {
  Vector axis = b - a;
  Vector nc = CGAL::cross_product(axis, c - a), nd = CGAL::cross_product(axis, d - a);
  double den = std::sqrt(nc.squared_length() * nd.squared_length());
  return den > 0 ? std::acos(std::clamp(nc * nd / den, -1.0, 1.0)) * 180 / M_PI : 0;
}

// Cached in the cell: every change of a vertex position rebuilds the cell infos of its star
// (RestrictedDelaunay::label_cells resets them; relocation_undo_test checks moves in place).
inline std::pair<double, double> dihedral_range(CellHandle c) {
  std::pair<double, double>& cached = c->info().dihedrals;
  if (std::isnan(cached.first))
    cached = dihedral_range(position(c->vertex(0)), position(c->vertex(1)), position(c->vertex(2)), position(c->vertex(3)));
  return cached;
}

// A cell that is part of the output mesh.
inline bool is_mesh_cell(CellHandle c) { return c->info().inside && !c->info().has_far_vertex; }

}  // namespace fcm
