// The --size-field interpolation (background_sizes.h): a linear size on a jittered 4 x 4 x 4 grid
// is reproduced inside the hull whatever the cell, the nearest sample's size is used outside it,
// and coplanar samples give the nearest sample's size everywhere.
// Usage: fcm_background_sizes_test
#include <cmath>
#include <cstdio>

#include "background_sizes.h"

namespace {

int failures = 0;
void check(bool ok, const char* what, double got, double expected) {
  if (!ok) {
    std::printf("FAILED: %s: got %.17g, expected %.17g\n", what, got, expected);
    ++failures;
  }
}

double linear_size(double x, double y, double z) { return 1 + 0.5 * x + 0.25 * y + 0.125 * z; }

}  // namespace

int main() {
  fcm::SizeSamples grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        // Jittered off the lattice so the cells are not cospherical; the hull stays [0, 3]^3.
        double jitter = (i > 0 && i < 3 && j > 0 && j < 3 && k > 0 && k < 3) ? 0.1 * ((i + 2 * j + 3 * k) % 3 - 1) : 0;
        double x = i + jitter, y = j - jitter, z = k + 0.5 * jitter;
        grid.points.insert(grid.points.end(), {x, y, z});
        grid.sizes.push_back(linear_size(x, y, z));
      }
  fcm::BackgroundSizes field(grid);
  check(field.smallest() == 1, "smallest", field.smallest(), 1);
  for (double t = 0.05; t < 3; t += 0.37) {
    double x = t, y = std::fmod(2.3 * t, 3), z = std::fmod(1.7 * t + 0.4, 3);
    double got = field.at(fcm::Point(x, y, z));
    check(std::abs(got - linear_size(x, y, z)) < 1e-12, "inside the hull", got, linear_size(x, y, z));
  }
  // Outside: the nearest sample, the corner (3, 3, 3) and the face sample (0, 1, 2).
  double corner = field.at(fcm::Point(4, 5, 6));
  check(corner == linear_size(3, 3, 3), "beyond a corner", corner, linear_size(3, 3, 3));
  double face = field.at(fcm::Point(-2, 1.1, 1.9));
  check(face == linear_size(0, 1, 2), "beyond a face", face, linear_size(0, 1, 2));

  fcm::SizeSamples plane;
  plane.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  plane.sizes = {1, 2, 3, 4};
  fcm::BackgroundSizes flat(plane);
  double above = flat.at(fcm::Point(0.9, 0.8, 5));
  check(above == 4, "coplanar samples", above, 4);

  if (failures == 0) std::printf("ok: background sizes\n");
  return failures == 0 ? 0 : 1;
}
