#include "vertex_relocation.h"

#include <algorithm>
#include <map>

#include "criteria.h"
#include "tet_quality.h"

namespace fcm {

bool VertexRelocation::movable(VertexHandle v) {
  const VertexInfo& info = v->info();
  return info.ball < 0 && (info.dimension == VertexDimension::patch || info.dimension == VertexDimension::interior);
}

Point VertexRelocation::project(VertexHandle v, const Point& target) const {
  if (v->info().dimension == VertexDimension::patch) return rd_.domain().closest_point_on_patch(target, v->info().feature);
  return target;
}

int VertexRelocation::count_bad(CellHandle c) const {
  int bad = 0;
  if (is_mesh_cell(c)) {
    Assessment a = assess_cell(rd_, criteria_, c);
    bad += a.bad() && !a.guarded();
  }
  for (int i = 0; i < 4; ++i)
    if (c->info().facets[i].restricted()) {
      Assessment a = assess_facet(rd_, criteria_, c, i);
      bad += a.bad() && !a.guarded();
    }
  return bad;
}

void VertexRelocation::add_old_cell(CellHandle c, RegionQuality& q) {
  if (rd_.triangulation().is_infinite(c)) return;
  q.bad += count_bad(c);
  if (!is_mesh_cell(c)) return;
  double lo = dihedral_range(c).first;
  q.min_dihedral = std::min(q.min_dihedral, lo);
  q.slivers += lo < sliver_bound_;
}

bool VertexRelocation::conforming(VertexHandle v, VertexDimension dimension, RegionQuality& after) {
  const RegularTriangulation& tr = rd_.triangulation();
  for (auto [c, id] : changed_) {
    if (c->info().id != id || tr.is_infinite(c)) continue;  // destroyed again by the insertion
    for (int i = 0; i < 4; ++i) {
      const FacetInfo& facet = c->info().facets[i];
      if (!facet.restricted()) continue;
      if (facet.surface_hits != 1) return false;
      for (int k = 1; k < 4; ++k)
        if (!rd_.vertex_on_patch(c->vertex((i + k) % 4), facet.patch)) return false;
    }
    for (int k = 0; k < 4; ++k) {
      VertexHandle u = c->vertex(k);
      if (u != v && u->info().ball >= 0 &&
          CGAL::squared_distance(position(v), position(u)) <= weight(u))
        return false;  // inside a protecting ball: the crease edges would no longer be guaranteed
    }
    after.bad += count_bad(c);
    if (is_mesh_cell(c)) {
      if (cap_facet(rd_, c) >= 0) return false;
      double lo = dihedral_range(c).first;
      after.min_dihedral = std::min(after.min_dihedral, lo);
      after.slivers += lo < sliver_bound_;
    }
  }
  // The restricted facets through v, each once (from its canonical side).
  std::vector<CellHandle> incident;
  tr.incident_cells(v, std::back_inserter(incident));
  std::map<std::uint64_t, int> link_uses;  // link vertex id -> restricted facets through v and it
  for (CellHandle c : incident) {
    int iv = c->index(v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv || !c->info().facets[i].restricted() || !rd_.is_canonical_side(c, i)) continue;
      for (int k = 1; k < 4; ++k)
        if (c->vertex((i + k) % 4) != v) ++link_uses[c->vertex((i + k) % 4)->info().id];
    }
  }
  if (dimension == VertexDimension::interior) return link_uses.empty();
  if (link_uses.empty()) return false;
  for (const auto& entry : link_uses)
    if (entry.second != 2) return false;  // not a topological disk (paper 2.4.1)
  return true;
}

bool VertexRelocation::acceptable(VertexHandle v, VertexDimension dimension, MoveRule rule, const RegionQuality& before) {
  RegionQuality after;
  if (!conforming(v, dimension, after) || after.bad > before.bad) return false;
  if (rule == MoveRule::no_new_sliver) return !(after.min_dihedral < sliver_bound_ && after.min_dihedral < before.min_dihedral);
  if (after.min_dihedral < std::min(before.min_dihedral, quality_floor_)) return false;
  return after.slivers < before.slivers ||
         (after.slivers == before.slivers && after.slivers > 0 && after.min_dihedral > before.min_dihedral);
}

