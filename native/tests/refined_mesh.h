// Shared by the library tests: a PSC from the command line, refined by Delaunay refinement alone.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "aabb_domain.h"
#include "criteria.h"
#include "fcm/medit_mesh.h"
#include "initialization.h"
#include "protecting_balls.h"
#include "psc.h"
#include "refinement.h"
#include "restricted_delaunay.h"

namespace fcm_test {

// The PSC and max size of a test's arguments INPUT.mesh MAX_SIZE; exits with its usage otherwise.
inline std::pair<fcm::Psc, double> psc_and_size(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT.mesh MAX_SIZE\n", argv[0]);
    std::exit(2);
  }
  return {fcm::build_validated_psc(fcm::read_medit(argv[1])), std::atof(argv[2])};
}

struct RefinedMesh {
  fcm::AabbDomain domain;
  fcm::SizeField sizes;
  fcm::CreaseProtection protection;
  fcm::RestrictedDelaunay rd;
  RefinedMesh(const fcm::Psc& psc, double max_size)
      : domain(psc, max_size),
        sizes(psc, max_size, {}),
        protection(psc, domain, sizes, fcm::MinSizeGuard(max_size / 50, 0, sizes), max_size / 10),
        rd(domain) {
    fcm::initialize_mesh(rd, protection, max_size);
    fcm::Criteria criteria{max_size, fcm::MinSizeGuard(max_size / 50, 0, sizes), max_size / 10, 2.0, 2.0, sizes};
    fcm::ProgressCallback quiet = [](const std::string&, long, long, const std::string&) {};
    fcm::Refinement refinement(rd, protection, criteria, 5000000, quiet);
    long inserted = 0;
    refinement.run(0, inserted);
  }
};

inline fcm::VertexHandle nearest_neighbour(const fcm::RegularTriangulation& tr, fcm::VertexHandle v) {
  std::vector<fcm::VertexHandle> neighbours;
  tr.finite_adjacent_vertices(v, std::back_inserter(neighbours));
  fcm::VertexHandle nearest = neighbours.front();
  for (fcm::VertexHandle u : neighbours)
    if (CGAL::squared_distance(fcm::position(u), fcm::position(v)) < CGAL::squared_distance(fcm::position(nearest), fcm::position(v)))
      nearest = u;
  return nearest;
}

}  // namespace fcm_test
