#include "refinement.h"

#include <algorithm>

#include "initialization.h"
#include "tet_quality.h"

namespace fcm {
namespace {
// The multiple-choice draws are seeded by a constant: the output depends on --seed only through
// the sliver perturbation, as before.
constexpr std::uint32_t kMultipleChoiceSeed = 20;
constexpr long kMaxCreaseRepairs = 200;
}  // namespace

Refinement::Refinement(RestrictedDelaunay& rd, CreaseProtection& protection, const Criteria& criteria,
                       long max_vertices, const ProgressCallback& progress)
    : rd_(rd),
      protection_(protection),
      criteria_(criteria),
      max_vertices_(max_vertices),
      progress_(progress),
      independent_set_(rd),
      multiple_choice_(kMultipleChoiceSeed) {}

void Refinement::consider_facet(CellHandle c, int i) {
  if (!c->info().facets[i].restricted()) return;
  Assessment a = assess_facet(rd_, criteria_, c, i);
  if (a.bad() && !a.guarded()) facet_queue_.push({a.priority, c->info().id, c, i});
}

void Refinement::consider_cell(CellHandle c) {
  if (!c->info().inside) return;
  Assessment a = assess_cell(rd_, criteria_, c);
  if (a.bad() && !a.guarded()) cell_queue_.push({a.priority, c->info().id, c, -1});
}

void Refinement::enqueue(const std::vector<CellHandle>& fresh) {
  if (fresh.empty()) return;
  std::uint64_t first_fresh_id = fresh.front()->info().id;
  for (CellHandle c : fresh) first_fresh_id = std::min(first_fresh_id, c->info().id);
  for (CellHandle c : fresh) {
    consider_cell(c);
    // Each facet once: from the fresh side, or from the older fresh cell when both are fresh.
    for (int i = 0; i < 4; ++i) {
      std::uint64_t neighbour_id = c->neighbor(i)->info().id;
      if (neighbour_id < first_fresh_id || c->info().id < neighbour_id) consider_facet(c, i);
    }
  }
}

void Refinement::enqueue_all() {
  const RegularTriangulation& tr = rd_.triangulation();
  for (auto c = tr.all_cells_begin(); c != tr.all_cells_end(); ++c) {
    consider_cell(c);
    for (int i = 0; i < 4; ++i)
      if (rd_.is_canonical_side(c, i)) consider_facet(c, i);
  }
}

bool Refinement::insert(const SteinerPoint& steiner, CellHandle source) {
  fresh_.clear();
  if (rd_.insert(WeightedPoint(steiner.point, 0), steiner.info, fresh_, source) == VertexHandle()) {
    ++skipped_guard_;
    return false;
  }
  ++insertions_;
  enqueue(fresh_);
  return true;
}

bool Refinement::reprotect(const std::vector<int>& changed_balls) {
  if (changed_balls.empty()) return false;
  ++protection_refinements_;
  for (int b : changed_balls) {
    VertexHandle v = protection_.balls()[b].vertex;
    if (v == VertexHandle()) continue;
    fresh_.clear();
    rd_.remove(v, fresh_);
    protection_.set_vertex(b, VertexHandle());
    enqueue(fresh_);
  }
  for (int b : changed_balls) {
    fresh_.clear();
    VertexHandle v = insert_protecting_ball(rd_, protection_, b, fresh_);
    enqueue(fresh_);
    if (v != VertexHandle()) remove_vertices_inside(v);
  }
  return true;
}

void Refinement::remove_vertices_inside(VertexHandle ball_vertex) {
  const RegularTriangulation& tr = rd_.triangulation();
  const double squared_radius = ball_vertex->point().weight();
  std::vector<VertexHandle> neighbours, inside;
  do {
    neighbours.clear();
    inside.clear();
    tr.finite_adjacent_vertices(ball_vertex, std::back_inserter(neighbours));
    for (VertexHandle v : neighbours)
      if (v->info().ball < 0 && v->info().dimension != VertexDimension::far &&
          CGAL::squared_distance(position(v), position(ball_vertex)) < squared_radius)
        inside.push_back(v);
    for (VertexHandle v : inside) {
      fresh_.clear();
      rd_.remove(v, fresh_);
      enqueue(fresh_);
    }
  } while (!inside.empty());
}

bool Refinement::apply(const SteinerPoint& steiner, CellHandle source) {
  switch (steiner.action) {
    case SteinerAction::insert:
      return insert(steiner, source);
    case SteinerAction::refine_protection:
      if (reprotect(protection_.refine_around(steiner.ball))) return true;
      ++skipped_protection_guard_;
      return false;
    case SteinerAction::skip:
      ++skipped_guard_;
      return false;
  }
  return false;
}

MeshStatus Refinement::refine_slivers(double bound, long& inserted) {
  const long start = insertions_ + protection_refinements_;
  std::vector<std::pair<std::uint64_t, CellHandle>> slivers;  // in id order, not memory order
  const RegularTriangulation& tr = rd_.triangulation();
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    if (is_mesh_cell(c) && dihedral_range(c).first < bound) slivers.emplace_back(c->info().id, c);
  std::sort(slivers.begin(), slivers.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto [id, c] : slivers) {
    if (c->info().id != id) continue;  // destroyed by an earlier point
    if (split_sliver_crease_edge(c, bound)) continue;
    if (assess_cell(rd_, criteria_, c).guarded()) {
      ++skipped_guard_;
      continue;
    }
    apply(cell_steiner_point(rd_, criteria_, c), c);
  }
  long cleanup = 0;
  MeshStatus status = run(0, cleanup);
  inserted = insertions_ + protection_refinements_ - start;
  return status;
}

// Sum of the dihedral angles at edge (i, j) of c over the mesh cells around it: the domain's wedge
// there (360 degrees inside the domain).
double Refinement::wedge_at_edge(CellHandle c, int i, int j) const {
  const RegularTriangulation& tr = rd_.triangulation();
  VertexHandle u = c->vertex(i), v = c->vertex(j);
  double wedge = 0;
  auto cell = tr.incident_cells(c, i, j), first = cell;
  do {
    if (tr.is_infinite(cell) || !is_mesh_cell(cell)) continue;
    Point others[2];
    int n = 0;
    for (int k = 0; k < 4; ++k)
      if (cell->vertex(k) != u && cell->vertex(k) != v) others[n++] = position(cell->vertex(k));
    wedge += dihedral_at_edge(position(u), position(v), others[0], others[1]);
  } while (++cell != first);
  return wedge;
}

bool Refinement::split_sliver_crease_edge(CellHandle c, double bound) {
  const int* sharpest = kTetEdges[0];
  double smallest = 180;
  for (const auto& e : kTetEdges) {
    double angle = dihedral_at_edge(position(c->vertex(e[0])), position(c->vertex(e[1])), position(c->vertex(e[2])),
                                    position(c->vertex(e[3])));
    if (angle < smallest) smallest = angle, sharpest = e;
  }
  int a = c->vertex(sharpest[0])->info().ball, b = c->vertex(sharpest[1])->info().ball;
  if (a < 0 || b < 0) return false;
  std::optional<std::pair<int, int>> segment = protection_.segment_between(a, b);
  // Where the crease's wedge itself is under the bound (the step capacitor's 13.7-degree creases)
  // no split can lift its tets; it would only spend vertices.
  if (!segment || wedge_at_edge(c, sharpest[0], sharpest[1]) < bound) return false;
  if (!reprotect(protection_.split_segment(segment->first, segment->second))) return false;
  ++sliver_crease_splits_;
  return true;
}

void Refinement::process(const Task& task) {
  CellHandle c = task.cell;
  SteinerPoint steiner;
  if (task.facet >= 0) {
    if (!c->info().facets[task.facet].restricted()) return;
    Assessment a = assess_facet(rd_, criteria_, c, task.facet);
    if (!a.bad()) return;
    steiner = facet_steiner_point(rd_, criteria_, c, task.facet);
  } else {
    if (!c->info().inside || !assess_cell(rd_, criteria_, c).bad()) return;
    steiner = cell_steiner_point(rd_, criteria_, c);
  }
  bool changed = apply(steiner, c);
  // A redirected point (encroached facet, protection) may leave the element in place: requeue it.
  if (changed && c->info().id == task.cell_id) {
    if (task.facet >= 0)
      consider_facet(c, task.facet);
    else
      consider_cell(c);
  }
}

int Refinement::count_missing_crease_edges() const {
  int missing = 0;
  for (const CreaseProtection::Chain& chain : protection_.chains())
    for (std::size_t k = 0; k + 1 < chain.balls.size(); ++k) {
      VertexHandle a = protection_.balls()[chain.balls[k]].vertex, b = protection_.balls()[chain.balls[k + 1]].vertex;
      missing += a == VertexHandle() || b == VertexHandle() || !rd_.is_edge(a, b);
    }
  return missing;
}

bool Refinement::repair_crease_edges() {
  const std::vector<CreaseProtection::Chain>& chains = protection_.chains();
  for (std::size_t i = 0; i < chains.size(); ++i)
    for (std::size_t k = 0; k + 1 < chains[i].balls.size(); ++k) {
      VertexHandle a = protection_.balls()[chains[i].balls[k]].vertex;
      VertexHandle b = protection_.balls()[chains[i].balls[k + 1]].vertex;
      if (a != VertexHandle() && b != VertexHandle() && rd_.is_edge(a, b)) continue;
      if (reprotect(protection_.split_segment(static_cast<int>(i), static_cast<int>(k)))) {
        ++crease_repairs_;
        return true;
      }
    }
  return false;
}

void Refinement::repair_all_crease_edges() {
  while (crease_repairs_ < kMaxCreaseRepairs && repair_crease_edges()) {
  }
}

void Refinement::reset_queues() {
  facet_queue_ = {};
  cell_queue_ = {};
  enqueue_all();
}

void Refinement::report_progress() {
  if (insertions_ - reported_insertions_ < 2000) return;
  reported_insertions_ = insertions_;
  long done = static_cast<long>(rd_.number_of_vertices());
  progress_("refine", done, progress_total(done),
            std::to_string(facet_queue_.size()) + " facets and " + std::to_string(cell_queue_.size()) + " cells queued");
}

void Refinement::select(const SteinerPoint& steiner) {
  switch (steiner.action) {
    case SteinerAction::insert:
      if (independent_set_.try_add(steiner.point)) selected_.push_back(steiner);
      break;
    case SteinerAction::refine_protection:
      // Rare, and it removes vertices, which the conflict regions do not describe: done at once.
      if (!reprotect(protection_.refine_around(steiner.ball))) ++skipped_protection_guard_;
      break;
    case SteinerAction::skip:
      ++skipped_guard_;
      break;
  }
}

long Refinement::insert_independent_set() {
  long start = insertions_ + protection_refinements_;
  reset_queues();
  independent_set_.clear();
  selected_.clear();
  // Facets in order, worst first (creases are protected by balls, so there are no crease edges).
  while (!facet_queue_.empty()) {
    Task task = facet_queue_.top();
    facet_queue_.pop();
    if (task.cell->info().id != task.cell_id || independent_set_.covers(task.cell)) continue;
    select(facet_steiner_point(rd_, criteria_, task.cell, task.facet));
  }
  // Cells by multiple choice among those no region covers yet.
  std::vector<BadCell> pool;
  pool.reserve(cell_queue_.size());
  for (; !cell_queue_.empty(); cell_queue_.pop()) {
    const Task& task = cell_queue_.top();
    pool.push_back({task.cell, task.cell_id, task.priority});
  }
  multiple_choice_.reset(std::move(pool));
  auto usable = [&](const BadCell& b) { return b.cell->info().id == b.id && !independent_set_.covers(b.cell); };
  for (BadCell worst; multiple_choice_.next(usable, worst);) select(cell_steiner_point(rd_, criteria_, worst.cell));
  for (const SteinerPoint& steiner : selected_) {
    if (static_cast<long>(rd_.number_of_vertices()) >= max_vertices_) break;
    insert(steiner);
    report_progress();
  }
  return insertions_ + protection_refinements_ - start;
}

MeshStatus Refinement::run(long batch, long& inserted) {
  long start = insertions_ + protection_refinements_;
  inserted = 0;
  repair_all_crease_edges();
  reset_queues();
  while (true) {
    inserted = insertions_ + protection_refinements_ - start;
    if (batch > 0 && inserted >= batch) return MeshStatus::success;
    if (static_cast<long>(rd_.number_of_vertices()) >= max_vertices_) return MeshStatus::limit_reached;
    std::priority_queue<Task>* queue = !facet_queue_.empty() ? &facet_queue_ : !cell_queue_.empty() ? &cell_queue_ : nullptr;
    if (!queue) {
      // Creases first in principle; in practice a missing crease edge only shows up once the
      // surface is dense, so check again whenever the queues run dry.
      if (crease_repairs_ < kMaxCreaseRepairs && repair_crease_edges()) continue;
      return MeshStatus::success;
    }
    Task task = queue->top();
    queue->pop();
    if (task.cell->info().id != task.cell_id) continue;  // destroyed since it was queued
    process(task);
    report_progress();
  }
}

MeshStatus Refinement::run_independent_set(long& inserted) {
  long start = insertions_ + protection_refinements_;
  repair_all_crease_edges();
  if (static_cast<long>(rd_.number_of_vertices()) >= max_vertices_) {
    inserted = 0;
    return MeshStatus::limit_reached;
  }
  ++independent_sets_;
  while (insert_independent_set() == 0 && crease_repairs_ < kMaxCreaseRepairs && repair_crease_edges()) {
  }
  inserted = insertions_ + protection_refinements_ - start;
  return static_cast<long>(rd_.number_of_vertices()) >= max_vertices_ ? MeshStatus::limit_reached : MeshStatus::success;
}

long Refinement::progress_total(long done) const {
  return std::min(max_vertices_, std::max(done, estimated_vertices_));
}

void Refinement::add_statistics(Statistics& statistics) const {
  long facets_left = 0, cells_left = 0;
  const RegularTriangulation& tr = rd_.triangulation();
  for (auto c = tr.all_cells_begin(); c != tr.all_cells_end(); ++c) {
    if (c->info().inside && assess_cell(rd_, criteria_, c).bad()) ++cells_left;
    for (int i = 0; i < 4; ++i)
      if (rd_.is_canonical_side(c, i) && c->info().facets[i].restricted() && assess_facet(rd_, criteria_, c, i).bad())
        ++facets_left;
  }
  statistics.set("steiner_insertions", insertions_);
  statistics.set("independent_sets", independent_sets_);
  statistics.set("protection_refinements", protection_refinements_);
  statistics.set("crease_edge_repairs", crease_repairs_);
  statistics.set("sliver_crease_splits", sliver_crease_splits_);
  statistics.set("skipped_min_size_guard", skipped_guard_);
  statistics.set("skipped_protection_guard", skipped_protection_guard_);
  statistics.set("unrefined_facets", facets_left);
  statistics.set("unrefined_cells", cells_left);
  statistics.set("protection_conflicts_unresolved", protection_.unresolved_conflicts());
  statistics.set("crease_edges_missing", count_missing_crease_edges());
}

}  // namespace fcm