// An undone move leaves the mesh as it was, so it must not unlock the neighbours of v it touched
// (RestrictedDelaunay unlocks every vertex of every cell it rebuilds). v itself is the caller's.
void VertexRelocation::remember_locks(VertexHandle v) {
  locks_.clear();
  for (CellHandle c : star_)
    for (int k = 0; k < 4; ++k)
      if (c->vertex(k) != v) locks_.emplace_back(c->vertex(k), c->vertex(k)->info().locked);
}

void VertexRelocation::restore_locks() {
  for (auto [u, locked] : locks_) u->info().locked = locked;
}

std::pair<VertexHandle, bool> VertexRelocation::move(VertexHandle v, const Point& target, MoveRule rule) {
  const Point origin = position(v);
  const VertexInfo info = v->info();
  if (target == origin) return {v, false};
  RegionQuality before;
  star_.clear();
  rd_.triangulation().incident_cells(v, std::back_inserter(star_));
  for (CellHandle c : star_) add_old_cell(c, before);
  remember_locks(v);

  changed_.clear();
  fresh_.clear();
  if (rd_.move_in_place(v, target, fresh_)) {
    // No flip needed: the changed cells are the star, the vertex keeps its handle.
    for (CellHandle c : fresh_) changed_.emplace_back(c, c->info().id);
    if (acceptable(v, info.dimension, rule, before)) {
      ++accepted_;
      return {v, true};
    }
    ++rejected_;
    fresh_.clear();
    if (rd_.move_in_place(v, origin, fresh_)) {
      restore_locks();
      return {v, false};
    }
    // Cannot happen in exact arithmetic (the original star was regular); fall through to the
    // general path from the moved position.
    changed_.clear();
  }
  // The cells the relocation destroys (v's star, then the old cells in conflict with the target),
  // so that a rejected move can put them back.
  destroyed_.clear();
  rd_.record_cells(star_, v, destroyed_);
  fresh_.clear();
  rd_.remove_for_insert(v, fresh_);
  std::uint64_t first_new = UINT64_MAX;
  for (CellHandle c : fresh_) changed_.emplace_back(c, c->info().id), first_new = std::min<std::uint64_t>(first_new, c->info().id);
  conflicts_.clear();
  rd_.cells_in_conflict(target, conflicts_);
  old_conflicts_.clear();
  for (CellHandle c : conflicts_) {
    if (c->info().id >= first_new) continue;
    rd_.fill_facets_facing_unfilled(c);
    add_old_cell(c, before);
    old_conflicts_.push_back(c);
  }
  rd_.record_cells(old_conflicts_, VertexHandle(), destroyed_);
  const std::size_t vertices_before = rd_.number_of_vertices();
  fresh_.clear();
  VertexHandle moved = rd_.insert(WeightedPoint(target, 0), info, fresh_);
  bool keep = false;
  if (moved != VertexHandle()) {
    for (CellHandle c : fresh_) changed_.emplace_back(c, c->info().id);
    keep = acceptable(moved, info.dimension, rule, before);
  }
  if (keep) {
    ++accepted_;
    return {moved, true};
  }
  ++rejected_;
  fresh_.clear();
  if (moved != VertexHandle() && rd_.number_of_vertices() == vertices_before + 1) {
    created_.clear();
    for (auto [c, id] : changed_)
      if (c->info().id == id) created_.push_back(c);
    if (rd_.restore_cells(moved, WeightedPoint(origin, 0), info, destroyed_, created_, fresh_)) {
      restore_locks();
      return {moved, false};
    }
  }
  if (moved != VertexHandle()) rd_.remove_for_insert(moved, fresh_);
  VertexHandle back = rd_.insert(WeightedPoint(origin, 0), info, fresh_);
  restore_locks();
  return {back, false};
}

}  // namespace fcm
