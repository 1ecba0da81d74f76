#pragma once
// Typed error for everything the user can get wrong: the file, the parameters, or the geometry.
// The mesher never aborts on user input; it throws this and main() maps the kind to an exit code.
#include <stdexcept>
#include <string>

namespace fcm {

enum class InputErrorKind {
  file,       // unreadable or malformed file (exit 3)
  parameter,  // invalid command-line parameter (exit 3)
  geometry,   // the surface is not a valid PSC (exit 2)
};

class InputError : public std::runtime_error {
 public:
  InputError(InputErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  InputErrorKind kind() const { return kind_; }

 private:
  InputErrorKind kind_;
};

}  // namespace fcm
