// fcm-aniso command line: the same exchange as fcm-tet (native/README.md: MEDIT in and out,
// PROGRESS / STATS on stdout, one ERROR line on stderr, exit codes 0-4), plus the metric field.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fcm/command_line.h"
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"
#include "initial_sampling.h"
#include "merged_mesh.h"
#include "metric_field.h"
#include "metric_collapse.h"
#include "metric_flips.h"
#include "metric_smoothing.h"
#include "refinement.h"
#include "star_set.h"

namespace {

using namespace fcm::cli;

const char* kUsage =
    "usage: fcm-aniso INPUT.mesh OUTPUT.mesh (--metric m11,m12,m13,m22,m23,m33 | --metric-sol BACKGROUND.mesh BACKGROUND.sol)\n"
    "                 [--alpha0 R] [--gamma0 G] [--rho0 R] [--sigma0 S] [--quality0 Q] [--sliver-min-radius R]\n"
    "                 [--inconsistency-min-radius R] [--inconsistency-max-distortion G] [--delta D] [--beta B]\n"
    "                 [--cosphericity G] [--pick-tries N] [--min-separation L] [--boundary-snap F] [--boundary-gap L]\n"
    "                 [--crease-spacing L] [--metric-step S] [--seed N] [--max-vertices N] [--optimization-rounds N]\n"
    "       fcm-aniso --version\n";

struct CommandLine {
  bool version = false;
  std::vector<std::string> files;
  std::string constant_metric, background_mesh, background_sol;
  aniso::Parameters parameters;
};

CommandLine parse(int argc, char** argv) {
  CommandLine cl;
  auto& p = cl.parameters;
  for (int a = 1; a < argc; ++a) {
    std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if (a + 1 >= argc) parameter_error(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--version") cl.version = true;
    else if (arg == "--metric") cl.constant_metric = value();
    else if (arg == "--metric-sol") {
      cl.background_mesh = value();
      cl.background_sol = value();
    }
    else if (arg == "--alpha0") p.alpha0 = parse_positive(arg, value());
    else if (arg == "--gamma0") p.gamma0 = parse_positive(arg, value());
    else if (arg == "--rho0") p.rho0 = parse_positive(arg, value());
    else if (arg == "--sigma0") p.sigma0 = parse_positive(arg, value());
    else if (arg == "--quality0") p.quality0 = parse_positive(arg, value());
    else if (arg == "--sliver-min-radius") p.sliver_min_radius = parse_positive(arg, value());
    else if (arg == "--inconsistency-min-radius") p.inconsistency_min_radius = parse_positive(arg, value());
    else if (arg == "--inconsistency-max-distortion") p.inconsistency_max_distortion = parse_positive(arg, value());
    else if (arg == "--delta") p.delta = parse_positive(arg, value());
    else if (arg == "--beta") p.beta = parse_positive(arg, value());
    else if (arg == "--cosphericity") p.cosphericity = parse_positive(arg, value());
    else if (arg == "--pick-tries") p.pick_tries = int(parse_count(arg, value()));
    else if (arg == "--min-separation") p.min_separation = parse_positive(arg, value());
    else if (arg == "--boundary-snap") p.boundary_snap = parse_positive(arg, value());
    else if (arg == "--boundary-gap") p.boundary_gap = parse_non_negative(arg, value());
    else if (arg == "--crease-spacing") p.crease_spacing = parse_positive(arg, value());
    else if (arg == "--metric-step") p.metric_step = parse_non_negative(arg, value());
    else if (arg == "--seed") p.seed = unsigned(parse_count(arg, value()));
    else if (arg == "--max-vertices") p.max_vertices = parse_count(arg, value());
    else if (arg == "--optimization-rounds") p.optimization_rounds = int(parse_count(arg, value()));
    else if (!arg.empty() && arg[0] == '-') parameter_error("unknown option " + arg);
    else cl.files.push_back(arg);
  }
  if (cl.version) return cl;
  if (cl.files.size() != 2) parameter_error("expected INPUT.mesh and OUTPUT.mesh");
  if (cl.constant_metric.empty() == cl.background_mesh.empty())
    parameter_error("give exactly one of --metric and --metric-sol");
  if (p.delta >= 1) parameter_error("--delta (picking ratio) must be below 1");
  if (p.gamma0 <= 1 || p.cosphericity <= 1) parameter_error("--gamma0 and --cosphericity must exceed 1");
  if (p.rho0 < 1) parameter_error("--rho0 must be at least 1");
  if (p.pick_tries < 1) parameter_error("--pick-tries must be at least 1");
  return cl;
}

std::unique_ptr<aniso::MetricField> metric_field(const CommandLine& cl) {
  if (cl.constant_metric.empty()) return aniso::background_metric_field(cl.background_mesh, cl.background_sol);
  std::vector<double> v;
  std::stringstream in(cl.constant_metric);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    double x = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0') parameter_error("--metric expects 6 numbers m11,m12,m13,m22,m23,m33, got '" + cl.constant_metric + "'");
    v.push_back(x);
  }
  if (v.size() != 6) parameter_error("--metric expects 6 numbers m11,m12,m13,m22,m23,m33, got '" + cl.constant_metric + "'");
  try {
    return aniso::constant_metric_field(aniso::checked_tensor(v.data(), "--metric"));
  } catch (const fcm::InputError& error) {
    parameter_error(error.what());
  }
}

int run(const CommandLine& cl) {
  using clock = std::chrono::steady_clock;
  auto started = clock::now();
  print_progress("read", 0, 1, "reading " + cl.files[0]);
  fcm::MeditMesh psc = fcm::read_medit(cl.files[0]);
  print_progress("validate", 0, 1, "checking the PSC");
  fcm::validate_psc(psc);
  auto field = metric_field(cl);
  aniso::Domain domain(psc);
  auto site_field = aniso::quantized_metric_field(*field, cl.parameters.metric_step,
                                                  0.5 * (domain.box_min() + domain.box_max()));
  aniso::StarSet stars(domain, *site_field);
  print_progress("initialize", 0, 1, "sampling corners and creases in the metric");
  aniso::add_initial_sites(stars, cl.parameters);
  stars.build_all_stars(nullptr);
  auto initialized = clock::now();
  aniso::RefinementReport report = aniso::refine(stars, cl.parameters, print_progress);
  auto refined = clock::now();
  print_progress("output", 0, 1, "merging the consistent stars");
  fcm::Statistics statistics;
  statistics.set("status_limit", report.limit_reached ? 1 : 0);
  statistics.set("inconsistent_stars", double(stars.inconsistent_stars()));
  statistics.set("restricted_facets_inconsistent", double(stars.inconsistent_facets()));
  statistics.set("sites", double(stars.size()));
  fcm::MeditMesh mesh = aniso::merged_mesh(stars, statistics);
  long collapses = 0, flips = 0, moves = 0;
  for (int round = 0; round < cl.parameters.optimization_rounds; ++round) {
    print_progress("optimize", round, cl.parameters.optimization_rounds, "collapses, flips and smoothing in the metric");
    collapses += aniso::collapse_short_edges(mesh, *field, 2);
    flips += aniso::flip_in_metric(mesh, *field, 3);
    moves += aniso::smooth_in_metric(mesh, *field, domain, 2);
  }
  statistics.set("optimization_collapses", double(collapses));
  statistics.set("optimization_flips", double(flips));
  statistics.set("optimization_moves", double(moves));
  statistics.set("vertices", double(mesh.vertex_count()));
  statistics.set("tets", double(mesh.tetrahedron_count()));
  for (int rule = aniso::surface_ball; rule < aniso::rule_count; ++rule) {
    std::string key = aniso::insertions_key(aniso::Rule(rule));
    statistics.set(key, double(report.insertions[rule]));
    statistics.set(key + "_on_patch", double(report.on_patch[rule]));
    statistics.set(key + "_on_crease", double(report.on_crease[rule]));
  }
  statistics.set("insertions_traded_for_facet", double(report.traded));
  statistics.set("abandoned_cells", double(report.abandoned));
  statistics.set("pick_valid_fallbacks", double(report.pick_fallbacks));
  statistics.set("stale_cells_rebuilt", double(report.stale_cells));
  aniso::add_metric_statistics(mesh, *field, statistics);
  fcm::add_quality_statistics(mesh, statistics);
  print_progress("write", 0, 1, "writing " + cl.files[1]);
  fcm::write_medit(cl.files[1], mesh);
  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  statistics.set("time_initialize", seconds(started, initialized));
  statistics.set("time_refine", seconds(initialized, refined));
  statistics.set("time_total", seconds(started, clock::now()));
  print_stats(statistics);
  if (report.limit_reached) {
    return report_error("limit", "--max-vertices " + std::to_string(cl.parameters.max_vertices) +
                                     " reached; the partial mesh was written", kLimit);
  }
  return kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return guarded_main(kUsage, [&] {
    CommandLine cl = parse(argc, argv);
    if (cl.version) {
      // The "fcm-tet" family prefix and exchange version are what core/native_runner checks.
      std::printf("fcm-aniso %s exchange=2\n", FCM_ANISO_VERSION);
      return int(kSuccess);
    }
    return run(cl);
  });
}
