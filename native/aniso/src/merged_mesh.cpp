#include "merged_mesh.h"

#include "cavity_fill.h"
#include "cell_overlap.h"
#include "metric_optimization.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace aniso {

namespace {
using Face = std::array<int, 3>;
}  // namespace

namespace {

// Orientation of the cell (face, apex) seen from the sorted face: cells sharing a face must see
// it from opposite sides.
int side_of(const StarSet& stars, const Face& f, int apex) {
  const Vec3& a = stars.site(f[0]).point;
  double v = (stars.site(f[1]).point - a).cross(stars.site(f[2]).point - a).dot(stars.site(apex).point - a);
  return v > 0 ? 1 : -1;
}

Corners corners_of(const StarSet& stars, const TetKey& k) {
  return {stars.site(k[0]).point, stars.site(k[1]).point, stars.site(k[2]).point, stars.site(k[3]).point};
}

// The consistent cells, then (when inconsistencies are left) the inconsistent cells held by most
// stars first, each taken only if every face stays shared by at most two cells on opposite sides
// and it overlaps no accepted cell in volume: cells of stars that disagree can fold over cells
// they share no face with, and the cavity between them then has no fill (the beam of the
// result-metric test at error 0.02).
std::vector<TetKey> cells_to_output(const StarSet& stars, fcm::Statistics& statistics) {
  std::vector<TetKey> cells = stars.consistent_cells();
  CellGrid accepted(stars.domain().box_min(), stars.domain().box_max(), cells.size());
  for (const TetKey& k : cells) accepted.add(corners_of(stars, k));
  std::map<Face, std::vector<int>> sides;  // face -> sides of the accepted cells on it
  auto faces_of = [](const TetKey& k) {
    return std::array<std::pair<Face, int>, 4>{{{{k[1], k[2], k[3]}, k[0]}, {{k[0], k[2], k[3]}, k[1]},
                                                {{k[0], k[1], k[3]}, k[2]}, {{k[0], k[1], k[2]}, k[3]}}};
  };
  for (const TetKey& k : cells)
    for (const auto& [face, apex] : faces_of(k)) sides[face].push_back(side_of(stars, face, apex));
  auto candidates = stars.inconsistent_cells();
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  long repaired = 0, overlapping = 0;
  for (const auto& [k, owners] : candidates) {
    bool fits = true;
    for (const auto& [face, apex] : faces_of(k)) {
      auto it = sides.find(face);
      if (it == sides.end()) continue;
      if (it->second.size() >= 2 || it->second[0] == side_of(stars, face, apex)) fits = false;
    }
    if (!fits) continue;
    Corners corners = corners_of(stars, k);
    if (accepted.overlaps(corners)) {
      ++overlapping;
      continue;
    }
    for (const auto& [face, apex] : faces_of(k)) sides[face].push_back(side_of(stars, face, apex));
    cells.push_back(k);
    accepted.add(corners);
    ++repaired;
  }
  statistics.set("inconsistent_cells", double(candidates.size()));
  statistics.set("inconsistent_cells_merged", double(repaired));
  statistics.set("inconsistent_cells_overlapping", double(overlapping));
  return cells;
}

}  // namespace

