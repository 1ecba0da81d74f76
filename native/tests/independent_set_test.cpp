// Algorithm 2 (paper 2.4.3) on a real part: the regions of one independent set are disjoint, and
// interleaving its batches with NODT (Algorithm 1) inserts fewer Steiner points than refinement
// alone for the same criteria (the paper: 3701 against 5499 vertices).
// Usage: fcm_independent_set_test INPUT.mesh MAX_SIZE
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aabb_domain.h"
#include "criteria.h"
#include "fcm/medit_mesh.h"
#include "independent_set.h"
#include "initialization.h"
#include "locking.h"
#include "nodt.h"
#include "protecting_balls.h"
#include "psc.h"
#include "refinement.h"
#include "restricted_delaunay.h"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  failures += !ok;
}

long steiner_insertions(const fcm::Refinement& refinement) {
  fcm::Statistics stats;
  refinement.add_statistics(stats);
  for (const auto& [name, value] : stats.entries())
    if (name == "steiner_insertions") return static_cast<long>(value);
  return -1;
}

// Refinement only (one point at a time) or Algorithm 1 with Algorithm 2 batches; returns the
// Steiner points inserted.
long mesh(const fcm::Psc& psc, double max_size, bool interleaved) {
  fcm::AabbDomain domain(psc);
  fcm::SizeField sizes(psc, max_size, {});
  fcm::CreaseProtection protection(psc, domain, sizes, fcm::MinSizeGuard(max_size / 50, 0, sizes), max_size / 10);
  fcm::RestrictedDelaunay rd(domain);
  fcm::initialize_mesh(rd, protection, max_size);
  fcm::Criteria criteria{max_size, fcm::MinSizeGuard(max_size / 50, 0, sizes), max_size / 10, 2.0, 2.0, sizes};
  fcm::ProgressCallback quiet = [](const std::string&, long, long, const std::string&) {};
  fcm::Refinement refinement(rd, protection, criteria, 5000000, quiet);
  long inserted = 0;
  if (!interleaved) {
    refinement.run(0, inserted);
    return steiner_insertions(refinement);
  }
  fcm::VertexRelocation relocation(rd, criteria, 15);
  fcm::Locking locking(rd.triangulation(), {45, 95});
  while (refinement.run_independent_set(inserted) == fcm::MeshStatus::success && inserted > 0)
    fcm::nodt_pass(rd, relocation, locking);
  return steiner_insertions(refinement);
}

void independent_regions(const fcm::Psc& psc, double max_size) {
  fcm::AabbDomain domain(psc);
  fcm::SizeField sizes(psc, max_size, {});  // the protection keeps a reference to it
  fcm::CreaseProtection protection(psc, domain, sizes, fcm::MinSizeGuard(max_size / 50, 0, sizes), max_size / 10);
  fcm::RestrictedDelaunay rd(domain);
  fcm::initialize_mesh(rd, protection, max_size);
  fcm::IndependentSet set(rd);
  const CGAL::Bbox_3& b = domain.bbox();
  fcm::Point center((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2);
  check(set.try_add(center), "a first point joins the empty set");
  check(!set.try_add(center), "the same point again overlaps its own region");
  std::vector<fcm::CellHandle> conflicts;
  rd.cells_in_conflict(center, conflicts);
  bool covered = !conflicts.empty();
  for (fcm::CellHandle c : conflicts)
    for (int i = 0; i < 4; ++i) covered = covered && set.covers(c) && set.covers(c->neighbor(i));
  check(covered, "the region is the conflict cells and their neighbours");
  set.clear();
  check(set.try_add(center), "clear() empties the set");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT.mesh MAX_SIZE\n", argv[0]);
    return 2;
  }
  fcm::Psc psc = fcm::build_validated_psc(fcm::read_medit(argv[1]));
  double max_size = std::atof(argv[2]);
  independent_regions(psc, max_size);
  long refine_only = mesh(psc, max_size, false), interleaved = mesh(psc, max_size, true);
  check(interleaved < refine_only, "Steiner points: refinement only " + std::to_string(refine_only) +
                                       ", interleaved with independent sets " + std::to_string(interleaved));
  return failures == 0 ? 0 : 1;
}
