#pragma once
// Algorithm 2: the refinement rules in priority order, applied until none applies. First the
// restricted boundary facets of every star (the surface rules of Delaunay refinement, in M_v,
// as the isotropic mesher's Del|dOmega and the paper's conclusion):
//   (s1) surface ball: r_v(f) > alpha0                                   -> Insert(surface point)
//   (s2) patch: a vertex of f is not on the patch its dual crosses       -> Insert(surface point)
//   (s3) approximation: f's centroid is off the surface by more than a fraction of its size (the
//        cavity fill's on_surface test, so the output's boundary passes it) -> Insert(surface point)
//   (s4) inconsistency: f restricted in S_v but not in another vertex's star -> Insert(surface point)
// the surface point being the center of f's largest surface Delaunay ball; then the restricted
// cells (M_v-circumcenter in Omega) of every star, the paper's rules:
//   (1) size / distortion: r_v(tau) >= alpha0 or gamma(tau) > gamma0 -> Insert(c_v(tau))
//   (2) radius-edge ratio rho_v(tau) > rho0                            -> Insert(Pick_valid)
//   (3) sliver: rho_v(tau) <= rho0 and sigma_v(tau) < sigma0           -> Insert(Pick_valid)
//       (also when the mean-ratio quality Q_v(tau) < quality0, see parameters.h)
//   (4) inconsistency: tau in S_v but not in the star of another vertex -> Insert(Pick_valid)
// through one priority queue (rule, then larger radius first) whose entries are checked again
// when popped. When the queue is empty every star is built again and the changed ones refined
// again (a few passes at most): Insert can miss a star in conflict with a moved point.
#include <functional>
#include <string>

#include "parameters.h"
#include "pick_valid.h"
#include "star_set.h"

namespace aniso {

enum Rule {
  no_rule = 0,
  surface_ball = 1, surface_patch, surface_distance, surface_inconsistent,
  cell_size, cell_radius_edge, cell_sliver, cell_inconsistent,
  rule_count
};

// STATS key of the insertions by a rule: insertions_rule1..4 for the paper's cell rules,
// insertions_surface_ball / _patch / _distance / _inconsistent for the facet rules.
std::string insertions_key(Rule rule);

struct RefinementReport {
  long insertions[rule_count] = {};  // by rule
  long on_patch[rule_count] = {};    // of those, sites placed on a patch / on a crease
  long on_crease[rule_count] = {};
  long traded = 0;           // cell refinement points traded for an encroached facet's surface point
  long abandoned = 0;        // bad cells / facets no usable refinement point was found for
  long pick_fallbacks = 0;   // Pick_valid returned a point with hits (no valid one in its tries)
  long stale_cells = 0;      // restricted cells that rebuilding the stars after a pass changed
  bool limit_reached = false;
};

using Progress = std::function<void(const std::string& phase, long done, long total, const std::string& text)>;

RefinementReport refine(StarSet& stars, const Parameters& parameters, const Progress& progress);

}  // namespace aniso
