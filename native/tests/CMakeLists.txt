# Test inputs are generated at test time by make_psc.py; check_mesh.py runs fcm-tet on one of them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(PSC_DIR ${CMAKE_CURRENT_BINARY_DIR}/psc)

add_test(NAME make_psc COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/make_psc.py ${PSC_DIR})
set_tests_properties(make_psc PROPERTIES FIXTURES_SETUP psc_inputs)

function(fcm_check name input)
  add_test(NAME ${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_mesh.py --fcm-tet $<TARGET_FILE:fcm-tet>
                   --input ${PSC_DIR}/${input}.mesh --output ${CMAKE_CURRENT_BINARY_DIR}/${name}.out.mesh ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED psc_inputs TIMEOUT 60)
endfunction()

# Meshing at max-size ~ 1/5 of the part (and finer for the cube).
fcm_check(mesh_cube cube --args "--max-size 2")
fcm_check(mesh_cube_fine cube --args "--max-size 1 --mode refine")
fcm_check(mesh_long_box long_box --args "--max-size 2 --mode refine")
fcm_check(mesh_l_prism l_prism --args "--max-size 4")
fcm_check(mesh_cylinder cylinder --args "--max-size 2")
fcm_check(mesh_wedge wedge --args "--max-size 2")
fcm_check(mesh_plate plate --args "--max-size 2")
# Room between facing creases (protecting_balls.cpp): faces 10 wide at max-size 9 need a vertex
# between the creases; without room for it the refinement took 465 vertices and 21 s here.
fcm_check(room_long_box long_box --args "--max-size 9" --expect-stat "vertices<=250" --expect-stat "min_dihedral>=20")
# Modes (paper's comparison) and the quality the optimisation must reach (issue 3: 20 degrees).
fcm_check(mode_refine cube --args "--max-size 2 --mode refine" --expect-stat "batches=1" --expect-stat "nodt_moves=0")
fcm_check(mode_refine_then_optimize cylinder --args "--max-size 2 --mode refine-then-optimize"
          --expect-stat "boundary_caps=0" --expect-stat "min_dihedral>=10")
fcm_check(quality_cylinder cylinder --args "--max-size 2" --expect-stat "boundary_caps=0" --expect-stat "tet10_inverted=0"
          --expect-stat "min_dihedral>=20")
fcm_check(quality_wedge30 wedge --args "--max-size 2" --expect-stat "boundary_caps=0" --expect-stat "min_dihedral>=20")
fcm_check(quality_plate plate --args "--max-size 2" --expect-stat "boundary_caps=0" --expect-stat "min_dihedral>=20")
# The input's own angle bounds (input_angles.h): the 30-degree crease and the 30-degree cap corner.
fcm_check(input_angles_wedge wedge --args "--max-size 2 --mode refine" --expect-stat "psc_min_crease_angle>=29.99"
          --expect-stat "psc_min_crease_angle<=30.01" --expect-stat "psc_min_corner_angle>=29.99"
          --expect-stat "psc_min_corner_angle<=30.01")
fcm_check(mode_independent_sets cylinder --args "--max-size 2 --batches independent-sets"
          --expect-stat "boundary_caps=0" --expect-stat "independent_sets>=2" --expect-stat "min_dihedral>=20")
fcm_check(bad_batches cube --args "--max-size 2 --batches all" --expect-exit 3 --expect-message "batches expects")
fcm_check(deterministic_seed cube --args "--max-size 2 --seed 7" --expect-stat "tets_dihedral_under_5=0")
fcm_check(bad_mode cube --args "--max-size 2 --mode fast" --expect-exit 3 --expect-message "mode expects")
fcm_check(limit_reached cube --args "--max-size 0.5 --max-vertices 100" --expect-exit 4 --expect-message "max-vertices")
# Multi-solid parts: conforming interfaces, tets tagged per solid, creases shared by 3 and 4 patches,
# a finer region in one solid.
fcm_check(multi_two_boxes two_boxes --args "--max-size 2" --expect-stat "psc_subdomains=2" --expect-stat "subdomain_violations=0")
fcm_check(multi_four_boxes four_boxes --args "--max-size 2" --expect-stat "subdomain_violations=0"
          --expect-stat "crease_edges_missing=0" --expect-stat "min_dihedral>=10")
fcm_check(multi_local_size two_boxes --args "--max-size 3 --local-sizes ${CMAKE_CURRENT_SOURCE_DIR}/data/two_boxes_sizes.txt"
          --expect-stat "subdomain_violations=0" --expect-local-size "2,1.0,3.0")
fcm_check(bad_local_size two_boxes --args "--max-size 3 --local-sizes ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sizes.txt"
          --expect-exit 3 --expect-message "the input has no Solid7")
# A size field (--size-field, make_psc.py): 1 mm at x = 0 growing linearly to 6 mm at x = 100 on
# the 100 x 10 x 10 long box. No edge may be longer than the field at its midpoint (criteria.h;
# crease segments too, and the flips after extraction add no edge), so edges centred at x <= 5
# are at most 1.25 long (the fine size x 1.25; measured: 1.234). 5,793 vertices (2.6 s) against
# 47,261 (26.7 s) for the whole box at --max-size 1.
set(FIELD_ARGS "--size-field ${PSC_DIR}/field_long_box.mesh")
fcm_check(size_field_long_box long_box --args "--max-size 8 ${FIELD_ARGS} ${PSC_DIR}/field_long_box.sol"
          --expect-max-edge "5,1.2500001" --expect-stat "vertices<=8000" --expect-stat "min_dihedral>=15")
# The min_size guard follows the field locally (--min-size-field-fraction, criteria.h). A spot
# refined to 0.05 mm (field_wedge_spot) on the far side of a 3-degree wedge lowers the guard to
# 0.02 x 0.05 = 0.001 there, and the 3-degree tip keeps the guard of 0.04: the mesh is the one
# with 0.04 everywhere (3,198 vertices, 1.7 s). With 0.001 everywhere, as before the guard followed
# the field, the tip refines on: not finished after 300 s (after 100 s on 6, 10 and 15-degree
# wedges). The tip is not resolved at 0.04 either (730 topology violations), so no fcm_check.
set(WEDGE_SPOT_FIELD "--size-field;${PSC_DIR}/field_wedge_spot.mesh;${PSC_DIR}/field_wedge_spot.sol")
add_test(NAME min_size_guard_local_at_the_tip
         COMMAND ${CMAKE_COMMAND} -DFCM_TET=$<TARGET_FILE:fcm-tet> -DINPUT=${PSC_DIR}/wedge3.mesh
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/min_size_guard_local
                 "-DARGS=--max-size;2;--min-size;0.04;--min-size-field-fraction;0.02;${WEDGE_SPOT_FIELD}"
                 "-DARGS2=--max-size;2;--min-size;0.04;${WEDGE_SPOT_FIELD}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.cmake)
set_tests_properties(min_size_guard_local_at_the_tip PROPERTIES TIMEOUT 60)
# On the 30-degree wedge, a valid mesh, the guard's lowest is that fraction of the field's smallest.
fcm_check(min_size_guard_follows_field wedge
          --args "--max-size 2 --min-size 0.04 --min-size-field-fraction 0.02 --size-field ${PSC_DIR}/field_wedge_spot.mesh ${PSC_DIR}/field_wedge_spot.sol"
          --expect-stat "min_size_guard_lowest<=0.0010001" --expect-stat "min_size_guard_lowest>=0.0009999"
          --expect-stat "min_dihedral>=20")
fcm_check(bad_min_size_field_fraction cube --args "--max-size 2 --min-size-field-fraction 2" --expect-exit 3
          --expect-message "min-size-field-fraction must be in")
# Bad .sol files: exit 3, the message names the fault.
function(fcm_bad_size_field name message)
  fcm_check(bad_size_field_${name} long_box --args "--max-size 8 ${FIELD_ARGS} ${PSC_DIR}/bad_field_${name}.sol"
            --expect-exit 3 --expect-message "${message}")
endfunction()
fcm_bad_size_field(count "holds 116 values but")
fcm_bad_size_field(type "one field of type 1")
fcm_bad_size_field(truncated "truncated")
fcm_bad_size_field(negative "the size of vertex 3 is -0.5")
fcm_bad_size_field(nan "non-finite value 'nan' for vertex 7")
fcm_bad_size_field(no_section "no SolAtVertices section")
fcm_check(bad_size_field_missing long_box --args "--max-size 8 ${FIELD_ARGS} ${PSC_DIR}/missing.sol"
          --expect-exit 3 --expect-message "cannot open")
fcm_check(bad_same_sides bad_same_sides --validate --expect-exit 2 --expect-message "Face6 has subdomain 1 on both sides")
fcm_check(bad_interface_sides bad_interface_sides --validate --expect-exit 2
          --expect-message "inconsistent orientation of Solid1")

# Invalid PSC: exit 2, message names the face or edge.
fcm_check(validate_cube cube --validate)
fcm_check(bad_open bad_open --validate --expect-exit 2 --expect-message "open")
fcm_check(bad_flipped bad_flipped --validate --expect-exit 2 --expect-message "triangle 1 of Face5 is flipped")
fcm_check(bad_self_intersection bad_self_intersection --validate --expect-exit 2 --expect-message "self-intersection")
fcm_check(bad_untagged bad_untagged --validate --expect-exit 2 --expect-message "no patch tag")
fcm_check(bad_untagged_crease bad_untagged_crease --args "--max-size 2" --expect-exit 2 --expect-message "not tagged as a crease")
# Unreadable files and bad parameters: exit 3.
fcm_check(bad_truncated bad_truncated --args "--max-size 2" --expect-exit 3 --expect-message "truncated")
fcm_check(bad_nan bad_nan --args "--max-size 2" --expect-exit 3 --expect-message "non-finite")
fcm_check(bad_index bad_index --args "--max-size 2" --expect-exit 3 --expect-message "vertex 99999")
fcm_check(bad_negative_count bad_negative_count --args "--max-size 2" --expect-exit 3 --expect-message "negative count")
fcm_check(bad_max_size cube --args "--max-size -1" --expect-exit 3 --expect-message "max-size")
fcm_check(missing_file does_not_exist --args "--max-size 2" --expect-exit 3 --expect-message "cannot open")

# The same on a PSC stored in tests/data (copied from FreeCAD's tessellation of a part).
function(fcm_check_data name input)
  add_test(NAME ${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_mesh.py --fcm-tet $<TARGET_FILE:fcm-tet>
                   --input ${CMAKE_CURRENT_SOURCE_DIR}/data/${input}.mesh --output ${CMAKE_CURRENT_BINARY_DIR}/${name}.out.mesh ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 60)
endfunction()

# Determinism (same input + options + seed = byte-identical output), default mode, on real parts
# copied from the FreeCAD tessellation (tests/data). Two runs in one test, compared byte for byte.
function(fcm_twice name input)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DFCM_TET=$<TARGET_FILE:fcm-tet> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/${input}.mesh
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 60)
endfunction()
fcm_twice(deterministic_cylinder cylinder_r3_h10 --max-size 1.5 --seed 3)
fcm_twice(deterministic_bracket bracket --max-size 8 --seed 1)

# Slivers at protected crease segments split the segment (Refinement::refine_slivers): the plate
# with fillets and holes of tests/parts.py (FreeCAD's tessellation) at max-size 1.5 kept 80 tets
# under 15 degrees (min 3.9) with points inserted in them, and crashed when a split's grown ball
# covered a vertex (Refinement::remove_vertices_inside).
fcm_check_data(sliver_crease_split_plate plate_fillets_hole --args "--max-size 1.5 --min-size 0.03 --facet-distance 0.15"
               --expect-stat "sliver_crease_splits>=1" --expect-stat "min_dihedral>=20")
# Issue 4's 100 x 40 x 3 mm plate with an r = 8 hole (FreeCAD's tessellation) at max-size 2: 321
# tets under 15 degrees (min 3.24) before the crease splits, then a crash where a ball insertion hid
# exactly one vertex (RestrictedDelaunay::insert).
# Also the tail rule: batches growing by half from ~100 to 10k vertices are about 12; without it
# the NODT passes kept re-creating a bad element per batch (17 batches).
fcm_check_data(plate_hole_sliver_free plate_hole --args "--max-size 2"
               --expect-stat "min_dihedral>=20" --expect-stat "tets_dihedral_under_15<=0" --expect-stat "batches<=13")

# Tests of the library's internals: an executable per source file, linked like fcm-tet.
function(fcm_library_test target source)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
  target_compile_definitions(${target} PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK _USE_MATH_DEFINES)
  target_link_libraries(${target} PRIVATE fcm_mesher CGAL::CGAL OpenMeshCore)
endfunction()

# Algorithm 2 (independent sets of conflict regions) on the bracket, through the library.
fcm_library_test(fcm_independent_set_test independent_set_test.cpp)
add_test(NAME independent_set COMMAND fcm_independent_set_test ${CMAKE_CURRENT_SOURCE_DIR}/data/bracket.mesh 8)
set_tests_properties(independent_set PROPERTIES TIMEOUT 120)

# The surface grid gives the AABB tree's segment hits bit for bit (coarse and fine cells).
fcm_library_test(fcm_surface_grid_test surface_grid_test.cpp)
add_test(NAME surface_grid_bracket COMMAND fcm_surface_grid_test ${CMAKE_CURRENT_SOURCE_DIR}/data/bracket.mesh 8)
add_test(NAME surface_grid_bracket_fine COMMAND fcm_surface_grid_test ${CMAKE_CURRENT_SOURCE_DIR}/data/bracket.mesh 1)
add_test(NAME surface_grid_cylinder COMMAND fcm_surface_grid_test ${CMAKE_CURRENT_SOURCE_DIR}/data/cylinder_r3_h10.mesh 1.5)

# Undoing a rejected relocation by restoring its cells leaves the state of remove + insert.
fcm_library_test(fcm_relocation_undo_test relocation_undo_test.cpp)
add_test(NAME relocation_undo_bracket COMMAND fcm_relocation_undo_test ${CMAKE_CURRENT_SOURCE_DIR}/data/bracket.mesh 8)
set_tests_properties(relocation_undo_bracket PROPERTIES TIMEOUT 120)

# A weighted point hiding one vertex (the count stays) still gives its vertex, info and cells.
fcm_library_test(fcm_hiding_insert_test hiding_insert_test.cpp)
add_test(NAME hiding_insert_bracket COMMAND fcm_hiding_insert_test ${CMAKE_CURRENT_SOURCE_DIR}/data/bracket.mesh 8)
set_tests_properties(hiding_insert_bracket PROPERTIES TIMEOUT 120)

# The --size-field interpolation: linear inside the background hull, nearest sample outside.
fcm_library_test(fcm_background_sizes_test background_sizes_test.cpp)
add_test(NAME background_sizes COMMAND fcm_background_sizes_test)

# 3-2 flips of the output mesh: taken when they improve it, never across a subdomain or a boundary.
fcm_library_test(fcm_flips_test flips_test.cpp)
add_test(NAME flips_bipyramid COMMAND fcm_flips_test)
