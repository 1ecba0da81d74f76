#include "refinement.h"

#include "cavity_fill.h"

#include <algorithm>
#include <queue>
#include <unordered_set>

namespace aniso {

std::string insertions_key(Rule rule) {
  switch (rule) {
    case surface_ball: return "insertions_surface_ball";
    case surface_patch: return "insertions_surface_patch";
    case surface_distance: return "insertions_surface_distance";
    case surface_inconsistent: return "insertions_surface_inconsistent";
    case cell_size: return "insertions_rule1";
    case cell_radius_edge: return "insertions_rule2";
    case cell_sliver: return "insertions_rule3";
    default: return "insertions_rule4";
  }
}

namespace {

// A bad cell, or a bad restricted facet (its sorted ids in key[0..2], key[3] = kFacet).
constexpr int kFacet = -1;

struct Entry {
  Rule rule;
  double radius;
  int star;
  TetKey key;
  bool operator<(const Entry& o) const {  // std::priority_queue pops the largest
    if (rule != o.rule) return rule > o.rule;
    return radius < o.radius;
  }
};

FaceKey face_of(const TetKey& key) { return {key[0], key[1], key[2]}; }
TetKey entry_key(const FaceKey& f) { return {f[0], f[1], f[2], kFacet}; }

class Refiner {
 public:
  Refiner(StarSet& stars, const Parameters& parameters)
      : stars_(stars), parameters_(parameters), picker_(stars, parameters) {}

  // The first surface rule that applies to a restricted facet.
  Rule rule_for(int v, const StarFacet& facet) const {
    if (facet.radius > parameters_.alpha0) return surface_ball;
    for (int id : facet.key) {
      const Site& s = stars_.site(id);
      if (!stars_.domain().feature_on_patch(s.kind, s.feature, facet.patch)) return surface_patch;
    }
    if (!on_surface(stars_, facet.key[0], facet.key[1], facet.key[2])) return surface_distance;
    if (!stars_.facet_consistent(facet.key) && facet.radius >= parameters_.inconsistency_min_radius &&
        distortion_over(v, facet.key) <= parameters_.inconsistency_max_distortion)
      return surface_inconsistent;
    return no_rule;
  }

  // The largest distortion between star v's metric and the metrics of a cell's or facet's vertices.
  template <std::size_t N>
  double distortion_over(int v, const std::array<int, N>& key) const {
    double largest = 1.0;
    for (int id : key)
      if (id != v) largest = std::max(largest, distortion(stars_.site(v).metric, stars_.site(id).metric));
    return largest;
  }

  // The first cell rule that applies to restricted cell `cell` of star v.
  Rule rule_for(int v, const StarCell& cell) const {
    const Site& center = stars_.site(v);
    if (cell.radius >= parameters_.alpha0) return cell_size;
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = stars_.site(cell.key[i]).point;
    const double distortion = distortion_over(v, cell.key);
    if (distortion > parameters_.gamma0) return cell_size;
    CellShape shape = shape_in_metric(p, center.metric);
    if (cell.radius > parameters_.rho0 * shape.shortest_edge) return cell_radius_edge;
    if ((shape.sliverity < parameters_.sigma0 || shape.mean_ratio < parameters_.quality0) &&
        cell.radius >= parameters_.sliver_min_radius)
      return cell_sliver;
    if (!stars_.consistent(cell.key) && cell.radius >= parameters_.inconsistency_min_radius &&
        distortion <= parameters_.inconsistency_max_distortion)
      return cell_inconsistent;
    return no_rule;
  }

  void push_star(int v) {
    for (const StarFacet& facet : stars_.star(v).facets) {
      Rule rule = rule_for(v, facet);
      if (rule) queue_.push({rule, facet.radius, v, entry_key(facet.key)});
    }
    for (const StarCell& cell : stars_.star(v).cells) {
      if (!cell.in_domain) continue;
      Rule rule = rule_for(v, cell);
      if (rule) queue_.push({rule, cell.radius, v, cell.key});
    }
  }

  // A cell or facet whose owners changed may have become inconsistent.
  void push_cell(const TetKey& key) {
    const auto* owners = stars_.owners(key);
    if (!owners || owners->size() == 4) return;
    int v = owners->front();
    const StarCell* cell = find(v, key);
    if (cell) queue_.push({cell_inconsistent, cell->radius, v, key});
  }

  void push_facet(const FaceKey& key) {
    const auto* owners = stars_.facet_owners(key);
    if (!owners || owners->size() == 3) return;
    int v = owners->front();
    const StarFacet* facet = stars_.restricted_facet(v, key);
    if (facet) queue_.push({surface_inconsistent, facet->radius, v, entry_key(key)});
  }

  const StarCell* find(int v, const TetKey& key) const {
    for (const StarCell& cell : stars_.star(v).cells)
      if (cell.key == key) return &cell;
    return nullptr;
  }

