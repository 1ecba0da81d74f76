#pragma once
// Algorithm 2: the refinement rules in priority order, applied until none applies:
//   (1) size / distortion: r_v(tau) >= alpha0 or gamma(tau) > gamma0 -> Insert(c_v(tau))
//   (2) radius-edge ratio rho_v(tau) > rho0                            -> Insert(Pick_valid)
//   (3) sliver: rho_v(tau) <= rho0 and sigma_v(tau) < sigma0           -> Insert(Pick_valid)
//       (also when the mean-ratio quality Q_v(tau) < quality0, see parameters.h)
//   (4) inconsistency: tau in S_v but not in the star of another vertex -> Insert(Pick_valid)
//   (5) surface conformity (not in the paper): a face of tau on the domain's boundary that is
//       not on a patch (tau cuts across a concave part)  -> Insert(the nearest patch point)
// over the restricted cells of every star, through one priority queue (rule, then larger
// circumradius first) whose entries are checked again when popped.
#include <functional>
#include <string>

#include "parameters.h"
#include "pick_valid.h"
#include "star_set.h"

namespace aniso {

struct RefinementReport {
  long insertions[6] = {0, 0, 0, 0, 0, 0};  // by rule (index 1..5)
  long abandoned = 0;        // bad cells no usable refinement point was found for
  long pick_fallbacks = 0;   // Pick_valid returned a point with hits (no valid one in its tries)
  bool limit_reached = false;
};

using Progress = std::function<void(const std::string& phase, long done, long total, const std::string& text)>;

RefinementReport refine(StarSet& stars, const Parameters& parameters, const Progress& progress);

}  // namespace aniso
