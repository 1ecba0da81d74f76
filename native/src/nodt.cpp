#include "nodt.h"

#include <algorithm>
#include <cmath>

#include "tet_quality.h"

namespace fcm {

bool nodt_position(const RegularTriangulation& tr, VertexHandle v, Point& result) {
  thread_local std::vector<CellHandle> cells;
  cells.clear();
  tr.incident_cells(v, std::back_inserter(cells));
  // Sums in cell-id order: the result must not depend on the walk.
  std::sort(cells.begin(), cells.end(), [](CellHandle a, CellHandle b) { return a->info().id < b->info().id; });
  const Point x = position(v);
  Vector weighted(0, 0, 0), boundary(0, 0, 0);
  double volume = 0;
  for (CellHandle c : cells) {
    if (tr.is_infinite(c) || !is_mesh_cell(c)) continue;
    const Point &a = position(c->vertex(0)), &b = position(c->vertex(1)), &p2 = position(c->vertex(2)),
                &d = position(c->vertex(3));
    double vol = std::abs(CGAL::volume(a, b, p2, d));
    if (vol <= 0) continue;
    weighted = weighted + vol * (CGAL::circumcenter(a, b, p2, d) - CGAL::ORIGIN);
    volume += vol;
    // Boundary facets through v: facets of this mesh cell whose neighbour is not a mesh cell.
    int iv = c->index(v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;
      CellHandle n = c->neighbor(i);
      if (!tr.is_infinite(n) && is_mesh_cell(n)) continue;
      Point q, r;
      bool first = true;
      for (int k = 1; k < 4; ++k) {
        int j = (i + k) % 4;
        if (j == iv) continue;
        (first ? q : r) = position(c->vertex(j));
        first = false;
      }
      Vector normal = 0.5 * CGAL::cross_product(q - x, r - x);  // |normal| = area
      if (normal * (position(c->vertex(i)) - x) < 0) normal = -normal;  // into the cell = into the domain
      boundary = boundary + (CGAL::squared_distance(x, q) + CGAL::squared_distance(x, r)) * normal;
    }
  }
  if (volume <= 0) return false;
  result = CGAL::ORIGIN + (weighted - 0.5 * (boundary / 6.0)) / volume;
  return true;
}

NodtReport nodt_pass(RestrictedDelaunay& rd, VertexRelocation& relocation, const Locking& locking) {
  const RegularTriangulation& tr = rd.triangulation();
  std::vector<std::pair<std::uint64_t, VertexHandle>> order;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    if (VertexRelocation::movable(v)) order.emplace_back(v->info().id, v);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  NodtReport report;
  for (auto [id, v] : order) {
    if (v->info().id != id) continue;  // memory reused: this vertex was moved already
    if (locking.update(v)) {
      ++report.locked;
      continue;
    }
    ++report.visited;
    Point optimal;
    if (!nodt_position(tr, v, optimal)) continue;
    Point origin = position(v);
    // Converged: a step below 10 % of the shortest incident edge is not worth a relocation
    // (5 % cost a quarter more time on the bracket for the same quality).
    thread_local std::vector<VertexHandle> neighbours;
    neighbours.clear();
    tr.finite_adjacent_vertices(v, std::back_inserter(neighbours));
    double shortest2 = HUGE_VAL;
    for (VertexHandle u : neighbours) shortest2 = std::min(shortest2, CGAL::squared_distance(origin, position(u)));
    if (CGAL::squared_distance(origin, optimal) < 0.01 * shortest2) {
      v->info().locked = true;  // until a neighbouring change unlocks it
      ++report.locked;
      continue;
    }
    bool done = false;
    for (double step : {1.0, 0.5}) {
      Point target = relocation.project(v, origin + step * (optimal - origin));
      if (CGAL::squared_distance(target, origin) == 0) break;
      auto [after, kept] = relocation.move(v, target, MoveRule::no_new_sliver);
      v = after;
      if (v == VertexHandle()) break;
      if (kept) {
        done = true;
        break;
      }
    }
    if (done) {
      ++report.moved;
    } else {
      // Rejected for this star: trying again is pointless until a neighbouring change unlocks it.
      if (v != VertexHandle()) v->info().locked = true;
      ++report.rejected;
    }
  }
  return report;
}

}  // namespace fcm
