// Sizing of the protecting balls. Invariants we maintain (they make every segment between two
// consecutive balls an edge of the regular triangulation, as long as no unweighted point is
// inserted inside a ball):
//   - consecutive balls overlap (r_a + r_b > chord),
//   - balls that are not consecutive do not intersect,
//   - a ball does not reach a patch or a crease it does not lie on,
//   - a ball leaves room for a vertex between it and a foreign crease farther than its size.
// Radii start at 0.6 x the longer adjacent spacing, so consecutive balls always overlap
// (0.6 + 0.6 > 1). Adjacent segments are graded within 2x: segments are split in halves, so a
// tighter bound would make every split force its neighbours' splits all along the chain (a
// torus seam with one corner conflict ended 32 times finer than its size everywhere). Radii then
// shrink where clearance, room or a non-adjacent ball demands; a segment whose balls stop
// overlapping is split.
//
// Room: where a foreign crease lies at a distance d above the size (the two creases of a face
// 1.1 sizes wide), the edge from a ball to it is too long and only a patch vertex between them
// can break it. That vertex owns the midpoint only if the midpoint's power distance to the ball,
// (d/2)^2 - r^2, exceeds its squared distance to the vertex, about (s/2)^2 for a vertex placed
// between the ball and its neighbour (spacing s): r^2 + (s/2)^2 <= (d/2)^2. Without this room the
// refinement chased the neck between the balls with ever closer points: a beam 1000 mm wide at
// max_size 880 (crease spacing 800, radii 450) got 28 vertices on each face's mid-line, 223 in
// all; with it the spacing halves to 400 and the beam takes 152.
#include "protecting_balls.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace fcm {
namespace {
constexpr double kSpacingToRadius = 0.6;
// Keep 10 % distance from foreign features and non-adjacent balls. Correctness needs only
// disjoint balls (the radical point of two consecutive balls on their chord has negative power to
// both and non-negative power to any ball it lies outside); the 10 % is caution, measured: with
// facing balls allowed to touch, the 8000 x 1000 x 1000 beam got a 0.85 degree tet at max_size
// 1000 and 753 vertices instead of 148 at 900.
constexpr double kClearance = 0.9;
constexpr double kMinimalOverlap = 1.02;  // r_a + r_b >= 1.02 chord
constexpr double kCornerReach = 0.85;
constexpr double kMaxReach = 0.95;  // a ball never reaches a neighbour's center (it would hide it)
// A segment whose curve bows out more than this fraction of its length (a circular arc turning
// more than about 45 degrees) is split whatever the facet distance allows: a quarter fillet left
// as one chord fans its tets around the chord into slivers.
constexpr double kMaxChordRatio = 0.1;
constexpr double kGrading = 2.0;  // max length ratio of adjacent segments of a chain (halving: 2)

// Length of the shorter neighbour of segment k (the chain wraps around when it is a loop
// without corner); infinite when it has none.
double shortest_adjacent_segment(const CreaseProtection::Chain& chain, std::size_t k, bool wraps) {
  std::size_t segments = chain.arc.size() - 1;
  auto length = [&](std::size_t j) { return chain.arc[j + 1] - chain.arc[j]; };
  double shortest = HUGE_VAL;
  if (k > 0 || wraps) shortest = std::min(shortest, length(k > 0 ? k - 1 : segments - 1));
  if (k + 1 < segments || wraps) shortest = std::min(shortest, length(k + 1 < segments ? k + 1 : 0));
  return shortest;
}

double distance(const Point& a, const Point& b) { return std::sqrt(CGAL::squared_distance(a, b)); }
}  // namespace

