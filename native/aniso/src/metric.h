#pragma once
// One anisotropic metric M (3x3 symmetric positive definite) and what the paper measures with it
// (section 2.1-2.2): its stretching transform F (F^T F = M, here the symmetric square root),
// M-lengths, and the relative distortion gamma(M, N) of Labelle and Shewchuk.
#include <Eigen/Dense>

namespace aniso {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

class Metric {
 public:
  Metric();  // identity
  explicit Metric(const Mat3& m);  // m must be SPD (checked by the callers that read user data)

  const Mat3& matrix() const { return m_; }
  const Mat3& stretch() const { return f_; }          // F, symmetric, F^T F = M
  const Mat3& inverse_stretch() const { return f_inv_; }
  Vec3 stretched(const Vec3& p) const { return f_ * p; }
  double length(const Vec3& v) const { return (f_ * v).norm(); }  // d_M for a vector
  double determinant() const { return m_.determinant(); }
  // Half-extents of the Euclidean box around the M-ball of radius r (sqrt of diag(M^-1) * r).
  Vec3 ball_box_half_extent(double r) const;

 private:
  Mat3 m_, f_, f_inv_, m_inv_;
};

// gamma(M, N) = max(||F_M^-1 F_N||, ||F_N^-1 F_M||), spectral norms (paper section 2.2).
double distortion(const Metric& a, const Metric& b);

// Symmetric matrix functions through the eigen decomposition (log-Euclidean interpolation).
Mat3 symmetric_log(const Mat3& m);
Mat3 symmetric_exp(const Mat3& m);

}  // namespace aniso
