// 3-2 flips (flips.h) on three tetrahedra around the axis ab of a triangular bipyramid whose
// apexes are `height` above and below its equilateral ring: tall, the three needles become two
// better tetrahedra; flat, they stay; a different subdomain, a triangle on ab or two boundary
// triangles on one new tetrahedron forbid the flip if one is curved. The bipyramid stands for a piece of a larger
// mesh: only the triangles a case adds are boundary.
// Usage: fcm_flips_test
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "flips.h"
#include "geometry_types.h"

namespace {

int failures = 0;
const auto flat = [](int) { return false; };
const auto curved = [](int) { return true; };
void check(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAILED: %s\n", what);
    ++failures;
  }
}

// Vertices: 0 = a (below), 1 = b (above), 2..4 the ring.
fcm::MeditMesh bipyramid(double height) {
  fcm::MeditMesh mesh;
  mesh.points = {0, 0, -height, 0, 0, height};
  for (int k = 0; k < 3; ++k) mesh.points.insert(mesh.points.end(), {std::cos(2 * M_PI * k / 3), std::sin(2 * M_PI * k / 3), 0});
  mesh.point_refs.assign(5, 0);
  for (int k = 0; k < 3; ++k) {
    int c = 2 + k, d = 2 + (k + 1) % 3;
    mesh.tetrahedra.insert(mesh.tetrahedra.end(), {0, 1, c, d});  // positive: the ring turns counter-clockwise
    mesh.tetrahedron_refs.push_back(1);
  }
  return mesh;
}

double volume(const fcm::MeditMesh& mesh, std::size_t t) {
  fcm::Point p[4];
  for (int k = 0; k < 4; ++k) {
    const double* x = &mesh.points[3 * mesh.tetrahedra[4 * t + k]];
    p[k] = fcm::Point(x[0], x[1], x[2]);
  }
  return CGAL::volume(p[0], p[1], p[2], p[3]);
}

}  // namespace

int main() {
  fcm::MeditMesh tall = bipyramid(1.5);
  tall.triangles = {0, 3, 2, 1, 2, 3};  // one outer triangle on each side: a boundary to keep
  tall.triangle_refs = {1, 1};
  double before = 0;
  for (std::size_t t = 0; t < tall.tetrahedron_count(); ++t) before += volume(tall, t);
  check(before > 0, "the test's tetrahedra are positively oriented");
  check(fcm::improve_by_flips(tall, flat) == 1, "the tall bipyramid flips once");
  check(tall.tetrahedron_count() == 2, "two tetrahedra are left");
  double after = 0;
  bool positive = true;
  for (std::size_t t = 0; t < tall.tetrahedron_count(); ++t) {
    after += volume(tall, t);
    positive = positive && volume(tall, t) > 0;
  }
  check(positive && std::abs(after - before) < 1e-12 * before, "they fill the same volume, positively oriented");
  std::set<std::set<int>> faces;
  for (std::size_t t = 0; t < tall.tetrahedron_count(); ++t)
    for (int k = 0; k < 4; ++k)
      faces.insert({tall.tetrahedra[4 * t + (k + 1) % 4], tall.tetrahedra[4 * t + (k + 2) % 4], tall.tetrahedra[4 * t + (k + 3) % 4]});
  bool boundary_kept = true;
  for (std::size_t t = 0; t < tall.triangle_count(); ++t)
    boundary_kept = boundary_kept && faces.count({tall.triangles[3 * t], tall.triangles[3 * t + 1], tall.triangles[3 * t + 2]});
  check(boundary_kept, "every boundary triangle is a face of a tetrahedron");

  fcm::MeditMesh flat_pyramid = bipyramid(0.3);
  check(fcm::improve_by_flips(flat_pyramid, flat) == 0 && flat_pyramid.tetrahedron_count() == 3, "the flat bipyramid does not flip");

  fcm::MeditMesh two_solids = bipyramid(1.5);
  two_solids.tetrahedron_refs[0] = 2;
  check(fcm::improve_by_flips(two_solids, flat) == 0, "tetrahedra of different subdomains do not flip");

  fcm::MeditMesh interface = bipyramid(1.5);
  interface.triangles.insert(interface.triangles.end(), {0, 1, 2});
  interface.triangle_refs.push_back(7);
  check(fcm::improve_by_flips(interface, flat) == 0, "an edge of a boundary or interface triangle is kept");

  fcm::MeditMesh cap = bipyramid(1.5);
  cap.triangles = {0, 3, 2, 0, 4, 3};  // both would bound the new tetrahedron below the ring
  cap.triangle_refs = {1, 1};
  check(fcm::improve_by_flips(cap, curved) == 0, "no new tetrahedron gets two triangles of a curved boundary");
  fcm::MeditMesh corner = bipyramid(1.5);
  corner.triangles = cap.triangles;
  corner.triangle_refs = cap.triangle_refs;
  check(fcm::improve_by_flips(corner, flat) == 1, "two flat boundary triangles on one new tetrahedron are fine");

  std::printf("%s\n", failures ? "flips test FAILED" : "flips test passed");
  return failures ? 1 : 0;
}
