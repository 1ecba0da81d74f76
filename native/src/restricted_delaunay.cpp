// All calls into CGAL's Regular_triangulation_3 go through this file, so its heavy templates are
// instantiated once.
#include "restricted_delaunay.h"

#include <algorithm>
#include <array>

namespace fcm {

RestrictedDelaunay::RestrictedDelaunay(const AabbDomain& domain) : domain_(domain) {
  const CGAL::Bbox_3& b = domain.bbox();
  double diagonal2 = CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) + CGAL::square(b.zmax() - b.zmin());
  duplicate_tolerance2_ = 1e-20 * diagonal2;
}

VertexHandle RestrictedDelaunay::insert(const WeightedPoint& p, VertexInfo info, std::vector<CellHandle>& fresh,
                                        CellHandle near) {
  std::size_t before = tr_.number_of_vertices();
  int dimension_before = tr_.dimension();
  VertexHandle v;
  if (dimension_before == 3) {
    RegularTriangulation::Locate_type lt;
    int li, lj;
    CellHandle c = tr_.locate(p, lt, li, lj, near != CellHandle() ? near : hint_);
    if (lt == RegularTriangulation::VERTEX || tr_.side_of_power_sphere(c, p) != CGAL::ON_BOUNDED_SIDE) {
      flush_unfilled();
      return VertexHandle();  // duplicate or hidden
    }
    mark_destroyed_cells(p, c);
    flush_unfilled();  // before CGAL reuses the memory of the cells it destroys
    v = tr_.insert(p, lt, c, li, lj);
  } else {
    v = tr_.insert(p, hint_);
  }
  // In dimension 3 the point was checked above, so CGAL made a new vertex, even where it hid others
  // (the unweighted vertices inside a protecting ball): the count then stays or drops. Taking an
  // unchanged count for a duplicate there left the ball's vertex without its info and hint_ on a
  // destroyed cell (a crash on the plate with a hole at max size 2, with crease splits).
  if (v == VertexHandle() || (dimension_before < 3 && tr_.number_of_vertices() == before)) return VertexHandle();
  info.id = next_vertex_id_++;
  v->info() = info;
  hint_ = v->cell();
  if (tr_.dimension() < 3) return v;  // no cells yet, nothing to cache
  std::size_t first = fresh.size();
  if (dimension_before < 3) {
    for (auto c = tr_.all_cells_begin(); c != tr_.all_cells_end(); ++c) fresh.push_back(c);
  } else {
    tr_.incident_cells(v, std::back_inserter(fresh));
  }
  fill_caches(fresh.begin() + first, fresh.end());
  hint_ = v->cell();
  return v;
}

// CGAL recycles the memory of destroyed cells and a freed cell still holds its old info, so queue
// entries recognise a destroyed cell only if we clear its id before CGAL destroys it.
void RestrictedDelaunay::mark_destroyed_cells(const WeightedPoint& p, CellHandle located) {
  dying_.clear();
  tr_.find_conflicts(p, located, CGAL::Emptyset_iterator(), std::back_inserter(dying_));
  for (CellHandle c : dying_) c->info().id = 0;
}

void RestrictedDelaunay::remove(VertexHandle v, std::vector<CellHandle>& fresh) {
  std::size_t first = fresh.size();
  remove_for_insert(v, fresh);
  unfilled_.clear();
  compute_caches(fresh.begin() + first, fresh.end());
}

void RestrictedDelaunay::remove_for_insert(VertexHandle v, std::vector<CellHandle>& fresh) {
  flush_unfilled();
  dying_.clear();
  tr_.incident_cells(v, std::back_inserter(dying_));
  for (CellHandle c : dying_) c->info().id = 0;
  std::size_t first = fresh.size();
  tr_.remove_and_give_new_cells(v, std::back_inserter(fresh));
  label_cells(fresh.begin() + first, fresh.end());
  unfilled_.assign(fresh.begin() + first, fresh.end());
  first_unfilled_id_ = unfilled_.empty() ? UINT64_MAX : unfilled_.front()->info().id;
  hint_ = fresh.size() > first ? fresh[first] : tr_.infinite_cell();
}

