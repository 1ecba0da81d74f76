#pragma once
// The domain Omega: the volume bounded by the PSC (the tagged surface fcm-tet reads, validated by
// fcm::validate_psc). Inside test, nearest points on patches and creases, the corners, the
// crossings of a segment or ray with the surface (the dual edges of restricted facets), and
// which patches meet at a crease or corner.
#include <map>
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

// Where a site lies: on a corner (B-rep vertex), a crease (B-rep edge), a patch (B-rep face) or
// inside the volume.
enum class SiteKind { corner = 0, crease = 1, patch = 2, interior = 3 };

struct Corner {
  Vec3 point;
  int ref = 0;  // B-rep vertex index
};

class Domain {
 public:
  explicit Domain(const fcm::MeditMesh& psc);
  ~Domain();

  bool inside(const Vec3& p) const;
  // Every point where the segment [a, b] / the ray from `origin` along `direction` meets the
  // surface, with the patch there (`feature`); a piece lying in a triangle gives both its ends.
  void crossings(const Vec3& a, const Vec3& b, std::vector<SurfacePoint>& hits) const;
  void ray_crossings(const Vec3& origin, const Vec3& direction, std::vector<SurfacePoint>& hits) const;
  // Whether a site of this kind on this feature lies on `patch`: a crease or corner lies on
  // every patch meeting there.
  bool feature_on_patch(SiteKind kind, int feature, int patch) const;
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
  void add_patch_incidence(const fcm::MeditMesh& psc);
  std::unique_ptr<Trees> trees_;
  std::vector<Corner> corners_;
  std::vector<Segment> segments_;
  std::vector<SurfacePoint> crease_vertices_;
  std::map<int, std::vector<int>> patches_of_crease_, patches_of_corner_;  // sorted patch ids
  Vec3 box_min_, box_max_;
};

}  // namespace aniso
