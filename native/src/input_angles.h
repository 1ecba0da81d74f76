#pragma once
// The smallest angles of the input surface, which bound what any conforming mesh of it can reach
// (paper 3: the method does not handle creases subtending small angles):
//   - at a crease, the interior dihedral angle of the solid between its two patches: the tets on a
//     mesh edge of that crease have dihedral angles there adding up to the angle between its two
//     boundary triangles, which is this angle on planar patches (a curved patch's chords make it
//     wider or narrower by about chord width / 2 radius), so it bounds the mesh's smallest angle;
//   - at a corner, the angle of a patch between two creases (a cusp where a circle is tangent to
//     a line is nearly 0): every boundary triangle of that patch at the corner has an angle at
//     most this, and the facet criteria can only be met by refining towards the corner until the
//     min-size guard stops.
// Measured on the tessellation, so a crease between curved patches reads a little wider or
// narrower than the CAD angle (chords).
#include <vector>

#include "psc.h"

namespace fcm {

struct InputAngles {
  double crease_angle = 180;  // degrees, smallest interior dihedral angle at a crease segment
  int crease = 0;             // its crease id (0: no crease)
  // Per crease id, the interior dihedral angle of its segments farthest from 180 (a tangent
  // crease, e.g. where a fillet meets its faces, stays near 180).
  std::vector<double> crease_angles;
  double corner_angle = 360;  // degrees, smallest angle of a patch at a corner between two creases
  int corner = 0;             // its B-rep vertex index (0: no corner)
};

InputAngles smallest_input_angles(const Psc& psc);

}  // namespace fcm
