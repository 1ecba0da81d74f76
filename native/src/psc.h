#pragma once
// The piecewise smooth complex (paper 2.1): the input triangle surface with its tags, possibly
// bounding several subdomains (solids) that share interface patches.
//
// With interface patches a crease can have 3 or 4 incident patches, so the whole surface is not
// 2-manifold and OpenMesh's TriMesh cannot hold it. The complex keeps its own edge adjacency
// (every surface edge with its incident triangles and crease tag); each subdomain's closed shell
// (its patches, oriented outward of it) is 2-manifold, which psc_validation.cpp checks per shell.
#include <array>
#include <map>
#include <string>
#include <unordered_map>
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

// The two subdomains a patch separates: its triangles point from `inner` into `outer`.
struct PatchSides {
  int inner = 1;
  int outer = 0;
  bool is_interface() const { return inner != 0 && outer != 0; }
};

using EdgeKey = std::uint64_t;
inline EdgeKey edge_key(int a, int b) {
  return (static_cast<EdgeKey>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

// The patches around one subdomain, each triangle oriented outward of it (a closed shell).
struct Shell {
  int subdomain = 0;
  std::vector<int> triangle_index;            // input triangle of each shell triangle
  std::vector<std::array<int, 3>> triangles;  // its vertices, oriented outward
};

// What the patch/subdomain tags of `input` say, checked (InputError(geometry) naming the patch):
// every patch has one entry, inner != outer, and every subdomain 1..n has triangles.
std::map<int, PatchSides> read_patch_sides(const MeditMesh& input);
// The shells of the subdomains 1..n (index s-1), from the triangles and the patch sides.
std::vector<Shell> make_shells(const MeditMesh& input, const std::map<int, PatchSides>& sides);

class Psc {
 public:
  // Requires combinatorially valid shells (see build_validated_psc); throws InputError(geometry)
  // for tags that contradict the surface.
  explicit Psc(const MeditMesh& input);

  std::vector<Point> points;           // by PSC vertex index
  std::vector<int> point_refs;         // B-rep vertex index of corners
  std::vector<Triangle> triangles;     // by input triangle index
  std::vector<std::array<int, 3>> triangle_vertices;
  std::vector<int> triangle_patch;
  std::vector<int> corners;            // PSC vertex indices, ascending
  std::vector<CreaseChain> creases;
  std::vector<PscVertexKind> vertex_kind;
  std::map<int, PatchSides> patch_sides;
  std::vector<Shell> shells;           // shells[s - 1] bounds subdomain s

  struct SurfaceEdge {
    int crease = 0;                // 0 = not a crease
    std::vector<int> triangles;    // 2 on a manifold edge, up to 4 where solids meet
  };
  const std::unordered_map<EdgeKey, SurfaceEdge>& edges() const { return edges_; }

  int subdomain_count() const { return static_cast<int>(shells.size()); }
  // Patches a vertex touches, sorted: the patch membership used by the topology criterion.
  const std::vector<int>& patches_of_vertex(int v) const { return vertex_patches_[v]; }
  const std::vector<int>& patches_of_crease(int id) const { return crease_patches_.at(id); }
  // Subdomains on either side of the patches around a vertex / crease (never 0), sorted.
  std::vector<int> subdomains_of_patches(const std::vector<int>& patches) const;

 private:
  void tag_creases(const MeditMesh& input);
  void classify_vertices(const MeditMesh& input);
  void chain_creases();

  std::unordered_map<EdgeKey, SurfaceEdge> edges_;
  std::vector<std::vector<std::pair<int, int>>> crease_neighbours_;  // vertex -> (vertex, crease id)
  std::vector<std::vector<int>> vertex_patches_;
  std::map<int, std::vector<int>> crease_patches_;
};

// A CGAL copy of one subdomain's shell, for Polygon_mesh_processing and Side_of_triangle_mesh.
SurfaceMesh make_surface_mesh(const Psc& psc, const Shell& shell);

// Runs every PSC check of the README (exit code 2 on failure) and returns the tagged surface.
Psc build_validated_psc(const MeditMesh& input);

inline std::string face_name(int patch) { return "Face" + std::to_string(patch); }
inline std::string edge_name(int crease) { return "Edge" + std::to_string(crease); }
inline std::string solid_name(int subdomain) { return "Solid" + std::to_string(subdomain); }

}  // namespace fcm
