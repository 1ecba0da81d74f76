#include "star_set.h"

#include "delaunay_types.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace aniso {

namespace {
using Delaunay = IdDelaunay;

// First M_v-radius searched for a star's neighbours (unit edges: a refined star reaches ~1.6).
constexpr double kFirstSearchRadius = 1.8;
}  // namespace

// ---- PointGrid ------------------------------------------------------------------------------

PointGrid::PointGrid(const Vec3& low, const Vec3& high, int resolution)
    : low_(low), high_(high), n_(resolution), buckets_(std::size_t(resolution) * resolution * resolution) {
  cell_size_ = ((high - low) / resolution).cwiseMax(Vec3::Constant(1e-300));
}

std::array<int, 3> PointGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c;
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(int((p(i) - low_(i)) / cell_size_(i)), 0, n_ - 1);
  return c;
}

void PointGrid::add(int id, const Vec3& p) {
  auto c = cell_of(p);
  buckets_[(std::size_t(c[0]) * n_ + c[1]) * n_ + c[2]].push_back(id);
  if (std::size_t(id) >= points_.size()) points_.resize(std::size_t(id) + 1);
  points_[std::size_t(id)] = p;
}

void PointGrid::query(const Vec3& low, const Vec3& high, std::vector<int>& out) const {
  auto a = cell_of(low), b = cell_of(high);
  for (int i = a[0]; i <= b[0]; ++i)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int k = a[2]; k <= b[2]; ++k)
        for (int id : buckets_[(std::size_t(i) * n_ + j) * n_ + k]) {
          const Vec3& p = points_[std::size_t(id)];
          if ((p.array() >= low.array()).all() && (p.array() <= high.array()).all()) out.push_back(id);
        }
}

bool PointGrid::covers_all(const Vec3& low, const Vec3& high) const {
  return (low.array() <= low_.array()).all() && (high.array() >= high_.array()).all();
}

// ---- StarSet --------------------------------------------------------------------------------

namespace {
PointGrid grid_for(const Domain& domain) {
  Vec3 margin = (domain.box_max() - domain.box_min()) * 1e-6 + Vec3::Constant(1e-12);
  return PointGrid(domain.box_min() - margin, domain.box_max() + margin, 48);
}
}  // namespace

StarSet::StarSet(const Domain& domain, const MetricField& field)
    : domain_(domain), field_(field), grid_(grid_for(domain)) {}

int StarSet::add_site(const Site& site) {
  int id = int(sites_.size());
  sites_.push_back(site);
  stars_.emplace_back();
  grid_.add(id, site.point);
  return id;
}

namespace {
// The facets through the hub whose dual Voronoi edge in M_v crosses the surface. The dual of a
// facet between two cells with circumcenters is the segment joining them; next to the hull or to
// a flat cell (whose circumcenter is at infinity) it is the ray from the other cell's
// circumcenter, perpendicular to the facet in stretched space, away from that cell.
void add_restricted_facets(const StarSet& stars, Delaunay::Vertex_handle hub,
                           const std::vector<Delaunay::Cell_handle>& cells,
                           const std::unordered_map<Delaunay::Cell_handle, std::size_t>& cell_index, Star& star) {
  auto site = [&](int id) -> const Site& { return stars.site(id); };
  const Metric& m = site(hub->info()).metric;
  std::unordered_set<FaceKey, IdArrayHash> seen;
  std::vector<SurfacePoint> hits;
  for (auto cell : cells) {
    auto own = cell_index.find(cell);
    if (own == cell_index.end()) continue;
    const StarCell& sc = star.cells[own->second];
    for (int i = 0; i < 4; ++i) {
      if (cell->vertex(i) == hub) continue;
      int f[3], n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != i) f[n++] = cell->vertex(k)->info();
      FaceKey key = make_face_key(f[0], f[1], f[2]);
      if (!seen.insert(key).second) continue;
      hits.clear();
      auto other = cell_index.find(cell->neighbor(i));
      if (other != cell_index.end()) {
        stars.domain().crossings(sc.center, star.cells[other->second].center, hits);
      } else {
        Vec3 a = m.stretched(site(f[0]).point), b = m.stretched(site(f[1]).point), d = m.stretched(site(f[2]).point);
        Vec3 normal = (b - a).cross(d - a);
        if (normal.dot(m.stretched(site(cell->vertex(i)->info()).point) - a) > 0) normal = -normal;
        stars.domain().ray_crossings(sc.center, m.inverse_stretch() * normal, hits);
      }
      if (hits.empty()) continue;
      StarFacet facet{key, Vec3::Zero(), -1.0, 0};
      for (const SurfacePoint& hit : hits) {
        double radius = m.length(hit.point - site(f[0]).point);
        if (radius > facet.radius) facet = {key, hit.point, radius, hit.feature};
      }
      star.facets.push_back(facet);
    }
  }
  std::sort(star.facets.begin(), star.facets.end(), [](const StarFacet& a, const StarFacet& b) { return a.key < b.key; });
}

}  // namespace

