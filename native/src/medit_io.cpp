// MEDIT ASCII .mesh reader and writer. The reader treats the file as hostile: every count, index
// and coordinate is checked, and every problem becomes an InputError naming the line.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"

namespace fcm {
namespace {

class Tokenizer {
 public:
  Tokenizer(std::string text, std::string path) : text_(std::move(text)), path_(std::move(path)) {}

  // Next whitespace-separated token, skipping '#' comments; empty at end of file.
  std::string next() {
    skip_blanks_and_comments();
    std::size_t begin = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  // True once only blanks and comments are left.
  bool exhausted() {
    skip_blanks_and_comments();
    return pos_ >= text_.size();
  }

  long long next_integer(const char* what) {
    std::string token = next();
    if (token.empty()) fail(std::string("file ends while reading ") + what);
    errno = 0;
    char* end = nullptr;
    long long value = std::strtoll(token.c_str(), &end, 10);
    if (errno != 0 || *end != '\0') fail(std::string("expected an integer for ") + what + ", got '" + token + "'");
    return value;
  }

  double next_real(const std::string& what) {
    std::string token = next();
    if (token.empty()) fail("file ends while reading " + what);
    char* end = nullptr;
    double value = std::strtod(token.c_str(), &end);
    if (*end != '\0') fail("expected a number for " + what + ", got '" + token + "'");
    if (!std::isfinite(value)) fail("non-finite value '" + token + "' for " + what);
    return value;
  }

  // A count can never exceed what the remaining bytes could hold (2 bytes per number at least).
  std::size_t next_count(const char* section, int numbers_per_entry) {
    long long count = next_integer(section);
    if (count < 0) fail(std::string("negative count in section ") + section);
    std::size_t remaining = text_.size() - pos_;
    // Divide rather than multiply: count * numbers_per_entry wraps for counts near 2^62.
    if (static_cast<unsigned long long>(count) > (remaining / 2 + 1) / numbers_per_entry)
      fail(std::string("count ") + std::to_string(count) + " in section " + section +
           " exceeds what the rest of the file holds (truncated file?)");
    return static_cast<std::size_t>(count);
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(InputErrorKind::file, path_ + ":" + std::to_string(line()) + ": " + message);
  }

 private:
  void skip_blanks_and_comments() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  int line() const {
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + pos_, '\n'));
  }

  std::string text_;
  std::string path_;
  std::size_t pos_ = 0;
};

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads `count` entries of `index_count` 1-based indices and one ref each; indices become 0-based.
void read_indexed_section(Tokenizer& in, const char* section, int index_count, std::vector<int>& indices,
                          std::vector<int>* refs) {
  std::size_t count = in.next_count(section, index_count + (refs ? 1 : 0));
  indices.reserve(indices.size() + count * index_count);
  for (std::size_t e = 0; e < count; ++e) {
    for (int k = 0; k < index_count; ++k) {
      long long index = in.next_integer(section);
      if (index < 1 || index > std::numeric_limits<int>::max())
        in.fail(std::string("index ") + std::to_string(index) + " out of range in section " + section);
      indices.push_back(static_cast<int>(index - 1));
    }
    if (refs) {
      long long ref = in.next_integer(section);
      if (ref < std::numeric_limits<int>::min() || ref > std::numeric_limits<int>::max())
        in.fail(std::string("ref out of range in section ") + section);
      refs->push_back(static_cast<int>(ref));
    }
  }
}

// "patch inner outer" triples: ids, not vertex indices, so they stay as written (>= 0).
void read_patch_subdomains(Tokenizer& in, std::vector<int>& triples) {
  std::size_t count = in.next_count("PatchSubdomains", 3);
  triples.reserve(triples.size() + 3 * count);
  for (std::size_t e = 0; e < 3 * count; ++e) {
    long long id = in.next_integer("PatchSubdomains");
    if (id < 0 || id > std::numeric_limits<int>::max())
      in.fail("patch or subdomain id " + std::to_string(id) + " out of range in section PatchSubdomains");
    triples.push_back(static_cast<int>(id));
  }
}

void check_indices(const Tokenizer& in, const std::vector<int>& indices, std::size_t vertex_count,
                   const char* section) {
  for (int index : indices)
    if (static_cast<std::size_t>(index) >= vertex_count)
      in.fail(std::string("section ") + section + " refers to vertex " + std::to_string(index + 1) +
              " but the file has " + std::to_string(vertex_count) + " vertices");
}

std::string read_whole_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(InputErrorKind::file, "cannot open '" + path + "'");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

}  // namespace

