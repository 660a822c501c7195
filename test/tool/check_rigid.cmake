# ctest: `coart learn --rigid` removes the head's rigid motion from a marker take before PCA.
# The synthetic take (make_marker_take) has one degree of freedom in the mouth, the opening, and
# a head that turns and moves: without --rigid the PCA needs dimensions for the head, with it one.
#   cmake -DCOART=<tool> -DMAKE_TAKE=<make_marker_take> -DOUT=<dir> -P check_rigid.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND ${MAKE_TAKE} ${OUT} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "make_marker_take failed")
endif()
set(take --motion ${OUT}/head.trc --align ${OUT}/head.lab --lag 0
         --channels "ULip.*,LLip.*,LCorner.*,RCorner.*,Chin.*")
function(learn out_var model)
  execute_process(COMMAND ${COART} learn ${take} ${ARGN} -o ${OUT}/${model} --json
                  OUTPUT_VARIABLE s ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(rc OR NOT EXISTS ${OUT}/${model})
    message(FATAL_ERROR "coart learn ${ARGN} failed: ${err}")
  endif()
  string(JSON dims GET "${s}" pca_dims)
  set(${out_var} ${dims} PARENT_SCOPE)
endfunction()
learn(kept kept.coart)
learn(removed auto.coart --rigid auto)
learn(named named.coart --rigid LFHD,RFHD,LBHD,RBHD)
if(NOT kept GREATER_EQUAL 3 OR NOT removed EQUAL 1 OR NOT named EQUAL 1)
  message(FATAL_ERROR "PCA dimensions: ${kept} with the head's motion (expected >= 3), "
                      "${removed} with --rigid auto, ${named} with the markers named (expected 1)")
endif()
file(READ ${OUT}/auto.coart a HEX)
file(READ ${OUT}/named.coart n HEX)
if(NOT a STREQUAL n)
  message(FATAL_ERROR "--rigid auto did not choose the four head markers")
endif()
# a marker the take does not have: an error naming it and the file, and no model
execute_process(COMMAND ${COART} learn ${take} --rigid LFHD,Nose,RBHD -o ${OUT}/never.coart
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0 OR NOT err MATCHES "no marker 'Nose'.*head.trc" OR EXISTS ${OUT}/never.coart)
  message(FATAL_ERROR "a missing rigid marker: rc ${rc}, message '${err}'")
endif()
execute_process(COMMAND ${COART} learn ${take} --rigid LFHD -o ${OUT}/never.coart
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0 OR NOT err MATCHES "at least 2 markers" OR EXISTS ${OUT}/never.coart)
  message(FATAL_ERROR "one rigid marker: rc ${rc}, message '${err}'")
endif()
message(STATUS "PCA dimensions: ${kept} with the head's motion, ${removed} without it")
