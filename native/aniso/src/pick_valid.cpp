#include "pick_valid.h"

#include <algorithm>
#include <cmath>

namespace aniso {

PointPicker::PointPicker(StarSet& stars, const Parameters& parameters)
    : stars_(stars), parameters_(parameters), random_(parameters.seed) {}

bool PointPicker::place(const Vec3& p, const Metric& m, double scale, GapGuard guard, Site& site) const {
  const Domain& domain = stars_.domain();
  const double snap = parameters_.boundary_snap * scale;
  // Onto the surface from at least half a unit edge: an interior site nearer than that makes
  // flat cells and restricted facets through it whose surface points are too close to insert.
  const double surface_snap = parameters_.boundary_snap * std::max(scale, 1.0);
  site = Site{p, Metric(), SiteKind::interior, 0};
  SurfacePoint patch = domain.nearest_on_patches(p);
  if (!domain.inside(p) || m.length(patch.point - p) < surface_snap) {
    site.point = patch.point;
    site.kind = SiteKind::patch;
    site.feature = patch.feature;
    if (domain.has_creases()) {
      SurfacePoint crease = domain.nearest_on_creases(site.point);
      if (m.length(crease.point - site.point) < snap) {
        site.point = crease.point;
        site.kind = SiteKind::crease;
        site.feature = crease.feature;
      }
    }
    for (const Corner& corner : domain.corners())
      if (m.length(corner.point - site.point) < snap) return false;  // corners are sites already
  }
  site.metric = stars_.field().at(site.point);
  // Moved: by more than the rounding of a projection back onto a curved patch.
  bool moved = m.length(site.point - p) > 1e-9 || site.kind == SiteKind::crease;
  bool guarded = guard == GapGuard::boundary ? moved : guard == GapGuard::crease && site.kind == SiteKind::crease;
  return !guarded || clear_of_sites(site);
}

bool PointPicker::clear_of_sites(const Site& site) const {
  return !stars_.has_site_within(site.point, site.metric, parameters_.boundary_gap);
}

bool PointPicker::separated(const Star& star, const Site& p) const {
  for (int q : star.link)
    if (std::min(p.metric.length(stars_.site(q).point - p.point),
                 stars_.site(q).metric.length(stars_.site(q).point - p.point)) < parameters_.min_separation)
      return false;
  return !star.cells.empty();
}

int PointPicker::hits(const Star& star, const Site& p, double scale) const {
  int count = 0;
  const double small = parameters_.beta * scale;
  const double g = parameters_.cosphericity;
  for (const StarCell& cell : star.cells) {
    if (!cell.in_domain || cell.radius > small) continue;
    Vec3 q[4];
    for (int i = 0; i < 4; ++i)
      q[i] = cell.key[i] == int(stars_.size()) ? p.point : stars_.site(cell.key[i]).point;
    CellShape shape = shape_in_metric(q, p.metric);
    if (cell.radius <= parameters_.rho0 * shape.shortest_edge && (shape.sliverity < parameters_.sigma0 || shape.mean_ratio < parameters_.quality0)) {
      ++count;  // a small sliver (Definition 4.2, first case)
      continue;
    }
    for (int other : star.link) {
      if (std::find(cell.key.begin(), cell.key.end(), other) != cell.key.end()) continue;
      double ratio = p.metric.length(stars_.site(other).point - cell.center) / cell.radius;
      if (ratio > 1.0 / g && ratio < g) {
        ++count;  // a small quasi-cospherical configuration (second case)
        break;
      }
    }
  }
  return count;
}

Candidate PointPicker::at(const Vec3& p, const Metric& m, double scale, GapGuard guard) {
  Candidate c;
  if (!place(p, m, scale, guard, c.site)) return c;
  if (stars_.has_site_within(c.site.point, c.site.metric, parameters_.min_separation)) {
    ++rejected_;
    return c;
  }
  c.star = stars_.tentative_star(c.site);
  c.valid = separated(c.star, c.site);
  if (!c.valid) ++rejected_;
  return c;
}

Candidate PointPicker::pick_valid(const StarCell& cell, const Metric& m) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  Candidate best;
  best.hits = 1 << 30;
  for (int attempt = 0; attempt < parameters_.pick_tries; ++attempt) {
    // Uniform in the M_v-ball: uniform in the unit ball, scaled, mapped back by F_v^-1.
    Vec3 u(normal(random_), normal(random_), normal(random_));
    u *= std::cbrt(uniform(random_)) / std::max(u.norm(), 1e-300);
    Vec3 p = cell.center + m.inverse_stretch() * (parameters_.delta * cell.radius * u);
    Candidate c;
    if (!place(p, m, cell.radius, GapGuard::boundary, c.site)) continue;
    // Too close to a site: refused before its star is built (most of Pick_valid's cost).
    if (stars_.has_site_within(c.site.point, c.site.metric, parameters_.min_separation)) continue;
    c.star = stars_.tentative_star(c.site);
    if (!separated(c.star, c.site)) continue;
    c.valid = true;
    c.hits = hits(c.star, c.site, cell.radius);
    if (c.hits < best.hits) best = std::move(c);
    if (best.hits == 0) return best;
  }
  if (best.valid)
    ++fallbacks_;
  else
    ++rejected_;
  return best;
}

}  // namespace aniso
