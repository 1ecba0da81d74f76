#include "volume_extraction.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>

#include "boundary_conformity.h"
#include "flips.h"

namespace fcm {
namespace {

double orientation_sign(const Point& a, const Point& b, const Point& c, const Point& d) {
  return CGAL::scalar_product(CGAL::cross_product(b - a, c - a), d - a);
}

// Sorts fixed-size records (indices followed by a ref) so the output never depends on memory order.
template <std::size_t N>
void sort_records(std::vector<int>& indices, std::vector<int>& refs) {
  std::vector<std::array<int, N + 1>> records(refs.size());
  for (std::size_t r = 0; r < refs.size(); ++r) {
    std::copy_n(&indices[N * r], N, records[r].begin());
    records[r][N] = refs[r];
  }
  std::sort(records.begin(), records.end());
  for (std::size_t r = 0; r < records.size(); ++r) {
    std::copy_n(records[r].begin(), N, &indices[N * r]);
    refs[r] = records[r][N];
  }
}

}  // namespace

MeditMesh extract_volume_mesh(const RestrictedDelaunay& rd, const CreaseProtection& protection, double sliver_bound,
                              Statistics& statistics) {
  const RegularTriangulation& tr = rd.triangulation();
  const Psc& psc = rd.domain().psc();

  const OutputCells output(rd, sliver_bound);
  // Vertices used by an output cell, numbered in insertion order.
  std::vector<VertexHandle> used;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    if (output.contains(c))
      for (int k = 0; k < 4; ++k) used.push_back(c->vertex(k));
  std::sort(used.begin(), used.end(), [](VertexHandle a, VertexHandle b) { return a->info().id < b->info().id; });
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::unordered_map<std::uint64_t, int> index_of;
  MeditMesh out;
  for (VertexHandle v : used) {
    index_of[v->info().id] = static_cast<int>(out.point_refs.size());
    Point p = position(v);
    out.points.insert(out.points.end(), {p.x(), p.y(), p.z()});
    bool corner = v->info().dimension == VertexDimension::corner;
    out.point_refs.push_back(corner ? psc.point_refs[v->info().feature] : 0);
    if (corner) out.corners.push_back(index_of[v->info().id]);
  }
  auto index = [&](VertexHandle v) { return index_of.at(v->info().id); };

  long far_cells_inside = 0, unrestricted_boundary = 0, topology_violations = 0;
  long interface_triangles = 0, wrong_subdomain_triangles = 0, relabelled_triangles = 0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    if (c->info().inside && c->info().has_far_vertex) ++far_cells_inside;
    if (!output.contains(c)) continue;
    std::array<VertexHandle, 4> v = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)};
    if (orientation_sign(position(v[0]), position(v[1]), position(v[2]), position(v[3])) < 0) std::swap(v[2], v[3]);
    for (VertexHandle vh : v) out.tetrahedra.push_back(index(vh));
    const int subdomain = output.subdomain(c);
    out.tetrahedron_refs.push_back(subdomain);

    for (int i = 0; i < 4; ++i) {
      // A facet between two subdomains: the boundary (neighbour outside) or an interface, which
      // the cell of the lower subdomain writes, so each interface triangle appears once.
      CellHandle n = c->neighbor(i);
      int other = output.contains(n) ? output.subdomain(n) : 0;
      if (other == subdomain || (other != 0 && other < subdomain)) continue;
      interface_triangles += other != 0;
      std::array<VertexHandle, 3> f = facet_vertices(c, i);
      // Out of this cell: its own fourth vertex lies on the negative side.
      if (orientation_sign(position(f[0]), position(f[1]), position(f[2]), position(c->vertex(i))) > 0)
        std::swap(f[1], f[2]);
      for (VertexHandle vh : f) out.triangles.push_back(index(vh));
      const TriangleLabel label = label_triangle(rd, c, i, subdomain, other);
      unrestricted_boundary += !label.restricted;
      relabelled_triangles += label.relabelled;
      topology_violations += !label.on_patch;
      // The patch must separate exactly these two subdomains.
      wrong_subdomain_triangles += !separates(psc, label.patch, subdomain, other);
      out.triangle_refs.push_back(label.patch);
    }
  }

  for (const CreaseProtection::Chain& chain : protection.chains())
    for (std::size_t k = 0; k + 1 < chain.balls.size(); ++k) {
      VertexHandle a = protection.balls()[chain.balls[k]].vertex, b = protection.balls()[chain.balls[k + 1]].vertex;
      if (a == VertexHandle() || b == VertexHandle() || !index_of.count(a->info().id) || !index_of.count(b->info().id) ||
          !rd.is_edge(a, b))
        continue;
      out.edges.insert(out.edges.end(), {index(a), index(b)});
      out.edge_refs.push_back(chain.crease_id);
    }

  // Flips on the sorted records, so that they never depend on memory order; the new tets are
  // appended, hence the second sort.
  sort_records<4>(out.tetrahedra, out.tetrahedron_refs);
  auto curved = [&](int patch) { return rd.domain().patch_is_curved(patch); };
  statistics.set("flips", static_cast<double>(improve_by_flips(out, curved)));
  sort_records<4>(out.tetrahedra, out.tetrahedron_refs);
  sort_records<3>(out.triangles, out.triangle_refs);
  sort_records<2>(out.edges, out.edge_refs);
  statistics.set("vertices", static_cast<double>(out.vertex_count()));
  statistics.set("tets", static_cast<double>(out.tetrahedron_count()));
  statistics.set("boundary_triangles", static_cast<double>(out.triangle_count()));
  statistics.set("crease_edges", static_cast<double>(out.edge_count()));
  statistics.set("corners", static_cast<double>(out.corners.size()));
  statistics.set("topology_violations", static_cast<double>(topology_violations));
  statistics.set("triangles_relabelled", static_cast<double>(relabelled_triangles));
  statistics.set("boundary_cells_added", static_cast<double>(output.added()));
  statistics.set("boundary_cells_removed", static_cast<double>(output.removed()));
  statistics.set("boundary_facets_not_restricted", static_cast<double>(unrestricted_boundary));
  statistics.set("interface_triangles", static_cast<double>(interface_triangles));
  statistics.set("subdomain_violations", static_cast<double>(wrong_subdomain_triangles));
  statistics.set("far_cells_inside", static_cast<double>(far_cells_inside));
  return out;
}

}  // namespace fcm
