// CGAL Mesh_3 driver for the benchmark: polyhedral domain with features from a tagged MEDIT
// surface (the same PSC our mesher reads), refinement + ODT + perturb + exude, MEDIT output.
//
//   cgal-mesh3 INPUT.mesh OUTPUT.mesh --edge-size E --facet-size F --facet-distance D
//              --cell-size C [--facet-angle 25] [--cell-radius-edge 2] [--seed 0]
//              [--no-odt] [--lloyd] [--no-perturb] [--no-exude]
//
// INPUT: Vertices, Triangles (closed, outward), Edges (ref = crease id: each crease becomes one
// protected polyline feature), Corners (ignored: CGAL finds corners where polylines meet).
// stdout: one line "STATS {json}" with the counts and the time of each phase.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Random.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Mesh_polyhedron_3<K>::type Polyhedron;
typedef CGAL::Polyhedral_mesh_domain_with_features_3<K> Mesh_domain;
typedef CGAL::Mesh_triangulation_3<Mesh_domain, CGAL::Default, CGAL::Sequential_tag>::type Tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr, Mesh_domain::Corner_index,
                                                Mesh_domain::Curve_index> C3t3;
typedef CGAL::Mesh_criteria_3<Tr> Mesh_criteria;
typedef K::Point_3 Point;

namespace params = CGAL::parameters;

struct Input {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> triangles;
  std::vector<std::array<std::size_t, 3>> edges;  // a, b, ref
};

static Input read_medit(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Input input;
  std::string keyword;
  while (in >> keyword) {
    if (keyword == "End") break;
    if (keyword == "MeshVersionFormatted" || keyword == "Dimension") { std::string v; in >> v; continue; }
    std::size_t n = 0;
    in >> n;
    if (keyword == "Vertices") {
      input.points.reserve(n);
      for (std::size_t i = 0; i < n; ++i) { double x, y, z; long r; in >> x >> y >> z >> r; input.points.emplace_back(x, y, z); }
    } else if (keyword == "Triangles") {
      for (std::size_t i = 0; i < n; ++i) { std::size_t a, b, c; long r; in >> a >> b >> c >> r; input.triangles.push_back({a - 1, b - 1, c - 1}); }
    } else if (keyword == "Edges") {
      for (std::size_t i = 0; i < n; ++i) { std::size_t a, b; long r; in >> a >> b >> r; input.edges.push_back({a - 1, b - 1, std::size_t(r)}); }
    } else if (keyword == "Corners" || keyword == "RequiredVertices") {
      for (std::size_t i = 0; i < n; ++i) { std::size_t c; in >> c; }
    } else if (keyword == "Tetrahedra") {
      for (std::size_t i = 0; i < n * 5; ++i) { long v; in >> v; }
    } else {
      throw std::runtime_error("unknown MEDIT keyword " + keyword);
    }
    if (!in) throw std::runtime_error("truncated MEDIT file " + path);
  }
  return input;
}

// Each crease id becomes one polyline (a path, or a closed loop ending at its start).
static std::vector<std::vector<Point>> crease_polylines(const Input& input) {
  std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t>>> by_crease;
  for (const auto& e : input.edges) by_crease[e[2]].push_back({e[0], e[1]});
  std::vector<std::vector<Point>> polylines;
  for (const auto& [crease, segments] : by_crease) {
    std::unordered_map<std::size_t, std::vector<std::size_t>> next;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      next[segments[s].first].push_back(s);
      next[segments[s].second].push_back(s);
    }
    std::vector<bool> used(segments.size(), false);
    std::size_t remaining = segments.size();
    while (remaining > 0) {
      // Start at an end (odd degree) if there is one left, else anywhere (a loop).
      std::size_t start = std::size_t(-1);
      for (const auto& [v, incident] : next) {
        std::size_t free_count = 0;
        for (auto s : incident) free_count += !used[s];
        if (free_count == 1) { start = v; break; }
        if (free_count > 0 && start == std::size_t(-1)) start = v;
      }
      std::vector<Point> polyline{input.points[start]};
      std::size_t at = start;
      while (true) {
        std::size_t chosen = std::size_t(-1);
        for (auto s : next[at]) if (!used[s]) { chosen = s; break; }
        if (chosen == std::size_t(-1)) break;
        used[chosen] = true;
        --remaining;
        at = segments[chosen].first == at ? segments[chosen].second : segments[chosen].first;
        polyline.push_back(input.points[at]);
      }
      polylines.push_back(std::move(polyline));
    }
  }
  return polylines;
}

static double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Progress on stderr, so that a job killed by the benchmark's timeout says where it was.
static void phase(const char* name, double seconds, std::size_t cells) {
  std::cerr << "PHASE " << name << " done in " << seconds << " s, " << cells << " cells in complex" << std::endl;
}

