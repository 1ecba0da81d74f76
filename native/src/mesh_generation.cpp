// The pipeline: validate the PSC, build the AABB domain, protect creases, initialize, refine,
// extract. Each stage is timed for STATS.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "aabb_domain.h"
#include "background_sizes.h"
#include "criteria.h"
#include "fcm/mesher.h"
#include "initialization.h"
#include "input_angles.h"
#include "locking.h"
#include "nodt.h"
#include "sliver_perturbation.h"
#include "vertex_relocation.h"
#include "protecting_balls.h"
#include "psc.h"
#include "refinement.h"
#include "restricted_delaunay.h"
#include "second_order_check.h"
#include "volume_extraction.h"

namespace fcm {
namespace {
// Rounds of sliver refinement after perturbation. 3 left coarse meshes (a few elements across a
// fillet or a flange) at 15.9-19.9 degrees that 6 lift to 20, and with curvature sizes dpak at
// 0.80 and 2.08 needs 10 (bench/robustness.py). A round that refines nothing ends them.
constexpr int kSliverRefinementRounds = 10;
// Batches of fewer Steiner points than 1/kTailBatchFraction of the vertices get no NODT pass.
constexpr long kTailBatchFraction = 100;
}  // namespace

void Statistics::set(const std::string& name, double value) {
  for (auto& entry : entries_)
    if (entry.first == name) {
      entry.second = value;
      return;
    }
  entries_.emplace_back(name, value);
}

const char* mode_name(MeshMode mode) {
  switch (mode) {
    case MeshMode::refine:
      return "refine";
    case MeshMode::refine_then_optimize:
      return "refine-then-optimize";
    case MeshMode::interleaved:
      return "interleaved";
  }
  return "interleaved";
}

MeshParameters resolve_parameters(const MeshParameters& requested) {
  MeshParameters p = requested;
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw InputError(InputErrorKind::parameter, message);
  };
  require(std::isfinite(p.max_size) && p.max_size > 0, "--max-size must be a positive number");
  if (p.min_size == 0) p.min_size = p.max_size / 50;
  if (p.facet_distance == 0) p.facet_distance = p.max_size / 10;
  require(std::isfinite(p.min_size) && p.min_size > 0 && p.min_size <= p.max_size,
          "--min-size must be positive and not above --max-size");
  require(std::isfinite(p.min_size_field_fraction) && p.min_size_field_fraction >= 0 && p.min_size_field_fraction <= 1,
          "--min-size-field-fraction must be in [0, 1]");
  require(std::isfinite(p.facet_distance) && p.facet_distance > 0, "--facet-distance must be positive");
  require(p.size_field.points.size() == 3 * p.size_field.sizes.size(), "--size-field needs one point per size");
  // Delaunay refinement terminates only for radius-edge bounds of at least 1 (facets) and 2 (cells)
  // in theory; smaller values are accepted down to 1 since the min_size guard stops it anyway.
  require(std::isfinite(p.facet_radius_edge) && p.facet_radius_edge >= 1, "--facet-radius-edge must be >= 1");
  require(std::isfinite(p.radius_edge_ratio) && p.radius_edge_ratio >= 1, "--radius-edge-ratio must be >= 1");
  require(p.max_vertices >= 16, "--max-vertices must be at least 16");
  require(std::isfinite(p.sliver_bound) && p.sliver_bound >= 0 && p.sliver_bound < 70.5,
          "--sliver-bound must be in [0, 70.5) degrees");
  require(std::isfinite(p.lock_min_dihedral) && std::isfinite(p.lock_max_dihedral) && p.lock_min_dihedral >= 0 &&
              p.lock_min_dihedral <= p.lock_max_dihedral && p.lock_max_dihedral <= 180,
          "--lock-interval must be MIN,MAX with 0 <= MIN <= MAX <= 180");
  return p;
}