bool RestrictedDelaunay::move_in_place(VertexHandle v, const Point& p, std::vector<CellHandle>& fresh) {
  star_.clear();
  tr_.incident_cells(v, std::back_inserter(star_));
  for (CellHandle c : star_)
    for (int i = 0; i < 4; ++i)
      if (tr_.is_infinite(c->neighbor(i)) || tr_.is_infinite(c)) return false;
  const WeightedPoint old = v->point();
  v->set_point(WeightedPoint(p, old.weight()));
  auto orientation = tr_.geom_traits().orientation_3_object();
  bool regular = true;
  for (CellHandle c : star_) {
    if (orientation(position(c->vertex(0)), position(c->vertex(1)), position(c->vertex(2)), position(c->vertex(3))) !=
        CGAL::POSITIVE) {
      regular = false;
      break;
    }
  }
  for (std::size_t k = 0; regular && k < star_.size(); ++k) {
    CellHandle c = star_[k];
    for (int i = 0; i < 4 && regular; ++i) {
      CellHandle n = c->neighbor(i);
      regular = tr_.side_of_power_sphere(c, n->vertex(n->index(c))->point(), false) != CGAL::ON_BOUNDED_SIDE;
    }
  }
  if (!regular) {
    v->set_point(old);
    return false;
  }
  std::size_t first = fresh.size();
  fresh.insert(fresh.end(), star_.begin(), star_.end());
  fill_caches(fresh.begin() + first, fresh.end());
  hint_ = v->cell();
  return true;
}

void RestrictedDelaunay::record_cells(const std::vector<CellHandle>& cells, VertexHandle relocated,
                                      std::vector<CellRecord>& records) const {
  for (CellHandle c : cells) {
    CellRecord r;
    for (int k = 0; k < 4; ++k) {
      r.vertices[k] = c->vertex(k) == relocated ? VertexHandle() : c->vertex(k);
      r.neighbors[k] = c->neighbor(k);
      r.mirrors[k] = c->neighbor(k)->index(c);
    }
    records.push_back(r);
  }
}

bool RestrictedDelaunay::restore_cells(VertexHandle moved, const WeightedPoint& origin, VertexInfo info,
                                       const std::vector<CellRecord>& records, const std::vector<CellHandle>& created,
                                       std::vector<CellHandle>& fresh) {
  auto less = [](CellHandle a, CellHandle b) { return &*a < &*b; };
  created_sorted_.assign(created.begin(), created.end());
  std::sort(created_sorted_.begin(), created_sorted_.end(), less);
  auto is_created = [&](CellHandle c) {
    return std::binary_search(created_sorted_.begin(), created_sorted_.end(), c, less);
  };
  // The facets of the records by their vertices: a pair lies inside the region, a single one on
  // its border, where it must face a kept cell that faces a created one.
  struct RecordFacet {
    std::array<const void*, 3> key;
    int record, facet;
  };
  thread_local std::vector<RecordFacet> facets;
  facets.clear();
  auto vertex_of = [&](const CellRecord& r, int k) { return r.vertices[k] == VertexHandle() ? moved : r.vertices[k]; };
  for (std::size_t r = 0; r < records.size(); ++r)
    for (int i = 0; i < 4; ++i) {
      RecordFacet f{{}, static_cast<int>(r), i};
      for (int k = 1; k < 4; ++k) {
        VertexHandle u = vertex_of(records[r], (i + k) % 4);
        if (u == tr_.infinite_vertex()) return false;
        f.key[k - 1] = &*u;
      }
      std::sort(f.key.begin(), f.key.end());
      facets.push_back(f);
    }
  std::sort(facets.begin(), facets.end(), [](const RecordFacet& a, const RecordFacet& b) { return a.key < b.key; });
  std::size_t border = 0;
  for (std::size_t k = 0; k < facets.size(); ++k) {
    bool paired = (k + 1 < facets.size() && facets[k + 1].key == facets[k].key) || (k > 0 && facets[k - 1].key == facets[k].key);
    if (k + 2 < facets.size() && facets[k + 2].key == facets[k].key) return false;
    if (paired) continue;
    const CellRecord& r = records[facets[k].record];
    CellHandle n = r.neighbors[facets[k].facet];
    if (is_created(n) || !is_created(n->neighbor(r.mirrors[facets[k].facet]))) return false;
    ++border;
  }
  std::size_t created_border = 0;
  for (CellHandle c : created) {
    if (tr_.is_infinite(c)) return false;
    for (int i = 0; i < 4; ++i) created_border += !is_created(c->neighbor(i));
  }
  if (border != created_border) return false;

  Tds& tds = tr_.tds();
  for (CellHandle c : created) c->info().id = 0;  // destroyed (see mark_destroyed_cells)
  for (CellHandle c : created) tds.delete_cell(c);
  moved->set_point(origin);
  restored_.clear();
  for (const CellRecord& r : records)
    restored_.push_back(tds.create_cell(vertex_of(r, 0), vertex_of(r, 1), vertex_of(r, 2), vertex_of(r, 3)));
  for (std::size_t k = 0; k < facets.size(); ++k) {
    const RecordFacet& f = facets[k];
    CellHandle c = restored_[f.record];
    if (k + 1 < facets.size() && facets[k + 1].key == f.key) {
      const RecordFacet& g = facets[k + 1];
      c->set_neighbor(f.facet, restored_[g.record]);
      restored_[g.record]->set_neighbor(g.facet, c);
      ++k;
    } else {
      const CellRecord& r = records[f.record];
      c->set_neighbor(f.facet, r.neighbors[f.facet]);
      r.neighbors[f.facet]->set_neighbor(r.mirrors[f.facet], c);
    }
  }
  // As a removal of `moved` would fill them, then its reinsertion at `origin`.
  std::size_t first = fresh.size();
  for (CellHandle c : restored_)
    if (!c->has_vertex(moved)) fresh.push_back(c);
  fill_caches(fresh.begin() + first, fresh.end());
  info.id = next_vertex_id_++;
  moved->info() = info;
  first = fresh.size();
  for (CellHandle c : restored_)
    if (c->has_vertex(moved)) fresh.push_back(c);
  fill_caches(fresh.begin() + first, fresh.end());
  hint_ = moved->cell();
  return true;
}

