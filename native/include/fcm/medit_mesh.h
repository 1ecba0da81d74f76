#pragma once
// MEDIT .mesh exchange data as flat arrays, 0-based in memory (1-based in the file).
#include <string>
#include <vector>

namespace fcm {

struct MeditMesh {
  std::vector<double> points;      // x y z per vertex
  std::vector<int> point_refs;     // one per vertex (B-rep vertex index for corners, 0 otherwise)
  std::vector<int> triangles;      // 3 vertex indices per triangle
  std::vector<int> triangle_refs;  // patch id (B-rep face index)
  std::vector<int> edges;          // 2 vertex indices per edge
  std::vector<int> edge_refs;      // crease id (B-rep edge index)
  std::vector<int> tetrahedra;     // 4 vertex indices per tetrahedron
  std::vector<int> tetrahedron_refs;
  std::vector<int> corners;        // vertex indices
  // Multi-solid input (keyword PatchSubdomains): per patch "patch inner outer", the triangles of
  // the patch pointing from subdomain `inner` into `outer` (solid indices, 1-based; 0 = outside).
  // Empty: every patch bounds subdomain 1 from outside (one solid, outward normals).
  std::vector<int> patch_subdomains;  // 3 per entry

  std::size_t vertex_count() const { return point_refs.size(); }
  std::size_t triangle_count() const { return triangle_refs.size(); }
  std::size_t edge_count() const { return edge_refs.size(); }
  std::size_t tetrahedron_count() const { return tetrahedron_refs.size(); }
  std::size_t patch_subdomain_count() const { return patch_subdomains.size() / 3; }
};

// Throws InputError(file) naming the line and section at fault: truncated data, bad counts,
// non-finite coordinates, indices out of range, unknown sections.
MeditMesh read_medit(const std::string& path);
// The same parser on the file's contents already in memory; `source_name` prefixes the messages.
MeditMesh parse_medit(const std::string& text, const std::string& source_name);
// Throws InputError(file) when the file cannot be written.
void write_medit(const std::string& path, const MeditMesh& mesh);

// The Vertices section of a MEDIT mesh (x y z per vertex), every other section skipped unread:
// a background mesh from Mmg or Gmsh may carry sections read_medit refuses (Ridges, Normals,
// Hexahedra). Throws InputError(file): cannot open, no Vertices section, truncated, not finite.
std::vector<double> read_medit_vertices(const std::string& path);

// MEDIT solution field types (the .sol "SolAtVertices" type codes, Mmg/Gmsh's convention).
enum class SolutionType { scalar = 1, vector = 2, symmetric_tensor = 3 };
// Numbers per vertex of a solution type: 1, 3, 6 (tensors in file order m11 m12 m22 m13 m23 m33).
int solution_components(SolutionType type);

// Reads the SolAtVertices section of the MEDIT .sol file `path`: one field of `type` per vertex of
// the background mesh `mesh_path`, which has `vertex_count` vertices. Returns the numbers in file
// order, solution_components(type) per vertex. Throws InputError(file) naming the file: no
// background vertices, cannot open, no SolAtVertices section, another field description, a count
// other than vertex_count (both numbers), truncated data, a non-finite number (naming the vertex).
std::vector<double> read_sol_at_vertices(const std::string& path, SolutionType type, std::size_t vertex_count,
                                         const std::string& mesh_path);

}  // namespace fcm
