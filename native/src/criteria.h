#pragma once
// Bad-element tests of paper 2.2 / 2.4.1 for restricted facets and restricted cells.
#include "geometry_types.h"
#include "restricted_delaunay.h"

namespace fcm {

struct Criteria {
  double max_size;
  double min_size;
  double facet_distance;
  double facet_radius_edge;
  double cell_radius_edge;
};

enum class Defect { none, size, approximation, shape, topology, flat, cap };

struct Assessment {
  Defect defect = Defect::none;
  double priority = 0;       // larger first
  double shortest_edge = 0;  // for the min_size guard
  bool bad() const { return defect != Defect::none; }
  bool guarded(const Criteria& c) const { return shortest_edge < c.min_size; }
  int cap_facet = -1;        // Defect::cap: the restricted facet whose surface center refines it
};

// Interior dihedral angle (degrees) of cell c at the edge shared by its facets i and j.
double dihedral_between_facets(CellHandle c, int i, int j);
// A cap (second-order killer): an inside cell with two restricted facets that would both curve
// onto the CAD, i.e. on one curved patch, or on curved patches nearly flat to each other (> 135
// degrees). Returns the index of the largest of those facets, -1 if the cell is no cap.
int cap_facet(const RestrictedDelaunay& rd, CellHandle c);

// A restricted facet (c, i); must only be called when c->info().facets[i].restricted().
Assessment assess_facet(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i);
// A restricted (inside) finite cell.
Assessment assess_cell(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c);

}  // namespace fcm
