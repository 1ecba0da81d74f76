// A weighted point that hides the one unweighted vertex inside its ball leaves the vertex count as
// it was; RestrictedDelaunay::insert must still return the new vertex with its info, and the next
// insertion (which starts its walk from the last inserted vertex) must work. Checked for many
// interior vertices of the refined bracket.
// Usage: fcm_hiding_insert_test INPUT.mesh MAX_SIZE
#include <cmath>
#include <cstdio>
#include <vector>

#include "refined_mesh.h"

int main(int argc, char** argv) {
  const auto [psc, max_size] = fcm_test::psc_and_size(argc, argv);
  fcm_test::RefinedMesh mesh(psc, max_size);
  fcm::RestrictedDelaunay& rd = mesh.rd;
  const fcm::RegularTriangulation& tr = rd.triangulation();
  std::vector<fcm::VertexHandle> interior;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    if (v->info().dimension == fcm::VertexDimension::interior) interior.push_back(v);
  int checked = 0;
  for (std::size_t k = 0; k < interior.size() && checked < 20; k += 7) {
    fcm::VertexHandle u = interior[k];
    const double nearest = std::sqrt(CGAL::squared_distance(fcm::position(fcm_test::nearest_neighbour(tr, u)), fcm::position(u)));
    const fcm::Point centre = fcm::position(u) + fcm::Vector(0.01 * nearest, 0, 0);
    const std::size_t before = rd.number_of_vertices();
    fcm::VertexInfo info;
    info.dimension = fcm::VertexDimension::interior;
    info.feature = 7;
    std::vector<fcm::CellHandle> fresh;
    fcm::VertexHandle v = rd.insert(fcm::WeightedPoint(centre, 0.09 * nearest * nearest), info, fresh);
    if (rd.number_of_vertices() != before) continue;  // it hid no vertex or several: not this case
    ++checked;
    if (v == fcm::VertexHandle() || v->info().feature != 7 || v->info().id == 0 || fresh.empty()) {
      std::printf("FAILED: the point that hid vertex %d came back without its vertex, info or cells\n", int(k));
      return 1;
    }
    fresh.clear();
    const fcm::Point next = centre + fcm::Vector(0, 0.5 * nearest, 0);
    if (rd.insert(fcm::WeightedPoint(next, 0), info, fresh) == fcm::VertexHandle() || !tr.is_valid()) {
      std::printf("FAILED: the insertion after the hiding one failed or broke the triangulation\n");
      return 1;
    }
  }
  if (checked < 5) {
    std::printf("FAILED: only %d insertions hid exactly one vertex; the test checks nothing\n", checked);
    return 1;
  }
  std::printf("OK: %d insertions that hid one vertex each returned their vertex\n", checked);
  return 0;
}
