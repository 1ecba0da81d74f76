#include "sliver_perturbation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tet_quality.h"

namespace fcm {
namespace {

// The raised target and its budget: a fifth of the tries per vertex, and at most one try per
// two vertices of the triangulation in all. Unbounded, the 30-degree wedge at 157k tets spent
// 89k tries (most of its run) on cells it cannot lift; the bracket at max-size 3 needs ~2.4k
// tries (8.3k vertices) to lift all of its cells to 20 degrees.
constexpr double kRaisedTarget = 20;
constexpr int kRaisedTriesDivisor = 5;
constexpr long kVerticesPerRaisedTry = 2;

// Uniform in [0, 1) from the raw 32-bit output, identical on every platform.
double uniform(std::mt19937& rng) { return rng() / 4294967296.0; }

Vector random_direction(std::mt19937& rng) {
  while (true) {
    Vector d(2 * uniform(rng) - 1, 2 * uniform(rng) - 1, 2 * uniform(rng) - 1);
    double n2 = d.squared_length();
    if (n2 > 1e-4 && n2 <= 1) return d / std::sqrt(n2);
  }
}

// Worst dihedral of v's mesh cells and the length of its shortest edge.
std::pair<double, double> star_measures(const RegularTriangulation& tr, VertexHandle v) {
  thread_local std::vector<CellHandle> cells;
  cells.clear();
  tr.incident_cells(v, std::back_inserter(cells));
  double worst = 180, shortest2 = HUGE_VAL;
  for (CellHandle c : cells) {
    if (tr.is_infinite(c)) continue;
    if (is_mesh_cell(c)) worst = std::min(worst, dihedral_range(c).first);
    for (int k = 0; k < 4; ++k)
      if (c->vertex(k) != v && c->vertex(k)->info().dimension != VertexDimension::far)
        shortest2 = std::min(shortest2, CGAL::squared_distance(position(v), position(c->vertex(k))));
  }
  return {worst, std::sqrt(shortest2)};
}

}  // namespace

long count_slivers(const RegularTriangulation& tr, double bound) {
  long n = 0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    n += is_mesh_cell(c) && dihedral_range(c).first < bound;
  return n;
}

namespace {

// Rounds of perturbation of the movable vertices of the cells under the relocation's bound,
// until `max_tries` tries in all.
void perturb_rounds(const RegularTriangulation& tr, VertexRelocation& relocation, std::mt19937& rng,
                    int max_tries_per_vertex, int rounds, long max_tries, PerturbationReport& report) {
  const long tries_before = report.tries;
  for (int round = 0; round < rounds && report.tries - tries_before < max_tries; ++round) {
    ++report.rounds;
    // Movable vertices of the slivers, in insertion order.
    std::vector<std::pair<std::uint64_t, VertexHandle>> targets;
    for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
      if (!is_mesh_cell(c) || dihedral_range(c).first >= relocation.sliver_bound()) continue;
      for (int k = 0; k < 4; ++k)
        if (VertexRelocation::movable(c->vertex(k))) targets.emplace_back(c->vertex(k)->info().id, c->vertex(k));
    }
    std::sort(targets.begin(), targets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    targets.erase(std::unique(targets.begin(), targets.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                  targets.end());
    if (targets.empty()) break;
    long moves_before = report.moves;
    for (auto [id, v] : targets) {
      if (report.tries - tries_before >= max_tries) break;
      if (v->info().id != id) continue;  // moved since (its handle now names another vertex)
      ++report.vertices;
      for (int t = 0; t < max_tries_per_vertex; ++t) {
        auto [worst, shortest] = star_measures(tr, v);
        if (worst >= relocation.sliver_bound()) break;
        // Step sizes from 2 % to 30 % of the shortest edge, growing with the tries.
        double amplitude = shortest * (0.02 + 0.28 * (t + 1) / max_tries_per_vertex);
        Point target = relocation.project(v, position(v) + amplitude * random_direction(rng));
        ++report.tries;
        auto [after, kept] = relocation.move(v, target, MoveRule::fewer_slivers);
        v = after;
        if (v == VertexHandle()) break;
        report.moves += kept;
      }
    }
    if (report.moves == moves_before) break;
  }
}

}  // namespace

PerturbationReport perturb_slivers(RestrictedDelaunay& rd, VertexRelocation& relocation, std::uint32_t seed,
                                   int max_tries_per_vertex, int rounds) {
  const RegularTriangulation& tr = rd.triangulation();
  std::mt19937 rng(seed);
  PerturbationReport report;
  // First aim above the bound (the target is 20 degrees) on a small budget, since most
  // of these cells are acceptable already; then the bound itself, which also repairs any cell
  // the first phase pushed under it.
  const double bound = relocation.sliver_bound();
  if (kRaisedTarget > bound) {
    relocation.set_sliver_bound(kRaisedTarget);
    long budget = static_cast<long>(tr.number_of_vertices()) / kVerticesPerRaisedTry;
    perturb_rounds(tr, relocation, rng, std::max(1, max_tries_per_vertex / kRaisedTriesDivisor), rounds, budget, report);
    relocation.set_sliver_bound(bound);
  }
  perturb_rounds(tr, relocation, rng, max_tries_per_vertex, rounds, std::numeric_limits<long>::max(), report);
  return report;
}

}  // namespace fcm