MeditMesh read_medit(const std::string& path) { return parse_medit(read_whole_file(path), path); }

MeditMesh parse_medit(const std::string& text, const std::string& source_name) {
  Tokenizer in(text, source_name);

  MeditMesh mesh;
  bool seen_version = false, seen_end = false;
  for (std::string token = in.next(); !token.empty(); token = in.next()) {
    std::string keyword = lowercase(token);
    if (keyword == "meshversionformatted") {
      long long version = in.next_integer("MeshVersionFormatted");
      if (version < 1 || version > 2) in.fail("unsupported MeshVersionFormatted " + std::to_string(version));
      seen_version = true;
    } else if (keyword == "dimension") {
      if (in.next_integer("Dimension") != 3) in.fail("only Dimension 3 is supported");
    } else if (keyword == "vertices") {
      std::size_t count = in.next_count("Vertices", 4);
      mesh.points.reserve(3 * count);
      mesh.point_refs.reserve(count);
      for (std::size_t v = 0; v < count; ++v) {
        for (int k = 0; k < 3; ++k) mesh.points.push_back(in.next_real("Vertices"));
        long long ref = in.next_integer("Vertices");
        if (ref < std::numeric_limits<int>::min() || ref > std::numeric_limits<int>::max())
          in.fail("vertex ref out of range");
        mesh.point_refs.push_back(static_cast<int>(ref));
      }
    } else if (keyword == "triangles") {
      read_indexed_section(in, "Triangles", 3, mesh.triangles, &mesh.triangle_refs);
    } else if (keyword == "edges") {
      read_indexed_section(in, "Edges", 2, mesh.edges, &mesh.edge_refs);
    } else if (keyword == "tetrahedra") {
      read_indexed_section(in, "Tetrahedra", 4, mesh.tetrahedra, &mesh.tetrahedron_refs);
    } else if (keyword == "corners") {
      read_indexed_section(in, "Corners", 1, mesh.corners, nullptr);
    } else if (keyword == "patchsubdomains") {
      read_patch_subdomains(in, mesh.patch_subdomains);
    } else if (keyword == "end") {
      seen_end = true;
      break;
    } else {
      in.fail("unknown or unsupported section '" + token + "'");
    }
  }
  if (!seen_version) in.fail("missing 'MeshVersionFormatted' header (not a MEDIT ASCII file?)");
  if (!seen_end) in.fail("missing 'End' keyword (truncated file?)");
  std::size_t n = mesh.vertex_count();
  check_indices(in, mesh.triangles, n, "Triangles");
  check_indices(in, mesh.edges, n, "Edges");
  check_indices(in, mesh.tetrahedra, n, "Tetrahedra");
  check_indices(in, mesh.corners, n, "Corners");
  return mesh;
}

namespace {
// Skips tokens up to `keyword` (case-insensitive); false at the end of the file.
bool skip_to_section(Tokenizer& in, const std::string& keyword) {
  for (std::string token = in.next(); !token.empty(); token = in.next())
    if (lowercase(token) == keyword) return true;
  return false;
}
}  // namespace

std::vector<double> read_medit_vertices(const std::string& path) {
  Tokenizer in(read_whole_file(path), path);
  if (!skip_to_section(in, "vertices")) throw InputError(InputErrorKind::file, path + " has no Vertices section");
  std::size_t count = in.next_count("Vertices", 4);
  std::vector<double> points;
  points.reserve(3 * count);
  for (std::size_t v = 0; v < count; ++v) {
    for (int k = 0; k < 3; ++k) points.push_back(in.next_real("Vertices"));
    in.next_integer("Vertices");  // the ref
  }
  return points;
}

