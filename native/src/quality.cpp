// Element quality of the output: dihedral angles and radius ratio (3 inradius / circumradius,
// 1 for the regular tetrahedron). Works on the flat output arrays, so it measures what is written.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "fcm/mesher.h"
#include "geometry_types.h"
#include "tet_quality.h"

namespace fcm {

void add_quality_statistics(const MeditMesh& mesh, Statistics& statistics) {
  double min_dihedral = 180, max_dihedral = 0, min_ratio = 1, sum_ratio = 0;
  long under[3] = {0, 0, 0};
  const double thresholds[3] = {5, 10, 15};
  std::size_t count = mesh.tetrahedron_count();
  for (std::size_t t = 0; t < count; ++t) {
    std::array<Point, 4> p;
    for (int k = 0; k < 4; ++k) {
      const double* x = &mesh.points[3 * mesh.tetrahedra[4 * t + k]];
      p[k] = Point(x[0], x[1], x[2]);
    }
    double tet_min = 180, tet_max = 0;
    for (const auto& e : kTetEdges) {
      double angle = dihedral_at_edge(p[e[0]], p[e[1]], p[e[2]], p[e[3]]);
      tet_min = std::min(tet_min, angle);
      tet_max = std::max(tet_max, angle);
    }
    min_dihedral = std::min(min_dihedral, tet_min);
    max_dihedral = std::max(max_dihedral, tet_max);
    for (int k = 0; k < 3; ++k) under[k] += tet_min < thresholds[k];

    double volume = std::abs(CGAL::volume(p[0], p[1], p[2], p[3]));
    double area = 0;
    for (int k = 0; k < 4; ++k) area += std::sqrt(Triangle(p[(k + 1) % 4], p[(k + 2) % 4], p[(k + 3) % 4]).squared_area());
    double inradius = area > 0 ? 3 * volume / area : 0;
    double circumradius = std::sqrt(CGAL::squared_radius(p[0], p[1], p[2], p[3]));
    double ratio = circumradius > 0 && std::isfinite(circumradius) ? 3 * inradius / circumradius : 0;
    min_ratio = std::min(min_ratio, ratio);
    sum_ratio += ratio;
  }
  // Mean length of the unique edges (each tet edge counted once).
  std::vector<std::pair<int, int>> edges;
  edges.reserve(6 * count);
  for (std::size_t t = 0; t < count; ++t)
    for (const auto& e : kTetEdges) {
      int a = mesh.tetrahedra[4 * t + e[0]], b = mesh.tetrahedra[4 * t + e[1]];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double total_length = 0;
  for (auto [a, b] : edges) {
    const double* x = &mesh.points[3 * a];
    const double* y = &mesh.points[3 * b];
    total_length += std::sqrt(CGAL::square(x[0] - y[0]) + CGAL::square(x[1] - y[1]) + CGAL::square(x[2] - y[2]));
  }
  statistics.set("mean_edge_length", edges.empty() ? 0 : total_length / edges.size());
  statistics.set("min_dihedral", count ? min_dihedral : 0);
  statistics.set("max_dihedral", count ? max_dihedral : 0);
  statistics.set("tets_dihedral_under_5", static_cast<double>(under[0]));
  statistics.set("tets_dihedral_under_10", static_cast<double>(under[1]));
  statistics.set("tets_dihedral_under_15", static_cast<double>(under[2]));
  statistics.set("min_radius_ratio", count ? min_ratio : 0);
  statistics.set("mean_radius_ratio", count ? sum_ratio / count : 0);
}

}  // namespace fcm
