#include "metric_flips.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "metric_optimization.h"
#include "star.h"

namespace aniso {
namespace {

using Tet = MeshInMetric::Tet;

class Flipper {
 public:
  Flipper(fcm::MeditMesh& mesh, const MetricField& field)
      : mesh_(mesh), m_(mesh, field), tets_(m_.tets), refs_(mesh.tetrahedron_refs) {
    orientation_sign_ = tets_.empty() || m_.orientation_of(tets_[0]) >= 0 ? 1.0 : -1.0;
  }

  long sweep() {
    alive_.assign(tets_.size(), 1);
    long flips = flips_2_3() + flips_3_2();
    std::vector<Tet> kept;
    std::vector<int> kept_refs;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t]) kept.push_back(tets_[t]), kept_refs.push_back(refs_[t]);
    tets_.swap(kept);
    refs_.swap(kept_refs);
    return flips;
  }

  void write_back() {
    mesh_.tetrahedra.clear();
    for (const Tet& t : tets_) mesh_.tetrahedra.insert(mesh_.tetrahedra.end(), t.begin(), t.end());
    mesh_.tetrahedron_refs = refs_;
  }

 private:
  // The new tets, in the input's orientation, if they are non-degenerate and fill exactly the
  // old ones' volume (so the flip is geometrically valid: the union is convex where it must be).
  bool oriented(std::vector<Tet>& fresh, const std::vector<int>& old) const {
    double old_volume = 0, new_volume = 0, scale = 0;
    for (int t : old) old_volume += std::abs(m_.orientation_of(tets_[std::size_t(t)]));
    for (Tet& t : fresh) {
      double v = m_.orientation_of(t) * orientation_sign_;
      if (v < 0) std::swap(t[0], t[1]), v = -v;
      if (!(v > 1e-12 * old_volume)) return false;
      new_volume += v;
    }
    scale = std::max(old_volume, new_volume);
    return std::abs(new_volume - old_volume) <= 1e-9 * scale;
  }

  bool better(const std::vector<Tet>& fresh, const std::vector<int>& old) const {
    double old_worst = 1e300, new_worst = 1e300;
    for (int t : old) old_worst = std::min(old_worst, m_.quality(tets_[std::size_t(t)]));
    for (const Tet& t : fresh) new_worst = std::min(new_worst, m_.quality(t));
    return new_worst > old_worst * (1 + 1e-6);
  }

  void replace(const std::vector<int>& old, const std::vector<Tet>& fresh) {
    int ref = refs_[std::size_t(old[0])];
    for (int t : old) alive_[std::size_t(t)] = 0;
    for (const Tet& t : fresh) tets_.push_back(t), refs_.push_back(ref), alive_.push_back(1);
  }

  bool worth_trying(const std::vector<int>& old) const {
    for (int t : old)
      if (!alive_[std::size_t(t)]) return false;
    double worst = 1e300;
    for (int t : old) worst = std::min(worst, m_.quality(tets_[std::size_t(t)]));
    return worst < kGoodQuality;
  }

  long flips_2_3() {
    std::unordered_map<std::array<int, 3>, std::vector<int>, IdArrayHash> faces;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      for (int skip = 0; skip < 4; ++skip) {
        std::array<int, 3> f;
        for (int i = 0, k = 0; i < 4; ++i)
          if (i != skip) f[std::size_t(k++)] = tets_[t][std::size_t(i)];
        std::sort(f.begin(), f.end());
        faces[f].push_back(int(t));
      }
    long flips = 0;
    for (const auto& [face, around] : faces) {
      if (around.size() != 2 || !worth_trying(around)) continue;
      int apex[2];
      for (int s = 0; s < 2; ++s)
        for (int v : tets_[std::size_t(around[std::size_t(s)])])
          if (v != face[0] && v != face[1] && v != face[2]) apex[s] = v;
      std::vector<Tet> fresh = {{face[0], face[1], apex[0], apex[1]},
                                {face[1], face[2], apex[0], apex[1]},
                                {face[2], face[0], apex[0], apex[1]}};
      if (oriented(fresh, around) && better(fresh, around)) replace(around, fresh), ++flips;
    }
    return flips;
  }

  long flips_3_2() {
    std::unordered_map<std::array<int, 2>, std::vector<int>, IdArrayHash> edges;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t])
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j) {
            std::array<int, 2> e = {tets_[t][std::size_t(i)], tets_[t][std::size_t(j)]};
            std::sort(e.begin(), e.end());
            edges[e].push_back(int(t));
          }
    long flips = 0;
    for (const auto& [edge, around] : edges) {
      if (around.size() != 3 || !worth_trying(around)) continue;
      // The ring: the vertices other than the edge's; a closed ring of three has each of them
      // in exactly two of the tets (an open one, on the boundary, has two vertices once).
      std::vector<int> ring;
      for (int t : around)
        for (int v : tets_[std::size_t(t)])
          if (v != edge[0] && v != edge[1]) ring.push_back(v);
      std::sort(ring.begin(), ring.end());
      if (!(ring.size() == 6 && ring[0] == ring[1] && ring[2] == ring[3] && ring[4] == ring[5] &&
            ring[1] != ring[2] && ring[3] != ring[4]))
        continue;
      std::vector<Tet> fresh = {{ring[0], ring[2], ring[4], edge[0]}, {ring[0], ring[2], ring[4], edge[1]}};
      if (oriented(fresh, around) && better(fresh, around)) replace(around, fresh), ++flips;
    }
    return flips;
  }

  fcm::MeditMesh& mesh_;
  MeshInMetric m_;
  std::vector<Tet>& tets_;  // m_'s, edited
  std::vector<int> refs_;
  std::vector<char> alive_;
  double orientation_sign_ = 1.0;
};

}  // namespace

long flip_in_metric(fcm::MeditMesh& mesh, const MetricField& field, int passes) {
  Flipper flipper(mesh, field);
  long flips = sweep_until_settled(passes, [&] { return flipper.sweep(); });
  flipper.write_back();
  return flips;
}

}  // namespace aniso
