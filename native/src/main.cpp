// fcm-tet command line: the contract is native/README.md. Everything is caught here: user errors
// become exit codes 2 or 3 with one ERROR line, anything else exit 1; nothing aborts.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fcm/command_line.h"
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"

namespace {

using namespace fcm::cli;

const char* kUsage =
    "usage: fcm-tet INPUT.mesh OUTPUT.mesh --max-size H [--min-size H] [--min-size-field-fraction F]\n"
    "               [--facet-distance E]\n"
    "               [--facet-radius-edge R] [--radius-edge-ratio R] [--seed N] [--max-vertices N]\n"
    "               [--mode refine|refine-then-optimize|interleaved] [--batches half|independent-sets]\n"
    "               [--nodt-iterations N]\n"
    "               [--sliver-bound DEG] [--perturbation-tries N] [--lock-interval MIN,MAX]\n"
    "               [--local-sizes FILE]   (lines 'Solid|Face|Edge|Vertex INDEX SIZE')\n"
    "               [--size-field BACKGROUND.mesh SIZES.sol]   (a size per background vertex)\n"
    "       fcm-tet --validate INPUT.mesh\n"
    "       fcm-tet --version\n";

struct CommandLine {
  bool version = false;
  bool validate_only = false;
  std::vector<std::string> files;
  fcm::MeshParameters parameters;
};

CommandLine parse(int argc, char** argv) {
  CommandLine cl;
  bool has_max_size = false;
  for (int a = 1; a < argc; ++a) {
    std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if (a + 1 >= argc) parameter_error(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--version") {
      cl.version = true;
    } else if (arg == "--validate") {
      cl.validate_only = true;
    } else if (arg == "--max-size") {
      cl.parameters.max_size = parse_positive(arg, value());
      has_max_size = true;
    } else if (arg == "--min-size") {
      cl.parameters.min_size = parse_positive(arg, value());
    } else if (arg == "--min-size-field-fraction") {
      cl.parameters.min_size_field_fraction = parse_number(arg, value());
    } else if (arg == "--facet-distance") {
      cl.parameters.facet_distance = parse_positive(arg, value());
    } else if (arg == "--facet-radius-edge") {
      cl.parameters.facet_radius_edge = parse_number(arg, value());
    } else if (arg == "--radius-edge-ratio") {
      cl.parameters.radius_edge_ratio = parse_number(arg, value());
    } else if (arg == "--seed") {
      cl.parameters.seed = static_cast<unsigned>(parse_count(arg, value()));
    } else if (arg == "--max-vertices") {
      cl.parameters.max_vertices = parse_count(arg, value());
    } else if (arg == "--mode") {
      cl.parameters.mode = parse_choice<fcm::MeshMode>(arg, value(), {{"refine", fcm::MeshMode::refine},
                                                       {"refine-then-optimize", fcm::MeshMode::refine_then_optimize},
                                                       {"interleaved", fcm::MeshMode::interleaved}});
    } else if (arg == "--batches") {
      cl.parameters.batches = parse_choice<fcm::BatchRule>(arg, value(), {{"half", fcm::BatchRule::half_vertex_count},
                                                          {"independent-sets", fcm::BatchRule::independent_sets}});
    } else if (arg == "--nodt-iterations") {
      cl.parameters.nodt_iterations = static_cast<int>(parse_count(arg, value()));
    } else if (arg == "--perturbation-tries") {
      cl.parameters.perturbation_tries = static_cast<int>(parse_count(arg, value()));
    } else if (arg == "--sliver-bound") {
      cl.parameters.sliver_bound = parse_number(arg, value());
    } else if (arg == "--lock-interval") {
      std::string text = value();
      std::size_t comma = text.find(',');
      if (comma == std::string::npos) parameter_error("--lock-interval expects MIN,MAX in degrees, got '" + text + "'");
      cl.parameters.lock_min_dihedral = parse_number(arg, text.substr(0, comma).c_str());
      cl.parameters.lock_max_dihedral = parse_number(arg, text.substr(comma + 1).c_str());
    } else if (arg == "--local-sizes") {
      cl.parameters.local_sizes = fcm::read_local_sizes(value());
    } else if (arg == "--size-field") {
      const std::string background = value();  // two values, taken in order
      cl.parameters.size_field = fcm::read_size_field(background, value());
    } else if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(kSuccess);
    } else if (arg.size() > 1 && arg[0] == '-' && arg[1] == '-') {
      parameter_error("unknown option " + arg);
    } else {
      cl.files.push_back(arg);
    }
  }
  if (cl.version) return cl;
  if (cl.validate_only) {
    if (cl.files.size() != 1) parameter_error("--validate takes exactly one INPUT.mesh");
  } else {
    if (cl.files.size() != 2) parameter_error("expected INPUT.mesh and OUTPUT.mesh");
    if (!has_max_size) parameter_error("--max-size is required");
  }
  return cl;
}

int run(int argc, char** argv) {
  CommandLine cl = parse(argc, argv);
  if (cl.version) {
    std::printf("fcm-tet %s exchange=2\n", FCM_VERSION);
    return kSuccess;
  }
  if (!cl.validate_only) fcm::resolve_parameters(cl.parameters);  // parameter errors before reading
  print_progress("read", 0, 1, cl.files[0]);
  fcm::MeditMesh surface = fcm::read_medit(cl.files[0]);
  if (cl.validate_only) {
    fcm::validate_psc(surface);
    print_progress("validate", 1, 1, "valid PSC");
    return kSuccess;
  }
  fcm::MeshResult result = fcm::generate_tetrahedral_mesh(surface, cl.parameters, print_progress);
  print_progress("write", 0, 1, cl.files[1]);
  fcm::write_medit(cl.files[1], result.volume);
  bool limit = result.status == fcm::MeshStatus::limit_reached;
  print_stats(result.statistics, {{"status", limit ? "limit" : "success"}, {"mode", fcm::mode_name(cl.parameters.mode)}});
  if (limit)
    return report_error("limit", "--max-vertices " + std::to_string(cl.parameters.max_vertices) +
                                     " reached; the partial mesh was written", kLimit);
  return kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return guarded_main(kUsage, [&] { return run(argc, argv); });
}
