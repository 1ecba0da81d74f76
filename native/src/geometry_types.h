#pragma once
// The one place where CGAL and OpenMesh types are named. Everything under include/ stays free of them.
#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace fcm {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Segment = Kernel::Segment_3;
using Ray = Kernel::Ray_3;
using Triangle = Kernel::Triangle_3;
using WeightedPoint = Kernel::Weighted_point_3;

// ---- piecewise smooth complex (input surface) ----
using PscMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

// ---- AABB trees over the PSC ----
using TriangleIterator = std::vector<Triangle>::const_iterator;
using TrianglePrimitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, TrianglePrimitive>>;
using SegmentIterator = std::vector<Segment>::const_iterator;
using SegmentPrimitive = CGAL::AABB_segment_primitive<Kernel, SegmentIterator>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SegmentPrimitive>>;

// ---- regular triangulation (the mesh being refined) ----

// Dimension of the PSC feature a vertex lies on; the far bounding-box vertices are never output.
enum class VertexDimension : std::int8_t { far = -1, corner = 0, crease = 1, patch = 2, interior = 3 };

struct VertexInfo {
  VertexDimension dimension = VertexDimension::interior;
  // corner: PSC vertex index; crease: crease id; patch: patch id; otherwise 0.
  int feature = 0;
  // Index of the protecting ball (corners and crease samples), -1 otherwise.
  int ball = -1;
  // Locking (paper 2.7): not optimised while all its incident cells are excellent. Every vertex
  // of a cell created by an insertion, removal or move is unlocked again.
  bool locked = false;
  // Insertion order: the only order used for output, so results never depend on pointers.
  std::uint64_t id = 0;
};

// What the restricted Delaunay triangulation knows about one facet, seen from one of its cells.
struct FacetInfo {
  bool computed = false;
  int surface_hits = 0;    // intersections of the dual (power) edge with the PSC surface
  int patch = 0;           // patch of the surface Delaunay ball center
  Point surface_center;    // farthest intersection = center of the surface Delaunay ball
  double squared_ball_radius = 0;  // power distance from the center to the facet vertices
  bool restricted() const { return surface_hits > 0; }
};

struct CellInfo {
  std::uint64_t id = 0;    // 0 = fresh cell whose cache is not filled yet
  bool inside = false;     // orthocenter inside the domain (subdomain > 0): a restricted cell
  int subdomain = 0;       // solid (1-based) holding the orthocenter, 0 outside
  bool has_far_vertex = false;
  Point orthocenter;       // weighted circumcenter, the dual power vertex
  std::array<FacetInfo, 4> facets;
  // (smallest, largest) dihedral angle in degrees once dihedral_range(CellHandle) has computed it
  // (NaN before): the optimisers ask for it several times per cell and pass (tet_quality.h).
  std::pair<double, double> dihedrals{std::numeric_limits<double>::quiet_NaN(), 0.0};
};

using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<
    VertexInfo, Kernel, CGAL::Regular_triangulation_vertex_base_3<Kernel>>;
// We never insert a point hidden by a protecting ball, so there are no hidden points to keep.
using CellBase = CGAL::Triangulation_cell_base_with_info_3<
    CellInfo, Kernel,
    CGAL::Regular_triangulation_cell_base_3<Kernel, CGAL::Triangulation_cell_base_3<Kernel>,
                                            CGAL::Discard_hidden_points>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase, CGAL::Sequential_tag>;
using RegularTriangulation = CGAL::Regular_triangulation_3<Kernel, Tds>;
using VertexHandle = RegularTriangulation::Vertex_handle;
using CellHandle = RegularTriangulation::Cell_handle;
using Facet = RegularTriangulation::Facet;

inline Point position(VertexHandle v) { return v->point().point(); }
inline double weight(VertexHandle v) { return v->point().weight(); }
// The vertices of facet i of cell c (the one opposite its vertex i).
inline std::array<VertexHandle, 3> facet_vertices(CellHandle c, int i) {
  return {c->vertex((i + 1) % 4), c->vertex((i + 2) % 4), c->vertex((i + 3) % 4)};
}

}  // namespace fcm
