#include "refinement.h"

#include "cavity_fill.h"

#include <algorithm>
#include <optional>
#include <queue>
#include <unordered_set>

namespace aniso {

namespace {

struct Entry {
  int rule;
  double radius;
  int star;
  TetKey key;
  bool operator<(const Entry& o) const {  // std::priority_queue pops the largest
    if (rule != o.rule) return rule > o.rule;
    return radius < o.radius;
  }
};

class Refiner {
 public:
  Refiner(StarSet& stars, const Parameters& parameters)
      : stars_(stars), parameters_(parameters), picker_(stars, parameters) {}

  // The first rule (1-4) that applies to `cell` of star v, 0 if none.
  int rule_for(int v, const StarCell& cell) const {
    const Site& center = stars_.site(v);
    if (cell.radius >= parameters_.alpha0) return 1;
    Vec3 p[4];
    double distortion = 1.0;
    for (int i = 0; i < 4; ++i) {
      const Site& s = stars_.site(cell.key[i]);
      p[i] = s.point;
      if (cell.key[i] != v) distortion = std::max(distortion, aniso::distortion(center.metric, s.metric));
    }
    if (distortion > parameters_.gamma0) return 1;
    CellShape shape = shape_in_metric(p, center.metric);
    if (cell.radius > parameters_.rho0 * shape.shortest_edge) return 2;
    if ((shape.sliverity < parameters_.sigma0 || shape.mean_ratio < parameters_.quality0) &&
        cell.radius >= parameters_.sliver_min_radius)
      return 3;
    if (!stars_.consistent(cell.key) && cell.radius >= parameters_.inconsistency_min_radius &&
        distortion <= parameters_.inconsistency_max_distortion)
      return 4;
    if (off_surface_boundary_face(cell)) return 5;
    return 0;
  }

  // Rule 5: the patch point nearest to a face of `cell` that bounds the domain (just beyond it
  // is outside Omega) without lying on a patch, i.e. the cell cuts across a concave part of the
  // surface (a hole) or reaches over a thin wall. Inserting that point is the surface refinement
  // of Delaunay meshing (a restricted facet's surface point): the faces there end up on patches.
  std::optional<Vec3> off_surface_boundary_face(const StarCell& cell) const {
    const Domain& domain = stars_.domain();
    Vec3 p[4];
    double longest = 0;
    for (int i = 0; i < 4; ++i) p[i] = stars_.site(cell.key[i]).point;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) longest = std::max(longest, (p[i] - p[j]).norm());
    for (int opposite = 0; opposite < 4; ++opposite) {
      int f[3], n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != opposite) f[n++] = i;
      Vec3 centroid = (p[f[0]] + p[f[1]] + p[f[2]]) / 3.0;
      SurfacePoint nearest = domain.nearest_on_patches(centroid);
      if (nearest.distance > longest) continue;  // far from the surface: an inner face
      if (on_surface(stars_, cell.key[f[0]], cell.key[f[1]], cell.key[f[2]])) continue;
      Vec3 normal = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
      if (normal.dot(p[opposite] - p[f[0]]) > 0) normal = -normal;
      Vec3 beyond = centroid + (1e-3 * longest / std::max(normal.norm(), 1e-300)) * normal;
      if (!domain.inside(beyond)) return nearest.point;
    }
    return std::nullopt;
  }

  void push_star(int v) {
    for (const StarCell& cell : stars_.star(v).cells) {
      if (!cell.in_domain) continue;
      int rule = rule_for(v, cell);
      if (rule) queue_.push({rule, cell.radius, v, cell.key});
    }
  }

  void push_cell(const TetKey& key) {
    const auto* owners = stars_.owners(key);
    if (!owners || owners->size() == 4) return;
    int v = owners->front();
    const StarCell* cell = find(v, key);
    if (cell) queue_.push({4, cell->radius, v, key});
  }

  const StarCell* find(int v, const TetKey& key) const {
    for (const StarCell& cell : stars_.star(v).cells)
      if (cell.key == key) return &cell;
    return nullptr;
  }

  RefinementReport run(const Progress& progress) {
    RefinementReport report;
    for (std::size_t v = 0; v < stars_.size(); ++v) push_star(int(v));
    long steps = 0;
    while (!queue_.empty()) {
      Entry e = queue_.top();
      queue_.pop();
      const StarCell* cell = find(e.star, e.key);
      if (!cell || !cell->in_domain) continue;  // stale: the star changed since
      if (abandoned_.count(abandoned_key(e.star, e.key))) continue;
      int rule = rule_for(e.star, *cell);
      if (rule == 0) continue;
      if (rule != e.rule) {
        queue_.push({rule, cell->radius, e.star, e.key});
        continue;
      }
      if (long(stars_.size()) >= parameters_.max_vertices) {
        report.limit_reached = true;
        break;
      }
      // A copy: the look-ahead stars of Pick_valid append to the sites, which may reallocate.
      const Metric m = stars_.site(e.star).metric;
      Candidate c;
      if (rule == 1) c = picker_.at(cell->center, m, cell->radius);
      if (rule == 5) c = picker_.at(*off_surface_boundary_face(*cell), m, cell->radius);
      if (!c.valid && rule != 5) c = picker_.pick_valid(*cell, m);
      if (!c.valid) {
        ++report.abandoned;
        abandoned_.insert(abandoned_key(e.star, e.key));
        continue;
      }
      std::vector<int> seeds(e.key.begin(), e.key.end());
      InsertResult inserted = stars_.insert(c.site, seeds, std::move(c.star));
      ++report.insertions[rule];
      for (int v : inserted.changed_stars) push_star(v);
      for (const TetKey& key : inserted.changed_cells) push_cell(key);
      if (progress && ++steps % 500 == 0)
        progress("refine", long(stars_.size()), parameters_.max_vertices,
                 "rule " + std::to_string(rule) + ", queue " + std::to_string(queue_.size()));
    }
    report.pick_fallbacks = picker_.fallbacks();
    return report;
  }

 private:
  StarSet& stars_;
  const Parameters& parameters_;
  PointPicker picker_;
  std::priority_queue<Entry> queue_;
  // (star, cell) pairs no refinement point was found for: not tried again while the cell lives
  // (retrying after every change around it was most of the run time on a thin plate), so the
  // attempts are bounded by the cells ever created.
  std::unordered_set<std::array<int, 5>, IdArrayHash> abandoned_;
  static std::array<int, 5> abandoned_key(int star, const TetKey& k) { return {star, k[0], k[1], k[2], k[3]}; }
};

}  // namespace

RefinementReport refine(StarSet& stars, const Parameters& parameters, const Progress& progress) {
  return Refiner(stars, parameters).run(progress);
}

}  // namespace aniso
