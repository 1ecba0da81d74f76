#include "metric_smoothing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "metric_optimization.h"

namespace aniso {
namespace {

struct Neighbourhood {
  std::vector<std::vector<int>> tets_of;       // incident tetrahedra per vertex
  std::vector<std::vector<int>> vertices_of;   // vertices sharing an edge, per vertex
  std::vector<std::vector<int>> triangles_of;  // incident boundary triangles per vertex
  std::vector<int> patch_of;  // 0 inside, the patch a boundary vertex slides on, kFixed
};
constexpr int kFixed = -1;  // on a crease or a corner, or on triangles of two patches

Neighbourhood neighbourhood(const fcm::MeditMesh& mesh) {
  Neighbourhood n;
  std::size_t count = mesh.vertex_count();
  n.tets_of.resize(count);
  n.vertices_of.resize(count);
  n.triangles_of.resize(count);
  n.patch_of.assign(count, 0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int i = 0; i < 3; ++i) {
      auto v = std::size_t(mesh.triangles[3 * t + std::size_t(i)]);
      int patch = mesh.triangle_refs[t];
      n.triangles_of[v].push_back(int(t));
      n.patch_of[v] = n.patch_of[v] == 0 || n.patch_of[v] == patch ? patch : kFixed;
    }
  for (int v : mesh.edges) n.patch_of[std::size_t(v)] = kFixed;
  for (int v : mesh.corners) n.patch_of[std::size_t(v)] = kFixed;
  for (std::size_t t = 0; t < mesh.tetrahedron_count(); ++t)
    for (int i = 0; i < 4; ++i) {
      int v = mesh.tetrahedra[4 * t + std::size_t(i)];
      n.tets_of[std::size_t(v)].push_back(int(t));
      for (int j = 0; j < 4; ++j)
        if (j != i) n.vertices_of[std::size_t(v)].push_back(mesh.tetrahedra[4 * t + std::size_t(j)]);
    }
  for (auto& list : n.vertices_of) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return n;
}

class Smoother {
 public:
  Smoother(fcm::MeditMesh& mesh, const MetricField& field, const Domain& domain)
      : mesh_(mesh), field_(field), domain_(domain), n_(neighbourhood(mesh)) {
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i) metric_.push_back(field.at(point_of(mesh, int(i))));
  }

  long sweep() {
    long moves = 0;
    for (std::size_t v = 0; v < mesh_.vertex_count(); ++v)
      if (n_.patch_of[v] != kFixed && !n_.tets_of[v].empty()) moves += try_move(int(v));
    return moves;
  }

 private:
  // What a position p of v (metric m there) costs: the worst and the energy of the tets and
  // edges around v (Q_M as the statistics measure it); a flipped tet makes the position invalid.
  struct Cost {
    double worst = 1.0;   // min Q_M
    double energy = 0.0;  // sum of 1 / Q_M (dominated by the bad tets) + sum of ln(l_M)^2
  };
  Cost cost(int v, const Vec3& p, const Metric& m) const {
    Cost c;
    for (int t : n_.tets_of[std::size_t(v)]) {
      const int* ids = &mesh_.tetrahedra[4 * std::size_t(t)];
      Vec3 q[4], before[4];
      const Metric* m_of[4];
      for (int i = 0; i < 4; ++i) {
        before[i] = point_of(mesh_, ids[i]);
        q[i] = ids[i] == v ? p : before[i];
        m_of[i] = ids[i] == v ? &m : &metric_[std::size_t(ids[i])];
      }
      if (orientation(q[0], q[1], q[2], q[3]) * orientation(before[0], before[1], before[2], before[3]) <= 0) return {0.0, HUGE_VAL};
      double quality = quality_in_metric(q, m_of);
      c.worst = std::min(c.worst, quality);
      c.energy += 1.0 / std::max(quality, 1e-12);
    }
    for (int u : n_.vertices_of[std::size_t(v)]) {
      Vec3 d = point_of(mesh_, u) - p;
      double l = 0.5 * (m.length(d) + metric_[std::size_t(u)].length(d));
      c.energy += std::pow(std::log(std::max(l, 1e-12)), 2);
    }
    return c;
  }

  // Where the edges from v would have unit metric length (v's metric): the average of the
  // neighbours pulled to unit distance along each edge.
  Vec3 unit_length_position(int v, const Vec3& p) const {
    const Metric& m = metric_[std::size_t(v)];
    Vec3 sum = Vec3::Zero();
    for (int u : n_.vertices_of[std::size_t(v)]) {
      Vec3 q = point_of(mesh_, u);
      double l = m.length(p - q);
      sum += l > 0 ? q + (p - q) / l : p;
    }
    return sum / double(n_.vertices_of[std::size_t(v)].size());
  }

