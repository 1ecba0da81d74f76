#include "cell_overlap.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>

namespace aniso {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;  // exact predicates on doubles
using Point = Kernel::Point_3;

constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

template <typename NT>
NT determinant(const Vec3& u0, const Vec3& u1, const Vec3& v0, const Vec3& v1, const Vec3& w0, const Vec3& w1) {
  NT u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i) u[i] = NT(u1(i)) - NT(u0(i)), v[i] = NT(v1(i)) - NT(v0(i)), w[i] = NT(w1(i)) - NT(w0(i));
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

// Sign of det(x - p, q - p, s - r): the side of x of the plane through the line pq parallel to
// rs (zero for every x when they are parallel). Interval arithmetic, exact when that is unsure.
CGAL::Sign side_of_edge_plane(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s, const Vec3& x) {
  if (x == p || x == q) return CGAL::ZERO;  // shared vertices: the filter cannot certify a zero
  {
    CGAL::Protect_FPU_rounding<true> protect;
    auto sign = CGAL::sign(determinant<CGAL::Interval_nt<false>>(p, x, p, q, r, s));
    if (CGAL::is_certain(sign)) return CGAL::get_certain(sign);
  }
  return CGAL::sign(determinant<CGAL::Exact_rational>(p, x, p, q, r, s));
}

// Whether the signs put all of a on one closed side and all of b on the other (a plane through
// no interior point of either: not every sign zero, which only a degenerate plane gives).
bool separating(const std::array<CGAL::Sign, 4>& a, const std::array<CGAL::Sign, 4>& b) {
  auto none_is = [](const std::array<CGAL::Sign, 4>& signs, CGAL::Sign sign) {
    return std::none_of(signs.begin(), signs.end(), [&](CGAL::Sign s) { return s == sign; });
  };
  bool any_nonzero = !none_is(a, CGAL::POSITIVE) || !none_is(a, CGAL::NEGATIVE) ||
                     !none_is(b, CGAL::POSITIVE) || !none_is(b, CGAL::NEGATIVE);
  return any_nonzero && ((none_is(a, CGAL::POSITIVE) && none_is(b, CGAL::NEGATIVE)) ||
                         (none_is(a, CGAL::NEGATIVE) && none_is(b, CGAL::POSITIVE)));
}

}  // namespace

bool interiors_overlap(const Corners& a, const Corners& b) {
  std::array<Point, 4> pa, pb;
  for (std::size_t i = 0; i < 4; ++i) {
    pa[i] = Point(a[i].x(), a[i].y(), a[i].z());
    pb[i] = Point(b[i].x(), b[i].y(), b[i].z());
  }
  // A flat cell has no interior.
  if (CGAL::orientation(pa[0], pa[1], pa[2], pa[3]) == CGAL::COPLANAR ||
      CGAL::orientation(pb[0], pb[1], pb[2], pb[3]) == CGAL::COPLANAR)
    return false;
  std::array<CGAL::Sign, 4> side_a, side_b;
  for (const auto* t : {&pa, &pb})
    for (const auto& f : kFaces) {
      const Point &p = (*t)[std::size_t(f[0])], &q = (*t)[std::size_t(f[1])], &r = (*t)[std::size_t(f[2])];
      // A vertex of the face is on its plane; the exact fallback would be taken to say so.
      auto side = [&](const Point& x) { return x == p || x == q || x == r ? CGAL::ZERO : CGAL::orientation(p, q, r, x); };
      for (std::size_t i = 0; i < 4; ++i) side_a[i] = side(pa[i]), side_b[i] = side(pb[i]);
      if (separating(side_a, side_b)) return false;
    }
  for (const auto& e : kEdges)
    for (const auto& g : kEdges) {
      const Vec3 &p = a[std::size_t(e[0])], &q = a[std::size_t(e[1])];
      const Vec3 &r = b[std::size_t(g[0])], &s = b[std::size_t(g[1])];
      for (std::size_t i = 0; i < 4; ++i) {
        side_a[i] = side_of_edge_plane(p, q, r, s, a[i]);
        side_b[i] = side_of_edge_plane(p, q, r, s, b[i]);
      }
      if (separating(side_a, side_b)) return false;
    }
  return true;
}

CellGrid::CellGrid(const Vec3& low, const Vec3& high, std::size_t expected_cells)
    : low_(low), n_(std::clamp(int(std::cbrt(double(expected_cells))), 1, 128)) {
  bucket_size_ = (high - low).cwiseMax(Vec3::Constant(1e-12)) / double(n_);
  buckets_.resize(std::size_t(n_) * std::size_t(n_) * std::size_t(n_));
}

std::vector<std::size_t> CellGrid::buckets_of(const CGAL::Bbox_3& box) const {
  auto index = [&](double x, int axis) {
    return std::clamp(int(std::floor((x - low_(axis)) / bucket_size_(axis))), 0, n_ - 1);
  };
  std::vector<std::size_t> out;
  for (int i = index(box.xmin(), 0); i <= index(box.xmax(), 0); ++i)
    for (int j = index(box.ymin(), 1); j <= index(box.ymax(), 1); ++j)
      for (int k = index(box.zmin(), 2); k <= index(box.zmax(), 2); ++k)
        out.push_back((std::size_t(i) * std::size_t(n_) + std::size_t(j)) * std::size_t(n_) + std::size_t(k));
  return out;
}

namespace {
CGAL::Bbox_3 box_of(const Corners& c) {
  CGAL::Bbox_3 box;
  for (const Vec3& p : c) box += CGAL::Bbox_3(p.x(), p.y(), p.z(), p.x(), p.y(), p.z());
  return box;
}
}  // namespace

void CellGrid::add(const Corners& cell) {
  CGAL::Bbox_3 box = box_of(cell);
  for (std::size_t bucket : buckets_of(box)) buckets_[bucket].push_back(cells_.size());
  cells_.push_back(cell);
  boxes_.push_back(box);
}

bool CellGrid::overlaps(const Corners& cell) const {
  CGAL::Bbox_3 box = box_of(cell);
  // A neighbour spanning several of the cell's buckets is listed in each: test it once.
  std::vector<std::size_t> nearby;
  for (std::size_t bucket : buckets_of(box))
    for (std::size_t other : buckets_[bucket])
      if (CGAL::do_overlap(box, boxes_[other])) nearby.push_back(other);
  std::sort(nearby.begin(), nearby.end());
  nearby.erase(std::unique(nearby.begin(), nearby.end()), nearby.end());
  return std::any_of(nearby.begin(), nearby.end(), [&](std::size_t other) { return interiors_overlap(cell, cells_[other]); });
}

}  // namespace aniso
