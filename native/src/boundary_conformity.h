#pragma once
// Where refinement must stop (the min-size guard) before every boundary triangle has its three
// vertices on the patch its dual crosses (paper 2.2's topology criterion), the output can often
// still conform without a new point: by labelling a triangle with the patch that does hold its
// vertices, or by letting one Delaunay cell in or out of the output. A node on a triangle of a
// patch it is not on is a node FreeCAD's getNodesByFace misses, so constraints on that face
// would too. Changing cell membership keeps the output a subset of the Delaunay triangulation,
// so it can never overlap itself.
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "restricted_delaunay.h"

namespace fcm {

struct TriangleLabel {
  int patch = 0;
  bool on_patch = false;    // its three vertices lie on `patch`
  bool relabelled = false;  // `patch` is not the one its dual crosses
  bool restricted = false;  // its dual crosses the surface
};

// The label of facet i of cell c as a triangle between `subdomain` (c's) and `other` (0: the
// outside): the patch its dual crosses (the nearest one when it crosses none), or else the one
// patch that holds its three vertices and separates the two subdomains. At a face's cusp
// (Idflibs EPL22: a chamfer plane between a line and an ellipse tangent to it) a triangle lying
// in the face has its circumcenter outside the thin tip, and its dual crosses the neighbour.
TriangleLabel label_triangle(const RestrictedDelaunay& rd, CellHandle c, int i, int subdomain, int other);

// Whether `patch` lies between these two subdomains (in either direction).
bool separates(const Psc& psc, int patch, int subdomain, int other);

// The cells of the output mesh: the restricted cells (orthocenter inside, no far vertex), with
// these changes, one cell at a time, each only where it removes two triangles off their patch and
// leaves the boundary a manifold whose new triangles are on theirs:
// - a cell outside with two faces on the boundary of cells of one subdomain joins it, unless it is
//   a sliver (a dihedral angle under `sliver_bound`, the perturbation's target): on Idflibs
//   0805 14 join, and the STEP capacitor at 1.8 fell from 4.67 to 0.42 degrees when any could;
// - a cell inside with two faces on the boundary leaves it (a cap).
class OutputCells {
 public:
  OutputCells(const RestrictedDelaunay& rd, double sliver_bound);
  bool contains(CellHandle c) const;
  int subdomain(CellHandle c) const;
  long added() const { return static_cast<long>(added_.size()); }
  long removed() const { return static_cast<long>(removed_.size()); }

 private:
  bool conforms_by_toggling(CellHandle c);
  bool edge_in_output_elsewhere(CellHandle c, int i, int j) const;

  const RestrictedDelaunay& rd_;
  const double sliver_bound_;
  std::unordered_map<std::uint64_t, int> added_;  // cell id -> the subdomain it joined
  std::unordered_set<std::uint64_t> removed_;
};

}  // namespace fcm
