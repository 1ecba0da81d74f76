#include "criteria.h"

#include <algorithm>
#include <cmath>

namespace fcm {
namespace {
// 6 x volume / longest edge^3 is 0.71 for the regular tetrahedron; below this a cell is flat.
constexpr double kFlatVolume = 1e-3;
}  // namespace

Assessment assess_facet(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i) {
  const FacetInfo& facet = c->info().facets[i];
  VertexHandle v[3] = {c->vertex((i + 1) % 4), c->vertex((i + 2) % 4), c->vertex((i + 3) % 4)};
  Point p[3] = {position(v[0]), position(v[1]), position(v[2])};
  double edge2[3] = {CGAL::squared_distance(p[0], p[1]), CGAL::squared_distance(p[1], p[2]),
                     CGAL::squared_distance(p[2], p[0])};
  Assessment result;
  result.priority = facet.squared_ball_radius;
  result.shortest_edge = std::sqrt(*std::min_element(edge2, edge2 + 3));
  double longest2 = *std::max_element(edge2, edge2 + 3);

  bool topology_ok = facet.surface_hits == 1;  // several hits: the dual edge crosses a fold
  for (VertexHandle vh : v) topology_ok = topology_ok && rd.vertex_on_patch(vh, facet.patch);
  if (!topology_ok) {
    result.defect = Defect::topology;
  } else if (longest2 > CGAL::square(criteria.max_size)) {
    result.defect = Defect::size;
  } else if (facet.squared_ball_radius > CGAL::square(criteria.facet_radius_edge * result.shortest_edge)) {
    // Radius of the surface Delaunay ball, not of the triangle: it is the distance at which the
    // Steiner point lands from every other vertex, so refining for it never creates shorter
    // edges (with unweighted vertices it is the circumradius on a flat patch).
    result.defect = Defect::shape;
  } else {
    // The dual line of the facet passes through its weighted circumcenter; the surface center
    // lies on it, so their distance is how far the facet is from the surface.
    Point center = Kernel().construct_weighted_circumcenter_3_object()(v[0]->point(), v[1]->point(), v[2]->point());
    if (CGAL::squared_distance(center, facet.surface_center) > CGAL::square(criteria.facet_distance))
      result.defect = Defect::approximation;
  }
  return result;
}

double dihedral_between_facets(CellHandle c, int i, int j) {
  // The shared edge is (k, l); the facets opposite i and j contain it and the vertices j and i.
  int k = 0;
  while (k == i || k == j) ++k;
  int l = 6 - i - j - k;
  Point a = position(c->vertex(k)), b = position(c->vertex(l));
  Vector axis = b - a;
  Vector ni = CGAL::cross_product(axis, position(c->vertex(j)) - a);  // in facet i (it contains j)
  Vector nj = CGAL::cross_product(axis, position(c->vertex(i)) - a);  // in facet j
  double denominator = std::sqrt(ni.squared_length() * nj.squared_length());
  if (denominator <= 0) return 180;
  return std::acos(std::clamp(ni * nj / denominator, -1.0, 1.0)) * 180 / M_PI;
}

int cap_facet(const RestrictedDelaunay& rd, CellHandle c) {
  constexpr double kFlatPair = 135;
  const CellInfo& info = c->info();
  int best = -1;
  for (int i = 0; i < 4; ++i) {
    const FacetInfo& fi = info.facets[i];
    if (!fi.restricted()) continue;
    for (int j = i + 1; j < 4; ++j) {
      const FacetInfo& fj = info.facets[j];
      if (!fj.restricted()) continue;
      bool curved_i = rd.domain().patch_is_curved(fi.patch), curved_j = rd.domain().patch_is_curved(fj.patch);
      if (!curved_i && !curved_j) continue;
      bool cap = (fi.patch == fj.patch) || dihedral_between_facets(c, i, j) > kFlatPair;
      if (!cap) continue;
      for (int f : {i, j})
        if (best < 0 || info.facets[f].squared_ball_radius > info.facets[best].squared_ball_radius) best = f;
    }
  }
  return best;
}

Assessment assess_cell(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c) {
  const CellInfo& info = c->info();
  Assessment result;
  const WeightedPoint& apex = c->vertex(0)->point();
  double radius2 = CGAL::squared_distance(info.orthocenter, apex.point()) - apex.weight();
  result.priority = radius2;
  double shortest2 = HUGE_VAL, longest2 = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      double e2 = CGAL::squared_distance(position(c->vertex(a)), position(c->vertex(b)));
      shortest2 = std::min(shortest2, e2);
      longest2 = std::max(longest2, e2);
    }
  result.shortest_edge = std::sqrt(shortest2);
  // Four (nearly) coplanar vertices, e.g. cocircular samples of two parallel circular creases:
  // the weights can make such a cell look round in the power metric, so test it unweighted.
  double volume6 = std::abs(CGAL::determinant(position(c->vertex(1)) - position(c->vertex(0)),
                                              position(c->vertex(2)) - position(c->vertex(0)),
                                              position(c->vertex(3)) - position(c->vertex(0))));
  if (info.has_far_vertex || longest2 > CGAL::square(criteria.max_size))
    result.defect = Defect::size;
  else if (radius2 > CGAL::square(criteria.cell_radius_edge) * shortest2)
    result.defect = Defect::shape;
  else if (volume6 < kFlatVolume * longest2 * std::sqrt(longest2))
    result.defect = Defect::flat;
  else if ((result.cap_facet = cap_facet(rd, c)) >= 0) {
    result.defect = Defect::cap;
    result.priority = c->info().facets[result.cap_facet].squared_ball_radius;
  }
  return result;
}

}  // namespace fcm
