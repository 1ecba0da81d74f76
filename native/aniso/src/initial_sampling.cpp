#include "initial_sampling.h"

#include <cmath>

namespace aniso {

namespace {

// Metric length rate along the unit direction t at x.
double rate(const MetricField& field, const Vec3& x, const Vec3& t) { return field.at(x).length(t); }

void sample_segment(StarSet& stars, const Domain::Segment& s, double spacing) {
  const MetricField& field = stars.field();
  Vec3 t = s.b - s.a;
  double length = t.norm();
  if (length <= 0) return;
  t /= length;
  // March in metric length (midpoint rule); a last piece under half a spacing is merged.
  std::vector<double> positions;
  double along = 0, last_piece = 0;
  for (;;) {
    double step = spacing / rate(field, s.a + along * t, t);
    step = spacing / rate(field, s.a + std::min(along + 0.5 * step, length) * t, t);
    if (along + step >= length) {
      last_piece = (length - along) * rate(field, s.a + 0.5 * (along + length) * t, t);
      break;
    }
    along += step;
    positions.push_back(along);
  }
  if (!positions.empty() && last_piece < 0.5 * spacing) positions.pop_back();
  for (double position : positions) {
    Vec3 p = s.a + position * t;
    stars.add_site(Site{p, field.at(p), SiteKind::crease, s.crease});
  }
}

}  // namespace

void add_initial_sites(StarSet& stars, const Parameters& parameters) {
  const Domain& domain = stars.domain();
  for (const Corner& corner : domain.corners())
    stars.add_site(Site{corner.point, stars.field().at(corner.point), SiteKind::corner, corner.ref});
  for (const SurfacePoint& v : domain.crease_vertices())
    stars.add_site(Site{v.point, stars.field().at(v.point), SiteKind::crease, v.feature});
  for (const Domain::Segment& segment : domain.crease_segments())
    sample_segment(stars, segment, parameters.crease_spacing);
}

}  // namespace aniso
