#pragma once
// Bad-element tests of paper 2.2 / 2.4.1 for restricted facets and restricted cells.
#include <memory>
#include <vector>

#include "fcm/mesher.h"
#include "geometry_types.h"
#include "psc.h"
#include "restricted_delaunay.h"

namespace fcm {

class BackgroundSizes;

// The maximum edge length on every feature, from max_size and the mesh regions. A size reaches
// down the dimensions: a solid's size bounds its cells, the facets of its patches, their creases
// and corners; a face's bounds its facets, creases and corners; an edge's its crease and ends.
// The background field (--size-field), if any, bounds every edge further by its value at the
// edge's midpoint.
class SizeField {
 public:
  SizeField() = default;
  // Throws InputError(parameter) for a region naming an entity the PSC does not have.
  SizeField(const Psc& psc, double max_size, const std::vector<LocalSize>& regions, const SizeSamples& field = {});

  double cell(int subdomain) const { return lookup(by_subdomain_, subdomain); }
  double facet(int patch) const { return lookup(by_patch_, patch); }
  double crease(int crease_id) const { return lookup(by_crease_, crease_id); }
  double corner(int psc_vertex) const { return lookup(by_corner_, psc_vertex); }
  // Smallest size anywhere, the background field's included.
  double smallest() const { return smallest_; }

  // The background field at x; infinite without one.
  double at(const Point& x) const;
  const BackgroundSizes* background() const { return background_.get(); }
  // Whether an element (its `count` corners, its longest edge of squared length `longest2`) is too
  // big: the longest edge above entity_size, or an edge longer than the field at its midpoint.
  // The field is only queried when its smallest size cannot decide, so without a field this is
  // the plain entity test.
  bool exceeded(double longest2, double entity_size, const Point* corners, int count) const {
    if (longest2 > entity_size * entity_size) return true;
    return background_ && longest2 > field_smallest_ * field_smallest_ && field_exceeded(corners, count);
  }

 private:
  bool field_exceeded(const Point* corners, int count) const;
  double lookup(const std::vector<double>& sizes, int index) const {
    return index >= 0 && static_cast<std::size_t>(index) < sizes.size() ? sizes[index] : max_size_;
  }
  double max_size_ = HUGE_VAL, smallest_ = HUGE_VAL, field_smallest_ = HUGE_VAL;
  std::vector<double> by_subdomain_, by_patch_, by_crease_, by_corner_;
  std::shared_ptr<const BackgroundSizes> background_;  // shared by the copies in Criteria
};

// The min_size guard: no element with an edge under it is refined and no point closer than it to
// a vertex is inserted, so that refinement ends at small input angles. It is min_size, or with a
// field fraction F > 0 the smaller of min_size and F times the background field at the element:
// a field fine at a few places then lowers the guard there only. Lowered everywhere, the guard
// lets refinement run on at every sharp corner of the part (a 3-degree wedge with one 0.05 mm
// spot: unfinished after 300 s, against 1.7 s; Idflibs SOD_523 refined at two spots: 462k
// vertices and growing, against 56k).
class MinSizeGuard {
 public:
  MinSizeGuard(double min_size, double field_fraction, const SizeField& sizes);
  // Whether `length`, measured at x, is under the guard.
  bool below(double length, const Point& x) const;
  // The guard's smallest value anywhere.
  double lowest() const { return lowest_; }

 private:
  double min_size_, field_fraction_, lowest_;
  SizeField sizes_;
};

struct Criteria {
  double max_size;
  MinSizeGuard min_size;
  double facet_distance;
  double facet_radius_edge;
  double cell_radius_edge;
  SizeField sizes;  // local max sizes; max_size where no region applies
  std::vector<double> crease_angles;  // InputAngles::crease_angles
};

enum class Defect { none, size, approximation, shape, topology, flat, cap };

struct Assessment {
  Defect defect = Defect::none;
  double priority = 0;       // larger first
  bool below_min_size = false;  // its shortest edge is under the min_size guard
  bool bad() const { return defect != Defect::none; }
  bool guarded() const { return below_min_size; }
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
