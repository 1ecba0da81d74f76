// interiors_overlap (cell_overlap.h) on tetrahedra whose answer is known: touching cells do not
// overlap, and two crossed wedges are told apart only by the plane through an edge of each.
#include <cstdio>
#include <string>

#include "cell_overlap.h"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  failures += !ok;
}

aniso::Corners shifted(aniso::Corners c, const aniso::Vec3& by) {
  for (auto& p : c) p += by;
  return c;
}

}  // namespace

int main() {
  using aniso::Vec3;
  using aniso::interiors_overlap;
  const aniso::Corners unit{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  check(interiors_overlap(unit, unit), "a cell overlaps itself");
  check(interiors_overlap(unit, shifted(unit, Vec3(0.2, 0.2, 0.2))), "a cell overlaps its shifted copy");
  check(!interiors_overlap(unit, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)}),
        "cells sharing a face from opposite sides touch only");
  check(interiors_overlap(unit, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.1, 0.1, 0.1)}),
        "cells sharing a face from the same side overlap");
  check(!interiors_overlap(unit, shifted(unit, Vec3(1, 0, 0))), "cells sharing a vertex touch only");
  // Wedges: A's top edge runs along x at z = 0, B's bottom edge along y at z = dz. No face plane
  // separates them; the plane z = dz / 2 through both edge directions does when dz > 0.
  const aniso::Corners a{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, -1), Vec3(0, 1, -1)};
  const aniso::Corners b{Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(-1, 0, 1), Vec3(1, 0, 1)};
  check(!interiors_overlap(a, shifted(b, Vec3(0, 0, 0.01))), "crossed wedges apart: an edge-edge plane separates them");
  check(!interiors_overlap(a, b), "crossed wedges whose edges meet touch only");
  check(interiors_overlap(a, shifted(b, Vec3(0, 0, -0.01))), "crossed wedges pushed together overlap");
  return failures == 0 ? 0 : 1;
}
