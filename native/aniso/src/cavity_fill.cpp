#include "cavity_fill.h"

#include "delaunay_types.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace aniso {

namespace {

using Face = std::array<int, 3>;  // sorted site ids


// Layers of cells a stubborn cavity may take in: with the advancing front, issue 4's plate at
// error 0.03 seed 1 closes its last cavity (at the hole's rim, through the thickness) in the
// sixth (3: 1 cavity and 33 triangles off the surface left).
constexpr int kGrowthRounds = 6;
constexpr std::size_t kMetricsTried = 64;  // vertex metrics tried per cavity
constexpr double kFillQuality = 0.2;    // a worse fill is taken in the last round only
constexpr double kSurfaceTolerance = 0.05;  // x longest edge: centroid distance to a patch

Face face_of(int a, int b, int c) {
  Face f{a, b, c};
  std::sort(f.begin(), f.end());
  return f;
}

// The four faces of a cell, each with the vertex opposite to it.
std::array<std::pair<Face, int>, 4> faces_of(const TetKey& k) {
  return {{{face_of(k[1], k[2], k[3]), k[0]}, {face_of(k[0], k[2], k[3]), k[1]},
           {face_of(k[0], k[1], k[3]), k[2]}, {face_of(k[0], k[1], k[2]), k[3]}}};
}

double orientation(const StarSet& stars, const Face& f, int apex) {
  const Vec3& a = stars.site(f[0]).point;
  return (stars.site(f[1]).point - a).cross(stars.site(f[2]).point - a).dot(stars.site(apex).point - a);
}

Incidence incidence_of(const std::vector<TetKey>& cells) {
  Incidence faces;
  faces.reserve(cells.size() * 3);
  for (const TetKey& k : cells)
    for (const auto& [face, apex] : faces_of(k)) faces[face].push_back(apex);
  return faces;
}

// Hole faces grouped into cavities: two holes sharing an edge bound the same cavity.
std::vector<std::vector<Hole>> cavities_of(const std::vector<Hole>& holes) {
  std::vector<int> parent(holes.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::unordered_map<long long, int> first_with_edge;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const Face& f = holes[h].face;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        long long edge = (long long)f[i] << 32 | unsigned(f[j]);
        auto [it, fresh] = first_with_edge.emplace(edge, int(h));
        if (!fresh) parent[root(int(h))] = root(it->second);
      }
  }
  std::unordered_map<int, std::size_t> cavity_of_root;  // in order of first hole: deterministic
  std::vector<std::vector<Hole>> cavities;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    auto [it, fresh] = cavity_of_root.emplace(root(int(h)), cavities.size());
    if (fresh) cavities.emplace_back();
    cavities[it->second].push_back(holes[h]);
  }
  return cavities;
}

// Whether `cells` close the cavity bounded by `hole_faces`: each of their faces is a hole face
// (taken once), an inner face of the fill (twice, and no face of the existing mesh), or a surface
// face no existing cell holds.
bool closes(const StarSet& stars, const std::unordered_set<Face, IdArrayHash>& hole_faces,
            const std::vector<TetKey>& cells, const Incidence& existing) {
  std::unordered_map<Face, int, IdArrayHash> uses;
  for (const TetKey& key : cells)
    for (const auto& [face, apex] : faces_of(key)) ++uses[face];
  std::size_t holes_used = 0;
  for (const auto& [face, count] : uses) {
    if (hole_faces.count(face)) {
      if (count != 1) return false;
      ++holes_used;
    } else if (existing.count(face) || count > 2 || (count == 1 && !on_surface(stars, face[0], face[1], face[2]))) {
      return false;
    }
  }
  return holes_used == hole_faces.size();
}

