# fcm-aniso on the PSCs of native/tests/make_psc.py (fixture psc_inputs of the parent tests).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(ANISO_PSC_DIR ${CMAKE_BINARY_DIR}/tests/psc)

function(aniso_check_file name input_path)
  add_test(NAME ${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_aniso.py --fcm-aniso $<TARGET_FILE:fcm-aniso>
                   --input ${input_path} --output ${CMAKE_CURRENT_BINARY_DIR}/${name}.out.mesh ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120)
endfunction()

function(aniso_check name input)
  aniso_check_file(${name} ${ANISO_PSC_DIR}/${input}.mesh ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED psc_inputs)
endfunction()

# The 10 mm cube: isotropic (h = 2) and stretched 4:1 (h = 2, 2, 0.5); zero inconsistent stars.
# Sliver refinement down to r_v 0.5 (default 0.7, the cube-linear setting) lifts the worst quality.
aniso_check(aniso_cube_isotropic cube --args "--metric 0.25,0,0,0.25,0,0.25 --sliver-min-radius 0.5"
            --expect-stat "metric_quality_min>=0.3")
aniso_check(aniso_cube_stretched cube --args "--metric 0.25,0,0,0.25,0,4"
            --expect-stat "metric_edge_share_in_range>=0.95" --expect-stat "metric_quality_min>=0.4")
# A graded field (cube-linear's 5:1 grading in z, see check_aniso.py): the stars disagree at the
# end (hundreds of inconsistent stars) and the merge must still close every cavity.
# Cells under quality 0.2 are refilled the same way (0.09 without that pass); flips and smoothing
# of the merged mesh (metric_collapse.h, metric_flips.h, metric_smoothing.h) lift the worst from
# 0.21 to 0.46. Points moved onto the boundary keep boundary_gap from the sites and the facet
# inconsistency rule is guarded by distortion (88 % of edges in range before, 94 % with).
aniso_check(aniso_cube_graded_closed cube --graded-metric --allow-inconsistent-stars
            --expect-stat "cavities_unfilled=0" --expect-stat "metric_quality_min>=0.4"
            --expect-stat "metric_edge_share_in_range>=0.93" --expect-stat "optimization_flips>=1")
# With the inconsistency rules unguarded the same field leaves edges under 0.71, which the
# collapses remove (none left to collapse with the defaults).
aniso_check(aniso_cube_graded_collapses cube --graded-metric --allow-inconsistent-stars
            --args "--inconsistency-max-distortion 100"
            --expect-stat "cavities_unfilled=0" --expect-stat "optimization_collapses>=1")
# The L prism (reflex crease) used to run past 120 s; now it ends in about a second, with
# inconsistent stars at the reflex crease whose cavities the merge closes (cones where the
# Delaunay cells of the cavity miss a hole face).
aniso_check(aniso_l_prism_closed l_prism --args "--metric 0.25,0,0,0.25,0,0.25" --allow-inconsistent-stars
            --expect-stat "cavities_unfilled=0" --expect-stat "metric_quality_min>=0.4")
# Without the optimization of the merged mesh the same prism keeps cells under 0.25.
aniso_check(aniso_l_prism_unoptimized l_prism --args "--metric 0.25,0,0,0.25,0,0.25 --optimization-rounds 0"
            --allow-inconsistent-stars --expect-stat "metric_quality_min<=0.25")
# The washer (a bore: a concave curved patch, as issue 4's plate) at sizes 4, 4, 1 on its 3 mm
# thickness: cells cutting across the bore left open cavities (volume 27 % short) until surface
# points went under their boundary faces (now the rules of the restricted boundary facets).
aniso_check(aniso_washer_closed washer --args "--metric 0.0625,0,0,0.0625,0,1" --allow-inconsistent-stars
            --expect-stat "cavities_unfilled=0")
# The cylinder (curved patch): with the centroid test two triangulations of one curved-surface
# quad met there (4 open boundary edges); restricted facets close it.
aniso_check(aniso_cylinder_closed cylinder --args "--metric 0.25,0,0,0.25,0,0.25"
            --expect-stat "cavities_unfilled=0")
# Issue 4's plate with a hole (FreeCAD's tessellation of 100 x 40 x 3 mm, r = 8) at sizes 4, 4, 1:
# closed, every boundary triangle's vertices on its patch, the restricted facets consistent.
aniso_check_file(aniso_plate_hole_closed ${CMAKE_SOURCE_DIR}/tests/data/plate_hole.mesh
                 --args "--metric 0.0625,0,0,0.0625,0,1 --seed 0"
                 --expect-stat "cavities_unfilled=0" --expect-stat "boundary_triangles_off_patch=0"
                 --expect-stat "restricted_facets_inconsistent=0")
# The same plate under issue 4's result metric (CalculiX stresses of the max_size 8 mesh, relative
# error 0.05, sizes up to 8 mm): two cavities at the hole's rim, through the thickness, that no
# vertex metric closes (their hole faces come from stars of different metrics) stayed open, 31
# boundary triangles off the surface; the advancing front (cavity_front.h) closes them.
aniso_check_file(aniso_plate_result_metric_closed ${CMAKE_SOURCE_DIR}/tests/data/plate_hole.mesh
                 --args "--metric-sol ${CMAKE_SOURCE_DIR}/tests/data/plate_hole_result_metric.mesh ${CMAKE_SOURCE_DIR}/tests/data/plate_hole_result_metric.sol --seed 0"
                 --allow-inconsistent-stars
                 --expect-stat "cavities_unfilled=0" --expect-stat "boundary_triangles_off_surface=0"
                 --expect-stat "boundary_triangles_off_patch=0")
# The same plate at relative error 0.03 (seed 1): stars of different metrics left caps at the hole,
# cells with three faces on the bore spanning its two rims, and a triangle on the bottom face took
# the side face its dual crossed next to their crease (the tet10 of both turned over when curved);
# the merge peels the caps (a cap also fails check_aniso.py) and gives each triangle a patch
# holding its vertices.
aniso_check_file(aniso_plate_result_metric_no_caps ${CMAKE_SOURCE_DIR}/tests/data/plate_hole.mesh
                 --args "--metric-sol ${CMAKE_SOURCE_DIR}/tests/data/plate_hole_result_metric_003.mesh ${CMAKE_SOURCE_DIR}/tests/data/plate_hole_result_metric_003.sol --seed 1"
                 --allow-inconsistent-stars
                 --expect-stat "cavities_unfilled=0" --expect-stat "surface_caps_peeled>=1"
                 --expect-stat "boundary_triangles_off_patch=0")
# The 20 x 5 x 5 beam of tests/test_anisotropic_result_metric.py under its result metric at
# relative error 0.02 (seed 1): inconsistent cells that fit face to face folded over accepted
# ones, and the cavity between them (44 of 500 mm3) had no fill; the merge now refuses cells
# that overlap accepted ones in volume.
aniso_check_file(aniso_beam_result_metric_closed ${CMAKE_SOURCE_DIR}/tests/data/beam.mesh
                 --args "--metric-sol ${CMAKE_SOURCE_DIR}/tests/data/beam_result_metric_002.mesh ${CMAKE_SOURCE_DIR}/tests/data/beam_result_metric_002.sol --seed 1"
                 --allow-inconsistent-stars
                 --expect-stat "cavities_unfilled=0" --expect-stat "inconsistent_cells_overlapping>=1")
# Bad metrics are parameter errors (exit 3) naming what is wrong.
aniso_check(aniso_metric_not_spd cube --args "--metric 1,2,0,1,0,1" --expect-exit 3 --expect-message "not positive definite")
aniso_check(aniso_metric_count cube --args "--metric 1,0,0,1" --expect-exit 3 --expect-message "6 numbers")
aniso_check(aniso_two_metrics cube --args "--metric 1,0,0,1,0,1 --metric-sol a.mesh a.sol" --expect-exit 3 --expect-message "exactly one")

# The exact overlap test of the merge (cell_overlap.h).
add_executable(aniso_cell_overlap_test cell_overlap_test.cpp ../src/cell_overlap.cpp)
target_include_directories(aniso_cell_overlap_test PRIVATE ../src)
target_link_libraries(aniso_cell_overlap_test PRIVATE CGAL::CGAL Eigen3::Eigen)
target_compile_definitions(aniso_cell_overlap_test PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
add_test(NAME aniso_cell_overlap COMMAND aniso_cell_overlap_test)
