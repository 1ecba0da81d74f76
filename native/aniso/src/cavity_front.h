#pragma once
// The cavity fill's last resort (cavity_fill.h): an advancing front. When no single metric makes
// a cavity's hole faces Delaunay facets of its vertices (faces taken from stars of different
// metrics, as in a strongly graded field at a rim), the cavity is closed one tetrahedron at a
// time: a front face (cavity on its inner side) is joined to the candidate vertex giving the
// best cell among those that stay valid, i.e. on the inner side, containing no other vertex,
// crossed by no edge of the front or of the mesh's boundary near it (and crossing none of their
// faces), with its centroid in the domain and each new face either inside the domain or on the
// surface (then it is a surface face of the mesh, taken once). Exact predicates throughout; the
// face that is closed each step is the one whose best cell (of its 16 best-shaped candidates) is
// best. Empty when the front stalls or has tested 8000 cells.
#include <array>
#include <unordered_map>
#include <vector>

#include "star.h"
#include "star_set.h"

namespace aniso {

struct Hole {
  FaceKey face;  // sorted site ids
  int apex;      // the vertex of the one cell holding it (the cavity lies on the other side)
};

// face -> the vertices opposite it in the cells holding it
using Incidence = std::unordered_map<FaceKey, std::vector<int>, IdArrayHash>;

// Cells closing `cavity` with vertices from `candidates` (sites near it, its hole faces'
// included); `existing` is the mesh's face incidence, which the cells must not overlap.
std::vector<TetKey> advancing_front_cells(const StarSet& stars, const std::vector<Hole>& cavity,
                                          const std::vector<int>& candidates, const Incidence& existing);

}  // namespace aniso
