#pragma once
// The regular triangulation with its restriction to the domain (paper 2.4.1): which cells are
// inside (orthocenter in the domain), which facets are restricted (dual power edge meets the
// surface) and where their surface Delaunay balls are. The caches live in the cell infos and are
// filled for every cell an insertion or removal creates, so the refinement reads them for free.
#include <array>
#include <cstdint>
#include <vector>

#include <CGAL/Robust_weighted_circumcenter_filtered_traits_3.h>

#include "aabb_domain.h"
#include "geometry_types.h"

namespace fcm {

class RestrictedDelaunay {
 public:
  explicit RestrictedDelaunay(const AabbDomain& domain);

  const RegularTriangulation& triangulation() const { return tr_; }
  const AabbDomain& domain() const { return domain_; }

  // Inserts `p`; returns a null handle when it would be hidden or duplicates a vertex.
  // The cells created are appended to `fresh`, their caches filled. `near`: as for cells_in_conflict.
  VertexHandle insert(const WeightedPoint& p, VertexInfo info, std::vector<CellHandle>& fresh,
                      CellHandle near = CellHandle());
  void remove(VertexHandle v, std::vector<CellHandle>& fresh);
  // remove, for a removal the next insert follows nearby (a relocation), which destroys most of
  // the new cells: they get their ids now but their caches only in that insert, and only those
  // it keeps. Until then only geometric queries (cells_in_conflict) may look at them.
  void remove_for_insert(VertexHandle v, std::vector<CellHandle>& fresh);
  // The facets of an older cell that face those unfilled cells, as remove would have left them
  // (computed from the new side): what assessing that cell before the insert reads.
  void fill_facets_facing_unfilled(CellHandle c);
  // Moves v to p (its weight kept) without changing the combinatorics, when its star stays a
  // positively oriented, locally regular set of cells; the star's caches are recomputed and its
  // cells appended to `fresh`. Returns false, changing nothing, when the move needs flips.
  bool move_in_place(VertexHandle v, const Point& p, std::vector<CellHandle>& fresh);

  // Undoing a relocation (remove v, insert it elsewhere) without a CGAL removal and reinsertion,
  // which cost several times more: the cells it destroys are recorded first and put back after.
  struct CellRecord {
    std::array<VertexHandle, 4> vertices;  // null: the relocated vertex (it changes handle)
    std::array<CellHandle, 4> neighbors;   // as they were when recorded
    std::array<int, 4> mirrors;            // index of the recorded cell in each neighbour
  };
  // Appends a record of each of `cells`, with `relocated`'s slots left null.
  void record_cells(const std::vector<CellHandle>& cells, VertexHandle relocated, std::vector<CellRecord>& records) const;
  // Replaces `created` (the live cells the relocation made) by the recorded ones, with `moved` put
  // back at `origin` under `info` and a new insertion id. Ids and caches come out as removing
  // `moved` and inserting `origin` would leave them: the cells not incident to it are filled first,
  // then its star; the restored cells are appended to `fresh` in that order. Returns false,
  // changing nothing, unless the records exactly tile the region of `created`.
  bool restore_cells(VertexHandle moved, const WeightedPoint& origin, VertexInfo info,
                     const std::vector<CellRecord>& records, const std::vector<CellHandle>& created,
                     std::vector<CellHandle>& fresh);

  // Cells whose orthosphere `p` (unweighted) is in conflict with: those an insertion would destroy.
  // `near`: a cell close to p where the walk starts (default: where the last change was), which
  // only saves time.
  void cells_in_conflict(const Point& p, std::vector<CellHandle>& cells, CellHandle near = CellHandle()) const;
  // The vertex of least power distance to `p`, and that power distance (< 0: p is inside its ball).
  std::pair<VertexHandle, double> nearest_power_vertex(const Point& p, CellHandle near = CellHandle()) const;
  bool is_edge(VertexHandle a, VertexHandle b) const;

  // Is `v` on `patch`? Crease and corner vertices are on every patch incident to their feature.
  bool vertex_on_patch(VertexHandle v, int patch) const;
  // The restricted facets of the triangulation, seen from the cell with the smaller id.
  bool is_canonical_side(CellHandle c, int i) const;

  std::size_t number_of_vertices() const { return tr_.number_of_vertices(); }

 private:
  void mark_destroyed_cells(const WeightedPoint& p, CellHandle located);
  void fill_caches(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last);
  // fill_caches in two steps: layouts, ids, vertex cells and unlocking; then the geometry.
  void label_cells(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last);
  void compute_caches(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last);
  // The geometry of the cells remove_for_insert left unfilled that are still alive.
  void flush_unfilled();
  void compute_cell(CellHandle c);
  void compute_facet(CellHandle c, int i);
  // The surface hits of a dual edge (a segment between two orthocenters or, for a hull facet, a
  // ray), sorted so that their order does not depend on the search structure.
  template <class Query>
  const std::vector<SurfaceHit>& dual_edge_hits(const Query& query);

  const AabbDomain& domain_;
  RegularTriangulation tr_;
  // Nearly flat cells (four surface points on a planar patch) have orthocenters that inexact
  // constructions put anywhere; this functor falls back to exact arithmetic when needed.
  CGAL::Robust_weighted_circumcenter_filtered_traits_3<Kernel> robust_traits_;
  std::uint64_t next_cell_id_ = 1;
  std::uint64_t next_vertex_id_ = 1;
  std::uint64_t first_unfilled_id_ = UINT64_MAX;
  double duplicate_tolerance2_;  // two surface hits closer than this are one hit (shared PSC edge)
  mutable CellHandle hint_;
  std::vector<SurfaceHit> hits_;
  const std::vector<SurfaceHit> no_hits_;
  std::vector<CellHandle> dying_, star_, created_sorted_, restored_, unfilled_;
  std::vector<char> known_;
};

}  // namespace fcm
