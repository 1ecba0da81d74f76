#include "cell_overlap.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

namespace aniso {

namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Exact::Point_3;

constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

std::array<Point, 4> exact(const Corners& c) {
  std::array<Point, 4> p;
  for (int i = 0; i < 4; ++i) p[std::size_t(i)] = Point(c[std::size_t(i)].x(), c[std::size_t(i)].y(), c[std::size_t(i)].z());
  return p;
}

// Whether the plane (p, q, r) has all of a on one closed side and all of b on the other.
bool separates(const Point& p, const Point& q, const Point& r, const std::array<Point, 4>& a,
               const std::array<Point, 4>& b) {
  bool a_negative = true, a_positive = true, b_negative = true, b_positive = true;
  for (const Point& x : a) {
    auto side = CGAL::orientation(p, q, r, x);
    a_negative = a_negative && side != CGAL::POSITIVE;
    a_positive = a_positive && side != CGAL::NEGATIVE;
  }
  if (!a_negative && !a_positive) return false;
  for (const Point& x : b) {
    auto side = CGAL::orientation(p, q, r, x);
    b_negative = b_negative && side != CGAL::POSITIVE;
    b_positive = b_positive && side != CGAL::NEGATIVE;
  }
  return (a_negative && b_positive) || (a_positive && b_negative);
}

}  // namespace

bool interiors_overlap(const Corners& corners_a, const Corners& corners_b) {
  auto a = exact(corners_a), b = exact(corners_b);
  // A flat cell has no interior.
  if (CGAL::orientation(a[0], a[1], a[2], a[3]) == CGAL::COPLANAR ||
      CGAL::orientation(b[0], b[1], b[2], b[3]) == CGAL::COPLANAR)
    return false;
  for (const auto* t : {&a, &b})
    for (const auto& f : kFaces)
      if (separates((*t)[std::size_t(f[0])], (*t)[std::size_t(f[1])], (*t)[std::size_t(f[2])], a, b)) return false;
  for (const auto& e : kEdges)
    for (const auto& g : kEdges) {
      const Point &p = a[std::size_t(e[0])], &q = a[std::size_t(e[1])];
      Point r = p + (b[std::size_t(g[1])] - b[std::size_t(g[0])]);  // the plane through pq parallel to g
      if (CGAL::collinear(p, q, r)) continue;
      if (separates(p, q, r, a, b)) return false;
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
  for (std::size_t bucket : buckets_of(box))
    for (std::size_t other : buckets_[bucket])
      if (CGAL::do_overlap(box, boxes_[other]) && interiors_overlap(cell, cells_[other])) return true;
  return false;
}

}  // namespace aniso