// The Delaunay cells (in metric m) of the cavity's vertices that close it; empty if they do not.
std::vector<TetKey> closing_cells(const StarSet& stars, const std::vector<Hole>& cavity,
                                  const std::vector<int>& vertices, const Metric& m,
                                  const Incidence& existing) {
  using Delaunay = IdDelaunay;
  std::vector<std::pair<Kernel::Point_3, int>> stretched;
  for (int id : vertices) {
    Vec3 q = m.stretched(stars.site(id).point);
    stretched.emplace_back(Kernel::Point_3(q.x(), q.y(), q.z()), id);
  }
  Delaunay dt(stretched.begin(), stretched.end());
  if (dt.dimension() < 3) return {};
  std::unordered_map<int, Delaunay::Vertex_handle> handle;
  for (auto v : dt.finite_vertex_handles()) handle[v->info()] = v;

  std::unordered_set<Face, IdArrayHash> hole_faces;
  for (const Hole& h : cavity) hole_faces.insert(h.face);
  std::vector<Delaunay::Cell_handle> stack;
  for (const Hole& h : cavity) {
    Delaunay::Cell_handle c;
    int i, j, k;
    if (!dt.is_facet(handle[h.face[0]], handle[h.face[1]], handle[h.face[2]], c, i, j, k)) return {};
    auto other = c->vertex(6 - i - j - k);
    bool c_is_inner = !dt.is_infinite(other) &&
                      (orientation(stars, h.face, other->info()) > 0) != (orientation(stars, h.face, h.apex) > 0);
    stack.push_back(c_is_inner ? c : c->neighbor(6 - i - j - k));
  }
  std::unordered_set<Delaunay::Cell_handle> inside;
  const std::size_t cap = 50 * cavity.size() + 50;
  while (!stack.empty()) {
    auto c = stack.back();
    stack.pop_back();
    if (inside.count(c)) continue;
    if (dt.is_infinite(c) || inside.size() > cap) return {};  // leaks out of the cavity
    int ids[4];
    Vec3 centroid = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
      ids[i] = c->vertex(i)->info();
      centroid += 0.25 * stars.site(ids[i]).point;
    }
    if (!stars.domain().inside(centroid)) return {};
    inside.insert(c);
    for (int i = 0; i < 4; ++i) {
      Face f = face_of(ids[(i + 1) % 4], ids[(i + 2) % 4], ids[(i + 3) % 4]);
      if (hole_faces.count(f) || on_surface(stars, f[0], f[1], f[2])) continue;
      stack.push_back(c->neighbor(i));
    }
  }
  std::vector<TetKey> cells;
  for (auto c : inside)
    cells.push_back(make_key(c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()));
  return closes(stars, hole_faces, cells, existing) ? cells : std::vector<TetKey>();
}

// The cone from cavity vertex v over every hole face not incident to it: a tetrahedralization
// of a closed cavity that is star-shaped from v (every cone cell on the inner side of its hole
// face, so the cells cover the cavity once). Empty when not.
std::vector<TetKey> cone_cells(const StarSet& stars, const std::vector<Hole>& cavity, int v,
                               const Incidence& existing) {
  std::unordered_set<Face, IdArrayHash> hole_faces;
  std::vector<TetKey> cells;
  for (const Hole& h : cavity) {
    hole_faces.insert(h.face);
    if (std::find(h.face.begin(), h.face.end(), v) != h.face.end()) continue;
    double inner = orientation(stars, h.face, v), outer = orientation(stars, h.face, h.apex);
    if (inner == 0 || (inner > 0) == (outer > 0)) return {};
    cells.push_back(make_key(h.face[0], h.face[1], h.face[2], v));
  }
  return closes(stars, hole_faces, cells, existing) ? cells : std::vector<TetKey>();
}

struct Fill {
  std::vector<TetKey> cells;  // empty: no metric closes the cavity
  double worst_quality = -1;
};

// Sites no cell holds (their stars agree on none of their cells: a corner at the end of a graded
// field lost this way took the corner of the part with it).
std::vector<int> orphan_sites(const StarSet& stars, const std::vector<TetKey>& cells) {
  std::vector<char> used(stars.size(), 0);
  for (const TetKey& k : cells)
    for (int v : k) used[std::size_t(v)] = 1;
  std::vector<int> orphans;
  for (std::size_t s = 0; s < stars.size(); ++s)
    if (!used[s]) orphans.push_back(int(s));
  return orphans;
}

