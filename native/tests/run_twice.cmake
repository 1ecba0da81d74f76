# Determinism: runs fcm-tet twice on INPUT with ARGS (a ;-list) and fails unless the two outputs
# are byte-identical. Usage: cmake -DFCM_TET=... -DINPUT=... -DOUT=prefix -DARGS="a;b" -P run_twice.cmake
foreach(run 1 2)
  execute_process(COMMAND ${FCM_TET} ${INPUT} ${OUT}.${run}.mesh ${ARGS}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fcm-tet run ${run} failed with ${rc}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}.1.mesh ${OUT}.2.mesh RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "two runs with the same input, options and seed wrote different files: ${OUT}.1.mesh ${OUT}.2.mesh")
endif()