int main(int argc, char** argv) try {
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "cgal-mesh3 CGAL " << CGAL_VERSION_STR << std::endl;
    return 0;
  }
  if (argc < 3) { std::cerr << "usage: cgal-mesh3 INPUT.mesh OUTPUT.mesh --edge-size E ...\n"; return 3; }
  std::string input_path = argv[1], output_path = argv[2];
  double edge_size = 0, facet_size = 0, facet_distance = 0, cell_size = 0;
  double facet_angle = 25, cell_radius_edge = 2;
  unsigned seed = 0;
  bool odt = true, lloyd = false, perturb = true, exude = true;
  for (int i = 3; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() { if (i + 1 >= argc) throw std::runtime_error(a + " needs a value"); return std::atof(argv[++i]); };
    if (a == "--edge-size") edge_size = value();
    else if (a == "--facet-size") facet_size = value();
    else if (a == "--facet-distance") facet_distance = value();
    else if (a == "--cell-size") cell_size = value();
    else if (a == "--facet-angle") facet_angle = value();
    else if (a == "--cell-radius-edge") cell_radius_edge = value();
    else if (a == "--seed") seed = unsigned(value());
    else if (a == "--no-odt") odt = false;
    else if (a == "--lloyd") { lloyd = true; odt = false; }
    else if (a == "--no-perturb") perturb = false;
    else if (a == "--no-exude") exude = false;
    else throw std::runtime_error("unknown option " + a);
  }
  if (edge_size <= 0 || facet_size <= 0 || facet_distance <= 0 || cell_size <= 0)
    throw std::runtime_error("--edge-size, --facet-size, --facet-distance and --cell-size are required and > 0");

  auto t0 = std::chrono::steady_clock::now();
  Input input = read_medit(input_path);
  Polyhedron polyhedron;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(input.points, input.triangles, polyhedron);
  if (!polyhedron.is_closed()) throw std::runtime_error("the input surface is not closed");
  auto polylines = crease_polylines(input);
  double t_read = seconds_since(t0);
  phase("read", t_read, 0);

  auto t1 = std::chrono::steady_clock::now();
  CGAL::Random random(seed);
  Mesh_domain domain(polyhedron, &random);
  domain.add_features(polylines.begin(), polylines.end());
  double t_domain = seconds_since(t1);
  phase("domain", t_domain, 0);

  Mesh_criteria criteria(params::edge_size = edge_size, params::facet_angle = facet_angle,
                         params::facet_size = facet_size, params::facet_distance = facet_distance,
                         params::cell_radius_edge_ratio = cell_radius_edge, params::cell_size = cell_size);
  auto t2 = std::chrono::steady_clock::now();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_lloyd(), params::no_odt(),
                                      params::no_perturb(), params::no_exude());
  double t_refine = seconds_since(t2);
  std::size_t refined_cells = c3t3.number_of_cells_in_complex();
  phase("refine", t_refine, refined_cells);

  auto t3 = std::chrono::steady_clock::now();
  if (lloyd) CGAL::lloyd_optimize_mesh_3(c3t3, domain);
  if (odt) CGAL::odt_optimize_mesh_3(c3t3, domain);
  double t_smooth = seconds_since(t3);
  phase(lloyd ? "lloyd" : "odt", t_smooth, c3t3.number_of_cells_in_complex());
  auto t4 = std::chrono::steady_clock::now();
  if (perturb) CGAL::perturb_mesh_3(c3t3, domain);
  double t_perturb = seconds_since(t4);
  phase("perturb", t_perturb, c3t3.number_of_cells_in_complex());
  auto t5 = std::chrono::steady_clock::now();
  if (exude) CGAL::exude_mesh_3(c3t3);
  double t_exude = seconds_since(t5);
  phase("exude", t_exude, c3t3.number_of_cells_in_complex());

  auto t6 = std::chrono::steady_clock::now();
  std::unordered_map<Tr::Vertex_handle, std::size_t> index;
  std::vector<Tr::Vertex_handle> vertices;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int k = 0; k < 4; ++k)
      if (index.emplace(c->vertex(k), vertices.size() + 1).second) vertices.push_back(c->vertex(k));
  std::ofstream out(output_path);
  out.precision(17);
  out << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << vertices.size() << "\n";
  for (auto v : vertices) {
    const auto p = c3t3.triangulation().point(v);
    out << p.x() << " " << p.y() << " " << p.z() << " 0\n";
  }
  out << "Tetrahedra\n" << c3t3.number_of_cells_in_complex() << "\n";
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    // CGAL cells are positively oriented.
    for (int k = 0; k < 4; ++k) out << index[c->vertex(k)] << " ";
    out << "1\n";
  }
  out << "End\n";
  out.close();
  double t_write = seconds_since(t6);

  std::cout << "STATS {\"vertices\": " << vertices.size() << ", \"tets\": " << c3t3.number_of_cells_in_complex()
            << ", \"tets_after_refinement\": " << refined_cells << ", \"polylines\": " << polylines.size()
            << ", \"time_read\": " << t_read << ", \"time_domain\": " << t_domain
            << ", \"time_refine\": " << t_refine << ", \"time_smooth\": " << t_smooth
            << ", \"time_perturb\": " << t_perturb << ", \"time_exude\": " << t_exude
            << ", \"time_write\": " << t_write << ", \"time_total\": " << seconds_since(t0) << "}" << std::endl;
  return 0;
} catch (const std::exception& e) {
  std::cerr << "ERROR " << e.what() << std::endl;
  return 1;
}
