// The surface grid only picks candidate triangles: segment queries through it must give exactly
// (bit for bit) the hits of the AABB tree alone, for segments of every length, including those
// along PSC edges and in the plane of a face (coplanar overlaps).
// Usage: fcm_surface_grid_test INPUT.mesh CELL_SIZE
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "aabb_domain.h"
#include "fcm/medit_mesh.h"
#include "psc.h"

namespace {

std::vector<fcm::SurfaceHit> sorted_hits(const fcm::AabbDomain& domain, const fcm::Segment& s) {
  std::vector<fcm::SurfaceHit> hits;
  domain.intersect(s, hits);
  std::sort(hits.begin(), hits.end(), [](const fcm::SurfaceHit& a, const fcm::SurfaceHit& b) {
    return std::make_tuple(a.point.x(), a.point.y(), a.point.z(), a.patch) <
           std::make_tuple(b.point.x(), b.point.y(), b.point.z(), b.patch);
  });
  return hits;
}

bool same(const std::vector<fcm::SurfaceHit>& a, const std::vector<fcm::SurfaceHit>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].point != b[k].point || a[k].patch != b[k].patch) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT.mesh CELL_SIZE\n", argv[0]);
    return 2;
  }
  const fcm::Psc psc = fcm::build_validated_psc(fcm::read_medit(argv[1]));
  const double cell_size = std::atof(argv[2]);
  const fcm::AabbDomain tree_only(psc), with_grid(psc, cell_size);
  const CGAL::Bbox_3& b = tree_only.bbox();

  std::mt19937_64 random(7);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random); };
  auto point_in_box = [&] {
    return fcm::Point(uniform(b.xmin() - 1, b.xmax() + 1), uniform(b.ymin() - 1, b.ymax() + 1),
                      uniform(b.zmin() - 1, b.zmax() + 1));
  };
  std::vector<fcm::Segment> segments;
  for (int k = 0; k < 20000; ++k) {
    // Mostly about a cell long, as the dual edges are; some across the whole part.
    fcm::Point a = point_in_box();
    double length = k % 10 == 0 ? uniform(0, 5 * cell_size) * 10 : uniform(0, 2 * cell_size);
    fcm::Vector d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    segments.emplace_back(a, a + length / std::sqrt(d.squared_length()) * d);
  }
  for (std::size_t t = 0; t < psc.triangles.size(); ++t) {
    const fcm::Triangle& tri = psc.triangles[t];
    segments.emplace_back(tri[0], tri[1]);  // along a PSC edge
    fcm::Point centroid = CGAL::centroid(tri);
    segments.emplace_back(CGAL::midpoint(tri[0], centroid), tri[2] + (tri[2] - centroid));  // in the face's plane
  }

  long mismatches = 0, with_hits = 0;
  for (const fcm::Segment& s : segments) {
    std::vector<fcm::SurfaceHit> expected = sorted_hits(tree_only, s), found = sorted_hits(with_grid, s);
    with_hits += !expected.empty();
    mismatches += !same(expected, found);
  }
  std::printf("%zu segments, %ld with surface hits, %ld where the grid differs from the tree\n", segments.size(),
              with_hits, mismatches);
  // Not vacuous: a good share of the segments must meet the surface.
  const bool ok = mismatches == 0 && with_hits > static_cast<long>(segments.size() / 10);
  std::printf("%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