Star StarSet::build_star(int center, const std::vector<int>& candidates) const {
  const Site& c = site(center);
  std::vector<std::pair<Kernel::Point_3, int>> stretched;
  stretched.reserve(candidates.size());
  for (int id : candidates) {
    Vec3 q = c.metric.stretched(site(id).point);
    stretched.emplace_back(Kernel::Point_3(q.x(), q.y(), q.z()), id);
  }
  Delaunay dt(stretched.begin(), stretched.end());
  Star star;
  if (dt.dimension() < 3) {
    star.exact = false;
    return star;
  }
  Delaunay::Vertex_handle hub;
  for (auto v : dt.finite_vertex_handles())
    if (v->info() == center) hub = v;
  if (hub == Delaunay::Vertex_handle()) {
    star.exact = false;
    return star;
  }
  std::vector<Delaunay::Cell_handle> cells;
  dt.incident_cells(hub, std::back_inserter(cells));
  std::unordered_set<int> link;
  std::unordered_map<Delaunay::Cell_handle, std::size_t> cell_index;  // cells with a circumcenter
  for (auto cell : cells) {
    if (dt.is_infinite(cell)) {
      // A hull facet of the local triangulation: the domain's boundary when its three vertices
      // lie on the surface; otherwise the edge of the searched region, which must then reach
      // well past it (see star_from_neighbourhood).
      double extent = 0;
      bool on_boundary = true;
      for (int i = 0; i < 4; ++i) {
        auto v = cell->vertex(i);
        if (dt.is_infinite(v)) continue;
        on_boundary = on_boundary && site(v->info()).kind != SiteKind::interior;
        extent = std::max(extent, c.metric.length(site(v->info()).point - c.point));
      }
      if (!on_boundary) star.hull_extent = std::max(star.hull_extent, extent);
      int at = cell->index(dt.infinite_vertex());
      auto q = [&](int i) { return c.metric.stretched(site(cell->vertex((at + i) % 4)->info()).point); };
      auto inner = cell->neighbor(at);
      star.hull.push_back(hull_facet(q(1), q(2), q(3), c.metric.stretched(site(inner->vertex(inner->index(cell))->info()).point)));
      continue;
    }
    StarCell sc;
    sc.key = make_key(cell->vertex(0)->info(), cell->vertex(1)->info(), cell->vertex(2)->info(), cell->vertex(3)->info());
    // In key order: stars of one metric compute the same circumcenter to the last bit, so they
    // agree on whether it is inside when it lies on the surface (cospherical sites on a face).
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) {
      p[i] = site(sc.key[i]).point;
      if (sc.key[i] != center) link.insert(sc.key[i]);
    }
    // A flat cell: four sites of one planar patch, off their plane by rounding only (snapped
    // sites). It has no circumball and no volume, and lies on the surface, not in the domain:
    // it is left out of the star (its vertices stay in the link). Counting it as an inexact star
    // grew the search to the whole part for every star on a flat face (a thin plate).
    if (!metric_circumcenter(p, c.metric, sc.center, sc.radius)) continue;
    sc.in_domain = domain_.inside(sc.center);
    // Only restricted cells must be certified Delaunay: the cells out of the domain across a
    // concave boundary (a hole) have huge circumballs and would grow the search to the whole part.
    if (sc.in_domain) star.reach = std::max(star.reach, c.metric.length(sc.center - c.point) + sc.radius);
    cell_index[cell] = star.cells.size();
    star.cells.push_back(sc);
  }
  add_restricted_facets(*this, hub, cells, cell_index, star);
  star.link.assign(link.begin(), link.end());
  std::sort(star.link.begin(), star.link.end());
  return star;
}

