#include "sliver_perturbation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tet_quality.h"

namespace fcm {
namespace {

// The raised target and its budget: a fifth of the tries per vertex, six rounds, and at most five
// tries per vertex of the triangulation in all. Unbounded, the 30-degree wedge at 157k tets spent
// 89k tries (most of its run) on cells it cannot lift. At one try per two vertices the torus
// (10k tets) kept 830 cells under 20 degrees; at five per vertex, with the descent steps, 86.
constexpr int kRaisedTriesDivisor = 5;
constexpr int kRaisedRounds = 6;
constexpr long kRaisedTriesPerVertex = 5;
constexpr int kBoundRounds = 3;  // rounds towards the bound itself
// The first tries of a vertex step down the gradient of its star's shortfall, with steps halving
// from this fraction of its shortest edge; the random tries follow.
constexpr int kDescentTries = 4;
constexpr double kFirstDescentStep = 0.3;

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

// Sum over v's mesh cells of (target - smallest dihedral)^2 for the cells under target, with v
// at p and the connectivity as it is.
double shortfall(const std::vector<CellHandle>& star, VertexHandle v, const Point& p, double target) {
  double sum = 0;
  for (CellHandle c : star) {
    Point q[4];
    for (int k = 0; k < 4; ++k) q[k] = c->vertex(k) == v ? p : position(c->vertex(k));
    double gap = target - dihedral_range(q[0], q[1], q[2], q[3]).first;
    if (gap > 0) sum += gap * gap;
  }
  return sum;
}

// Unit direction that lowers v's shortfall fastest (forward differences with step h), or the
// null vector when the shortfall is flat there. Random steps waste most tries on a sliver whose
// fourth vertex must leave the plane of the other three in one particular direction.
Vector descent_direction(const RegularTriangulation& tr, VertexHandle v, double target, double h) {
  thread_local std::vector<CellHandle> star;
  star.clear();
  tr.incident_cells(v, std::back_inserter(star));
  star.erase(std::remove_if(star.begin(), star.end(), [&](CellHandle c) { return tr.is_infinite(c) || !is_mesh_cell(c); }),
             star.end());
  const Point p = position(v);
  const double f = shortfall(star, v, p, target);
  Vector gradient(shortfall(star, v, p + Vector(h, 0, 0), target) - f, shortfall(star, v, p + Vector(0, h, 0), target) - f,
                  shortfall(star, v, p + Vector(0, 0, h), target) - f);
  double n2 = gradient.squared_length();
  return n2 > 0 ? -gradient / std::sqrt(n2) : CGAL::NULL_VECTOR;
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
        Vector step = CGAL::NULL_VECTOR;
        if (t < kDescentTries)
          step = shortest * kFirstDescentStep / (1 << t) *
                 descent_direction(tr, v, relocation.sliver_bound(), 1e-4 * shortest);
        if (step == CGAL::NULL_VECTOR)  // random step sizes from 2 % to 30 % of the shortest edge, growing with the tries
          step = shortest * (0.02 + 0.28 * (t + 1) / max_tries_per_vertex) * random_direction(rng);
        Point target = relocation.project(v, position(v) + step);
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
                                   int max_tries_per_vertex, long max_tries) {
  const RegularTriangulation& tr = rd.triangulation();
  std::mt19937 rng(seed);
  PerturbationReport report;
  // First aim above the bound (the target is 20 degrees) on a small budget, since most
  // of these cells are acceptable already; then the bound itself, which also repairs any cell
  // the first phase pushed under it.
  const double bound = relocation.sliver_bound();
  if (kRaisedSliverTarget > bound) {
    // A move here may trade slivers but never pushes a cell under the bound: the second phase
    // might not lift it back (the torus kept one at 11 degrees).
    relocation.set_sliver_bound(kRaisedSliverTarget);
    relocation.set_quality_floor(bound);
    long budget = std::min(max_tries, static_cast<long>(tr.number_of_vertices()) * kRaisedTriesPerVertex);
    perturb_rounds(tr, relocation, rng, std::max(1, max_tries_per_vertex / kRaisedTriesDivisor), kRaisedRounds, budget, report);
    relocation.set_sliver_bound(bound);
    relocation.set_quality_floor(0);
  }
  perturb_rounds(tr, relocation, rng, max_tries_per_vertex, kBoundRounds, max_tries, report);
  return report;
}

}  // namespace fcm
