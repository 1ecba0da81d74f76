#pragma once
// Paper 2.4: refinement in order of increasing dimension (crease edges, restricted facets, then
// restricted cells), one Steiner point at a time from priority queues.
#include <cstdint>
#include <queue>
#include <tuple>
#include <vector>

#include "criteria.h"
#include "fcm/mesher.h"
#include "independent_set.h"
#include "protecting_balls.h"
#include "restricted_delaunay.h"
#include "steiner_points.h"

namespace fcm {

class Refinement {
 public:
  Refinement(RestrictedDelaunay& rd, CreaseProtection& protection, const Criteria& criteria, long max_vertices,
             const ProgressCallback& progress);

  // Refines until no element is bad, or until `batch` Steiner points were inserted (0 = no
  // limit), one at a time from the priority queues (worst first). `inserted` receives the number
  // of points inserted by this call.
  MeshStatus run(long batch, long& inserted);
  // One batch of Algorithm 2 (paper 2.4.3): the independent set of conflict regions, built from
  // the bad facets (worst first), then from the bad cells (multiple choice), inserted at once.
  // inserted == 0 means nothing is left to refine. The paper optimises after each such batch.
  MeshStatus run_independent_set(long& inserted);
  // The fallback of paper 2.6 for the slivers perturbation left: the Steiner point of every mesh
  // cell whose smallest dihedral angle is under `bound` (its orthocenter, or the surface point of
  // the facet it encroaches), each cell once, then refinement until no element is bad. A sliver
  // whose smallest angle sits at a protected crease segment splits that segment instead (unless
  // the crease's wedge there is under `bound`): the angles of the tets around the segment sum to
  // the wedge, and a point inserted in the sliver only adds a tet to them. `inserted` receives the points (and protection changes) it made.
  MeshStatus refine_slivers(double bound, long& inserted);
  // Forget the queues and assess every element again (after vertices moved).
  void reset_queues();
  void add_statistics(Statistics& statistics) const;
  // Total of the `PROGRESS refine` lines: the estimated final vertex count, never below `done`
  // and never above --max-vertices.
  void set_estimated_vertices(long estimate) { estimated_vertices_ = estimate; }
  long progress_total(long done) const;

 private:
  struct Task {
    double priority;
    std::uint64_t cell_id;  // the cell is stale when its id changed (CGAL recycles cell memory)
    CellHandle cell;
    int facet;  // -1 for the cell itself
    bool operator<(const Task& other) const {
      // Largest priority first; ties go to the oldest cell, so the order never depends on pointers.
      return std::tie(priority, other.cell_id, other.facet) < std::tie(other.priority, cell_id, facet);
    }
  };

  void enqueue(const std::vector<CellHandle>& fresh);
  void enqueue_all();
  void consider_facet(CellHandle c, int i);
  void consider_cell(CellHandle c);
  void process(const Task& task);
  // Inserts or reprotects; true if the mesh changed. `source`: the live cell the point comes from,
  // where locating it starts (the last change can be far away).
  bool apply(const SteinerPoint& steiner, CellHandle source = CellHandle());
  long insert_independent_set();  // returns how many points (or protection changes) it made
  void repair_all_crease_edges();
  // Adds a Steiner point to the independent set (or refines the protection at once).
  void select(const SteinerPoint& steiner);
  void report_progress();
  bool insert(const SteinerPoint& steiner, CellHandle source = CellHandle());  // false if hidden or a duplicate
  // Reinserts the balls whose size changed; false if there was nothing to change.
  bool reprotect(const std::vector<int>& changed_balls);
  // Removes the unweighted vertices a (re)inserted ball covers. The protection assumes none
  // (protecting_balls.cpp), and the regular triangulation drops such a vertex as hidden at the
  // next insertion near it, behind the back of everything that holds it.
  void remove_vertices_inside(VertexHandle ball_vertex);
  // Splits the crease segment at which the sliver c has its smallest dihedral angle, if it has it
  // at one and the domain's wedge there is at least `bound`; true if the protection changed.
  bool split_sliver_crease_edge(CellHandle c, double bound);
  double wedge_at_edge(CellHandle c, int i, int j) const;
  // Splits the protection where two consecutive balls are not joined by an edge; true if it did.
  bool repair_crease_edges();
  int count_missing_crease_edges() const;

  RestrictedDelaunay& rd_;
  CreaseProtection& protection_;
  Criteria criteria_;
  long max_vertices_;
  long estimated_vertices_ = 0;
  const ProgressCallback& progress_;
  std::priority_queue<Task> facet_queue_, cell_queue_;
  std::vector<CellHandle> fresh_;
  IndependentSet independent_set_;
  MultipleChoice multiple_choice_;
  std::vector<SteinerPoint> selected_;
  long reported_insertions_ = 0;

  long insertions_ = 0;
  long protection_refinements_ = 0;
  long skipped_guard_ = 0;
  long skipped_protection_guard_ = 0;
  long crease_repairs_ = 0;
  long sliver_crease_splits_ = 0;
  long independent_sets_ = 0;
};

}  // namespace fcm
