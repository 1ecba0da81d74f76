#include "metric_collapse.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "metric_optimization.h"

namespace aniso {
namespace {

using Tet = MeshInMetric::Tet;
constexpr double kShortest = 0.7071067811865476;  // 1 / sqrt(2)
constexpr double kLongest = 1.4142135623730951;   // sqrt(2)

class Collapser {
 public:
  Collapser(fcm::MeditMesh& mesh, const MetricField& field)
      : mesh_(mesh), m_(mesh, field), point_(m_.points), metric_(m_.metrics), tets_(m_.tets) {
    std::size_t n = mesh.vertex_count();
    fixed_.assign(n, 0);
    for (int v : mesh.triangles) fixed_[std::size_t(v)] = 1;
    for (int v : mesh.edges) fixed_[std::size_t(v)] = 1;
    for (int v : mesh.corners) fixed_[std::size_t(v)] = 1;
    removed_.assign(n, 0);
    tets_of_.resize(n);
    alive_.assign(tets_.size(), 1);
    for (std::size_t t = 0; t < tets_.size(); ++t)
      for (int v : tets_[t]) tets_of_[std::size_t(v)].push_back(int(t));
  }

  long sweep() {
    long removed = 0;
    for (std::size_t v = 0; v < point_.size(); ++v)
      if (!fixed_[v] && !removed_[v]) removed += try_collapse(int(v));
    return removed;
  }

  // Writes the surviving tets and vertices back, renumbered.
  void write_back() {
    std::vector<int> new_id(point_.size(), -1);
    fcm::MeditMesh& m = mesh_;
    std::vector<double> points;
    std::vector<int> refs;
    for (std::size_t v = 0; v < point_.size(); ++v)
      if (!removed_[v]) {
        new_id[v] = int(refs.size());
        points.insert(points.end(), {point_[v].x(), point_[v].y(), point_[v].z()});
        refs.push_back(m.point_refs[v]);
      }
    std::vector<int> tets, tet_refs;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t]) {
        for (int v : tets_[t]) tets.push_back(new_id[std::size_t(v)]);
        tet_refs.push_back(m.tetrahedron_refs[t]);
      }
    for (std::vector<int>* ids : {&m.triangles, &m.edges, &m.corners})
      for (int& v : *ids) v = new_id[std::size_t(v)];
    m.points.swap(points);
    m.point_refs.swap(refs);
    m.tetrahedra.swap(tets);
    m.tetrahedron_refs.swap(tet_refs);
  }

 private:
  double metric_length(int a, int b) const {
    Vec3 d = point_[std::size_t(b)] - point_[std::size_t(a)];
    return 0.5 * (metric_[std::size_t(a)].length(d) + metric_[std::size_t(b)].length(d));
  }

  std::vector<int> live_tets(int v) {
    auto& list = tets_of_[std::size_t(v)];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](int t) {
                                if (!alive_[std::size_t(t)]) return true;
                                const Tet& k = tets_[std::size_t(t)];
                                return std::find(k.begin(), k.end(), v) == k.end();
                              }),
               list.end());
    return list;
  }

  std::vector<int> neighbours(const std::vector<int>& tets, int v) const {
    std::vector<int> out;
    for (int t : tets)
      for (int u : tets_[std::size_t(t)])
        if (u != v) out.push_back(u);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  bool try_collapse(int v) {
    std::vector<int> star = live_tets(v);
    if (star.empty()) return false;
    std::vector<int> around = neighbours(star, v);
    std::vector<std::pair<double, int>> candidates;
    for (int u : around) {
      double l = metric_length(v, u);
      if (l < kShortest) candidates.push_back({l, u});
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [length, u] : candidates)
      if (collapse_onto(v, u, star, around)) return true;
    return false;
  }

  bool collapse_onto(int v, int u, const std::vector<int>& star, const std::vector<int>& around_v) {
    std::vector<int> star_u = live_tets(u);
    std::vector<int> around_u = neighbours(star_u, u);
    // Link condition (on vertices): the common neighbours of u and v are exactly the vertices of
    // the cells around the edge uv; otherwise the collapse would glue two parts of the mesh.
    std::vector<int> shared, ring;
    std::set_intersection(around_v.begin(), around_v.end(), around_u.begin(), around_u.end(), std::back_inserter(shared));
    std::vector<int> on_edge;
    for (int t : star) {
      const Tet& k = tets_[std::size_t(t)];
      if (std::find(k.begin(), k.end(), u) == k.end()) continue;
      on_edge.push_back(t);
      for (int w : k)
        if (w != u && w != v) ring.push_back(w);
    }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    if (on_edge.empty() || shared != ring) return false;

    double worst_before = 1e300;
    for (int t : star) worst_before = std::min(worst_before, m_.quality(tets_[std::size_t(t)]));
    double floor = std::min(worst_before, kGoodQuality);
    std::vector<std::pair<int, Tet>> changed;
    for (int t : star) {
      const Tet& k = tets_[std::size_t(t)];
      if (std::find(k.begin(), k.end(), u) != k.end()) continue;
      Tet moved = k;
      std::replace(moved.begin(), moved.end(), v, u);
      double before = m_.orientation_of(k), after = m_.orientation_of(moved);
      if (!(after * before > 0) || std::abs(after) < 1e-9 * std::abs(before) || m_.quality(moved) < floor) return false;
      changed.push_back({t, moved});
    }
    for (int w : around_v)
      if (w != u && metric_length(u, w) > kLongest && metric_length(v, w) <= kLongest) return false;
    for (int t : on_edge) alive_[std::size_t(t)] = 0;
    for (const auto& [t, moved] : changed) {
      tets_[std::size_t(t)] = moved;
      tets_of_[std::size_t(u)].push_back(t);
    }
    removed_[std::size_t(v)] = 1;
    tets_of_[std::size_t(v)].clear();
    return true;
  }

  fcm::MeditMesh& mesh_;
  MeshInMetric m_;
  const std::vector<Vec3>& point_;
  const std::vector<Metric>& metric_;
  std::vector<Tet>& tets_;  // m_'s, edited
  std::vector<char> alive_, fixed_, removed_;
  std::vector<std::vector<int>> tets_of_;
};

}  // namespace

long collapse_short_edges(fcm::MeditMesh& mesh, const MetricField& field, int passes) {
  Collapser collapser(mesh, field);
  long removed = sweep_until_settled(passes, [&] { return collapser.sweep(); });
  collapser.write_back();
  return removed;
}

}  // namespace aniso
