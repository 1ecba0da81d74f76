#pragma once
// Pick_valid (paper Algorithm 3, Definition 4.2): a random point of the picking region
// P_v(tau) = B_v(c_v(tau), delta r_v(tau)) that no hitting set hits, i.e. whose own star would
// hold no small sliver and no small quasi-cospherical configuration ("small": circumradius at
// most beta r_v(tau)). Points leaving the domain or encroaching on it go onto the surface.
#include <random>

#include "parameters.h"
#include "star_set.h"

namespace aniso {

struct Candidate {
  bool valid = false;   // a site was found at all
  Site site;
  Star star;            // the site's tentative star (for Insert)
  int hits = 0;         // hitting sets of the returned point (0 unless Pick_valid gave up)
};

// Which placed points must keep boundary_gap from every site (in their own metric): the points
// of the volume rules moved onto the boundary or onto a crease, the size rule's surface points
// that fall on a crease (the creases are sampled at unit spacing up front), or none (the other
// surface rules: their points close the surface and follow its curvature, nearer if need be).
enum class GapGuard { none, crease, boundary };

class PointPicker {
 public:
  PointPicker(StarSet& stars, const Parameters& parameters);

  // Moves p onto the patch / crease it encroaches on (within boundary_snap * scale in metric m; onto
  // the surface from boundary_snap * max(scale, 1));
  // false when p falls onto a corner's neighbourhood, or within boundary_gap of a site where
  // `guard` asks for the gap.
  bool place(const Vec3& p, const Metric& m, double scale, GapGuard guard, Site& site) const;
  // The point itself (rule 1's circumcenter, a restricted facet's surface point), placed as by `place` with
  // `scale` the cell's radius; not valid if unusable.
  Candidate at(const Vec3& p, const Metric& m, double scale, GapGuard guard);
  Candidate pick_valid(const StarCell& cell, const Metric& m);

  long fallbacks() const { return fallbacks_; }
  long rejected() const { return rejected_; }

 private:
  int hits(const Star& star, const Site& p, double scale) const;
  bool separated(const Star& star, const Site& p) const;
  bool clear_of_sites(const Site& site) const;  // no site within boundary_gap, in its own metric

  StarSet& stars_;
  const Parameters& parameters_;
  std::mt19937 random_;
  long fallbacks_ = 0, rejected_ = 0;
};

}  // namespace aniso