  // The apex that makes the worst tet around v regular in v's metric, over its opposite face.
  Vec3 regular_apex_position(int v, const Vec3& p) const {
    const Metric& m = metric_[std::size_t(v)];
    int worst_tet = -1;
    double worst = 2.0;
    for (int t : n_.tets_of[std::size_t(v)]) {
      Vec3 q[4];
      for (int i = 0; i < 4; ++i) q[i] = point_of(mesh_, mesh_.tetrahedra[4 * std::size_t(t) + std::size_t(i)]);
      double quality = shape_in_metric(q, m).mean_ratio;
      if (quality < worst) worst = quality, worst_tet = t;
    }
    Vec3 face[3];
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      int id = mesh_.tetrahedra[4 * std::size_t(worst_tet) + std::size_t(i)];
      if (id != v) face[k++] = m.stretched(point_of(mesh_, id));
    }
    Vec3 centroid = (face[0] + face[1] + face[2]) / 3.0;
    Vec3 normal = (face[1] - face[0]).cross(face[2] - face[0]);
    double edge = ((face[1] - face[0]).norm() + (face[2] - face[1]).norm() + (face[0] - face[2]).norm()) / 3.0;
    if (normal.norm() == 0) return p;
    normal.normalize();
    Vec3 here = m.stretched(p);
    if ((here - centroid).dot(normal) < 0) normal = -normal;  // stay on v's side of the face
    return m.inverse_stretch() * (centroid + normal * edge * std::sqrt(2.0 / 3.0));
  }

  // A boundary vertex slides on its patch: the candidate goes onto the nearest point of the PSC,
  // which must lie on v's patch, and no boundary triangle around v may turn over.
  bool onto_own_patch(int v, Vec3& candidate) const {
    SurfacePoint nearest = domain_.nearest_on_patches(candidate);
    if (nearest.feature != n_.patch_of[std::size_t(v)]) return false;
    Vec3 p = point_of(mesh_, v);
    for (int t : n_.triangles_of[std::size_t(v)]) {
      Vec3 before[3], after[3];
      for (int i = 0; i < 3; ++i) {
        int id = mesh_.triangles[3 * std::size_t(t) + std::size_t(i)];
        before[i] = point_of(mesh_, id);
        after[i] = id == v ? nearest.point : before[i];
      }
      Vec3 n_before = (before[1] - before[0]).cross(before[2] - before[0]);
      Vec3 n_after = (after[1] - after[0]).cross(after[2] - after[0]);
      if (!(n_before.dot(n_after) > 0.5 * n_before.norm() * n_after.norm())) return false;
    }
    candidate = nearest.point;
    return candidate != p;
  }

  // The candidate of least energy that keeps the worst tet around v at least as good as it was
  // (or good: Q_M >= kGoodQuality), so that no move makes a bad element.
  bool try_move(int v) {
    Vec3 p = point_of(mesh_, v);
    Cost now = cost(v, p, metric_[std::size_t(v)]);
    double floor = std::min(now.worst, kGoodQuality);
    double best_energy = now.energy;
    Vec3 best_point = p;
    Metric best_metric = metric_[std::size_t(v)];
    // Around a bad cell the worst decides alone: a move is kept when it lifts the worst cell,
    // even at the cost of edge lengths (the energy would trade one bad cell for many good edges).
    bool bad = now.worst < kGoodQuality;
    double best_worst = now.worst;
    for (const Vec3& target : {unit_length_position(v, p), regular_apex_position(v, p)})
      for (double step : {1.0, 0.5, 0.25, 0.125}) {
        Vec3 candidate = p + step * (target - p);
        if (n_.patch_of[std::size_t(v)] != 0 && !onto_own_patch(v, candidate)) continue;
        Metric m = field_.at(candidate);
        Cost c = cost(v, candidate, m);
        bool better = bad ? c.worst > best_worst * (1 + 1e-6)
                          : c.worst >= floor && c.energy < best_energy * (1 - 1e-6);
        if (better) best_energy = c.energy, best_worst = c.worst, best_point = candidate, best_metric = m;
      }
    if (best_point == p) return false;
    for (int i = 0; i < 3; ++i) mesh_.points[3 * std::size_t(v) + std::size_t(i)] = best_point[i];
    metric_[std::size_t(v)] = best_metric;
    return true;
  }

  fcm::MeditMesh& mesh_;
  const MetricField& field_;
  const Domain& domain_;
  Neighbourhood n_;
  std::vector<Metric> metric_;
};

}  // namespace

long smooth_in_metric(fcm::MeditMesh& mesh, const MetricField& field, const Domain& domain, int passes) {
  Smoother smoother(mesh, field, domain);
  return sweep_until_settled(passes, [&] { return smoother.sweep(); });
}

}  // namespace aniso
