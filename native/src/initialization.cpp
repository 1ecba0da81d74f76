#include "initialization.h"

#include <algorithm>
#include <map>

namespace fcm {

VertexHandle insert_protecting_ball(RestrictedDelaunay& rd, CreaseProtection& protection, int ball,
                                    std::vector<CellHandle>& fresh) {
  const ProtectingBall& b = protection.balls()[ball];
  VertexInfo info;
  info.dimension = b.dimension;
  info.feature = b.feature;
  info.ball = ball;
  VertexHandle v = rd.insert(WeightedPoint(b.center, b.radius * b.radius), info, fresh);
  protection.set_vertex(ball, v);
  return v;
}

void initialize_mesh(RestrictedDelaunay& rd, CreaseProtection& protection, double max_size) {
  std::vector<CellHandle> fresh;  // the refinement scans every cell once initialization is done
  // Eight far points first: every cell near the domain is then finite, so every dual edge that
  // matters is a segment. They are far enough that no cell through them is needed in the output.
  const CGAL::Bbox_3& box = rd.domain().bbox();
  Point center((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
  double half = 2 * std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()}) + max_size;
  VertexInfo far;
  far.dimension = VertexDimension::far;
  for (int corner = 0; corner < 8; ++corner) {
    Vector offset((corner & 1 ? half : -half), (corner & 2 ? half : -half), (corner & 4 ? half : -half));
    rd.insert(WeightedPoint(center + offset, 0), far, fresh);
  }

  for (std::size_t b = 0; b < protection.balls().size(); ++b)
    insert_protecting_ball(rd, protection, static_cast<int>(b), fresh);

  // One seed per patch (its largest triangle's centroid) so that no patch can be missed by the
  // restricted Delaunay triangulation, whatever the protection looks like.
  const Psc& psc = rd.domain().psc();
  std::map<int, std::size_t> largest_triangle;
  for (std::size_t t = 0; t < psc.triangles.size(); ++t) {
    auto [it, inserted] = largest_triangle.emplace(psc.triangle_patch[t], t);
    if (!inserted && psc.triangles[t].squared_area() > psc.triangles[it->second].squared_area()) it->second = t;
  }
  for (auto [patch, t] : largest_triangle) {
    const Triangle& tri = psc.triangles[t];
    Point seed = CGAL::centroid(tri[0], tri[1], tri[2]);
    if (rd.nearest_power_vertex(seed).second <= 0) continue;  // covered by a protecting ball
    VertexInfo info;
    info.dimension = VertexDimension::patch;
    info.feature = patch;
    rd.insert(WeightedPoint(seed, 0), info, fresh);
  }
}

}  // namespace fcm
