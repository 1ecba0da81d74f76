#include "background_sizes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"

namespace fcm {

SizeSamples read_size_field(const std::string& mesh_path, const std::string& sol_path) {
  MeditMesh background = read_medit(mesh_path);
  SizeSamples samples;
  samples.sizes = read_sol_at_vertices(sol_path, SolutionType::scalar, background.vertex_count(), mesh_path);
  for (std::size_t v = 0; v < samples.sizes.size(); ++v)
    if (!(samples.sizes[v] > 0)) {  // finite already: the reader refuses inf and nan
      std::ostringstream message;
      message << sol_path << ": the size of vertex " << v + 1 << " is " << samples.sizes[v] << "; sizes must be > 0";
      throw InputError(InputErrorKind::file, message.str());
    }
  samples.points = std::move(background.points);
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
}

double BackgroundSizes::at(const Point& x) const {
  if (triangulation_.dimension() == 3) {
    Delaunay::Cell_handle cell = triangulation_.locate(x, hint_);
    hint_ = cell;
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
  return sizes_[triangulation_.nearest_vertex(x, hint_)->info()];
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