  // The rule that applies to the entry's cell or facet now, with the refinement point's
  // candidate (invalid when none is usable); no_rule when the entry is stale or fine.
  Rule candidate_for(const Entry& e, Candidate& c, bool& traded) {
    // A copy: the look-ahead stars of Pick_valid append to the sites, which may reallocate.
    const Metric m = stars_.site(e.star).metric;
    if (e.key[3] == kFacet) {
      const StarFacet* facet = stars_.restricted_facet(e.star, face_of(e.key));
      if (!facet) return no_rule;
      Rule rule = rule_for(e.star, *facet);
      if (rule == e.rule)
        c = picker_.at(facet->surface_point, m, facet->radius, rule == surface_ball ? GapGuard::crease : GapGuard::none);
      return rule;
    }
    const StarCell* cell = find(e.star, e.key);
    if (!cell || !cell->in_domain) return no_rule;
    Rule rule = rule_for(e.star, *cell);
    if (rule != e.rule) return rule;
    if (rule == cell_size) c = picker_.at(cell->center, m, cell->radius, GapGuard::boundary);
    if (!c.valid) c = picker_.pick_valid(*cell, m);
    if (c.valid && c.site.kind == SiteKind::interior) {
      // A volume point in a surface Delaunay ball is traded for the ball's center (Delaunay
      // refinement's encroachment rule): left inside, it would sit next to the surface, below
      // the separation the facet's own surface point needs. A ball under boundary_gap belongs
      // to a fine facet whose center would make boundary edges below the range: neither point
      // is inserted (trading anyway sampled cube-linear's faces at 0.6-0.8).
      if (const StarFacet* encroached = encroached_facet(c)) {
        if (encroached->radius < parameters_.boundary_gap) {
          c.valid = false;
          return rule;
        }
        Candidate surface = picker_.at(encroached->surface_point, stars_.site(encroached->key[0]).metric,
                                       encroached->radius, GapGuard::boundary);
        if (surface.valid) {
          c = std::move(surface);
          traded = true;
        }
      }
    }
    return rule;
  }

  // A restricted facet of a star next to the candidate whose surface ball (in that star's
  // metric) holds the candidate; null if none.
  const StarFacet* encroached_facet(const Candidate& c) const {
    for (int u : c.star.link) {
      const Metric& mu = stars_.site(u).metric;
      for (const StarFacet& facet : stars_.star(u).facets)
        if (mu.length(c.site.point - facet.surface_point) < facet.radius) return &facet;
    }
    return nullptr;
  }

  double radius_of(const Entry& e) const {
    if (e.key[3] == kFacet) return stars_.restricted_facet(e.star, face_of(e.key))->radius;
    return find(e.star, e.key)->radius;
  }

  RefinementReport run(const Progress& progress) {
    RefinementReport report;
    long steps = 0;
    // Each pass ends by building every star again: Insert can miss a star in conflict with a
    // site that was moved onto the surface away from the cell or facet that asked for it (the
    // result-metric beam of the loop test: 12 stale cells; with the cell size rule before the
    // surface rules a constant-metric cube kept 15 stale, inconsistent stars). The next pass
    // refines the rebuilt stars; the last rebuild stands (exact stars, maybe not all refined).
    for (int pass = 0; pass < kRebuildPasses; ++pass) {
      for (std::size_t v = 0; v < stars_.size(); ++v) push_star(int(v));
      drain(report, progress, steps);
      if (report.limit_reached) break;
      Changes stale = stars_.build_all_stars(nullptr);
      report.stale_cells += long(stale.cells.size());
      if (stale.cells.empty() && stale.facets.empty()) break;
    }
    report.pick_fallbacks = picker_.fallbacks();
    return report;
  }

  void drain(RefinementReport& report, const Progress& progress, long& steps) {
    while (!queue_.empty()) {
      Entry e = queue_.top();
      queue_.pop();
      if (abandoned_.count(abandoned_key(e.star, e.key))) continue;
      if (long(stars_.size()) >= parameters_.max_vertices) {
        report.limit_reached = true;
        break;
      }
      Candidate c;
      bool traded = false;
      Rule rule = candidate_for(e, c, traded);
      if (rule == no_rule) continue;
      if (rule != e.rule) {
        queue_.push({rule, radius_of(e), e.star, e.key});
        continue;
      }
      if (!c.valid) {
        ++report.abandoned;
        abandoned_.insert(abandoned_key(e.star, e.key));
        continue;
      }
      report.traded += traded;
      report.on_patch[rule] += c.site.kind == SiteKind::patch;
      report.on_crease[rule] += c.site.kind == SiteKind::crease;
      std::vector<int> seeds(e.key.begin(), e.key.end());
      seeds.erase(std::remove(seeds.begin(), seeds.end(), kFacet), seeds.end());
      InsertResult inserted = stars_.insert(c.site, seeds, std::move(c.star));
      ++report.insertions[rule];
      for (int v : inserted.changed_stars) push_star(v);
      for (const TetKey& key : inserted.changed.cells) push_cell(key);
      for (const FaceKey& key : inserted.changed.facets) push_facet(key);
      if (progress && ++steps % 500 == 0)
        progress("refine", long(stars_.size()), parameters_.max_vertices,
                 insertions_key(rule) + ", queue " + std::to_string(queue_.size()));
    }
  }

 private:
  static constexpr int kRebuildPasses = 3;
  StarSet& stars_;
  const Parameters& parameters_;
  PointPicker picker_;
  std::priority_queue<Entry> queue_;
  // (star, cell or facet) pairs no refinement point was found for: not tried again while they
  // live (retrying after every change around it was most of the run time on a thin plate), so
  // the attempts are bounded by the cells and facets ever created.
  std::unordered_set<std::array<int, 5>, IdArrayHash> abandoned_;
  static std::array<int, 5> abandoned_key(int star, const TetKey& k) { return {star, k[0], k[1], k[2], k[3]}; }
};

}  // namespace

RefinementReport refine(StarSet& stars, const Parameters& parameters, const Progress& progress) {
  return Refiner(stars, parameters).run(progress);
}

}  // namespace aniso
