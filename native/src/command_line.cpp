#include "fcm/command_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

namespace fcm::cli {

void parameter_error(const std::string& message) { throw InputError(InputErrorKind::parameter, message); }

namespace {
// strtod over the whole text, finite, and `accepted`; otherwise "<option> expects <what>".
template <typename Accepted>
double parse_double(const std::string& option, const char* text, const char* what, Accepted accepted) {
  char* end = nullptr;
  double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value) || !accepted(value))
    parameter_error(option + " expects " + what + ", got '" + text + "'");
  return value;
}
}  // namespace

double parse_number(const std::string& option, const char* text) {
  return parse_double(option, text, "a number", [](double) { return true; });
}

double parse_positive(const std::string& option, const char* text) {
  return parse_double(option, text, "a positive number", [](double v) { return v > 0; });
}

double parse_non_negative(const std::string& option, const char* text) {
  return parse_double(option, text, "a non-negative number", [](double v) { return v >= 0; });
}

long parse_count(const std::string& option, const char* text) {
  char* end = nullptr;
  long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0)
    parameter_error(option + " expects a non-negative integer, got '" + text + "'");
  return value;
}

void print_progress(const std::string& phase, long done, long total, const std::string& text) {
  std::printf("PROGRESS %s %ld %ld %s\n", phase.c_str(), done, std::max(done, total), text.c_str());
  std::fflush(stdout);
}

void print_stats(const Statistics& statistics, std::initializer_list<std::pair<const char*, const char*>> labels) {
  std::printf("STATS {");
  const char* separator = "";
  for (const auto& [name, text] : labels) {
    std::printf("%s\"%s\": \"%s\"", separator, name, text);
    separator = ", ";
  }
  for (const auto& [name, value] : statistics.entries()) {
    if (value == std::floor(value) && std::abs(value) < 1e15)
      std::printf("%s\"%s\": %.0f", separator, name.c_str(), value);
    else
      std::printf("%s\"%s\": %.6g", separator, name.c_str(), value);
    separator = ", ";
  }
  std::printf("}\n");
  std::fflush(stdout);
}

int report_error(const char* kind, const std::string& message, int code) {
  std::string one_line = message;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  std::fprintf(stderr, "ERROR %s: %s\n", kind, one_line.c_str());
  return code;
}

int guarded_main(const char* usage, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    switch (e.kind()) {
      case InputErrorKind::geometry:
        return report_error("geometry", e.what(), kGeometry);
      case InputErrorKind::parameter:
        return report_error("parameter", std::string(e.what()) + "\n" + usage, kParameters);
      case InputErrorKind::file:
        return report_error("file", e.what(), kParameters);
    }
  } catch (const std::bad_alloc&) {
    return report_error("internal", "out of memory; try a larger size or a smaller --max-vertices", kInternal);
  } catch (const std::exception& e) {
    return report_error("internal", e.what(), kInternal);
  } catch (...) {
    return report_error("internal", "unknown exception", kInternal);
  }
  return kInternal;
}

}  // namespace fcm::cli
