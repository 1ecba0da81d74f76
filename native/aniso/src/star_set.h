#pragma once
// The star set {S_v} (paper section 3.1) and Insert (Algorithm 1): a new site is inserted into
// every star that has a cell in conflict with it, and gets its own star. Stars are kept per
// vertex, each computed in its own stretched space; `owners` maps every restricted cell to the
// stars holding it, so a cell is consistent when all four of its vertices' stars hold it, and
// `facet_owners` does the same for restricted boundary facets (consistent when held by three).
#include <unordered_map>
#include <vector>

#include "domain.h"
#include "metric_field.h"
#include "star.h"

namespace aniso {

struct Site {
  Vec3 point;
  Metric metric;
  SiteKind kind = SiteKind::interior;
  int feature = 0;  // corner: B-rep vertex; crease: B-rep edge; patch: B-rep face
};

// Uniform bucket grid over the domain's box, for the neighbourhood queries of star building.
class PointGrid {
 public:
  PointGrid(const Vec3& low, const Vec3& high, int resolution);
  void add(int id, const Vec3& p);
  // Ids of the points in the axis-aligned box [low, high].
  void query(const Vec3& low, const Vec3& high, std::vector<int>& out) const;
  bool covers_all(const Vec3& low, const Vec3& high) const;  // the box contains the whole grid

 private:
  std::array<int, 3> cell_of(const Vec3& p) const;
  Vec3 low_, high_, cell_size_;
  int n_;
  std::vector<std::vector<int>> buckets_;
  std::vector<Vec3> points_;
};

// Restricted cells and restricted boundary facets whose owner set changed.
struct Changes {
  std::vector<TetKey> cells;
  std::vector<FaceKey> facets;
};

struct InsertResult {
  int site = -1;
  std::vector<int> changed_stars;   // the new star and every star that took the site
  Changes changed;
};

class StarSet {
 public:
  StarSet(const Domain& domain, const MetricField& field);

  const Domain& domain() const { return domain_; }
  const MetricField& field() const { return field_; }
  const std::vector<Site>& sites() const { return sites_; }
  const Site& site(int id) const { return sites_[std::size_t(id)]; }
  const Star& star(int id) const { return stars_[std::size_t(id)]; }
  std::size_t size() const { return sites_.size(); }

  // Adds sites without building stars (initial sampling); then build_all_stars(), which (called
  // again) also returns the cells and facets that a star built from scratch holds differently.
  int add_site(const Site& site);
  Changes build_all_stars(const std::function<void(std::size_t)>& progress);

  // The sites in the axis-aligned box [low, high].
  std::vector<int> sites_in_box(const Vec3& low, const Vec3& high) const;
  // True when a site lies within M-distance r of p (a grid query: no star is built).
  bool has_site_within(const Vec3& p, const Metric& m, double r) const;
  // The star a site at `site` would get, without inserting it (Pick_valid's look-ahead).
  Star tentative_star(const Site& site);
  // Stars in conflict with p, searched from `seeds` through the links of conflicting stars.
  std::vector<int> stars_in_conflict(const Vec3& p, const std::vector<int>& seeds) const;
  // `own_star` is the site's tentative_star, when the caller has it (it is not recomputed).
  InsertResult insert(const Site& site, const std::vector<int>& seeds, Star own_star);

  const std::vector<int>* owners(const TetKey& key) const;
  // Restricted boundary facets: the stars holding one, whether all three of its vertices' stars
  // do, the facet as star `star` holds it (null if not), and how many are held by some only.
  const std::vector<int>* facet_owners(const FaceKey& key) const;
  bool facet_consistent(const FaceKey& key) const;
  const StarFacet* restricted_facet(int star, const FaceKey& key) const;
  std::size_t inconsistent_facets() const;
  bool consistent(const TetKey& key) const;
  std::size_t inconsistent_stars() const;
  std::vector<TetKey> consistent_cells() const;
  // Restricted cells held by some but not all of their vertices' stars, with their owner count.
  std::vector<std::pair<TetKey, int>> inconsistent_cells() const;

 private:
  Star build_star(int center, const std::vector<int>& candidates) const;
  Star star_from_neighbourhood(int center, double radius) const;
  void replace_star(int center, Star star, Changes& changed);

  const Domain& domain_;
  const MetricField& field_;
  std::vector<Site> sites_;
  std::vector<Star> stars_;
  PointGrid grid_;
  std::unordered_map<TetKey, std::vector<int>, IdArrayHash> owners_;
  std::unordered_map<FaceKey, std::vector<int>, IdArrayHash> facet_owners_;
};

}  // namespace aniso
