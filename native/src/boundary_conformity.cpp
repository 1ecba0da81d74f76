#include "boundary_conformity.h"

#include <algorithm>
#include <array>
#include <vector>

#include "tet_quality.h"

namespace fcm {
namespace {

// The one patch that holds the three vertices and separates the two subdomains, or -1 if none
// or several do.
int patch_holding(const RestrictedDelaunay& rd, const std::array<VertexHandle, 3>& f, int subdomain, int other) {
  const Psc& psc = rd.domain().psc();
  const VertexInfo& first = f[0]->info();
  std::vector<int> candidates;
  if (first.dimension == VertexDimension::patch)
    candidates = {first.feature};
  else if (first.dimension == VertexDimension::crease)
    candidates = psc.patches_of_crease(first.feature);
  else if (first.dimension == VertexDimension::corner)
    candidates = psc.patches_of_vertex(first.feature);
  int found = -1;
  for (int patch : candidates) {
    if (!rd.vertex_on_patch(f[1], patch) || !rd.vertex_on_patch(f[2], patch) || !separates(psc, patch, subdomain, other))
      continue;
    if (found != -1) return -1;
    found = patch;
  }
  return found;
}

}  // namespace

bool separates(const Psc& psc, int patch, int subdomain, int other) {
  auto sides = psc.patch_sides.find(patch);
  return sides != psc.patch_sides.end() &&
         std::minmax(sides->second.inner, sides->second.outer) == std::minmax(subdomain, other);
}

TriangleLabel label_triangle(const RestrictedDelaunay& rd, CellHandle c, int i, int subdomain, int other) {
  const std::array<VertexHandle, 3> f = facet_vertices(c, i);
  const FacetInfo& facet = c->info().facets[i];
  TriangleLabel label;
  label.restricted = facet.restricted();
  label.patch = label.restricted
                    ? facet.patch
                    : rd.domain().closest_surface_point(CGAL::centroid(position(f[0]), position(f[1]), position(f[2]))).patch;
  label.on_patch = std::all_of(f.begin(), f.end(), [&](VertexHandle v) { return rd.vertex_on_patch(v, label.patch); });
  if (!label.on_patch) {
    int holding = patch_holding(rd, f, subdomain, other);
    if (holding != -1) {
      label.patch = holding;
      label.on_patch = label.relabelled = true;
    }
  }
  return label;
}

OutputCells::OutputCells(const RestrictedDelaunay& rd, double sliver_bound) : rd_(rd), sliver_bound_(sliver_bound) {
  const RegularTriangulation& tr = rd.triangulation();
  std::vector<CellHandle> cells;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    if (!c->info().has_far_vertex) cells.push_back(c);
  // In id order, so the choices never depend on memory order.
  std::sort(cells.begin(), cells.end(), [](CellHandle a, CellHandle b) { return a->info().id < b->info().id; });
  for (CellHandle c : cells) conforms_by_toggling(c);
}

bool OutputCells::contains(CellHandle c) const {
  if (rd_.triangulation().is_infinite(c)) return false;
  if (is_mesh_cell(c)) return removed_.count(c->info().id) == 0;
  return added_.count(c->info().id) != 0;
}

int OutputCells::subdomain(CellHandle c) const {
  auto joined = added_.find(c->info().id);
  return joined != added_.end() ? joined->second : c->info().subdomain;
}

bool OutputCells::edge_in_output_elsewhere(CellHandle c, int i, int j) const {
  auto cell = rd_.triangulation().incident_cells(c, i, j), first = cell;
  do {
    if (cell != c && contains(cell)) return true;
  } while (++cell != first);
  return false;
}

bool OutputCells::conforms_by_toggling(CellHandle c) {
  const bool inside = contains(c);
  // Faces toward output cells (`in`) and toward the others (`out`).
  std::vector<int> in, out;
  int neighbours_subdomain = -1;
  for (int i = 0; i < 4; ++i) {
    CellHandle n = c->neighbor(i);
    if (!contains(n)) {
      out.push_back(i);
      continue;
    }
    if (neighbours_subdomain != -1 && subdomain(n) != neighbours_subdomain) return false;
    neighbours_subdomain = subdomain(n);
    in.push_back(i);
  }
  if (in.size() != 2) return false;
  if (!inside && dihedral_range(c).first < sliver_bound_) return false;
  const int s = neighbours_subdomain;
  if (inside && subdomain(c) != s) return false;  // leaving would open an interface
  // A boundary face as its inside cell writes it: c's own face, or the neighbour's across it.
  auto on_patch = [&](int i, bool from_c) {
    if (from_c) return label_triangle(rd_, c, i, s, 0).on_patch;
    CellHandle n = c->neighbor(i);
    return label_triangle(rd_, n, n->index(c), s, 0).on_patch;
  };
  // The faces on the boundary now, and those that will be once c is toggled.
  const std::vector<int>& now = inside ? out : in;
  const std::vector<int>& then = inside ? in : out;
  for (int i : now)
    if (on_patch(i, inside)) return false;
  for (int i : then)
    if (!on_patch(i, !inside)) return false;
  // The two faces toward the outside share the edge of the vertices opposite the others. That
  // edge joins the output with c or leaves it with c: on another output cell it would be a
  // non-manifold edge, or one left with a gap in its ring.
  if (edge_in_output_elsewhere(c, in[0], in[1])) return false;
  if (inside)
    removed_.insert(c->info().id);
  else
    added_.emplace(c->info().id, s);
  return true;
}

}  // namespace fcm
