#include "cavity_front.h"

#include "cavity_fill.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <map>
#include <unordered_set>

namespace aniso {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Oriented = std::array<int, 3>;  // a face whose positive side (CGAL orientation) is the cavity

FaceKey sorted(const Oriented& f) { return make_face_key(f[0], f[1], f[2]); }

class Front {
 public:
  Front(const StarSet& stars, const std::vector<int>& candidates, const Incidence& existing)
      : stars_(stars), candidates_(candidates), existing_(existing) {}

  bool start(const std::vector<Hole>& cavity) {
    for (const Hole& h : cavity) {
      Oriented f{h.face[0], h.face[1], h.face[2]};
      auto side = CGAL::orientation(point(f[0]), point(f[1]), point(f[2]), point(h.apex));
      if (side == CGAL::COPLANAR) return false;
      if (side == CGAL::POSITIVE) std::swap(f[1], f[2]);
      front_[h.face] = f;
      blockers_.push_back(h.apex);
    }
    // The mesh's other boundary faces near the cavity (its surface, other cavities' holes) are
    // walls the new cells may not cross either.
    std::unordered_set<int> near(candidates_.begin(), candidates_.end());
    for (const auto& [face, apexes] : existing_) {
      if (apexes.size() != 1 || front_.count(face)) continue;
      if (near.count(face[0]) || near.count(face[1]) || near.count(face[2])) {
        walls_.push_back(face);
        blockers_.push_back(apexes[0]);
      }
    }
    blockers_.insert(blockers_.end(), candidates_.begin(), candidates_.end());
    std::sort(blockers_.begin(), blockers_.end());
    blockers_.erase(std::unique(blockers_.begin(), blockers_.end()), blockers_.end());
    return true;
  }

  // Closes the front step by step; the cells, or empty when it stalls or runs out of tries.
  std::vector<TetKey> run(std::size_t max_steps) {
    for (std::size_t step = 0; step < max_steps && !front_.empty(); ++step) {
      const Best* best = nullptr;
      Oriented best_face{};
      for (const auto& [key, face] : front_) {
        auto cached = best_.find(key);
        if (cached == best_.end()) cached = best_.emplace(key, best_cell(face)).first;
        if (tries_ > kMaxTries) return {};
        if (cached->second.apex >= 0 && (!best || cached->second.quality > best->quality))
          best = &cached->second, best_face = face;
      }
      if (!best) return {};
      close(best_face, best->apex);
    }
    if (!front_.empty()) return {};
    return cells_;
  }

 private:
  const Point& point(int id) {
    auto it = points_.find(id);
    if (it == points_.end()) {
      const Vec3& p = stars_.site(id).point;
      it = points_.emplace(id, Point(p.x(), p.y(), p.z())).first;
    }
    return it->second;
  }

  // A front face's best cell: its apex (-1 if none) and quality, and the box of every cell
  // tested for it (only a change inside that box can change the answer).
  struct Best {
    int apex = -1;
    double quality = -1;
    CGAL::Bbox_3 tested;
  };

  // The best valid cell on `face` among its kRanked best-shaped candidates.
  Best best_cell(const Oriented& face) {
    std::vector<std::pair<double, int>> ranked;
    for (int v : candidates_) {
      if (v == face[0] || v == face[1] || v == face[2]) continue;
      if (CGAL::orientation(point(face[0]), point(face[1]), point(face[2]), point(v)) != CGAL::POSITIVE) continue;
      ranked.push_back({quality_in_own_metrics(stars_, make_key(face[0], face[1], face[2], v)), v});
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a > b; });
    if (ranked.size() > kRanked) ranked.resize(kRanked);
    Best best;
    best.tested = point(face[0]).bbox() + point(face[1]).bbox() + point(face[2]).bbox();
    for (const auto& [quality, v] : ranked) {
      ++tries_;
      best.tested += point(v).bbox();
      if (valid(face, v)) {
        best.apex = v;
        best.quality = quality;
        break;
      }
    }
    return best;
  }

  // The three faces of the cell (face, apex) other than `face`, each oriented with the cell on
  // its negative side (so its positive side is what is left of the cavity).
  std::array<Oriented, 3> side_faces(const Oriented& f, int apex) {
    std::array<Oriented, 3> sides = {Oriented{f[0], f[1], apex}, Oriented{f[1], f[2], apex}, Oriented{f[2], f[0], apex}};
    const int opposite[3] = {f[2], f[0], f[1]};
    for (int i = 0; i < 3; ++i) {
      Oriented& s = sides[std::size_t(i)];
      if (CGAL::orientation(point(s[0]), point(s[1]), point(s[2]), point(opposite[i])) == CGAL::POSITIVE)
        std::swap(s[1], s[2]);
    }
    return sides;
  }

