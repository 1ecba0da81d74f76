# Runs fcm-tet twice on INPUT and fails unless the two outputs are byte-identical: with ARGS (a
# ;-list) both times (determinism), or with ARGS then ARGS2 (two options that must agree).
# Usage: cmake -DFCM_TET=... -DINPUT=... -DOUT=prefix -DARGS="a;b" [-DARGS2="c;d"] -P run_twice.cmake
if(NOT DEFINED ARGS2)
  set(ARGS2 ${ARGS})
endif()
foreach(run 1 2)
  if(run EQUAL 1)
    set(run_args ${ARGS})
  else()
    set(run_args ${ARGS2})
  endif()
  execute_process(COMMAND ${FCM_TET} ${INPUT} ${OUT}.${run}.mesh ${run_args}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fcm-tet run ${run} failed with ${rc}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}.1.mesh ${OUT}.2.mesh RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "the two runs wrote different files: ${OUT}.1.mesh (${ARGS}) ${OUT}.2.mesh (${ARGS2})")
endif()