int solution_components(SolutionType type) {
  switch (type) {
    case SolutionType::scalar: return 1;
    case SolutionType::vector: return 3;
    case SolutionType::symmetric_tensor: return 6;
  }
  return 0;
}

std::vector<double> read_sol_at_vertices(const std::string& path, SolutionType type, std::size_t vertex_count,
                                         const std::string& mesh_path) {
  if (vertex_count == 0) throw InputError(InputErrorKind::file, mesh_path + " has no vertices to carry " + path);
  Tokenizer in(read_whole_file(path), path);
  // The header (MeshVersionFormatted, Dimension) and any other section before it are skipped.
  if (!skip_to_section(in, "solatvertices"))
    throw InputError(InputErrorKind::file, path + " has no SolAtVertices section");
  // Compared with the background's count before any allocation, so a hostile count costs nothing.
  long long count = in.next_integer("the SolAtVertices count");
  long long fields = in.next_integer("the SolAtVertices field count");
  long long found_type = fields == 1 ? in.next_integer("the SolAtVertices field type") : 0;
  const std::string wanted = "1 " + std::to_string(static_cast<int>(type));
  if (fields != 1 || found_type != static_cast<int>(type))
    in.fail("SolAtVertices must hold one field of type " + std::to_string(static_cast<int>(type)) + " (\"" + wanted +
            "\"), got \"" + std::to_string(fields) + (fields == 1 ? " " + std::to_string(found_type) : "") + "\"");
  if (count < 0 || static_cast<unsigned long long>(count) != vertex_count)
    in.fail("SolAtVertices holds " + std::to_string(count) + " values but " + mesh_path + " has " +
            std::to_string(vertex_count) + " vertices");
  const int components = solution_components(type);
  std::vector<double> values;
  values.reserve(vertex_count * components);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const std::string what = "vertex " + std::to_string(v + 1) + " of SolAtVertices";
    for (int k = 0; k < components; ++k) {
      if (in.exhausted()) in.fail("truncated: the file ends in the values of " + what);
      values.push_back(in.next_real(what));
    }
  }
  return values;
}

namespace {
void write_section(std::FILE* out, const char* name, const std::vector<int>& indices, const std::vector<int>* refs,
                   int per_entry) {
  std::size_t count = indices.size() / per_entry;
  if (count == 0) return;
  std::fprintf(out, "%s\n%zu\n", name, count);
  for (std::size_t e = 0; e < count; ++e) {
    for (int k = 0; k < per_entry; ++k) std::fprintf(out, "%d ", indices[e * per_entry + k] + 1);
    if (refs) std::fprintf(out, "%d", (*refs)[e]);
    std::fputc('\n', out);
  }
}
}  // namespace

void write_medit(const std::string& path, const MeditMesh& mesh) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw InputError(InputErrorKind::file, "cannot write '" + path + "'");
  std::fprintf(out, "MeshVersionFormatted 2\nDimension 3\nVertices\n%zu\n", mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    std::fprintf(out, "%.17g %.17g %.17g %d\n", mesh.points[3 * v], mesh.points[3 * v + 1], mesh.points[3 * v + 2],
                 mesh.point_refs[v]);
  write_section(out, "Tetrahedra", mesh.tetrahedra, &mesh.tetrahedron_refs, 4);
  write_section(out, "Triangles", mesh.triangles, &mesh.triangle_refs, 3);
  write_section(out, "Edges", mesh.edges, &mesh.edge_refs, 2);
  write_section(out, "Corners", mesh.corners, nullptr, 1);
  if (!mesh.patch_subdomains.empty()) {
    std::fprintf(out, "PatchSubdomains\n%zu\n", mesh.patch_subdomain_count());
    for (std::size_t e = 0; e < mesh.patch_subdomain_count(); ++e)
      std::fprintf(out, "%d %d %d\n", mesh.patch_subdomains[3 * e], mesh.patch_subdomains[3 * e + 1],
                   mesh.patch_subdomains[3 * e + 2]);
  }
  std::fprintf(out, "End\n");
  bool failed = std::ferror(out) != 0;
  if (std::fclose(out) != 0 || failed) throw InputError(InputErrorKind::file, "error while writing '" + path + "'");
}

}  // namespace fcm