// The cavity's vertices: those of its hole faces, and the orphan sites in their bounding box.
Fill fill(const StarSet& stars, const std::vector<Hole>& cavity, const Incidence& existing,
          const std::vector<int>& orphans) {
  std::vector<int> vertices;
  Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
  for (const Hole& h : cavity)
    for (int v : h.face) {
      vertices.push_back(v);
      low = low.cwiseMin(stars.site(v).point);
      high = high.cwiseMax(stars.site(v).point);
    }
  for (int v : orphans) {
    const Vec3& p = stars.site(v).point;
    if ((p.array() >= low.array()).all() && (p.array() <= high.array()).all()) vertices.push_back(v);
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  // Of the metrics that close the cavity, the one whose worst cell is best.
  Fill best;
  if (vertices.size() < 4) return best;
  auto consider = [&](std::vector<TetKey> cells) {
    if (cells.empty()) return;
    double worst = 1e300;
    for (const TetKey& k : cells) worst = std::min(worst, quality_in_own_metrics(stars, k));
    if (worst > best.worst_quality) best = {std::move(cells), worst};
  };
  // Up to kMetricsTried vertex metrics, spread over the cavity's vertices: the first 12 only left
  // the beam of the result-metric loop test open in 3 of 8 perturbed metrics (2 of 8 with all);
  // all of them took minutes on the large cavities of issue 4's plate.
  const std::size_t step = (vertices.size() + kMetricsTried - 1) / kMetricsTried;
  for (std::size_t i = 0; i < vertices.size(); i += step)
    consider(closing_cells(stars, cavity, vertices, stars.site(vertices[i]).metric, existing));
  // Cones (when the Delaunay cells of the vertices miss a hole face, as in a constant metric
  // where every vertex metric gives the same triangulation).
  for (int v : vertices) consider(cone_cells(stars, cavity, v, existing));
  if (best.cells.empty()) {
    // The advancing front, from every site near the cavity: where the cavity meets the surface,
    // sites of the mesh around it (a crease site between two of its vertices) may be needed to
    // close it on the surface.
    Vec3 margin = 0.1 * (high - low);
    std::vector<int> near = stars.sites_in_box(low - margin, high + margin);
    near.insert(near.end(), vertices.begin(), vertices.end());
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    std::vector<TetKey> cells = advancing_front_cells(stars, cavity, near, existing);
    std::unordered_set<Face, IdArrayHash> hole_faces;
    for (const Hole& h : cavity) hole_faces.insert(h.face);
    if (!cells.empty() && closes(stars, hole_faces, cells, existing)) consider(std::move(cells));
  }
  return best;
}

// Surface faces (held by one cell, on the surface) with an edge that is not shared by exactly
// two surface faces, each with the apex of its cell.
std::vector<Hole> mismatched_surface_faces(const StarSet& stars, const Incidence& faces) {
  std::vector<Hole> surface;
  std::unordered_map<long long, int> faces_on_edge;
  auto edge = [](int a, int b) { return (long long)std::min(a, b) << 32 | unsigned(std::max(a, b)); };
  for (const auto& [face, apexes] : faces)
    if (apexes.size() == 1 && on_surface(stars, face[0], face[1], face[2])) {
      surface.push_back({face, apexes[0]});
      for (int i = 0; i < 3; ++i) ++faces_on_edge[edge(face[i], face[(i + 1) % 3])];
    }
  std::vector<Hole> mismatched;
  for (const Hole& h : surface)
    for (int i = 0; i < 3; ++i)
      if (faces_on_edge[edge(h.face[i], h.face[(i + 1) % 3])] != 2) {
        mismatched.push_back(h);
        break;
      }
  std::sort(mismatched.begin(), mismatched.end(), [](const Hole& a, const Hole& b) { return a.face < b.face; });
  return mismatched;
}

// Faces held by one cell whose centroid is off the PSC by more than 1e-3 of its diagonal (the
// count merged_mesh reports as boundary_triangles_off_surface): chords cutting a curved patch.
std::size_t faces_off_surface(const StarSet& stars, const std::vector<TetKey>& cells) {
  const Domain& domain = stars.domain();
  double tolerance = 1e-3 * (domain.box_max() - domain.box_min()).norm();
  std::size_t count = 0;
  for (const auto& [face, apexes] : incidence_of(cells)) {
    if (apexes.size() != 1) continue;
    Vec3 centroid = (stars.site(face[0]).point + stars.site(face[1]).point + stars.site(face[2]).point) / 3.0;
    count += domain.nearest_on_patches(centroid).distance > tolerance;
  }
  return count;
}

}  // namespace

double quality_in_own_metrics(const StarSet& stars, const TetKey& k) {
  Vec3 p[4];
  for (int i = 0; i < 4; ++i) p[i] = stars.site(k[i]).point;
  double worst = 1e300;
  for (int v : k) worst = std::min(worst, shape_in_metric(p, stars.site(v).metric).mean_ratio);
  return worst;
}

