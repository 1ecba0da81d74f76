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
  buckets_per_axis_ = std::max(1, static_cast<int>(std::cbrt(static_cast<double>(sites.size()))));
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
}

BackgroundSizes::Delaunay::Cell_handle BackgroundSizes::start_cell(const Point& x) const {
  const int n = buckets_per_axis_;
  int index[3];
  for (int axis = 0; axis < 3; ++axis) {
    double extent = box_.max(axis) - box_.min(axis);
    double t = extent > 0 ? (x[axis] - box_.min(axis)) / extent : 0;
    index[axis] = std::clamp(static_cast<int>(std::floor(t * n)), 0, n - 1);
  }
  return bucket_cells_[(static_cast<std::size_t>(index[0]) * n + index[1]) * n + index[2]];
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
