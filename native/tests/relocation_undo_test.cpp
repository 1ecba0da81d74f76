// A relocation that needed flips is undone by putting its recorded cells back
// (RestrictedDelaunay::restore_cells) and its removal's cells get their caches only if the
// insertion keeps them (remove_for_insert). Both must leave exactly the state of the plain route,
// remove + insert at the target then remove + insert back at the origin: same cells, same
// relative cell ids, same caches, same vertex ids, cells and locks. Checked on two copies of one
// refined mesh, for many interior and patch vertices moved towards a neighbour. Then, with every
// cell's cached dihedral range filled (tet_quality.h), moves in place (the cells stay, the vertex
// moves) must leave no cell whose cached range differs from its angles (an undone move puts the
// vertex back, so it could not show a stale range).
// Usage: fcm_relocation_undo_test INPUT.mesh MAX_SIZE
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "refined_mesh.h"
#include "restricted_delaunay.h"
#include "tet_quality.h"
#include "vertex_relocation.h"

namespace {

fcm::VertexHandle vertex_with_id(const fcm::RegularTriangulation& tr, std::uint64_t id) {
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    if (v->info().id == id) return v;
  return fcm::VertexHandle();
}

// Everything later steps read, with cell ids replaced by their rank (only their order matters).
std::vector<double> state(const fcm::RegularTriangulation& tr) {
  std::vector<fcm::CellHandle> cells;
  for (auto c = tr.all_cells_begin(); c != tr.all_cells_end(); ++c) cells.push_back(c);
  std::sort(cells.begin(), cells.end(), [](fcm::CellHandle a, fcm::CellHandle b) { return a->info().id < b->info().id; });
  std::map<std::uint64_t, double> rank;
  for (std::size_t k = 0; k < cells.size(); ++k) rank[cells[k]->info().id] = static_cast<double>(k);
  std::vector<double> out;
  for (fcm::CellHandle c : cells) {
    const fcm::CellInfo& info = c->info();
    for (int k = 0; k < 4; ++k) out.push_back(tr.is_infinite(c->vertex(k)) ? -1.0 : double(c->vertex(k)->info().id));
    for (int k = 0; k < 4; ++k) out.push_back(rank.at(c->neighbor(k)->info().id));
    out.insert(out.end(), {double(info.inside), double(info.subdomain), double(info.has_far_vertex)});
    if (tr.is_infinite(c)) continue;
    out.insert(out.end(), {info.orthocenter.x(), info.orthocenter.y(), info.orthocenter.z()});
    for (const fcm::FacetInfo& f : info.facets) {
      out.insert(out.end(), {double(f.surface_hits), double(f.patch), f.squared_ball_radius});
      if (f.restricted()) out.insert(out.end(), {f.surface_center.x(), f.surface_center.y(), f.surface_center.z()});
    }
  }
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    out.insert(out.end(), {double(v->info().id), v->point().x(), v->point().y(), v->point().z(),
                           rank.at(v->cell()->info().id), double(v->info().locked)});
  return out;
}

// VertexRelocation::move's path for a move that needs flips, rejected.
void relocate_and_restore(fcm::RestrictedDelaunay& rd, fcm::VertexHandle v, const fcm::Point& target, int& restored) {
  const fcm::Point origin = fcm::position(v);
  const fcm::VertexInfo info = v->info();
  std::vector<fcm::CellHandle> star, fresh, conflicts, old_conflicts, created;
  std::vector<std::pair<fcm::CellHandle, std::uint64_t>> changed;
  std::vector<fcm::RestrictedDelaunay::CellRecord> records;
  rd.triangulation().incident_cells(v, std::back_inserter(star));
  rd.record_cells(star, v, records);
  rd.remove_for_insert(v, fresh);
  std::uint64_t first_new = UINT64_MAX;
  for (fcm::CellHandle c : fresh) changed.emplace_back(c, c->info().id), first_new = std::min(first_new, c->info().id);
  rd.cells_in_conflict(target, conflicts);
  for (fcm::CellHandle c : conflicts)
    if (c->info().id < first_new) rd.fill_facets_facing_unfilled(c), old_conflicts.push_back(c);
  rd.record_cells(old_conflicts, fcm::VertexHandle(), records);
  fresh.clear();
  fcm::VertexHandle moved = rd.insert(fcm::WeightedPoint(target, 0), info, fresh);
  for (fcm::CellHandle c : fresh) changed.emplace_back(c, c->info().id);
  for (auto [c, id] : changed)
    if (c->info().id == id) created.push_back(c);
  fresh.clear();
  if (moved != fcm::VertexHandle() &&
      rd.restore_cells(moved, fcm::WeightedPoint(origin, 0), info, records, created, fresh)) {
    ++restored;
    return;
  }
  if (moved != fcm::VertexHandle()) rd.remove(moved, fresh);
  rd.insert(fcm::WeightedPoint(origin, 0), info, fresh);
}

void relocate_plainly(fcm::RestrictedDelaunay& rd, fcm::VertexHandle v, const fcm::Point& target) {
  const fcm::Point origin = fcm::position(v);
  const fcm::VertexInfo info = v->info();
  std::vector<fcm::CellHandle> fresh;
  rd.remove(v, fresh);
  fcm::VertexHandle moved = rd.insert(fcm::WeightedPoint(target, 0), info, fresh);
  if (moved != fcm::VertexHandle()) rd.remove(moved, fresh);
  rd.insert(fcm::WeightedPoint(origin, 0), info, fresh);
}


void fill_dihedral_caches(const fcm::RegularTriangulation& tr) {
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) fcm::dihedral_range(c);
}

