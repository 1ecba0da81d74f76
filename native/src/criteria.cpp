#include "criteria.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "background_sizes.h"
#include "fcm/input_error.h"

namespace fcm {
namespace {
// 6 x volume / longest edge^3 is 0.71 for the regular tetrahedron; below this a cell is flat.
constexpr double kFlatVolume = 1e-3;

const char* kind_name(LocalSize::Kind kind) {
  switch (kind) {
    case LocalSize::Kind::solid: return "Solid";
    case LocalSize::Kind::face: return "Face";
    case LocalSize::Kind::edge: return "Edge";
    case LocalSize::Kind::vertex: return "Vertex";
  }
  return "?";
}

[[noreturn]] void parameter_error(const std::string& message) {
  throw InputError(InputErrorKind::parameter, message);
}

// sizes[index] = min(sizes[index], size), growing the table with `fill`.
void lower(std::vector<double>& sizes, int index, double size, double fill) {
  if (static_cast<std::size_t>(index) >= sizes.size()) sizes.resize(index + 1, fill);
  sizes[index] = std::min(sizes[index], size);
}
}  // namespace

std::vector<LocalSize> read_local_sizes(const std::string& path) {
  std::ifstream file(path);
  if (!file) parameter_error("--local-sizes: cannot open '" + path + "'");
  std::vector<LocalSize> regions;
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    std::string kind;
    if (!(fields >> kind)) continue;
    LocalSize region;
    std::string rest;
    if (!(fields >> region.index >> region.size) || (fields >> rest))
      parameter_error(path + ":" + std::to_string(number) + ": expected 'Solid|Face|Edge|Vertex INDEX SIZE'");
    if (kind == "Solid") region.kind = LocalSize::Kind::solid;
    else if (kind == "Face") region.kind = LocalSize::Kind::face;
    else if (kind == "Edge") region.kind = LocalSize::Kind::edge;
    else if (kind == "Vertex") region.kind = LocalSize::Kind::vertex;
    else parameter_error(path + ":" + std::to_string(number) + ": unknown entity kind '" + kind + "'");
    regions.push_back(region);
  }
  return regions;
}

SizeField::SizeField(const Psc& psc, double max_size, const std::vector<LocalSize>& regions, const SizeSamples& field)
    : max_size_(max_size) {
  // Requested sizes per entity, validated against what the PSC has.
  std::set<int> corner_refs;
  for (int c : psc.corners) corner_refs.insert(psc.point_refs[c]);
  std::vector<double> solid, face, edge, vertex;
  for (const LocalSize& r : regions) {
    std::string name = std::string(kind_name(r.kind)) + std::to_string(r.index);
    if (!(std::isfinite(r.size) && r.size > 0)) parameter_error("local size of " + name + " must be positive");
    bool exists = false;
    switch (r.kind) {
      case LocalSize::Kind::solid:
        exists = r.index >= 1 && r.index <= psc.subdomain_count();
        if (exists) lower(solid, r.index, r.size, max_size);
        break;
      case LocalSize::Kind::face:
        exists = psc.patch_sides.count(r.index) > 0;
        if (exists) lower(face, r.index, r.size, max_size);
        break;
      case LocalSize::Kind::edge:
        for (const CreaseChain& chain : psc.creases) exists = exists || chain.crease_id == r.index;
        if (exists) lower(edge, r.index, r.size, max_size);
        break;
      case LocalSize::Kind::vertex:
        exists = r.index > 0 && corner_refs.count(r.index) > 0;
        if (exists) lower(vertex, r.index, r.size, max_size);
        break;
    }
    if (!exists) parameter_error("local size for " + name + ": the input has no " + name);
  }
  auto get = [&](const std::vector<double>& sizes, int index) {
    return index >= 0 && static_cast<std::size_t>(index) < sizes.size() ? sizes[index] : max_size;
  };
  smallest_ = max_size;
  for (int s = 1; s <= psc.subdomain_count(); ++s) lower(by_subdomain_, s, get(solid, s), max_size);
  for (const auto& [patch, sides] : psc.patch_sides) {
    double size = std::min({get(face, patch), cell(sides.inner), cell(sides.outer)});
    lower(by_patch_, patch, size, max_size);
  }
  for (const CreaseChain& chain : psc.creases) {
    double size = get(edge, chain.crease_id);
    for (int patch : psc.patches_of_crease(chain.crease_id)) size = std::min(size, facet(patch));
    lower(by_crease_, chain.crease_id, size, max_size);
  }
  for (int c : psc.corners) {
    double size = get(vertex, psc.point_refs[c]);
    for (int patch : psc.patches_of_vertex(c)) size = std::min(size, facet(patch));
    lower(by_corner_, c, size, max_size);
  }
  for (const auto* sizes : {&by_subdomain_, &by_patch_, &by_crease_, &by_corner_})
    for (double size : *sizes) smallest_ = std::min(smallest_, size);
  if (!field.empty()) {
    background_ = std::make_shared<const BackgroundSizes>(field);
    field_smallest_ = background_->smallest();
    smallest_ = std::min(smallest_, field_smallest_);
  }
}

