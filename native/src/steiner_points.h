#pragma once
// Steiner points of paper 2.4.2, with the encroachment redirection: a cell's point that falls in a
// restricted facet's surface Delaunay ball yields that facet's point instead, and a point that
// falls in a protecting ball, or a cap hanging on a much larger one, asks for finer protection
// instead of being inserted.
#include "criteria.h"
#include "geometry_types.h"
#include "restricted_delaunay.h"

namespace fcm {

enum class SteinerAction {
  insert,             // insert `point` tagged `info`
  refine_protection,  // protecting ball `ball` is in the way: split the crease there
  skip,               // redirected to an element below the min_size guard, or a duplicate point
};

struct SteinerPoint {
  SteinerAction action = SteinerAction::skip;
  Point point;
  VertexInfo info;
  int ball = -1;
};

SteinerPoint facet_steiner_point(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i);
SteinerPoint cell_steiner_point(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c);

}  // namespace fcm
