#pragma once
// The initial sites: every PSC corner and crease vertex, plus crease points spaced
// `crease_spacing` apart in the metric (integrated along each segment), so creases start
// resolved in the metric and the refinement's boundary points land on patches.
#include "parameters.h"
#include "star_set.h"

namespace aniso {

void add_initial_sites(StarSet& stars, const Parameters& parameters);

}  // namespace aniso
