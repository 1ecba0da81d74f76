#pragma once
// Paper 2.3: the first mesh = far bounding box + protected corners and creases + one seed per patch.
#include <vector>

#include "protecting_balls.h"
#include "restricted_delaunay.h"

namespace fcm {

void initialize_mesh(RestrictedDelaunay& rd, CreaseProtection& protection, double max_size);

// Inserts ball `ball` as a weighted vertex and records its handle in `protection`.
VertexHandle insert_protecting_ball(RestrictedDelaunay& rd, CreaseProtection& protection, int ball,
                                    std::vector<CellHandle>& fresh);

}  // namespace fcm
