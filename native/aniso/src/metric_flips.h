#pragma once
// Flips of the merged mesh in the metric: 2-3 (an inner face becomes an edge between its two
// apexes) and 3-2 (an inner edge of three tetrahedra becomes a face), kept when the worse of the
// new tetrahedra is better in the metric (mean-ratio Q_M, DESIGN.md 7) than the worst of the old
// ones. Moving vertices (metric_smoothing.h) cannot fix a cell whose connectivity is wrong for the
// metric; flips can. Boundary triangles and crease edges are never touched.
#include "fcm/medit_mesh.h"
#include "metric_field.h"

namespace aniso {

// Returns the number of flips done over at most `passes` sweeps.
long flip_in_metric(fcm::MeditMesh& mesh, const MetricField& field, int passes);

}  // namespace aniso
