#include "metric_field.h"

#include "delaunay_types.h"

#include <cmath>
#include <sstream>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"

namespace aniso {

namespace {

using Background = IdDelaunay;

[[noreturn]] void file_error(const std::string& message) {
  throw fcm::InputError(fcm::InputErrorKind::file, message);
}

class ConstantField : public MetricField {
 public:
  explicit ConstantField(const Mat3& m) : metric_(m) {}
  Metric at(const Vec3&) const override { return metric_; }

 private:
  Metric metric_;
};

class BackgroundField : public MetricField {
 public:
  BackgroundField(const std::vector<Vec3>& points, std::vector<Mat3> logs) : logs_(std::move(logs)) {
    std::vector<std::pair<Kernel::Point_3, int>> sites;
    for (std::size_t i = 0; i < points.size(); ++i)
      sites.emplace_back(Kernel::Point_3(points[i].x(), points[i].y(), points[i].z()), int(i));
    triangulation_.insert(sites.begin(), sites.end());
  }

  Metric at(const Vec3& x) const override {
    Kernel::Point_3 p(x.x(), x.y(), x.z());
    if (triangulation_.dimension() < 3) return Metric(symmetric_exp(logs_[nearest(p)]));
    auto cell = triangulation_.locate(p, hint_);
    hint_ = cell;
    if (triangulation_.is_infinite(cell)) return Metric(symmetric_exp(logs_[nearest(p)]));
    // Barycentric coordinates from signed volumes.
    Vec3 corner[4];
    for (int i = 0; i < 4; ++i) {
      const auto& q = cell->vertex(i)->point();
      corner[i] = Vec3(q.x(), q.y(), q.z());
    }
    auto volume = [](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
      return (b - a).cross(c - a).dot(d - a);
    };
    double total = volume(corner[0], corner[1], corner[2], corner[3]);
    Mat3 log_m = Mat3::Zero();
    for (int i = 0; i < 4; ++i) {
      Vec3 replaced[4] = {corner[0], corner[1], corner[2], corner[3]};
      replaced[i] = x;
      double weight = volume(replaced[0], replaced[1], replaced[2], replaced[3]) / total;
      log_m += weight * logs_[cell->vertex(i)->info()];
    }
    return Metric(symmetric_exp(log_m));
  }

 private:
  int nearest(const Kernel::Point_3& p) const { return triangulation_.nearest_vertex(p)->info(); }

  Background triangulation_;
  std::vector<Mat3> logs_;
  mutable Background::Cell_handle hint_;
};

}  // namespace

Mat3 checked_tensor(const double v[6], const std::string& what) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(v[i])) file_error(what + " has a non-finite entry");
  Mat3 m;
  m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  Eigen::SelfAdjointEigenSolver<Mat3> solver(m, Eigen::EigenvaluesOnly);
  if (solver.eigenvalues().minCoeff() <= 0.0) {
    std::ostringstream text;
    text << what << " is not positive definite (smallest eigenvalue " << solver.eigenvalues().minCoeff() << ")";
    file_error(text.str());
  }
  return m;
}

std::unique_ptr<MetricField> constant_metric_field(const Mat3& m) {
  return std::make_unique<ConstantField>(m);
}

std::unique_ptr<MetricField> background_metric_field(const std::string& mesh_path,
                                                     const std::string& sol_path) {
  const std::vector<double> coordinates = fcm::read_medit_vertices(mesh_path);
  const std::size_t count = coordinates.size() / 3;
  const std::vector<double> file_order =
      fcm::read_sol_at_vertices(sol_path, fcm::SolutionType::symmetric_tensor, count, mesh_path);
  std::vector<Vec3> points;
  std::vector<Mat3> logs;
  for (std::size_t i = 0; i < count; ++i) {
    const double* t = &file_order[6 * i];  // m11 m12 m22 m13 m23 m33
    const double rows[6] = {t[0], t[1], t[3], t[2], t[4], t[5]};
    logs.push_back(symmetric_log(checked_tensor(rows, sol_path + ": tensor " + std::to_string(i + 1))));
    points.emplace_back(coordinates[3 * i], coordinates[3 * i + 1], coordinates[3 * i + 2]);
  }
  return std::make_unique<BackgroundField>(points, std::move(logs));
}

namespace {
class QuantizedField : public MetricField {
 public:
  QuantizedField(const MetricField& field, double step, const Vec3& anchor)
      : field_(field), step_(step), anchor_log_(symmetric_log(field.at(anchor).matrix())) {}
  Metric at(const Vec3& x) const override {
    Metric m = field_.at(x);
    if (step_ <= 0) return m;
    Mat3 offset = symmetric_log(m.matrix()) - anchor_log_;
    Mat3 rounded = anchor_log_ + (offset / step_).array().round().matrix() * step_;
    return Metric(symmetric_exp(0.5 * (rounded + rounded.transpose())));
  }

 private:
  const MetricField& field_;
  double step_;
  Mat3 anchor_log_;
};
}  // namespace

std::unique_ptr<MetricField> quantized_metric_field(const MetricField& field, double step, const Vec3& anchor) {
  return std::make_unique<QuantizedField>(field, step, anchor);
}

}  // namespace aniso
