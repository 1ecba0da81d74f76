#pragma once
// The one Delaunay triangulation type of fcm-aniso: points carry a site (or background vertex) id.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

namespace aniso {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using IdDelaunay = CGAL::Delaunay_triangulation_3<
    Kernel, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>>>;

}  // namespace aniso