Star StarSet::star_from_neighbourhood(int center, double radius) const {
  const Site& c = site(center);
  std::vector<int> candidates;
  for (;;) {
    Vec3 half = c.metric.ball_box_half_extent(radius);
    candidates.clear();
    grid_.query(c.point - half, c.point + half, candidates);
    // Keep the M_v-ball only (the box around an ellipsoid holds up to twice as many sites).
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(), [&](int id) {
                       return c.metric.length(site(id).point - c.point) > radius;
                     }), candidates.end());
    if (std::find(candidates.begin(), candidates.end(), center) == candidates.end()) candidates.push_back(center);
    Star star = build_star(center, candidates);
    bool everything = grid_.covers_all(c.point - half, c.point + half);
    // Exact when every circumball lies inside the searched M_v-ball (no other site can be in
    // it) and the hull facets around v, if any, are well inside it (nothing found beyond them).
    if ((star.exact && star.reach <= radius && 2.0 * star.hull_extent <= radius) || everything) {
      star.exact = star.exact || everything;
      return star;
    }
    radius = std::max({1.4 * radius, 1.05 * star.reach, 2.1 * star.hull_extent});
  }
}

namespace {
// Updates `owners` (key -> the stars holding it) for star `center` going from holding `before`
// to holding `after`, appending every key whose owner list changed to `changed`.
template <class Key>
void update_owners(std::unordered_map<Key, std::vector<int>, IdArrayHash>& owners, int center,
                   const std::vector<Key>& before, const std::vector<Key>& after, std::vector<Key>& changed) {
  std::unordered_set<Key, IdArrayHash> kept(after.begin(), after.end());
  for (const Key& key : before) {
    if (kept.count(key)) continue;
    auto it = owners.find(key);
    if (it == owners.end()) continue;
    auto& list = it->second;
    list.erase(std::remove(list.begin(), list.end(), center), list.end());
    changed.push_back(key);
    if (list.empty()) owners.erase(it);
  }
  std::unordered_set<Key, IdArrayHash> held(before.begin(), before.end());
  for (const Key& key : after) {
    if (held.count(key)) continue;
    owners[key].push_back(center);
    changed.push_back(key);
  }
}

std::vector<TetKey> restricted_cells(const Star& star) {
  std::vector<TetKey> keys;
  for (const StarCell& cell : star.cells)
    if (cell.in_domain) keys.push_back(cell.key);
  return keys;
}

std::vector<FaceKey> facet_keys(const Star& star) {
  std::vector<FaceKey> keys;
  for (const StarFacet& facet : star.facets) keys.push_back(facet.key);
  return keys;
}
}  // namespace

void StarSet::replace_star(int center, Star star, Changes& changed) {
  Star& old = stars_[std::size_t(center)];
  update_owners(owners_, center, restricted_cells(old), restricted_cells(star), changed.cells);
  update_owners(facet_owners_, center, facet_keys(old), facet_keys(star), changed.facets);
  old = std::move(star);
}

Changes StarSet::build_all_stars(const std::function<void(std::size_t)>& progress) {
  Changes changed;
  for (std::size_t v = 0; v < sites_.size(); ++v) {
    replace_star(int(v), star_from_neighbourhood(int(v), kFirstSearchRadius), changed);
    if (progress && v % 256 == 0) progress(v);
  }
  return changed;
}

std::vector<int> StarSet::sites_in_box(const Vec3& low, const Vec3& high) const {
  std::vector<int> found;
  grid_.query(low, high, found);
  return found;
}

bool StarSet::has_site_within(const Vec3& p, const Metric& m, double r) const {
  Vec3 half = m.ball_box_half_extent(r);
  std::vector<int> near;
  grid_.query(p - half, p + half, near);
  return std::any_of(near.begin(), near.end(), [&](int id) { return m.length(site(id).point - p) < r; });
}

