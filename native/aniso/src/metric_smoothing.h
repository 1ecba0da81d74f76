#pragma once
// Smoothing of the merged mesh in the metric: vertices move, one at a time, to the
// candidate of least energy (sum of 1 / Q_M over their tets plus sum of ln(l_M)^2 over their
// edges; Q_M the mean-ratio quality of DESIGN.md 7) among the position that gives their edges unit
// metric length and the apex that makes their worst tet regular, at steps 1, 1/2, 1/4, 1/8; a move
// never inverts a tet nor lowers the worst one around the vertex (below kGoodQuality); around a
// cell under kGoodQuality the move that lifts the worst cell wins, whatever the energy. Star consistency is
// a property of the sites, measured before. A vertex on one patch slides on it (its candidates go
// onto the PSC, and its boundary triangles may not turn over); vertices on creases and corners stay
// put, so the boundary still lies on the PSC.
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"
#include "domain.h"
#include "metric_field.h"

namespace aniso {

// Returns the number of accepted moves over `passes` sweeps.
long smooth_in_metric(fcm::MeditMesh& mesh, const MetricField& field, const Domain& domain, int passes);

}  // namespace aniso