CreaseProtection::CreaseProtection(const Psc& psc, const AabbDomain& domain, const SizeField& sizes,
                                   const MinSizeGuard& min_size, double max_chord_error)
    : psc_(psc), domain_(domain), sizes_(sizes), min_size_(min_size), max_chord_error_(max_chord_error) {
  corner_ball_of_vertex_.assign(psc.points.size(), -1);
  corner_creases_.assign(psc.points.size(), {});
  for (int c : psc.corners) {
    corner_ball_of_vertex_[c] = static_cast<int>(balls_.size());
    ProtectingBall ball;
    ball.center = psc.points[c];
    ball.dimension = VertexDimension::corner;
    ball.feature = c;
    balls_.push_back(ball);
  }
  for (std::size_t i = 0; i < psc.creases.size(); ++i) {
    const CreaseChain& crease = psc.creases[i];
    Chain chain;
    chain.crease_id = crease.crease_id;
    chains_.push_back(chain);
    double length = crease.length();
    bool loop = crease.vertices.front() == crease.vertices.back();
    int segments = std::max(static_cast<int>(std::ceil(length / sizes.crease(crease.crease_id) - 1e-9)), loop ? 4 : 1);
    int first = crease.has_corner_ends ? corner_ball_of_vertex_[crease.vertices.front()]
                                       : add_crease_ball(static_cast<int>(i), 0.0);
    int last = crease.has_corner_ends ? corner_ball_of_vertex_[crease.vertices.back()] : first;
    chains_[i].balls.push_back(first);
    chains_[i].arc.push_back(0.0);
    for (int k = 1; k < segments; ++k) {
      double s = length * k / segments;
      chains_[i].balls.push_back(add_crease_ball(static_cast<int>(i), s));
      chains_[i].arc.push_back(s);
    }
    chains_[i].balls.push_back(last);
    chains_[i].arc.push_back(length);
    if (crease.has_corner_ends)
      for (int end : {crease.vertices.front(), crease.vertices.back()}) corner_creases_[end].push_back(crease.crease_id);
  }
  for (auto& ids : corner_creases_) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  }
  settle();
}

std::vector<int> CreaseProtection::own_creases(int ball) const {
  const ProtectingBall& b = balls_[ball];
  return b.dimension == VertexDimension::corner ? corner_creases_[b.feature] : std::vector<int>{b.feature};
}

double CreaseProtection::own_size(int ball) const {
  const ProtectingBall& b = balls_[ball];
  double size = b.dimension == VertexDimension::corner ? sizes_.corner(b.feature) : sizes_.crease(b.feature);
  return std::min(size, sizes_.at(b.center));
}

double CreaseProtection::roomy_radius(int ball, double radius) const {
  const ProtectingBall& b = balls_[ball];
  double spacing = 0;
  for (int n : neighbours_[ball]) spacing = std::max(spacing, distance(b.center, balls_[n].center));
  // Only a crease nearer than sqrt((2r)^2 + s^2) can ask for a smaller radius.
  double reach = std::sqrt(4 * radius * radius + spacing * spacing);
  double d = domain_.distance_to_other_creases(b.center, reach, own_creases(ball));
  if (d <= own_size(ball) || d >= reach) return radius;  // an edge to it may stay, or it is far enough
  return std::min(radius, 0.5 * std::sqrt(std::max(0.0, d * d - spacing * spacing)));
}

int CreaseProtection::add_crease_ball(int chain, double arc) {
  ProtectingBall ball;
  ball.center = psc_.creases[chain].point_at(arc, psc_.points);
  ball.dimension = VertexDimension::crease;
  ball.feature = psc_.creases[chain].crease_id;
  balls_.push_back(ball);
  return static_cast<int>(balls_.size()) - 1;
}

bool CreaseProtection::can_split(int chain, int k) const {
  const Chain& c = chains_[chain];
  const double half = 0.5 * (c.arc[k + 1] - c.arc[k]);
  return !min_size_.below(half, psc_.creases[chain].point_at(c.arc[k] + half, psc_.points));
}

void CreaseProtection::insert_split(int chain, int k) {
  Chain& c = chains_[chain];
  double s = 0.5 * (c.arc[k] + c.arc[k + 1]);
  int ball = add_crease_ball(chain, s);
  c.balls.insert(c.balls.begin() + k + 1, ball);
  c.arc.insert(c.arc.begin() + k + 1, s);
}

double CreaseProtection::chord_error(int chain, int k) const {
  const CreaseChain& crease = psc_.creases[chain];
  const Chain& c = chains_[chain];
  Segment chord(balls_[c.balls[k]].center, balls_[c.balls[k + 1]].center);
  if (chord.is_degenerate()) return 0;
  auto begin = std::upper_bound(crease.arc_length.begin(), crease.arc_length.end(), c.arc[k]);
  auto end = std::lower_bound(crease.arc_length.begin(), crease.arc_length.end(), c.arc[k + 1]);
  double error = 0;
  for (auto it = begin; it < end; ++it)
    error = std::max(error, std::sqrt(CGAL::squared_distance(psc_.points[crease.vertices[it - crease.arc_length.begin()]], chord)));
  return error;
}

