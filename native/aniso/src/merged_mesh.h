#pragma once
// Output (paper section 4.3): once the stars are consistent, the cells held by all four of their
// vertices' stars form the mesh. Inconsistent cells left by the guards of refinement.h (counted
// in STATS) are merged greedily where they fit face to face and overlap no accepted cell
// (cell_overlap.h; STATS inconsistent_cells_overlapping), most-held first; the cavities still
// open after that are filled (cavity_fill.h). Boundary triangles (faces of one merged cell) are
// restricted boundary facets and take the patch their dual crosses (counted in STATS when not:
// boundary_triangles_not_restricted), or a patch holding their three vertices when that one does
// not (counted when none does: boundary_triangles_off_patch); boundary edges between two patches whose ends lie on creases take the
// nearest crease's id; corners keep their B-rep vertex. Measures follow DESIGN.md section 7.
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"
#include "star_set.h"

namespace aniso {

fcm::MeditMesh merged_mesh(const StarSet& stars, fcm::Statistics& statistics);

// DESIGN.md 7: edge length in the metric (UGAWG), share in [1/sqrt2, sqrt2], quality in the metric.
void add_metric_statistics(const fcm::MeditMesh& mesh, const MetricField& field, fcm::Statistics& statistics);

}  // namespace aniso
