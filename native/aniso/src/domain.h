#pragma once
// The domain Omega: the volume bounded by the PSC (the tagged surface fcm-tet reads, validated by
// fcm::validate_psc). Inside test, nearest points on patches and creases, and the corners.
#include <memory>
#include <vector>

#include "fcm/medit_mesh.h"
#include "metric.h"

namespace aniso {

struct SurfacePoint {
  Vec3 point;
  int feature = 0;  // patch id (B-rep face) or crease id (B-rep edge)
  double distance = 0;  // Euclidean distance from the query point
};

struct Corner {
  Vec3 point;
  int ref = 0;  // B-rep vertex index
};

class Domain {
 public:
  explicit Domain(const fcm::MeditMesh& psc);
  ~Domain();

  bool inside(const Vec3& p) const;
  SurfacePoint nearest_on_patches(const Vec3& p) const;
  bool has_creases() const;
  SurfacePoint nearest_on_creases(const Vec3& p) const;
  const std::vector<Corner>& corners() const { return corners_; }
  // Crease polylines as PSC segments (a, b) with their crease id, for the initial sampling.
  struct Segment { Vec3 a, b; int crease; };
  const std::vector<Segment>& crease_segments() const { return segments_; }
  // PSC vertices lying on a crease (not corners), with their crease id.
  const std::vector<SurfacePoint>& crease_vertices() const { return crease_vertices_; }
  Vec3 box_min() const { return box_min_; }
  Vec3 box_max() const { return box_max_; }

 private:
  struct Trees;
  std::unique_ptr<Trees> trees_;
  std::vector<Corner> corners_;
  std::vector<Segment> segments_;
  std::vector<SurfacePoint> crease_vertices_;
  Vec3 box_min_, box_max_;
};

}  // namespace aniso