  bool valid(const Oriented& f, int apex) {
    TetKey cell = make_key(f[0], f[1], f[2], apex);
    auto sides = side_faces(f, apex);
    std::unordered_set<FaceKey, IdArrayHash> faces_of_cell = {sorted(f)};
    for (const Oriented& s : sides) {
      FaceKey key = sorted(s);
      faces_of_cell.insert(key);
      auto closing = front_.find(key);
      if (closing != front_.end()) {  // closed only from its inner side
        int other = *std::find_if(cell.begin(), cell.end(), [&](int v) { return v != s[0] && v != s[1] && v != s[2]; });
        const Oriented& g = closing->second;
        if (CGAL::orientation(point(g[0]), point(g[1]), point(g[2]), point(other)) != CGAL::POSITIVE) return false;
        continue;
      }
      if (existing_.count(key) || new_surface_.count(key)) return false;
      Vec3 centroid = (stars_.site(s[0]).point + stars_.site(s[1]).point + stars_.site(s[2]).point) / 3.0;
      if (!on_surface(stars_, s[0], s[1], s[2]) && !stars_.domain().inside(centroid)) return false;
    }
    Vec3 centroid = Vec3::Zero();
    for (int v : cell) centroid += 0.25 * stars_.site(v).point;
    if (!stars_.domain().inside(centroid)) return false;
    Kernel::Tetrahedron_3 tet(point(cell[0]), point(cell[1]), point(cell[2]), point(cell[3]));
    CGAL::Bbox_3 box = tet.bbox();
    for (int u : blockers_) {
      if (std::find(cell.begin(), cell.end(), u) != cell.end()) continue;
      if (CGAL::do_overlap(box, point(u).bbox()) && !tet.has_on_unbounded_side(point(u))) return false;
    }
    // Walls: the front, the new surface faces and the mesh's boundary faces near the cavity.
    auto blocked_by = [&](const FaceKey& w) {
      if (faces_of_cell.count(w)) return false;
      CGAL::Bbox_3 wall_box = point(w[0]).bbox() + point(w[1]).bbox() + point(w[2]).bbox();
      if (!CGAL::do_overlap(box, wall_box)) return false;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (crosses(cell[std::size_t(i)], cell[std::size_t(j)], w[0], w[1], w[2])) return true;
      for (int i = 0; i < 3; ++i) {
        int a = w[std::size_t(i)], b = w[std::size_t((i + 1) % 3)];
        for (int k = 0; k < 4; ++k) {
          int p = cell[std::size_t((k + 1) % 4)], q = cell[std::size_t((k + 2) % 4)], r = cell[std::size_t((k + 3) % 4)];
          if (crosses(a, b, p, q, r)) return true;
        }
      }
      return false;
    };
    for (const auto& [key, face] : front_)
      if (blocked_by(key)) return false;
    for (const FaceKey& w : new_surface_)
      if (blocked_by(w)) return false;
    for (const FaceKey& w : walls_)
      if (blocked_by(w)) return false;
    return true;
  }

  // Whether segment (a, b) meets triangle (p, q, r) anywhere but at shared vertices and edges
  // (touching counts as meeting: the cell is refused).
  bool crosses(int a, int b, int p, int q, int r) {
    int tri[3] = {p, q, r};
    bool a_shared = a == p || a == q || a == r, b_shared = b == p || b == q || b == r;
    if (a_shared && b_shared) return false;
    if (a_shared || b_shared) {
      int s = a_shared ? a : b, t = a_shared ? b : a;
      if (CGAL::orientation(point(p), point(q), point(r), point(t)) != CGAL::COPLANAR) return false;
      int u = -1, w = -1;
      for (int x : tri)
        if (x != s) (u < 0 ? u : w) = x;
      // In the plane: t inside the closed angle of the triangle at s.
      return CGAL::coplanar_orientation(point(s), point(u), point(w), point(t)) != CGAL::NEGATIVE &&
             CGAL::coplanar_orientation(point(s), point(w), point(u), point(t)) != CGAL::NEGATIVE;
    }
    return CGAL::do_intersect(Kernel::Segment_3(point(a), point(b)), Kernel::Triangle_3(point(p), point(q), point(r)));
  }

  void close(const Oriented& f, int apex) {
    CGAL::Bbox_3 changed = point(f[0]).bbox() + point(f[1]).bbox() + point(f[2]).bbox() + point(apex).bbox();
    for (auto it = best_.begin(); it != best_.end();)
      it = CGAL::do_overlap(it->second.tested, changed) ? best_.erase(it) : std::next(it);
    front_.erase(sorted(f));
    for (const Oriented& s : side_faces(f, apex)) {
      FaceKey key = sorted(s);
      if (front_.erase(key)) continue;
      if (on_surface(stars_, s[0], s[1], s[2])) new_surface_.insert(key);
      else front_[key] = s;
    }
    cells_.push_back(make_key(f[0], f[1], f[2], apex));
  }

  const StarSet& stars_;
  const std::vector<int>& candidates_;
  const Incidence& existing_;
  // Candidates tried per front face, best-shaped first, and cells tested per cavity at most: a
  // cavity the front cannot close (cells of the merge that overlap around it) otherwise cost
  // minutes on the result-metric beam; the plate's largest closed cavity took 3149.
  static constexpr std::size_t kRanked = 16;
  static constexpr long kMaxTries = 8000;
  std::map<FaceKey, Oriented> front_;  // ordered: the same cavity closes the same way every run
  std::map<FaceKey, Best> best_;       // cached per front face
  long tries_ = 0;
  std::unordered_set<FaceKey, IdArrayHash> new_surface_;
  std::vector<FaceKey> walls_;
  std::vector<int> blockers_;  // vertices no new cell may contain
  std::unordered_map<int, Point> points_;
  std::vector<TetKey> cells_;
};

}  // namespace

std::vector<TetKey> advancing_front_cells(const StarSet& stars, const std::vector<Hole>& cavity,
                                          const std::vector<int>& candidates, const Incidence& existing) {
  Front front(stars, candidates, existing);
  if (!front.start(cavity)) return {};
  return front.run(8 * (cavity.size() + candidates.size()));
}

}  // namespace aniso
