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

// The field with log M - log M(anchor) rounded entrywise to multiples of `step` (0: the field
// itself). Sites whose metrics differ by less than that get the same one, so their stars are one
// Delaunay triangulation and agree exactly; a graded field's slight variation between neighbours
// made stars disagree on every near-cospherical configuration (sites on a plate's two faces).
// The lattice is anchored at the field's own tensor at `anchor`, so a constant field is left
// exactly as it is (rounding log M itself sized a 2, 2, 0.5 field at 2.01, 2.01, 0.497 and its
// edges in range fell from 97.9 % to 93.1 %). The distortion to the true metric is at most
// exp(3 step / 4) (spectral norm of the rounding).
std::unique_ptr<MetricField> quantized_metric_field(const MetricField& field, double step, const Vec3& anchor);

// Checks a user tensor: finite, positive definite; `what` names it in the message.
Mat3 checked_tensor(const double values[6], const std::string& what);

}  // namespace aniso
