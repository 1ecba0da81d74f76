#include "steiner_points.h"

#include <algorithm>
#include <cmath>

namespace fcm {
namespace {

// A cap whose largest facet's surface ball is this many times smaller than a protecting ball at
// one of its vertices, on a crease whose faces meet within kTangentCrease degrees of flat, is
// refined through that ball.
constexpr double kCapBallRatio = 2;
constexpr double kTangentCrease = 30;

// The last check every candidate goes through: never insert inside a protecting ball (that would
// hide the point and could break the protected crease edges) nor closer than the min_size guard to a vertex.
// `near`: the element refined, next to p, where the point location starts.
SteinerPoint checked(const RestrictedDelaunay& rd, const Criteria& criteria, const Point& p, VertexInfo info,
                     CellHandle near) {
  SteinerPoint result;
  result.point = p;
  result.info = info;
  auto [nearest, power] = rd.nearest_power_vertex(p, near);
  if (power < 0 && nearest->info().ball >= 0) {
    result.action = SteinerAction::refine_protection;
    result.ball = nearest->info().ball;
  } else if (criteria.min_size.below(std::sqrt(std::max(power, 0.0)), p)) {
    result.action = SteinerAction::skip;
  } else {
    result.action = SteinerAction::insert;
  }
  return result;
}

// The vertex of c with the largest protecting ball (its weight is the squared radius) on a
// tangent crease, if any.
VertexHandle largest_tangent_crease_ball(CellHandle c, const Criteria& criteria) {
  VertexHandle largest;
  for (int k = 0; k < 4; ++k) {
    VertexHandle v = c->vertex(k);
    const VertexInfo& info = v->info();
    if (info.ball < 0 || info.dimension != VertexDimension::crease) continue;
    const std::size_t crease = static_cast<std::size_t>(info.feature);
    if (crease >= criteria.crease_angles.size() || std::abs(criteria.crease_angles[crease] - 180) > kTangentCrease)
      continue;
    if (largest == VertexHandle() || v->point().weight() > largest->point().weight()) largest = v;
  }
  return largest;
}

}  // namespace

SteinerPoint facet_steiner_point(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i) {
  if (assess_facet(rd, criteria, c, i).guarded()) return SteinerPoint();
  const FacetInfo& facet = c->info().facets[i];
  VertexInfo info;
  info.dimension = VertexDimension::patch;
  info.feature = facet.patch;
  return checked(rd, criteria, facet.surface_center, info, c);
}

SteinerPoint cell_steiner_point(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c) {
  // A cap is refined on the surface: the center of its largest restricted facet's surface ball.
  int cap = cap_facet(rd, c);
  if (cap >= 0) {
    // Unless it hangs on a protecting ball much larger than itself on a tangent crease (a fillet's
    // edge, a seam): its facets' power centers then lie just outside that ball, so each point
    // inserted there only makes the next, smaller cap with the ball's vertex, down to the min_size
    // guard (a cluster on fillet blends). Smaller balls on the crease are what removes it. At
    // sharp creases and cusps (the STEP capacitor) smaller balls only made more caps.
    VertexHandle ball_vertex = largest_tangent_crease_ball(c, criteria);
    if (ball_vertex != VertexHandle() &&
        ball_vertex->point().weight() > kCapBallRatio * kCapBallRatio * c->info().facets[cap].squared_ball_radius) {
      SteinerPoint refine;
      refine.action = SteinerAction::refine_protection;
      refine.ball = ball_vertex->info().ball;
      return refine;
    }
    return facet_steiner_point(rd, criteria, c, cap);
  }
  const Point& p = c->info().orthocenter;
  thread_local std::vector<CellHandle> conflicts;
  conflicts.clear();
  rd.cells_in_conflict(p, conflicts, c);
  // Encroachment: refine the restricted facet with the largest surface ball that contains p.
  CellHandle encroached_cell;
  int encroached_index = -1;
  double largest = -1;
  for (CellHandle k : conflicts)
    for (int f = 0; f < 4; ++f) {
      const FacetInfo& facet = k->info().facets[f];
      if (facet.restricted() && facet.squared_ball_radius > largest &&
          CGAL::squared_distance(p, facet.surface_center) < facet.squared_ball_radius) {
        largest = facet.squared_ball_radius;
        encroached_cell = k;
        encroached_index = f;
      }
    }
  if (encroached_index >= 0) return facet_steiner_point(rd, criteria, encroached_cell, encroached_index);
  VertexInfo info;
  info.dimension = VertexDimension::interior;
  return checked(rd, criteria, p, info, c);
}

}  // namespace fcm
