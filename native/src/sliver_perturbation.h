#pragma once
// Sliver perturbation (paper 2.6, after [Li00]): every movable vertex incident to a sliver (a mesh
// cell with a dihedral angle under the bound) is perturbed, up to 100 times, until its incident
// slivers are gone: first a few steps down the gradient of its star's shortfall under the bound,
// then at random. A perturbation of a patch vertex is reprojected onto its patch; each
// one is validated by VertexRelocation (restricted triangulation kept locally) and accepted only
// if it reduces the slivers of the changed cells (or keeps their number and raises the worst angle).
// The random numbers come from --seed, so the result is deterministic.
#include <cstdint>
#include <random>

#include "vertex_relocation.h"

namespace fcm {

struct PerturbationReport {
  long vertices = 0, moves = 0, tries = 0, rounds = 0;
};

PerturbationReport perturb_slivers(RestrictedDelaunay& rd, VertexRelocation& relocation, std::uint32_t seed,
                                   int max_tries_per_vertex = 100, int rounds = 3);

// Mesh cells with a dihedral angle under `bound`.
long count_slivers(const RegularTriangulation& tr, double bound);

}  // namespace fcm
