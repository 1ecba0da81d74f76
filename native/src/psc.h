#pragma once
// The piecewise smooth complex (paper 2.1): the input triangle surface with its tags.
#include <map>
#include <vector>

#include "fcm/medit_mesh.h"
#include "geometry_types.h"

namespace fcm {

enum class PscVertexKind : int { patch = 0, crease = 1, corner = 2 };

// A crease polyline. Open chains run corner to corner (possibly the same corner, as a circle
// through its B-rep vertex); a closed chain without a corner repeats its first vertex at the end.
struct CreaseChain {
  int crease_id = 0;
  bool has_corner_ends = true;
  std::vector<int> vertices;     // PSC vertex indices along the polyline
  std::vector<double> arc_length;  // cumulative length at each vertex
  double length() const { return arc_length.back(); }
  Point point_at(double s, const std::vector<Point>& points) const;  // s in [0, length()]
};

class Psc {
 public:
  // Requires a combinatorially valid input (see build_validated_psc); throws InputError(geometry)
  // for tags that contradict the surface.
  explicit Psc(const MeditMesh& input);

  PscMesh mesh;
  OpenMesh::FPropHandleT<int> patch_id;
  OpenMesh::EPropHandleT<int> crease_id;        // 0 = not a crease
  OpenMesh::VPropHandleT<PscVertexKind> vertex_kind;

  std::vector<Point> points;           // by PSC vertex index
  std::vector<int> point_refs;         // B-rep vertex index of corners
  std::vector<Triangle> triangles;     // by input triangle index
  std::vector<int> triangle_patch;
  std::vector<int> corners;            // PSC vertex indices, ascending
  std::vector<CreaseChain> creases;

  // Patches a vertex touches, sorted: the patch membership used by the topology criterion.
  const std::vector<int>& patches_of_vertex(int v) const { return vertex_patches_[v]; }
  const std::vector<int>& patches_of_crease(int id) const { return crease_patches_.at(id); }

 private:
  void tag_creases(const MeditMesh& input);
  void classify_vertices(const MeditMesh& input);
  void chain_creases();

  std::vector<std::vector<int>> vertex_patches_;
  std::map<int, std::vector<int>> crease_patches_;
};

// A CGAL copy of the surface, for Polygon_mesh_processing and Side_of_triangle_mesh.
SurfaceMesh make_surface_mesh(const Psc& psc);

// Runs every PSC check of the README (exit code 2 on failure) and returns the tagged surface.
Psc build_validated_psc(const MeditMesh& input);

inline std::string face_name(int patch) { return "Face" + std::to_string(patch); }
inline std::string edge_name(int crease) { return "Edge" + std::to_string(crease); }

}  // namespace fcm
