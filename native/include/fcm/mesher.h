#pragma once
// Public entry points of the tetrahedral mesher: standard types only.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"

namespace fcm {

// Paper section 3's comparison: refinement alone, refinement then optimisation, or refinement
// interleaved with optimisation (Algorithm 1, the default).
enum class MeshMode { refine, refine_then_optimize, interleaved };

// How the interleaved mode forms its refinement batches: half the vertex count of Steiner points
// in priority order (the default: fewest NODT passes), or Algorithm 2's independent sets of
// conflict regions with multiple-choice selection (paper 2.4.3: fewer vertices, many more passes).
enum class BatchRule { half_vertex_count, independent_sets };

// A mesh region: a maximum size on one B-rep entity (FreeCAD's 1-based Solid/Face/Edge/Vertex
// index; a solid is a subdomain, a face a patch, an edge a crease, a vertex a corner's ref).
struct LocalSize {
  enum class Kind { solid, face, edge, vertex };
  Kind kind = Kind::solid;
  int index = 0;
  double size = 0;
};

// A spatially varying size: a size (maximum edge length) at each vertex of a background point
// set, interpolated linearly in the cells of the points' Delaunay triangulation, the nearest
// point's size outside their convex hull. Empty: no field.
struct SizeSamples {
  std::vector<double> points;  // x y z per sample
  std::vector<double> sizes;   // one per sample, finite and > 0
  bool empty() const { return sizes.empty(); }
};

// The vertices of the MEDIT mesh `mesh_path` (its elements are ignored) and the scalar
// SolAtVertices of `sol_path` (Mmg/Gmsh's isotropic size file). Throws InputError(file) naming the
// file at fault, and the 1-based vertex of a size that is not finite and > 0.
SizeSamples read_size_field(const std::string& mesh_path, const std::string& sol_path);

struct MeshParameters {
  double max_size = 0;           // required, > 0
  double min_size = 0;           // 0 = max_size / 50
  // > 0: the guard is the smaller of min_size and this times the size field at the element
  // (MinSizeGuard); 0: min_size everywhere.
  double min_size_field_fraction = 0;
  double facet_distance = 0;     // 0 = max_size / 10
  double facet_radius_edge = 2.0;
  double radius_edge_ratio = 2.0;
  unsigned seed = 0;
  long max_vertices = 5000000;
  MeshMode mode = MeshMode::interleaved;
  BatchRule batches = BatchRule::half_vertex_count;
  int nodt_iterations = 20;        // NODT passes: per batch 2 (interleaved), all at the end (refine-then-optimize)
  double sliver_bound = 15;        // perturbation target: no mesh cell with a dihedral angle under this (degrees)
  int perturbation_tries = 100;    // per vertex and round (paper 2.6)
  double lock_min_dihedral = 45;   // excellent cells (locking, paper 2.7): all dihedral angles in [min, max]
  double lock_max_dihedral = 95;
  std::vector<LocalSize> local_sizes;  // mesh regions, each below max_size
  SizeSamples size_field;              // --size-field: the local size is also at most the field's
};

// Reads a local sizes file: one "Solid|Face|Edge|Vertex INDEX SIZE" per line, '#' comments;
// throws InputError(parameter) naming the line.
std::vector<LocalSize> read_local_sizes(const std::string& path);

const char* mode_name(MeshMode mode);

// Fills the defaults (0 = derived from max_size) and throws InputError(parameter) on bad values.
MeshParameters resolve_parameters(const MeshParameters& requested);

enum class MeshStatus { success, limit_reached };

// Ordered name/value pairs, printed as the STATS json object.
class Statistics {
 public:
  void set(const std::string& name, double value);
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

// phase, done, total, free text
using ProgressCallback = std::function<void(const std::string&, long, long, const std::string&)>;

struct MeshResult {
  MeditMesh volume;
  MeshStatus status = MeshStatus::success;
  Statistics statistics;
};

// PSC checks only; throws InputError(geometry) naming the faces (Face3) or edges (Edge5) at fault.
void validate_psc(const MeditMesh& surface);

// Validates, then meshes the enclosed volume.
MeshResult generate_tetrahedral_mesh(const MeditMesh& surface, const MeshParameters& parameters,
                                     const ProgressCallback& progress);

// Dihedral angle and radius-ratio statistics of the tetrahedra of `mesh` (degrees).
void add_quality_statistics(const MeditMesh& mesh, Statistics& statistics);

}  // namespace fcm
