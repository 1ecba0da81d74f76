#pragma once
// Sliver perturbation (paper 2.6, after [Li00]): every movable vertex incident to a sliver (a mesh
// cell with a dihedral angle under the bound) is perturbed, up to 100 times, until its incident
// slivers are gone: first a few steps down the gradient of its star's shortfall under the bound,
// then at random. A perturbation of a patch vertex is reprojected onto its patch; each
// one is validated by VertexRelocation (restricted triangulation kept locally) and accepted only
// if it reduces the slivers of the changed cells (or keeps their number and raises the worst angle).
// The random numbers come from --seed, so the result is deterministic.
#include <cstdint>
#include <limits>
#include <random>

#include "vertex_relocation.h"

namespace fcm {

// The smallest dihedral angle the optimisation aims for above --sliver-bound (issue 3's target).
constexpr double kRaisedSliverTarget = 20;

struct PerturbationReport {
  long vertices = 0, moves = 0, tries = 0, rounds = 0;
  PerturbationReport& operator+=(const PerturbationReport& other) {
    vertices += other.vertices, moves += other.moves, tries += other.tries, rounds += other.rounds;
    return *this;
  }
};

// `max_tries` bounds the tries of each of the two phases (towards kRaisedSliverTarget, then
// towards the relocation's bound).
PerturbationReport perturb_slivers(RestrictedDelaunay& rd, VertexRelocation& relocation, std::uint32_t seed,
                                   int max_tries_per_vertex = 100, long max_tries = std::numeric_limits<long>::max());

// Mesh cells with a dihedral angle under `bound`.
long count_slivers(const RegularTriangulation& tr, double bound);

}  // namespace fcm