// Final vertex count of the triangulation, for progress bars only: 6 vertices per local-size cube
// of each solid's volume, half the PSC vertex count for the surface, 100 for the far box and the
// protection (bracket at 4: estimate 4048, final 3896). With a background field, the cube's size
// is its mean over the samples in the solid's bounding box, roughly.
long estimate_vertex_count(const Psc& psc, const SizeField& sizes) {
  double estimate = 0.5 * psc.points.size() + 100;
  for (const Shell& shell : psc.shells) {
    double volume6 = 0;
    CGAL::Bbox_3 box;
    for (const auto& tri : shell.triangles) {
      volume6 += CGAL::scalar_product(psc.points[tri[0]] - CGAL::ORIGIN,
                                      CGAL::cross_product(psc.points[tri[1]] - CGAL::ORIGIN, psc.points[tri[2]] - CGAL::ORIGIN));
      box += psc.points[tri[0]].bbox();
    }
    const double size = sizes.cell(shell.subdomain);
    estimate += sizes.background() ? std::abs(volume6) * sizes.background()->mean_inverse_cube(box, size)
                                   : std::abs(volume6) / std::pow(size, 3);
  }
  return estimate < 1e15 ? static_cast<long>(estimate) : static_cast<long>(1e15);
}

MeshResult generate_tetrahedral_mesh(const MeditMesh& surface, const MeshParameters& requested,
                                     const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  MeshParameters parameters = resolve_parameters(requested);
  const bool default_min_size = requested.min_size == 0;
  MeshResult result;
  Statistics& stats = result.statistics;
  auto start = Clock::now(), stage = start;
  auto lap = [&](const char* name) {
    auto now = Clock::now();
    stats.set(std::string("time_") + name, std::chrono::duration<double>(now - stage).count());
    stage = now;
  };

  progress("validate", 0, 1, "PSC checks");
  Psc psc = build_validated_psc(surface);
  stats.set("psc_triangles", static_cast<double>(psc.triangles.size()));
  stats.set("psc_creases", static_cast<double>(psc.creases.size()));
  stats.set("psc_corners", static_cast<double>(psc.corners.size()));
  stats.set("psc_subdomains", static_cast<double>(psc.subdomain_count()));
  const InputAngles input_angles = smallest_input_angles(psc);
  stats.set("psc_min_crease_angle", input_angles.crease_angle);
  stats.set("psc_min_crease_angle_edge", input_angles.crease);
  stats.set("psc_min_corner_angle", input_angles.corner_angle);
  stats.set("psc_min_corner_angle_vertex", input_angles.corner);
  SizeField sizes(psc, parameters.max_size, parameters.local_sizes, parameters.size_field);
  // The min-size guard follows the finest region (or field size) unless it was given.
  if (default_min_size) parameters.min_size = sizes.smallest() / 50;
  lap("validate");

  progress("initialize", 0, 1, "AABB trees and crease protection");
  AabbDomain domain(psc, parameters.max_size);
  const MinSizeGuard min_size(parameters.min_size, parameters.min_size_field_fraction, sizes);
  stats.set("min_size_guard_lowest", min_size.lowest());
  CreaseProtection protection(psc, domain, sizes, min_size, parameters.facet_distance);
  RestrictedDelaunay rd(domain);
  initialize_mesh(rd, protection, parameters.max_size);
  lap("initialize");

  Criteria criteria{parameters.max_size, min_size, parameters.facet_distance, parameters.facet_radius_edge,
                    parameters.radius_edge_ratio, sizes, input_angles.crease_angles};
  Refinement refinement(rd, protection, criteria, parameters.max_vertices, progress);
  refinement.set_estimated_vertices(estimate_vertex_count(psc, sizes));
  auto refine_progress = [&](const std::string& text) {
    long done = static_cast<long>(rd.number_of_vertices());
    progress("refine", done, refinement.progress_total(done), text);
  };
  refine_progress("started");
  VertexRelocation relocation(rd, criteria, parameters.sliver_bound);
  Locking locking(rd.triangulation(), {parameters.lock_min_dihedral, parameters.lock_max_dihedral});
  NodtReport nodt_total;
  auto optimize = [&](int passes) {
    for (int pass = 0; pass < passes; ++pass) {
      NodtReport r = nodt_pass(rd, relocation, locking);
      nodt_total.moved += r.moved;
      nodt_total.rejected += r.rejected;
      nodt_total.visited += r.visited;
      if (r.moved == 0) break;
    }
  };
  long batches = 0, inserted = 0;
  double time_optimize = 0;
  if (parameters.mode == MeshMode::interleaved) {
    // Algorithm 1: while refinement inserts Steiner points, optimise.
    constexpr int kPassesPerBatch = 1;
    while (true) {
      if (parameters.batches == BatchRule::independent_sets) {
        result.status = refinement.run_independent_set(inserted);
      } else {
        long batch = std::max<long>(64, static_cast<long>(rd.number_of_vertices()) / 2);
        result.status = refinement.run(batch, inserted);
      }
      ++batches;
      refine_progress("batch " + std::to_string(batches) + ": " + std::to_string(inserted) + " inserted");
      if (inserted == 0 || result.status != MeshStatus::success) break;
      if (parameters.batches == BatchRule::half_vertex_count &&
          inserted * kTailBatchFraction < static_cast<long>(rd.number_of_vertices())) {
        // The tail: refinement had run dry, and what is left is the few elements each NODT pass
        // (a visit of every vertex) turns bad again, a point or a few per batch (plate_hole at 2:
        // 17 batches, 12.0-12.9 s user; now 11, 8.5-9.6 s). Finish refining without passes.
        result.status = refinement.run(0, inserted);
        break;
      }
      auto t0 = Clock::now();
      optimize(std::min(kPassesPerBatch, parameters.nodt_iterations));
      time_optimize += std::chrono::duration<double>(Clock::now() - t0).count();
      progress("optimize", batches, 0, "NODT after batch " + std::to_string(batches));
    }
  } else {
    result.status = refinement.run(0, inserted);
    batches = 1;
  }
  lap("refine");
  if (parameters.mode == MeshMode::refine_then_optimize) {
    progress("optimize", 0, parameters.nodt_iterations, "NODT");
    optimize(parameters.nodt_iterations);
  }
  PerturbationReport perturbation;
  long sliver_refinements = 0;
  long slivers_before = count_slivers(rd.triangulation(), parameters.sliver_bound);
  if (parameters.mode != MeshMode::refine && result.status == MeshStatus::success) {
    progress("perturb", 0, slivers_before, "sliver perturbation");
    perturbation = perturb_slivers(rd, relocation, parameters.seed, parameters.perturbation_tries);
    // Paper 2.6's fallback for the cells perturbation cannot lift: refine them, then perturb the
    // new neighbourhoods, on one try per vertex (the step capacitor's crease slivers, which
    // neither refinement nor perturbation lifts, would otherwise cost each round a full
    // perturbation). Bounded rounds, so the loop terminates even where refinement only moves
    // the slivers around.
    const double target = std::max(kRaisedSliverTarget, parameters.sliver_bound);
    for (int round = 0; round < kSliverRefinementRounds && result.status == MeshStatus::success; ++round) {
      if (count_slivers(rd.triangulation(), target) == 0) break;
      long refined = 0;
      result.status = refinement.refine_slivers(target, refined);
      sliver_refinements += refined;
      if (refined == 0) break;
      perturbation += perturb_slivers(rd, relocation, parameters.seed + round + 1, parameters.perturbation_tries,
                                      static_cast<long>(rd.number_of_vertices()));
    }
  }
  lap("optimize");
  stats.set("time_optimize", stats.entries().back().second + time_optimize);
  stats.set("batches", static_cast<double>(batches));
  stats.set("nodt_moves", static_cast<double>(nodt_total.moved));
  stats.set("nodt_rejected", static_cast<double>(nodt_total.rejected));
  stats.set("slivers_before_perturbation", static_cast<double>(slivers_before));
  stats.set("perturbation_vertices", static_cast<double>(perturbation.vertices));
  stats.set("perturbation_moves", static_cast<double>(perturbation.moves));
  stats.set("perturbation_tries", static_cast<double>(perturbation.tries));
  stats.set("sliver_refinements", static_cast<double>(sliver_refinements));
  stats.set("slivers_after_perturbation", static_cast<double>(count_slivers(rd.triangulation(), parameters.sliver_bound)));
  refinement.add_statistics(stats);
  stats.set("protecting_balls", static_cast<double>(protection.balls().size()));

  progress("output", 0, 1, "extracting tetrahedra");
  result.volume = extract_volume_mesh(rd, protection, parameters.sliver_bound, stats);
  add_quality_statistics(result.volume, stats);
  add_second_order_statistics(result.volume, domain, stats);
  for (const auto& [name, value] : stats.entries())
    if (name == "mean_edge_length") stats.set("mean_edge_over_max_size", value / parameters.max_size);
  lap("extract");
  stats.set("time_total", std::chrono::duration<double>(Clock::now() - start).count());
  return result;
}

}  // namespace fcm
