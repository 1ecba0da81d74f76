#include "metric.h"

#include <algorithm>
#include <cmath>

namespace aniso {

namespace {

template <class Function>
Mat3 spectral_map(const Mat3& m, Function f) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(m);
  Vec3 values = solver.eigenvalues().unaryExpr(f);
  return solver.eigenvectors() * values.asDiagonal() * solver.eigenvectors().transpose();
}

double spectral_norm(const Mat3& a) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(a.transpose() * a, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

}  // namespace

Metric::Metric() : Metric(Mat3::Identity()) {}

Metric::Metric(const Mat3& m) : m_(0.5 * (m + m.transpose())) {
  f_ = spectral_map(m_, [](double x) { return std::sqrt(x); });
  f_inv_ = spectral_map(m_, [](double x) { return 1.0 / std::sqrt(x); });
  m_inv_ = spectral_map(m_, [](double x) { return 1.0 / x; });
}

Vec3 Metric::ball_box_half_extent(double r) const {
  return Vec3(std::sqrt(m_inv_(0, 0)), std::sqrt(m_inv_(1, 1)), std::sqrt(m_inv_(2, 2))) * r;
}

double distortion(const Metric& a, const Metric& b) {
  return std::max(spectral_norm(a.inverse_stretch() * b.stretch()),
                  spectral_norm(b.inverse_stretch() * a.stretch()));
}

Mat3 symmetric_log(const Mat3& m) {
  return spectral_map(m, [](double x) { return std::log(x); });
}

Mat3 symmetric_exp(const Mat3& m) {
  return spectral_map(m, [](double x) { return std::exp(x); });
}

}  // namespace aniso
