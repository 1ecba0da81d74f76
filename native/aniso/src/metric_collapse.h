#pragma once
// Collapse of short edges of the merged mesh in the metric: an interior vertex whose shortest
// edge is shorter than 1/sqrt(2) in the metric (outside the UGAWG range [0.71, 1.41]) merges into
// that edge's other end, when the cells it leaves are valid (none inverted, the link condition
// holds), no new edge is longer than sqrt(2) and the worst cell stays at least as good (or good,
// Q_M >= kGoodQuality). The star-set refinement inserts sites where stars disagree; where the metric
// grades fast that leaves many edges short of unit length, which flips and moves cannot remove.
// Boundary vertices (on a patch, crease or corner) are never removed.
#include "fcm/medit_mesh.h"
#include "metric_field.h"

namespace aniso {

// Returns the number of vertices removed over at most `passes` sweeps; renumbers the vertices.
long collapse_short_edges(fcm::MeditMesh& mesh, const MetricField& field, int passes);

}  // namespace aniso
