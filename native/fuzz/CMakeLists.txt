# libFuzzer target for the MEDIT reader + PSC validation (FCM_BUILD_FUZZER=ON, clang only).
# It compiles the reader and validation sources itself, instrumented (coverage + ASan + UBSan),
# so fcm_mesher and fcm-tet stay uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FCM_BUILD_FUZZER needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

add_executable(fuzz_medit_reader fuzz_medit_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/medit_io.cpp
  ${PROJECT_SOURCE_DIR}/src/psc.cpp
  ${PROJECT_SOURCE_DIR}/src/psc_validation.cpp
)
target_include_directories(fuzz_medit_reader PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(fuzz_medit_reader PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK _USE_MATH_DEFINES)
target_compile_options(fuzz_medit_reader PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_options(fuzz_medit_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_medit_reader PRIVATE CGAL::CGAL OpenMeshCore)