double CreaseProtection::segment_size(int chain, int k) const {
  const Chain& c = chains_[chain];
  double size = sizes_.crease(c.crease_id);
  for (int ball : {c.balls[k], c.balls[k + 1]})
    if (balls_[ball].dimension == VertexDimension::corner) size = std::min(size, sizes_.corner(balls_[ball].feature));
  if (!sizes_.background()) return size;
  // The field at both ends and halfway, so crease samples follow it as the facets and cells do.
  const Point& a = balls_[c.balls[k]].center;
  const Point& b = balls_[c.balls[k + 1]].center;
  return std::min({size, sizes_.at(a), sizes_.at(b), sizes_.at(CGAL::midpoint(a, b))});
}

bool CreaseProtection::adjacent(int a, int b) const {
  const std::vector<int>& n = neighbours_[a];
  return a == b || std::find(n.begin(), n.end(), b) != n.end();
}

void CreaseProtection::compute_radii() {
  neighbours_.assign(balls_.size(), {});
  for (const Chain& chain : chains_)
    for (std::size_t k = 0; k + 1 < chain.balls.size(); ++k) {
      int a = chain.balls[k], b = chain.balls[k + 1];
      if (!adjacent(a, b)) {
        neighbours_[a].push_back(b);
        neighbours_[b].push_back(a);
      }
    }
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    ProtectingBall& ball = balls_[i];
    bool corner = ball.dimension == VertexDimension::corner;
    double longest = 0, shortest = HUGE_VAL;
    for (int n : neighbours_[i]) {
      longest = std::max(longest, distance(ball.center, balls_[n].center));
      shortest = std::min(shortest, distance(ball.center, balls_[n].center));
    }
    // A corner ball reaches almost to its nearest neighbour: where creases meet at an acute
    // angle, the first samples must stay small (they face each other), and a large corner ball
    // still overlaps them.
    double r = neighbours_[i].empty() ? 0.5 * own_size(static_cast<int>(i))
               : corner               ? kCornerReach * shortest
                                      : kSpacingToRadius * longest;
    const std::vector<int>& own_patches =
        corner ? psc_.patches_of_vertex(ball.feature) : psc_.patches_of_crease(ball.feature);
    r = std::min(r, kClearance * domain_.distance_to_other_patches(ball.center, r / kClearance, own_patches));
    r = std::min(r, kClearance * domain_.distance_to_other_creases(ball.center, r / kClearance, own_creases(static_cast<int>(i))));
    ball.radius = roomy_radius(static_cast<int>(i), r);
  }
  // Non-adjacent balls that intersect both shrink; a sweep along x finds the candidate pairs.
  std::vector<int> order(balls_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::make_pair(balls_[a].center.x(), a) < std::make_pair(balls_[b].center.x(), b);
  });
  double largest = 0;
  for (const ProtectingBall& ball : balls_) largest = std::max(largest, ball.radius);
  std::vector<double> factor(balls_.size(), 1.0);
  for (std::size_t p = 0; p < order.size(); ++p) {
    const ProtectingBall& a = balls_[order[p]];
    for (std::size_t q = p + 1; q < order.size(); ++q) {
      const ProtectingBall& b = balls_[order[q]];
      if (b.center.x() - a.center.x() > a.radius + largest) break;
      double d = distance(a.center, b.center);
      if (d >= a.radius + b.radius || adjacent(order[p], order[q])) continue;
      double f = kClearance * d / (a.radius + b.radius);
      factor[order[p]] = std::min(factor[order[p]], f);
      factor[order[q]] = std::min(factor[order[q]], f);
    }
  }
  for (std::size_t i = 0; i < balls_.size(); ++i) balls_[i].radius *= factor[i];
  grow_to_overlap();
}

// A ball shrunk by a conflict (typically the first sample next to an acute corner, facing the
// first sample of the other crease) may stop overlapping its neighbour; growing the neighbour
// instead of splitting, when it has room, avoids an endless cascade of splits toward the corner.
void CreaseProtection::grow_to_overlap() {
  for (const Chain& chain : chains_)
    for (std::size_t k = 0; k + 1 < chain.balls.size(); ++k) {
      int a = chain.balls[k], b = chain.balls[k + 1];
      double chord = distance(balls_[a].center, balls_[b].center);
      if (balls_[a].radius + balls_[b].radius >= kMinimalOverlap * chord) continue;
      int big = balls_[a].radius >= balls_[b].radius ? a : b;
      int small = big == a ? b : a;
      double wanted = kMinimalOverlap * chord - balls_[small].radius;
      if (wanted < kMaxReach * chord && fits(big, wanted)) balls_[big].radius = wanted;
    }
}