bool on_surface(const StarSet& stars, int a, int b, int c) {
  const Site& p = stars.site(a);
  const Site& q = stars.site(b);
  const Site& r = stars.site(c);
  if (p.kind == SiteKind::interior || q.kind == SiteKind::interior || r.kind == SiteKind::interior) return false;
  // On one patch: a face cutting across a crease, with a vertex on each side of it near the
  // crease, passes the distance test below (the result-metric beam: 5 boundary triangles).
  for (const Site* s : {&p, &q, &r})
    if (s->kind == SiteKind::patch)
      for (const Site* t : {&p, &q, &r})
        if (!stars.domain().feature_on_patch(t->kind, t->feature, s->feature)) return false;
  double longest = std::max({(p.point - q.point).norm(), (q.point - r.point).norm(), (r.point - p.point).norm()});
  Vec3 centroid = (p.point + q.point + r.point) / 3.0;
  return stars.domain().nearest_on_patches(centroid).distance <= kSurfaceTolerance * longest;
}

namespace {

struct FillCounts {
  long filled = 0, added = 0, removed = 0;
  std::size_t unfilled = 0, holes_before = 0;
};

// The growth rounds: fills every cavity of `cells` (after taking out `taken_out`), growing the
// ones no fill closes.
FillCounts close_cavities(const StarSet& stars, std::vector<TetKey>& cells,
                          const std::unordered_set<TetKey, IdArrayHash>& taken_out) {
  FillCounts counts;
  cells.erase(std::remove_if(cells.begin(), cells.end(), [&](const TetKey& k) { return taken_out.count(k) > 0; }),
              cells.end());
  counts.removed = long(taken_out.size());
  for (int round = 0; round <= kGrowthRounds; ++round) {
    Incidence faces = incidence_of(cells);
    std::vector<int> orphans = orphan_sites(stars, cells);
    std::vector<Hole> holes;
    for (const auto& [face, apexes] : faces)
      if (apexes.size() == 1 && !on_surface(stars, face[0], face[1], face[2])) holes.push_back({face, apexes[0]});
    std::sort(holes.begin(), holes.end(), [](const Hole& a, const Hole& b) { return a.face < b.face; });
    if (round == 0) counts.holes_before = holes.size();
    std::vector<TetKey> new_cells;
    std::unordered_set<TetKey, IdArrayHash> to_remove;
    bool last_round = round == kGrowthRounds;
    counts.unfilled = 0;
    for (const auto& cavity : cavities_of(holes)) {
      Fill f = fill(stars, cavity, faces, orphans);
      if (!f.cells.empty() && (last_round || f.worst_quality >= kFillQuality)) {
        ++counts.filled;
        new_cells.insert(new_cells.end(), f.cells.begin(), f.cells.end());
        continue;
      }
      ++counts.unfilled;
      if (!last_round)  // grow: the cells holding its hole faces join the cavity
        for (const Hole& h : cavity) to_remove.insert(make_key(h.face[0], h.face[1], h.face[2], h.apex));
    }
    counts.added += long(new_cells.size());
    counts.removed += long(to_remove.size());
    cells.erase(std::remove_if(cells.begin(), cells.end(), [&](const TetKey& k) { return to_remove.count(k) > 0; }),
                cells.end());
    cells.insert(cells.end(), new_cells.begin(), new_cells.end());
    if (counts.unfilled == 0) break;
  }
  std::sort(cells.begin(), cells.end());
  return counts;
}

}  // namespace

