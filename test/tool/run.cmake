# run(<command...>): the command must exit 0; its stdout is left in ${last_output}.
# Included by the test/tool/check_*.cmake scripts that share it.
function(run)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE o ERROR_VARIABLE e RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${o}\n${e}")
  endif()
  set(last_output "${o}" PARENT_SCOPE)
endfunction()
