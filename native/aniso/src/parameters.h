#pragma once
// Constants of Algorithm 2 and Pick_valid (paper sections 4-5), in metric units: the target
// element has unit edges in M, so the sizing field sf is 1 and alpha_0 is a circumradius bound.
// The paper's termination conditions (18)-(19) need rho_0 and beta above 2 Gamma gamma_0^2,
// which for a 100:1 field (Gamma = 100) are far from practical values; termination here rests on
// `min_separation` (no two sites closer than this in the metric of the new one: a packing bound)
// and on Pick_valid returning its best candidate after `pick_tries` (so every call ends).
namespace aniso {

struct Parameters {
  double alpha0 = 0.8;          // rule (1): refine when r_v(tau) >= alpha0 (sf = 1)
  double gamma0 = 3.0;          // rule (1): refine when the distortion of tau exceeds gamma0.
                                // Not the paper's "close to 1": refining for distortion does not
                                // make the stars of a graded field agree (cube-linear at 1.2:
                                // 2.6x the sites, 75 % of the stars inconsistent against 84 %),
                                // it over-refines (issue 4's plate at 1.5: mean edge 0.56, 26 %
                                // in range; at 3: 0.96, 88 %) and leaves more cavities the merge
                                // cannot close (result-metric beam: 5 of 14 runs open at 1.5,
                                // 2 of 16 at 3); cube-linear's cells stay under 1.5 anyway
  double rho0 = 2.0;            // rule (2): radius-edge bound
  double sigma0 = 0.2;          // rule (3): sliverity bound, (Vol / e^3)^(1/3); 0.49 = regular
  double quality0 = 0.4;        // rule (3) too: mean-ratio quality in M_v below this (not in the
                                // paper: its sigma misses wedges with one short edge)
  double sliver_min_radius = 0.75;  // rule (3) only for cells with r_v >= this: refining smaller
                                   // ones for shape cascades (measured on cube-linear); the merged
                                   // mesh's optimization (metric_smoothing.h) fixes their shapes
                                   // instead (cube-linear at 0.7: 98.2 % of edges in range, at
                                   // 0.75: 98.6 %, both with min quality 0.50)
  double inconsistency_min_radius = 0.7;  // rule (4) only for cells with r_v >= this: in a
                                   // field whose gradient scales with its size (cube-linear) the
                                   // distortion between neighbours never drops below gamma0 by
                                   // refinement, and refining small inconsistent cells runs away
  double inconsistency_max_distortion = 1.05;  // and only where the metric is nearly uniform
                                   // over the cell (a constant field: 1): in a graded one (99 %
                                   // of cube-linear's inconsistent cells lie at 1.1-1.5) refining
                                   // does not make the stars agree; measured there, it left more
                                   // inconsistent stars (9.4k against 8.3k) and short edges
  double delta = 0.3;           // picking ratio: the picking region is B_v(c, delta r)
  double beta = 2.5;            // hitting sets: only slivers / configurations with r <= beta r_v
  double cosphericity = 1.03;   // quasi-cospherical: a site within [1/g, g] r' of a circumcenter
  int pick_tries = 12;          // random points tried by Pick_valid
  double min_separation = 0.2;  // metric distance under which no site is inserted
  double boundary_snap = 0.5;   // x r_v: refinement points this close to a crease go onto it;
                                // x max(r_v, 1) for the surface
  double boundary_gap = 0.71;   // metric distance (in the new site's metric) under which a
                                // volume rule's point moved onto the boundary, the size rule's
                                // surface point on a crease, or a surface ball's center traded for
                                // a volume point is not inserted (GapGuard, pick_valid.h): a
                                // boundary edge below the length range [0.71, 1.41]. Without it
                                // cube-linear got 3,225 patch and 572 crease sites (crease edges at
                                // mean length 0.46) and 94.3 % of edges in range. Not for the other
                                // surface rules: guarding them too failed 6 of 9 plate adaptations
  double crease_spacing = 1.0;  // metric length between the initial crease samples
  double metric_step = 0.1;     // sites take the field with log M rounded to this (metric_field.h)
  unsigned seed = 0;
  long max_vertices = 2000000;
  int optimization_rounds = 3;  // rounds of flips (metric_flips.h) and smoothing (metric_smoothing.h)
                                // of the merged mesh; 0: the merged stars as they are
};

}  // namespace aniso