bool CreaseProtection::fits(int ball, double radius) const {
  const ProtectingBall& b = balls_[ball];
  for (std::size_t j = 0; j < balls_.size(); ++j)
    if (!adjacent(ball, static_cast<int>(j)) &&
        distance(b.center, balls_[j].center) * kClearance < radius + balls_[j].radius)
      return false;
  bool corner = b.dimension == VertexDimension::corner;
  const std::vector<int>& own_patches = corner ? psc_.patches_of_vertex(b.feature) : psc_.patches_of_crease(b.feature);
  double reach = radius / kClearance;
  return domain_.distance_to_other_patches(b.center, reach, own_patches) >= reach &&
         domain_.distance_to_other_creases(b.center, reach, own_creases(ball)) >= reach &&
         roomy_radius(ball, radius) >= radius;
}

std::vector<std::pair<int, int>> CreaseProtection::splits_needed() {
  std::vector<std::pair<int, int>> splits;
  unresolved_conflicts_ = 0;
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    const Chain& chain = chains_[i];
    for (std::size_t k = 0; k + 1 < chain.balls.size(); ++k) {
      const ProtectingBall& a = balls_[chain.balls[k]];
      const ProtectingBall& b = balls_[chain.balls[k + 1]];
      double length = chain.arc[k + 1] - chain.arc[k];
      bool needed = length > segment_size(static_cast<int>(i), static_cast<int>(k)) * (1 + 1e-9) || length > kGrading * shortest_adjacent_segment(chain, k, !psc_.creases[i].has_corner_ends) * (1 + 1e-9) ||
                    a.radius + b.radius < kMinimalOverlap * distance(a.center, b.center) ||
                    chord_error(static_cast<int>(i), static_cast<int>(k)) > std::min(max_chord_error_, kMaxChordRatio * length);
      if (!needed) continue;
      if (can_split(static_cast<int>(i), static_cast<int>(k)))
        splits.emplace_back(static_cast<int>(i), static_cast<int>(k));
      else
        ++unresolved_conflicts_;
    }
  }
  return splits;
}

void CreaseProtection::settle() {
  for (int round = 0; round < 64; ++round) {
    compute_radii();
    std::vector<std::pair<int, int>> splits = splits_needed();
    if (splits.empty()) return;
    // Split from the end of each chain so the earlier indices stay valid.
    std::sort(splits.rbegin(), splits.rend());
    for (auto [chain, k] : splits) insert_split(chain, k);
  }
}

std::vector<int> CreaseProtection::apply_splits(std::vector<std::pair<int, int>> splits) {
  splits.erase(std::remove_if(splits.begin(), splits.end(), [&](auto s) { return !can_split(s.first, s.second); }),
               splits.end());
  if (splits.empty()) return {};
  std::vector<std::pair<Point, double>> before;
  for (const ProtectingBall& ball : balls_) before.emplace_back(ball.center, ball.radius);
  std::sort(splits.rbegin(), splits.rend());
  splits.erase(std::unique(splits.begin(), splits.end()), splits.end());
  for (auto [chain, k] : splits) insert_split(chain, k);
  settle();
  std::vector<int> changed;
  for (std::size_t i = 0; i < balls_.size(); ++i)
    if (i >= before.size() || before[i].first != balls_[i].center ||
        std::abs(before[i].second - balls_[i].radius) > 1e-12 * sizes_.smallest())
      changed.push_back(static_cast<int>(i));
  return changed;
}

std::vector<int> CreaseProtection::refine_around(int ball) {
  std::vector<std::pair<int, int>> splits;
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    const std::vector<int>& balls = chains_[i].balls;
    for (std::size_t k = 0; k < balls.size(); ++k) {
      if (balls[k] != ball) continue;
      if (k > 0) splits.emplace_back(static_cast<int>(i), static_cast<int>(k) - 1);
      if (k + 1 < balls.size()) splits.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
  }
  return apply_splits(std::move(splits));
}

std::vector<int> CreaseProtection::split_segment(int chain, int k) { return apply_splits({{chain, k}}); }

std::optional<std::pair<int, int>> CreaseProtection::segment_between(int a, int b) const {
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    const std::vector<int>& balls = chains_[i].balls;
    for (std::size_t k = 0; k + 1 < balls.size(); ++k)
      if ((balls[k] == a && balls[k + 1] == b) || (balls[k] == b && balls[k + 1] == a))
        return std::make_pair(static_cast<int>(i), static_cast<int>(k));
  }
  return std::nullopt;
}

}  // namespace fcm
