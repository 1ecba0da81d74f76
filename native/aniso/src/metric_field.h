#pragma once
// The metric field M_x over the domain (paper section 2.2): a constant tensor, or a tensor per
// vertex of a background mesh (MEDIT .mesh + .sol, the Mmg/Gmsh exchange) interpolated
// log-Euclidean (log M linear in the barycentric coordinates of the background Delaunay cell),
// which keeps every interpolated tensor SPD.
#include <memory>
#include <string>
#include <vector>

#include "metric.h"

namespace aniso {

class MetricField {
 public:
  virtual ~MetricField() = default;
  virtual Metric at(const Vec3& x) const = 0;
};

std::unique_ptr<MetricField> constant_metric_field(const Mat3& m);

// Reads the background vertices from `mesh_path` and one symmetric tensor per vertex from
// `sol_path` (SolAtVertices, type 3, file order m11 m12 m22 m13 m23 m33). Throws
// fcm::InputError naming the file, line and tensor at fault (count mismatch, not SPD, not finite).
std::unique_ptr<MetricField> background_metric_field(const std::string& mesh_path,
                                                     const std::string& sol_path);

// Checks a user tensor: finite, positive definite; `what` names it in the message.
Mat3 checked_tensor(const double values[6], const std::string& what);

}  // namespace aniso
