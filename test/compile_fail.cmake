# Compile a file that must not compile: cmake -DCXX= -DFLAGS= -DSOURCE= -DEXPECT= -DMAX_LINES= -P
# this file (-DLIBS=: what follows the source on the command line, for a program that must not
# link). Passes when the compiler fails, its output contains EXPECT, and its errors take at
# most MAX_LINES lines (a readable message, not pages of template instantiations).
execute_process(COMMAND ${CXX} ${FLAGS} ${SOURCE} ${LIBS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled; it must not")
endif()
string(FIND "${err}" "${EXPECT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the errors do not say ${EXPECT}:\n${err}")
endif()
string(REGEX MATCHALL "\n" lines "${err}")
list(LENGTH lines n)
if(n GREATER MAX_LINES)
  message(FATAL_ERROR "${n} lines of errors, more than ${MAX_LINES}:\n${err}")
endif()
message(STATUS "${n} lines of errors, with ${EXPECT}")
