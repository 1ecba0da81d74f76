// libFuzzer target: the bytes are a MEDIT .mesh file. The reader, and when it parses the PSC
// construction and validation (no meshing), must either succeed or throw fcm::InputError.
// Any other exception, a crash, a leak or undefined behaviour is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fcm/input_error.h"
#include "fcm/medit_mesh.h"
#include "fcm/mesher.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fcm::MeditMesh mesh = fcm::parse_medit(text, "fuzz.mesh");
    fcm::validate_psc(mesh);
  } catch (const fcm::InputError&) {
    // expected rejection of a malformed file or an invalid PSC
  } catch (const std::exception& e) {
    std::fprintf(stderr, "untyped exception escaped the reader/validation: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "non-std exception escaped the reader/validation\n");
    std::abort();
  }
  return 0;
}