namespace {

// CGAL's vertex removal builds the new cells from maps keyed by handles, so the layout of a cell
// (which vertex has index 0..3) and the order of the new cells follow memory addresses. Every
// floating-point construction reads the vertices in index order, so the layout is made canonical:
// the two vertices of smallest insertion id first, the other two in the order that keeps the
// permutation even (orientation unchanged). Neighbours move with their opposite vertices.
void canonical_layout(CellHandle c) {
  std::array<int, 4> p = {0, 1, 2, 3};
  std::sort(p.begin(), p.end(), [&](int a, int b) { return c->vertex(a)->info().id < c->vertex(b)->info().id; });
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
  if (inversions % 2) std::swap(p[2], p[3]);
  if (p == std::array<int, 4>{0, 1, 2, 3}) return;
  VertexHandle v[4] = {c->vertex(p[0]), c->vertex(p[1]), c->vertex(p[2]), c->vertex(p[3])};
  CellHandle n[4] = {c->neighbor(p[0]), c->neighbor(p[1]), c->neighbor(p[2]), c->neighbor(p[3])};
  c->set_vertices(v[0], v[1], v[2], v[3]);
  c->set_neighbors(n[0], n[1], n[2], n[3]);
}

std::array<std::uint64_t, 4> vertex_ids(CellHandle c) {
  return {c->vertex(0)->info().id, c->vertex(1)->info().id, c->vertex(2)->info().id, c->vertex(3)->info().id};
}

}  // namespace

void RestrictedDelaunay::fill_caches(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last) {
  label_cells(first, last);
  compute_caches(first, last);
}

void RestrictedDelaunay::label_cells(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last) {
  // Cell ids (tie-breaks, canonical sides) in an order that depends on the vertices only.
  for (auto it = first; it != last; ++it) canonical_layout(*it);
  std::sort(first, last, [](CellHandle a, CellHandle b) { return vertex_ids(a) < vertex_ids(b); });
  // Each vertex starts its incident-cell walks from a cell chosen the same way on every run.
  for (auto it = first; it != last; ++it)
    for (int k = 0; k < 4; ++k) (*it)->vertex(k)->set_cell(*it);
  for (auto it = first; it != last; ++it) {
    (*it)->info() = CellInfo();
    (*it)->info().id = next_cell_id_++;
    for (int k = 0; k < 4; ++k) (*it)->vertex(k)->info().locked = false;
  }
}

