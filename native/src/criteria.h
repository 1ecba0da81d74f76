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

enum class Defect { none, size, approximation, shape, topology, flat };

struct Assessment {
  Defect defect = Defect::none;
  double priority = 0;       // larger first
  double shortest_edge = 0;  // for the min_size guard
  bool bad() const { return defect != Defect::none; }
  bool guarded(const Criteria& c) const { return shortest_edge < c.min_size; }
};

// A restricted facet (c, i); must only be called when c->info().facets[i].restricted().
Assessment assess_facet(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i);
// A restricted (inside) finite cell.
Assessment assess_cell(const Criteria& criteria, CellHandle c);

}  // namespace fcm