namespace {

// Cells none of whose faces is shared with another cell, all four on the surface: flat cells of
// four sites of one curved patch, lying on the mesh's own boundary triangles there (stars agree on
// such a cell under a strongly graded field). They hold no volume, and curving their mid-nodes
// onto the patch turned them inside out (issue 4's plate, error 0.03 seed 2). Taken out unless
// that leaves more surface edges unmatched. Returns how many were taken out.
long remove_detached_surface_cells(const StarSet& stars, std::vector<TetKey>& cells) {
  Incidence faces = incidence_of(cells);
  auto detached = [&](const TetKey& k) {
    for (const auto& [face, apex] : faces_of(k))
      if (faces.at(face).size() != 1 || !on_surface(stars, face[0], face[1], face[2])) return false;
    return true;
  };
  std::vector<TetKey> kept;
  for (const TetKey& k : cells)
    if (!detached(k)) kept.push_back(k);
  if (kept.size() == cells.size() ||
      mismatched_surface_faces(stars, incidence_of(kept)).size() > mismatched_surface_faces(stars, faces).size())
    return 0;
  long removed = long(cells.size() - kept.size());
  cells = std::move(kept);
  return removed;
}

// Caps: cells with three or four faces on the boundary, all on one patch that holds their four
// vertices. Such a cell covers a vertex's whole umbrella on that patch and holds only the sliver
// between a chord and the patch (none at all on a plane); curving its mid-nodes onto a curved
// patch turns it over, and with its six edges on the boundary no free mid-node can untangle it
// (issue 4's plate, error 0.03 seed 1: four caps spanning the hole's two rims). Taken out while
// their other face lies on the surface (it becomes the boundary there), repeatedly since a cap
// glued to another leaves it detached, unless a corner would go with it; all kept when that
// leaves more surface edges unmatched. Returns how many were taken out.
long peel_surface_caps(const StarSet& stars, std::vector<TetKey>& cells) {
  const Domain& domain = stars.domain();
  Incidence faces = incidence_of(cells);
  std::unordered_map<int, int> cells_at_vertex;
  for (const TetKey& k : cells)
    for (int v : k) ++cells_at_vertex[v];
  auto patch_of = [&](const Face& f) {
    Vec3 centroid = (stars.site(f[0]).point + stars.site(f[1]).point + stars.site(f[2]).point) / 3.0;
    return domain.nearest_on_patches(centroid).feature;
  };
  auto is_cap = [&](const TetKey& k) {
    int boundary_faces = 0, patch = -1;
    for (const auto& [face, apex] : faces_of(k)) {
      if (!on_surface(stars, face[0], face[1], face[2])) return false;
      if (faces.at(face).size() != 1) continue;
      int p = patch_of(face);
      if (boundary_faces++ > 0 && p != patch) return false;
      patch = p;
    }
    if (boundary_faces < 3) return false;
    for (int v : k) {
      const Site& site = stars.site(v);
      if (!domain.feature_on_patch(site.kind, site.feature, patch)) return false;
      if (site.kind == SiteKind::corner && cells_at_vertex[v] == 1) return false;
    }
    return true;
  };
  std::unordered_set<TetKey, IdArrayHash> peeled;
  for (bool again = true; again;) {
    again = false;
    for (const TetKey& k : cells) {
      if (peeled.count(k) || !is_cap(k)) continue;
      peeled.insert(k);
      again = true;
      for (const auto& [face, apex] : faces_of(k)) {
        auto& apexes = faces[face];
        apexes.erase(std::find(apexes.begin(), apexes.end(), apex));
        if (apexes.empty()) faces.erase(face);
      }
      for (int v : k) --cells_at_vertex[v];
    }
  }
  if (peeled.empty()) return 0;
  std::vector<TetKey> kept;
  for (const TetKey& k : cells)
    if (!peeled.count(k)) kept.push_back(k);
  if (mismatched_surface_faces(stars, incidence_of(kept)).size() > mismatched_surface_faces(stars, incidence_of(cells)).size())
    return 0;
  cells = std::move(kept);
  return long(peeled.size());
}

// Cells of quality under kFillQuality with two faces on the boundary whose two other faces lie on
// the surface too (flat cells on a curved patch or across a crease): taking one out moves the
// boundary onto those two faces. Not when the edge they share is on the boundary already (the
// surface would fold there). Returns how many were taken out.
long peel_boundary_slivers(const StarSet& stars, std::vector<TetKey>& cells) {
  Incidence faces = incidence_of(cells);
  std::unordered_map<long long, int> boundary_faces_on_edge;
  auto edge = [](int a, int b) { return (long long)std::min(a, b) << 32 | unsigned(std::max(a, b)); };
  for (const auto& [face, apexes] : faces)
    if (apexes.size() == 1)
      for (int i = 0; i < 3; ++i) ++boundary_faces_on_edge[edge(face[i], face[(i + 1) % 3])];
  std::unordered_set<TetKey, IdArrayHash> peeled;
  for (const TetKey& k : cells) {
    if (quality_in_own_metrics(stars, k) >= kFillQuality) continue;
    std::vector<Face> inner;
    for (const auto& [face, apex] : faces_of(k))
      if (faces.at(face).size() != 1) inner.push_back(face);
    if (inner.size() != 2) continue;
    bool on = true;
    for (const Face& f : inner) on = on && on_surface(stars, f[0], f[1], f[2]) && faces.at(f).size() == 2;
    if (!on) continue;
    int shared[2], n = 0;
    for (int v : inner[0])
      if (std::find(inner[1].begin(), inner[1].end(), v) != inner[1].end()) shared[n++] = v;
    if (n != 2 || boundary_faces_on_edge[edge(shared[0], shared[1])] != 0) continue;
    // Taken out one at a time: the faces around are updated so that neighbours see the new boundary.
    peeled.insert(k);
    for (const auto& [face, apex] : faces_of(k)) {
      auto& apexes = faces[face];
      apexes.erase(std::find(apexes.begin(), apexes.end(), apex));
      for (int i = 0; i < 3; ++i) boundary_faces_on_edge[edge(face[i], face[(i + 1) % 3])] += apexes.size() == 1 ? 1 : -1;
    }
  }
  cells.erase(std::remove_if(cells.begin(), cells.end(), [&](const TetKey& k) { return peeled.count(k) > 0; }), cells.end());
  return long(peeled.size());
}

}  // namespace

