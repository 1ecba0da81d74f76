#include "background_sizes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"

namespace fcm {

SizeSamples read_size_field(const std::string& mesh_path, const std::string& sol_path) {
  SizeSamples samples;
  samples.points = read_medit_vertices(mesh_path);
  samples.sizes = read_sol_at_vertices(sol_path, SolutionType::scalar, samples.points.size() / 3, mesh_path);
  for (std::size_t v = 0; v < samples.sizes.size(); ++v)
    if (!(samples.sizes[v] > 0)) {  // finite already: the reader refuses inf and nan
      std::ostringstream message;
      message << sol_path << ": the size of vertex " << v + 1 << " is " << samples.sizes[v] << "; sizes must be > 0";
      throw InputError(InputErrorKind::file, message.str());
    }
  return samples;
}

BackgroundSizes::BackgroundSizes(const SizeSamples& samples) : sizes_(samples.sizes) {
  std::vector<std::pair<Point, int>> sites;
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    sites.emplace_back(Point(samples.points[3 * i], samples.points[3 * i + 1], samples.points[3 * i + 2]),
                       static_cast<int>(i));
    smallest_ = std::min(smallest_, sizes_[i]);
  }
  triangulation_.insert(sites.begin(), sites.end());
  if (triangulation_.dimension() < 3) return;  // no cells: every query takes the nearest sample
  for (const auto& site : sites) box_ += site.first.bbox();
  buckets_per_axis_ = std::max(1, static_cast<int>(3 * std::cbrt(static_cast<double>(sites.size()))));
  const int n = buckets_per_axis_;
  bucket_cells_.reserve(static_cast<std::size_t>(n) * n * n);
  Delaunay::Cell_handle previous;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        auto center = [&](int axis, int index) {
          return box_.min(axis) + (box_.max(axis) - box_.min(axis)) * (index + 0.5) / n;
        };
        previous = triangulation_.locate(Point(center(0, i), center(1, j), center(2, k)), previous);
        bucket_cells_.push_back(previous);
      }
  bound_buckets();
}

int BackgroundSizes::axis_index(int axis, double coordinate) const {
  double extent = box_.max(axis) - box_.min(axis);
  double t = extent > 0 ? (coordinate - box_.min(axis)) / extent : 0;
  return std::clamp(static_cast<int>(std::floor(t * buckets_per_axis_)), 0, buckets_per_axis_ - 1);
}

std::size_t BackgroundSizes::bucket(const Point& x) const {
  const std::size_t n = buckets_per_axis_;
  return (axis_index(0, x.x()) * n + axis_index(1, x.y())) * n + axis_index(2, x.z());
}

// Inside the hull the field is a convex combination of the sizes at the corners of the cell
// holding x, so the smallest corner size of every cell whose box meets the bucket bounds it there.
// A bucket with a corner outside the hull (convex: then only) keeps 0.
void BackgroundSizes::bound_buckets() {
  const int n = buckets_per_axis_;
  bucket_lower_bounds_.assign(bucket_cells_.size(), HUGE_VAL);
  for (auto cell = triangulation_.finite_cells_begin(); cell != triangulation_.finite_cells_end(); ++cell) {
    CGAL::Bbox_3 cell_box;
    double smallest = HUGE_VAL;
    for (int i = 0; i < 4; ++i) {
      cell_box += cell->vertex(i)->point().bbox();
      smallest = std::min(smallest, sizes_[cell->vertex(i)->info()]);
    }
    int low[3], high[3];
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = axis_index(axis, cell_box.min(axis));
      high[axis] = axis_index(axis, cell_box.max(axis));
    }
    for (int i = low[0]; i <= high[0]; ++i)
      for (int j = low[1]; j <= high[1]; ++j)
        for (int k = low[2]; k <= high[2]; ++k) {
          double& bound = bucket_lower_bounds_[(static_cast<std::size_t>(i) * n + j) * n + k];
          bound = std::min(bound, smallest);
        }
  }
  // Which bucket corners (an (n + 1)^3 lattice, each located once) lie inside the hull.
  const int m = n + 1;
  std::vector<char> corner_inside(static_cast<std::size_t>(m) * m * m);
  Delaunay::Cell_handle previous;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        auto lattice = [&](int axis, int index) {
          return box_.min(axis) + (box_.max(axis) - box_.min(axis)) * index / n;
        };
        previous = triangulation_.locate(Point(lattice(0, i), lattice(1, j), lattice(2, k)), previous);
        corner_inside[(static_cast<std::size_t>(i) * m + j) * m + k] = !triangulation_.is_infinite(previous);
      }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int corner = 0; corner < 8; ++corner) {
          std::size_t at = (static_cast<std::size_t>(i + (corner & 1)) * m + j + ((corner >> 1) & 1)) * m + k +
                           ((corner >> 2) & 1);
          if (!corner_inside[at]) bucket_lower_bounds_[(static_cast<std::size_t>(i) * n + j) * n + k] = 0;
        }
}

double BackgroundSizes::lower_bound(const Point& x) const {
  if (bucket_lower_bounds_.empty()) return 0;
  for (int axis = 0; axis < 3; ++axis)
    if (x[axis] < box_.min(axis) || x[axis] > box_.max(axis)) return 0;  // clamped buckets do not hold x
  return bucket_lower_bounds_[bucket(x)];
}

double BackgroundSizes::at(const Point& x) const {
  Delaunay::Cell_handle cell;  // outside the hull: the infinite cell there starts the nearest search
  if (triangulation_.dimension() == 3) {
    cell = triangulation_.locate(x, start_cell(x));
    if (!triangulation_.is_infinite(cell)) {
      // Barycentric coordinates: the signed volumes with x in place of each corner.
      Point corner[4];
      for (int i = 0; i < 4; ++i) corner[i] = cell->vertex(i)->point();
      const double total = CGAL::volume(corner[0], corner[1], corner[2], corner[3]);
      double size = 0, low = HUGE_VAL, high = 0;
      for (int i = 0; i < 4; ++i) {
        Point replaced[4] = {corner[0], corner[1], corner[2], corner[3]};
        replaced[i] = x;
        const double corner_size = sizes_[cell->vertex(i)->info()];
        size += CGAL::volume(replaced[0], replaced[1], replaced[2], replaced[3]) / total * corner_size;
        low = std::min(low, corner_size);
        high = std::max(high, corner_size);
      }
      // Rounding can leave a weight slightly negative near a face; stay within the corners' sizes.
      return std::clamp(size, low, high);
    }
  }
  return sizes_[triangulation_.nearest_vertex(x, cell)->info()];
}

double BackgroundSizes::mean_inverse_cube(const CGAL::Bbox_3& box, double cap) const {
  double sum = 0;
  long inside = 0;
  for (auto v = triangulation_.finite_vertices_begin(); v != triangulation_.finite_vertices_end(); ++v) {
    if (!CGAL::do_overlap(box, v->point().bbox())) continue;
    sum += std::pow(std::min(sizes_[v->info()], cap), -3);
    ++inside;
  }
  if (inside > 0) return sum / inside;
  Point center(0.5 * (box.xmin() + box.xmax()), 0.5 * (box.ymin() + box.ymax()), 0.5 * (box.zmin() + box.zmax()));
  return std::pow(std::min(at(center), cap), -3);
}

}  // namespace fcm