void RestrictedDelaunay::compute_caches(std::vector<CellHandle>::iterator first, std::vector<CellHandle>::iterator last) {
  if (first == last) return;
  for (auto it = first; it != last; ++it) compute_cell(*it);
  // A neighbour not filled yet or destroyed (id 0) has no orthocenter to meet: whoever fills it
  // computes the shared facet.
  for (auto it = first; it != last; ++it)
    for (int i = 0; i < 4; ++i)
      if (!(*it)->info().facets[i].computed && (*it)->neighbor(i)->info().id != 0) compute_facet(*it, i);
  // Subdomains: a cell whose dual edge to a neighbour of known side meets no surface triangle
  // is in the neighbour's subdomain (every shell is closed), which saves most ray-shooting tests; only
  // the cells left (dual edges crossing the surface all around) ask the domain. The ids of the
  // range are increasing, not always consecutive (flush_unfilled drops the destroyed ones).
  const std::uint64_t first_id = (*first)->info().id;
  known_.assign((*(last - 1))->info().id - first_id + 1, 0);
  auto is_known = [&](CellHandle n) {
    if (tr_.is_infinite(n)) return true;
    std::uint64_t id = n->info().id;
    return id != 0 && (id < first_id || known_[id - first_id]);
  };
  for (bool progress = true; progress;) {
    progress = false;
    for (auto it = first; it != last; ++it) {
      CellHandle c = *it;
      if (known_[c->info().id - first_id]) continue;
      if (tr_.is_infinite(c)) {
        known_[c->info().id - first_id] = 1;
        progress = true;
        continue;
      }
      for (int i = 0; i < 4; ++i) {
        CellHandle n = c->neighbor(i);
        if (tr_.is_infinite(n) || c->info().facets[i].surface_hits != 0 || !is_known(n)) continue;
        c->info().subdomain = n->info().subdomain;
        c->info().inside = n->info().inside;
        known_[c->info().id - first_id] = 1;
        progress = true;
        break;
      }
    }
  }
  for (auto it = first; it != last; ++it) {
    CellHandle c = *it;
    if (known_[c->info().id - first_id]) continue;
    c->info().subdomain = domain_.subdomain_at(c->info().orthocenter);
    c->info().inside = c->info().subdomain > 0;
  }
}

void RestrictedDelaunay::fill_facets_facing_unfilled(CellHandle c) {
  for (int i = 0; i < 4; ++i) {
    CellHandle n = c->neighbor(i);
    if (unfilled_.empty() || n->info().id < first_unfilled_id_) continue;
    compute_cell(n);  // again in flush_unfilled if n survives, to the same value
    compute_facet(n, n->index(c));
  }
}

void RestrictedDelaunay::flush_unfilled() {
  unfilled_.erase(std::remove_if(unfilled_.begin(), unfilled_.end(), [](CellHandle c) { return c->info().id == 0; }),
                  unfilled_.end());
  compute_caches(unfilled_.begin(), unfilled_.end());
  unfilled_.clear();
}

