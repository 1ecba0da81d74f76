// The pipeline: validate the PSC, build the AABB domain, protect creases, initialize, refine,
// extract. Each stage is timed for STATS.
#include <chrono>
#include <cmath>

#include "aabb_domain.h"
#include "criteria.h"
#include "fcm/mesher.h"
#include "initialization.h"
#include "protecting_balls.h"
#include "psc.h"
#include "refinement.h"
#include "restricted_delaunay.h"
#include "second_order_check.h"
#include "volume_extraction.h"

namespace fcm {

void Statistics::set(const std::string& name, double value) {
  for (auto& entry : entries_)
    if (entry.first == name) {
      entry.second = value;
      return;
    }
  entries_.emplace_back(name, value);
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
  require(std::isfinite(p.facet_distance) && p.facet_distance > 0, "--facet-distance must be positive");
  // Delaunay refinement terminates only for radius-edge bounds of at least 1 (facets) and 2 (cells)
  // in theory; smaller values are accepted down to 1 since the min_size guard stops it anyway.
  require(std::isfinite(p.facet_radius_edge) && p.facet_radius_edge >= 1, "--facet-radius-edge must be >= 1");
  require(std::isfinite(p.radius_edge_ratio) && p.radius_edge_ratio >= 1, "--radius-edge-ratio must be >= 1");
  require(p.max_vertices >= 16, "--max-vertices must be at least 16");
  return p;
}

MeshResult generate_tetrahedral_mesh(const MeditMesh& surface, const MeshParameters& requested,
                                     const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  MeshParameters parameters = resolve_parameters(requested);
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
  lap("validate");

  progress("initialize", 0, 1, "AABB trees and crease protection");
  AabbDomain domain(psc);
  CreaseProtection protection(psc, domain, parameters.max_size, parameters.min_size, parameters.facet_distance);
  RestrictedDelaunay rd(domain);
  initialize_mesh(rd, protection, parameters.max_size);
  lap("initialize");

  Criteria criteria{parameters.max_size, parameters.min_size, parameters.facet_distance, parameters.facet_radius_edge,
                    parameters.radius_edge_ratio};
  Refinement refinement(rd, protection, criteria, parameters.max_vertices, progress);
  progress("refine", static_cast<long>(rd.number_of_vertices()), parameters.max_vertices, "started");
  result.status = refinement.run();
  lap("refine");
  refinement.add_statistics(stats);
  stats.set("protecting_balls", static_cast<double>(protection.balls().size()));

  progress("output", 0, 1, "extracting tetrahedra");
  result.volume = extract_volume_mesh(rd, protection, stats);
  add_quality_statistics(result.volume, stats);
  add_second_order_statistics(result.volume, domain, stats);
  for (const auto& [name, value] : stats.entries())
    if (name == "mean_edge_length") stats.set("mean_edge_over_max_size", value / parameters.max_size);
  lap("extract");
  stats.set("time_total", std::chrono::duration<double>(Clock::now() - start).count());
  return result;
}

}  // namespace fcm