// Cells whose cached dihedral range is not the one of their vertices' positions now.
long stale_dihedral_caches(const fcm::RegularTriangulation& tr) {
  long stale = 0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    const std::pair<double, double> cached = c->info().dihedrals;
    if (std::isnan(cached.first)) continue;
    stale += cached != fcm::dihedral_range(fcm::position(c->vertex(0)), fcm::position(c->vertex(1)),
                                           fcm::position(c->vertex(2)), fcm::position(c->vertex(3)));
  }
  return stale;
}

// Moves in place every third movable vertex from the second on (those the relocations above left
// alone, so they still have their ids) a twentieth of the way to its nearest neighbour.
int move_in_place(fcm::RestrictedDelaunay& rd, const std::vector<std::uint64_t>& ids) {
  int moved = 0;
  std::vector<fcm::CellHandle> fresh;
  for (std::size_t k = 1; k < ids.size(); k += 3) {
    fcm::VertexHandle v = vertex_with_id(rd.triangulation(), ids[k]);
    if (v == fcm::VertexHandle()) continue;
    const fcm::VertexHandle nearest = fcm_test::nearest_neighbour(rd.triangulation(), v);
    fresh.clear();
    moved += rd.move_in_place(v, fcm::position(v) + 0.05 * (fcm::position(nearest) - fcm::position(v)), fresh);
  }
  return moved;
}

}  // namespace

int main(int argc, char** argv) {
  const auto [psc, max_size] = fcm_test::psc_and_size(argc, argv);
  auto undone = std::make_unique<fcm_test::RefinedMesh>(psc, max_size);
  auto plain = std::make_unique<fcm_test::RefinedMesh>(psc, max_size);
  if (state(undone->rd.triangulation()) != state(plain->rd.triangulation())) {
    std::printf("FAILED: two refinements of the same input differ\n");
    return 1;
  }
  std::vector<std::uint64_t> ids;
  for (auto v = plain->rd.triangulation().finite_vertices_begin(); v != plain->rd.triangulation().finite_vertices_end(); ++v)
    if (fcm::VertexRelocation::movable(v)) ids.push_back(v->info().id);
  std::sort(ids.begin(), ids.end());
  int moves = 0, restored = 0;
  for (std::size_t k = 0; k < ids.size(); k += 3, ++moves) {
    fcm::VertexHandle a = vertex_with_id(undone->rd.triangulation(), ids[k]);
    fcm::VertexHandle b = vertex_with_id(plain->rd.triangulation(), ids[k]);
    // 60 % of the way to the nearest neighbour: far enough to need flips.
    const fcm::VertexHandle nearest = fcm_test::nearest_neighbour(plain->rd.triangulation(), b);
    const fcm::Point target = fcm::position(b) + 0.6 * (fcm::position(nearest) - fcm::position(b));
    relocate_and_restore(undone->rd, a, target, restored);
    relocate_plainly(plain->rd, b, target);
  }
  bool same = state(undone->rd.triangulation()) == state(plain->rd.triangulation());
  std::printf("%s: %d moves undone (%d by restoring the recorded cells); state %s the one of remove + insert\n",
              same && restored > moves / 2 ? "ok" : "FAILED", moves, restored, same ? "equal to" : "DIFFERENT from");
  fill_dihedral_caches(plain->rd.triangulation());
  const int in_place = move_in_place(plain->rd, ids);
  const long stale = stale_dihedral_caches(plain->rd.triangulation());
  const bool fresh_caches = stale == 0 && in_place > 0;
  std::printf("%s: %d vertices moved in place, %ld cells with a stale dihedral range\n", fresh_caches ? "ok" : "FAILED",
              in_place, stale);
  return same && restored > moves / 2 && fresh_caches ? 0 : 1;
}