fcm::MeditMesh merged_mesh(const StarSet& stars, fcm::Statistics& statistics) {
  const Domain& domain = stars.domain();
  std::vector<TetKey> cells = cells_to_output(stars, statistics);
  fill_cavities(stars, cells, statistics);
  std::vector<int> new_id(stars.size(), -1), site_of;
  fcm::MeditMesh mesh;
  auto id_of = [&](int site) {
    if (new_id[std::size_t(site)] < 0) {
      new_id[std::size_t(site)] = int(mesh.vertex_count());
      site_of.push_back(site);
      const Site& s = stars.site(site);
      for (int k = 0; k < 3; ++k) mesh.points.push_back(s.point(k));
      mesh.point_refs.push_back(s.kind == SiteKind::corner ? s.feature : 0);
      if (s.kind == SiteKind::corner) mesh.corners.push_back(new_id[std::size_t(site)]);
    }
    return new_id[std::size_t(site)];
  };
  // Faces seen once are boundary faces; keep each with its cell's fourth vertex for orientation.
  std::map<Face, std::pair<int, std::array<int, 4>>> faces;
  for (const TetKey& key : cells) {
    std::array<int, 4> t{id_of(key[0]), id_of(key[1]), id_of(key[2]), id_of(key[3])};
    Vec3 a = point_of(mesh, t[0]), b = point_of(mesh, t[1]), c = point_of(mesh, t[2]), d = point_of(mesh, t[3]);
    if ((b - a).cross(c - a).dot(d - a) < 0) std::swap(t[2], t[3]);
    mesh.tetrahedra.insert(mesh.tetrahedra.end(), t.begin(), t.end());
    mesh.tetrahedron_refs.push_back(1);
    static const int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // outward
    for (const auto& f : kFace) {
      Face sorted{t[f[0]], t[f[1]], t[f[2]]};
      std::sort(sorted.begin(), sorted.end());
      auto& entry = faces[sorted];
      ++entry.first;
      entry.second = {t[f[0]], t[f[1]], t[f[2]], 0};
    }
  }
  double off_surface = 0, not_restricted = 0, off_patch = 0;
  std::map<std::pair<int, int>, std::vector<int>> patches_of_edge;
  for (const auto& [sorted, entry] : faces) {
    if (entry.first != 1) continue;
    const auto& f = entry.second;
    int ids[3] = {site_of[std::size_t(f[0])], site_of[std::size_t(f[1])], site_of[std::size_t(f[2])]};
    // A boundary triangle is a restricted boundary facet and takes the patch its dual crosses;
    // one that is not (left by the merge of inconsistent stars) takes the nearest patch. Either
    // gives way to a patch holding all three vertices when it does not: next to a crease, the
    // dual of a triangle on one patch can cross the other (issue 4's plate, error 0.03 seed 1: a
    // triangle on the bottom face took the side face, and curving onto it turned its tet10 over).
    FaceKey key = make_face_key(ids[0], ids[1], ids[2]);
    Vec3 centroid = (point_of(mesh, f[0]) + point_of(mesh, f[1]) + point_of(mesh, f[2])) / 3.0;
    std::vector<int> patches;  // candidates, the preferred first
    if (const auto* owners = stars.facet_owners(key)) {
      patches.push_back(stars.restricted_facet(owners->front(), key)->patch);
    } else {
      ++not_restricted;
    }
    patches.push_back(domain.nearest_on_patches(centroid).feature);
    for (int id : ids)
      if (stars.site(id).kind == SiteKind::patch) patches.push_back(stars.site(id).feature);
    auto holds_vertices = [&](int patch) {
      return std::all_of(std::begin(ids), std::end(ids), [&](int id) {
        return domain.feature_on_patch(stars.site(id).kind, stars.site(id).feature, patch);
      });
    };
    auto holding = std::find_if(patches.begin(), patches.end(), holds_vertices);
    int patch = holding != patches.end() ? *holding : patches.front();
    if (holding == patches.end()) ++off_patch;
    // The cavity fill's test, relative to the triangle's size: a chord of a curved patch is on it.
    if (!on_surface(stars, ids[0], ids[1], ids[2])) ++off_surface;
    mesh.triangles.insert(mesh.triangles.end(), {f[0], f[1], f[2]});
    mesh.triangle_refs.push_back(patch);
    for (int i = 0; i < 3; ++i) {
      int a = f[i], b = f[(i + 1) % 3];
      patches_of_edge[{std::min(a, b), std::max(a, b)}].push_back(patch);
    }
  }
  // Crease edges: between two patches, both ends on creases or corners.
  std::vector<int> on_feature_line(mesh.vertex_count(), 0);
  for (std::size_t s = 0; s < stars.size(); ++s)
    if (new_id[s] >= 0)
      on_feature_line[std::size_t(new_id[s])] =
          stars.site(int(s)).kind == SiteKind::corner || stars.site(int(s)).kind == SiteKind::crease;
  for (const auto& [edge, patches] : patches_of_edge) {
    if (patches.size() != 2 || patches[0] == patches[1]) continue;
    if (!on_feature_line[std::size_t(edge.first)] || !on_feature_line[std::size_t(edge.second)]) continue;
    if (!domain.has_creases()) continue;
    Vec3 middle = 0.5 * (point_of(mesh, edge.first) + point_of(mesh, edge.second));
    mesh.edges.insert(mesh.edges.end(), {edge.first, edge.second});
    mesh.edge_refs.push_back(domain.nearest_on_creases(middle).feature);
  }
  statistics.set("boundary_triangles", double(mesh.triangle_count()));
  statistics.set("boundary_triangles_off_surface", off_surface);
  statistics.set("boundary_triangles_not_restricted", not_restricted);
  statistics.set("boundary_triangles_off_patch", off_patch);
  statistics.set("crease_edges", double(mesh.edge_count()));
  statistics.set("corners", double(mesh.corners.size()));
  return mesh;
}

void add_metric_statistics(const fcm::MeditMesh& mesh, const MetricField& field, fcm::Statistics& statistics) {
  std::vector<Metric> metric;
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) metric.push_back(field.at(point_of(mesh, int(i))));
  std::set<std::pair<int, int>> edges;
  double q_min = 1e300, q_sum = 0;
  long q_under = 0;
  for (std::size_t t = 0; t < mesh.tetrahedron_count(); ++t) {
    const int* v = &mesh.tetrahedra[4 * t];
    Vec3 p[4];
    const Metric* m[4];
    for (int i = 0; i < 4; ++i) {
      p[i] = point_of(mesh, v[i]);
      m[i] = &metric[std::size_t(v[i])];
      for (int j = i + 1; j < 4; ++j) edges.insert({std::min(v[i], v[j]), std::max(v[i], v[j])});
    }
    double q = quality_in_metric(p, m);
    q_min = std::min(q_min, q);
    q_sum += q;
    if (q < 0.49) ++q_under;
  }
  long in_range = 0;
  double l_min = 1e300, l_max = 0, l_sum = 0;
  for (const auto& [a, b] : edges) {
    Vec3 d = point_of(mesh, b) - point_of(mesh, a);
    double la = metric[std::size_t(a)].length(d), lb = metric[std::size_t(b)].length(d);
    double l = std::abs(la - lb) > 1e-3 ? (la - lb) / std::log(la / lb) : 0.5 * (la + lb);
    in_range += l >= 1.0 / std::sqrt(2.0) && l <= std::sqrt(2.0);
    l_min = std::min(l_min, l);
    l_max = std::max(l_max, l);
    l_sum += l;
  }
  double n_edges = double(std::max<std::size_t>(edges.size(), 1));
  double n_tets = double(std::max<std::size_t>(mesh.tetrahedron_count(), 1));
  statistics.set("metric_edges", double(edges.size()));
  statistics.set("metric_edge_share_in_range", double(in_range) / n_edges);
  statistics.set("metric_edge_length_min", edges.empty() ? 0 : l_min);
  statistics.set("metric_edge_length_max", l_max);
  statistics.set("metric_edge_length_mean", l_sum / n_edges);
  statistics.set("metric_quality_min", mesh.tetrahedron_count() ? q_min : 0);
  statistics.set("metric_quality_mean", q_sum / n_tets);
  statistics.set("metric_tets_quality_under_0_49", double(q_under));
}

}  // namespace aniso