Star StarSet::tentative_star(const Site& candidate) {
  // The candidate takes the next id but stays out of the grid; nothing else sees it.
  sites_.push_back(candidate);
  Star star = star_from_neighbourhood(int(sites_.size()) - 1, kFirstSearchRadius);
  sites_.pop_back();
  return star;
}

std::vector<int> StarSet::stars_in_conflict(const Vec3& p, const std::vector<int>& seeds) const {
  std::vector<int> result;
  std::unordered_set<int> seen(seeds.begin(), seeds.end());
  std::vector<int> queue(seeds.begin(), seeds.end());
  while (!queue.empty()) {
    int w = queue.back();
    queue.pop_back();
    if (!star(w).in_conflict(p, site(w).metric)) continue;
    result.push_back(w);
    for (int u : star(w).link)
      if (seen.insert(u).second) queue.push_back(u);
  }
  std::sort(result.begin(), result.end());
  return result;
}

InsertResult StarSet::insert(const Site& new_site, const std::vector<int>& seeds, Star own_star) {
  InsertResult result;
  // The new site's neighbours seed the search too: the stars that take it are (in a constant
  // metric exactly) those of its link, and the refinement point may have been moved onto the
  // surface away from the cell or facet that asked for it, out of the seeds' circumballs.
  std::vector<int> starts = seeds;
  starts.insert(starts.end(), own_star.link.begin(), own_star.link.end());
  std::vector<int> conflicting = stars_in_conflict(new_site.point, starts);
  int id = add_site(new_site);
  result.site = id;
  replace_star(id, std::move(own_star), result.changed);
  result.changed_stars.push_back(id);
  // By Bowyer-Watson, the new cells of S_w are p joined to facets of old cells of S_w: the old
  // link plus p are all the candidates S_w needs.
  for (int w : conflicting) {
    std::vector<int> candidates = star(w).link;
    candidates.push_back(w);
    candidates.push_back(id);
    Star rebuilt = build_star(w, candidates);
    rebuilt.exact = rebuilt.exact && star(w).exact;
    replace_star(w, std::move(rebuilt), result.changed);
    result.changed_stars.push_back(w);
  }
  return result;
}

const std::vector<int>* StarSet::owners(const TetKey& key) const {
  auto it = owners_.find(key);
  return it == owners_.end() ? nullptr : &it->second;
}

const std::vector<int>* StarSet::facet_owners(const FaceKey& key) const {
  auto it = facet_owners_.find(key);
  return it == facet_owners_.end() ? nullptr : &it->second;
}

bool StarSet::facet_consistent(const FaceKey& key) const {
  const auto* list = facet_owners(key);
  return list && list->size() == 3;
}

const StarFacet* StarSet::restricted_facet(int star_id, const FaceKey& key) const {
  const auto& facets = star(star_id).facets;
  auto it = std::lower_bound(facets.begin(), facets.end(), key,
                             [](const StarFacet& f, const FaceKey& k) { return f.key < k; });
  return it != facets.end() && it->key == key ? &*it : nullptr;
}

std::size_t StarSet::inconsistent_facets() const {
  return std::size_t(std::count_if(facet_owners_.begin(), facet_owners_.end(),
                                   [](const auto& entry) { return entry.second.size() < 3; }));
}

bool StarSet::consistent(const TetKey& key) const {
  const auto* list = owners(key);
  return list && list->size() == 4;
}

std::size_t StarSet::inconsistent_stars() const {
  std::unordered_set<int> stars;
  for (const auto& [key, list] : owners_)
    if (list.size() < 4) stars.insert(list.begin(), list.end());
  return stars.size();
}

std::vector<TetKey> StarSet::consistent_cells() const {
  std::vector<TetKey> cells;
  for (const auto& [key, list] : owners_)
    if (list.size() == 4) cells.push_back(key);
  std::sort(cells.begin(), cells.end());
  return cells;
}

std::vector<std::pair<TetKey, int>> StarSet::inconsistent_cells() const {
  std::vector<std::pair<TetKey, int>> cells;
  for (const auto& [key, list] : owners_)
    if (list.size() < 4) cells.emplace_back(key, int(list.size()));
  std::sort(cells.begin(), cells.end());
  return cells;
}


}  // namespace aniso