void RestrictedDelaunay::compute_cell(CellHandle c) {
  CellInfo& info = c->info();
  if (tr_.is_infinite(c)) return;
  for (int k = 0; k < 4; ++k)
    if (c->vertex(k)->info().dimension == VertexDimension::far) info.has_far_vertex = true;
  info.orthocenter = robust_traits_.construct_weighted_circumcenter_3_object()(
      c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
}

template <class Query>
const std::vector<SurfaceHit>& RestrictedDelaunay::dual_edge_hits(const Query& query) {
  hits_.clear();
  domain_.intersect(query, hits_);
  std::sort(hits_.begin(), hits_.end(), [](const SurfaceHit& a, const SurfaceHit& b) {
    return std::make_tuple(a.point.x(), a.point.y(), a.point.z(), a.patch) <
           std::make_tuple(b.point.x(), b.point.y(), b.point.z(), b.patch);
  });
  return hits_;
}

void RestrictedDelaunay::compute_facet(CellHandle c, int i) {
  CellHandle n = c->neighbor(i);
  int j = n->index(c);
  FacetInfo facet;
  facet.computed = true;
  bool c_infinite = tr_.is_infinite(c), n_infinite = tr_.is_infinite(n);
  const std::vector<SurfaceHit>* hits = &no_hits_;
  if (!c_infinite && !n_infinite) {
    const Point& a = c->info().orthocenter;
    const Point& b = n->info().orthocenter;
    hits = &dual_edge_hits(Segment(a, b));
  } else if (c_infinite != n_infinite) {
    // A convex hull facet (or a facet through the infinite vertex, which has no dual to test).
    CellHandle finite = c_infinite ? n : c;
    int opposite = c_infinite ? j : i;
    CellHandle infinite = c_infinite ? c : n;
    if (infinite->vertex(infinite->index(finite)) == tr_.infinite_vertex()) {
      Point a = position(finite->vertex((opposite + 1) % 4));
      Point b = position(finite->vertex((opposite + 2) % 4));
      Point d = position(finite->vertex((opposite + 3) % 4));
      Vector normal = CGAL::cross_product(b - a, d - a);
      if (normal * (position(finite->vertex(opposite)) - a) > 0) normal = -normal;
      const Point& source = finite->info().orthocenter;
      hits = &dual_edge_hits(Ray(source, normal));
    }
  }
  if (!hits->empty()) {
    // The farthest hit centers the largest empty surface ball; power distance is the same to
    // the three facet vertices along the dual edge, so one vertex is enough to compare.
    const WeightedPoint& apex = c->vertex((i + 1) % 4)->point();
    facet.squared_ball_radius = -1;
    const Point* previous = nullptr;
    for (const SurfaceHit& hit : *hits) {
      if (!previous || CGAL::squared_distance(*previous, hit.point) > duplicate_tolerance2_) ++facet.surface_hits;
      previous = &hit.point;
      double power = CGAL::squared_distance(hit.point, apex.point()) - apex.weight();
      if (power > facet.squared_ball_radius) {
        facet.squared_ball_radius = power;
        facet.surface_center = hit.point;
        facet.patch = hit.patch;
      }
    }
  }
  c->info().facets[i] = facet;
  n->info().facets[j] = facet;
}

void RestrictedDelaunay::cells_in_conflict(const Point& p, std::vector<CellHandle>& cells, CellHandle near) const {
  WeightedPoint wp(p, 0);
  RegularTriangulation::Locate_type lt;
  int li, lj;
  CellHandle c = tr_.locate(wp, lt, li, lj, near != CellHandle() ? near : hint_);
  if (lt == RegularTriangulation::VERTEX) return;
  tr_.find_conflicts(wp, c, CGAL::Emptyset_iterator(), std::back_inserter(cells));
}

std::pair<VertexHandle, double> RestrictedDelaunay::nearest_power_vertex(const Point& p, CellHandle near) const {
  VertexHandle v = tr_.nearest_power_vertex(p, near != CellHandle() ? near : hint_);
  return {v, CGAL::squared_distance(p, position(v)) - weight(v)};
}

bool RestrictedDelaunay::is_edge(VertexHandle a, VertexHandle b) const {
  CellHandle c;
  int i, j;
  return tr_.is_edge(a, b, c, i, j);
}

bool RestrictedDelaunay::vertex_on_patch(VertexHandle v, int patch) const {
  const VertexInfo& info = v->info();
  const Psc& psc = domain_.psc();
  switch (info.dimension) {
    case VertexDimension::patch:
      return info.feature == patch;
    case VertexDimension::crease: {
      const std::vector<int>& patches = psc.patches_of_crease(info.feature);
      return std::binary_search(patches.begin(), patches.end(), patch);
    }
    case VertexDimension::corner: {
      const std::vector<int>& patches = psc.patches_of_vertex(info.feature);
      return std::binary_search(patches.begin(), patches.end(), patch);
    }
    default:
      return false;
  }
}

bool RestrictedDelaunay::is_canonical_side(CellHandle c, int i) const {
  return c->info().id < c->neighbor(i)->info().id;
}

}  // namespace fcm
