#pragma once
// The conforming fallback of the merge: when stars still disagree at termination, the cells taken
// from them leave cavities (faces held by one cell that are not on the domain's surface). Each
// cavity is filled with the Delaunay cells of its own vertices, in the metric of one of them,
// when those cells close it exactly: every hole face taken once, every new inner face twice,
// every other new face on the surface, nothing else touched; failing that (and a cone from one
// of its vertices), by an advancing front (cavity_front.h). A cavity that nothing closes is
// grown by the cells around it (up to six layers) and tried again, and so is one whose best
// fill has a cell of mean-ratio quality under 0.2 (taken in the last round); what is open after
// that stays open and is counted (STATS cavities_unfilled, boundary_triangles_off_surface).
// A second pass takes out the cells of surface faces whose edges are not shared by exactly two
// surface faces (one piece of surface triangulated two ways) and fills again, kept when better
// (STATS surface_faces_mismatched). A third pass refills the cells of quality under 0.2 the same
// way, kept when the worst cell improves and nothing opens or leaves the surface. Last, caps
// (cells with three or four boundary faces on one patch that holds all their vertices) are taken
// out (STATS surface_caps_peeled), and cells under 0.2 with two boundary faces whose two other
// faces lie on the surface (STATS boundary_slivers_peeled).
#include <vector>

#include "cavity_front.h"
#include "fcm/mesher.h"
#include "star.h"
#include "star_set.h"

namespace aniso {

// True when the face (a, b, c) of site ids lies on the domain's surface (its vertices are
// boundary sites and its centroid is on a patch, to a small fraction of its size).
bool on_surface(const StarSet& stars, int a, int b, int c);

// Mean-ratio quality of a cell, the worst over its vertices' metrics.
double quality_in_own_metrics(const StarSet& stars, const TetKey& k);

// Fills the cavities left by `cells` (sorted keys, a face-to-face complex); returns the cells
// removed and added through `cells`, and counts in `statistics`.
void fill_cavities(const StarSet& stars, std::vector<TetKey>& cells, fcm::Statistics& statistics);

}  // namespace aniso
