#pragma once
// What fcm-tet and fcm-aniso share on their command lines (the contract is native/README.md):
// option parsing that refuses bad values with a parameter error, the PROGRESS and STATS lines on
// stdout, and the guard that turns every exception into one ERROR line and an exit code, so that
// nothing aborts.
#include <functional>
#include <initializer_list>
#include <string>
#include <utility>

#include "fcm/input_error.h"
#include "fcm/mesher.h"

namespace fcm::cli {

enum ExitCode { kSuccess = 0, kInternal = 1, kGeometry = 2, kParameters = 3, kLimit = 4 };

[[noreturn]] void parameter_error(const std::string& message);

double parse_number(const std::string& option, const char* text);    // any finite number
double parse_positive(const std::string& option, const char* text);  // finite and > 0
double parse_non_negative(const std::string& option, const char* text);  // finite and >= 0
long parse_count(const std::string& option, const char* text);       // integer >= 0

// The value of an option taking one of a few names (--mode, --batches).
template <typename Choice>
Choice parse_choice(const std::string& option, const std::string& value,
                    std::initializer_list<std::pair<const char*, Choice>> choices) {
  std::string names;
  std::size_t index = 0;
  for (const auto& [name, choice] : choices) {
    if (value == name) return choice;
    names += index == 0 ? "" : index + 1 == choices.size() ? " or " : ", ";
    names += name;
    ++index;
  }
  parameter_error(option + " expects " + names + ", got '" + value + "'");
}

void print_progress(const std::string& phase, long done, long total, const std::string& text);

// STATS {"<label>": "<text>", ..., "<statistic>": <number>, ...}: integers exactly, others %.6g.
void print_stats(const Statistics& statistics,
                 std::initializer_list<std::pair<const char*, const char*>> labels = {});

// "ERROR <kind>: <message on one line>" on stderr; returns `code`.
int report_error(const char* kind, const std::string& message, int code);

// Runs `body` and maps what it throws to an exit code: geometry 2, parameter and file 3 (a
// parameter error also prints `usage`), out of memory and anything else 1.
int guarded_main(const char* usage, const std::function<int()>& body);

}  // namespace fcm::cli