void fill_cavities(const StarSet& stars, std::vector<TetKey>& cells, fcm::Statistics& statistics) {
  FillCounts counts = close_cavities(stars, cells, {});
  // Two triangulations of one piece of surface (a quad split both ways by cells of different
  // stars) leave surface edges not held by exactly two surface faces, and no hole face. Second
  // pass: the cells holding those faces are taken out and their cavities filled; kept only when
  // it leaves fewer mismatches and no more open cavities.
  std::vector<Hole> mismatched = mismatched_surface_faces(stars, incidence_of(cells));
  std::size_t mismatched_before = mismatched.size();
  if (!mismatched.empty()) {
    std::unordered_set<TetKey, IdArrayHash> taken_out;
    for (const Hole& h : mismatched) taken_out.insert(make_key(h.face[0], h.face[1], h.face[2], h.apex));
    std::vector<TetKey> retry = cells;
    FillCounts second = close_cavities(stars, retry, taken_out);
    std::vector<Hole> left = mismatched_surface_faces(stars, incidence_of(retry));
    if (second.unfilled <= counts.unfilled && left.size() < mismatched.size()) {
      cells = std::move(retry);
      mismatched = std::move(left);
      counts.filled += second.filled;
      counts.added += second.added;
      counts.removed += second.removed;
      counts.unfilled = second.unfilled;
    }
  }
  // Third pass, the same way: the cells under kFillQuality are taken out and their cavities
  // refilled; kept when the worst cell improves and no cavity is left open.
  auto worst_of = [&](const std::vector<TetKey>& mesh) {
    double worst = 1e300;
    for (const TetKey& k : mesh) worst = std::min(worst, quality_in_own_metrics(stars, k));
    return worst;
  };
  std::unordered_set<TetKey, IdArrayHash> poor;
  for (const TetKey& k : cells)
    if (quality_in_own_metrics(stars, k) < kFillQuality) poor.insert(k);
  if (!poor.empty() && counts.unfilled == 0) {
    std::vector<TetKey> retry = cells;
    FillCounts third = close_cavities(stars, retry, poor);
    if (third.unfilled == 0 && worst_of(retry) > worst_of(cells) &&
        mismatched_surface_faces(stars, incidence_of(retry)).size() <= mismatched.size() &&
        faces_off_surface(stars, retry) <= faces_off_surface(stars, cells)) {
      cells = std::move(retry);
      counts.filled += third.filled;
      counts.added += third.added;
      counts.removed += third.removed;
    }
  }
  statistics.set("surface_caps_peeled", double(peel_surface_caps(stars, cells)));
  statistics.set("detached_surface_cells_removed", double(remove_detached_surface_cells(stars, cells)));
  statistics.set("boundary_slivers_peeled", double(peel_boundary_slivers(stars, cells)));
  statistics.set("hole_faces_before_fill", double(counts.holes_before));
  statistics.set("surface_faces_mismatched_before_fill", double(mismatched_before));
  statistics.set("surface_faces_mismatched", double(mismatched.size()));
  statistics.set("cavities_filled", double(counts.filled));
  statistics.set("cavities_unfilled", double(counts.unfilled));
  statistics.set("cavity_cells_added", double(counts.added));
  statistics.set("cavity_cells_removed", double(counts.removed));
}

}  // namespace aniso