double SizeField::at(const Point& x) const { return background_ ? background_->at(x) : HUGE_VAL; }

MinSizeGuard::MinSizeGuard(double min_size, double field_fraction, const SizeField& sizes)
    : min_size_(min_size), field_fraction_(field_fraction), sizes_(sizes) {
  lowest_ = field_fraction > 0 && sizes.background()
                ? std::min(min_size, field_fraction * sizes.background()->smallest())
                : min_size;
}

bool MinSizeGuard::below(double length, const Point& x) const {
  if (length >= min_size_) return false;
  if (length < lowest_) return true;
  return length < field_fraction_ * sizes_.at(x);  // only between the two, so a field walk is rare
}

// Each edge against the field at its midpoint, not the element against the field at its centroid:
// crease segments are bounded at their midpoints too (protecting_balls.cpp), so a protected
// segment, which refinement cannot break, never makes its cells and facets too big. Measured at
// the centroid, the cells around a 4.0 segment on the bracket with the field 4.04 at its midpoint
// but less at their centroids stayed too big whatever was inserted: 44,000 vertices, not 4,000.
// The 1e-9 is the crease test's tolerance.
bool SizeField::field_exceeded(const Point* corners, int count) const {
  constexpr double kTolerance = 1 + 1e-9;
  const double smallest2 = field_smallest_ * field_smallest_;
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b) {
      double length2 = CGAL::squared_distance(corners[a], corners[b]);
      if (length2 <= smallest2) continue;
      const Point midpoint = CGAL::midpoint(corners[a], corners[b]);
      if (length2 <= CGAL::square(background_->lower_bound(midpoint))) continue;  // no walk needed
      if (length2 > CGAL::square(kTolerance * background_->at(midpoint))) return true;
    }
  return false;
}

Assessment assess_facet(const RestrictedDelaunay& rd, const Criteria& criteria, CellHandle c, int i) {
  const FacetInfo& facet = c->info().facets[i];
  VertexHandle v[3] = {c->vertex((i + 1) % 4), c->vertex((i + 2) % 4), c->vertex((i + 3) % 4)};
  Point p[3] = {position(v[0]), position(v[1]), position(v[2])};
  double edge2[3] = {CGAL::squared_distance(p[0], p[1]), CGAL::squared_distance(p[1], p[2]),
                     CGAL::squared_distance(p[2], p[0])};
  Assessment result;
  result.priority = facet.squared_ball_radius;
  const double shortest = std::sqrt(*std::min_element(edge2, edge2 + 3));
  result.below_min_size = criteria.min_size.below(shortest, CGAL::centroid(p[0], p[1], p[2]));
  double longest2 = *std::max_element(edge2, edge2 + 3);

  bool topology_ok = facet.surface_hits == 1;  // several hits: the dual edge crosses a fold
  for (VertexHandle vh : v) topology_ok = topology_ok && rd.vertex_on_patch(vh, facet.patch);
  if (!topology_ok) {
    result.defect = Defect::topology;
  } else if (criteria.sizes.exceeded(longest2, criteria.sizes.facet(facet.patch), p, 3)) {
    result.defect = Defect::size;
  } else if (facet.squared_ball_radius > CGAL::square(criteria.facet_radius_edge * shortest)) {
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
  const Point corners[4] = {position(c->vertex(0)), position(c->vertex(1)), position(c->vertex(2)),
                            position(c->vertex(3))};
  result.below_min_size =
      criteria.min_size.below(std::sqrt(shortest2), CGAL::centroid(corners[0], corners[1], corners[2], corners[3]));
  // Four (nearly) coplanar vertices, e.g. cocircular samples of two parallel circular creases:
  // the weights can make such a cell look round in the power metric, so test it unweighted.
  double volume6 = std::abs(CGAL::determinant(corners[1] - corners[0], corners[2] - corners[0], corners[3] - corners[0]));
  if (info.has_far_vertex || criteria.sizes.exceeded(longest2, criteria.sizes.cell(info.subdomain), corners, 4))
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
