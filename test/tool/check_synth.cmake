# ctest: the best settings beat both baselines on the held-out split (issue 5's bar), and
# `coart synth` writes curves for the whole take, refusing bad input without writing anything.
#   cmake -DCOART=<tool> -DDATA=<test/data> -DOUT=<dir> -P check_synth.cmake
set(beat "${DATA}/beat-reamey-26-103/26_reamey_0_103_103_head")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND ${COART} learn --motion ${beat}.json --align ${beat}.TextGrid --range 0:39.9 --lag 0.15
                        -o ${OUT}/best.coart OUTPUT_QUIET RESULT_VARIABLE rc)
execute_process(COMMAND ${COART} eval --model ${OUT}/best.coart --motion ${beat}.json --align ${beat}.TextGrid
                        --range 39.9:51 --json OUTPUT_VARIABLE ev RESULT_VARIABLE rc2)
if(rc OR rc2)
  message(FATAL_ERROR "coart learn/eval (best) failed: ${ev}")
endif()
string(JSON keys GET "${ev}" keys)
foreach(metric rmse bilabial)
  string(JSON l GET "${ev}" methods learned ${metric})
  string(JSON lin GET "${ev}" methods linear ${metric})
  string(JSON cm GET "${ev}" methods cohen_massaro ${metric})
  if(NOT l LESS lin OR NOT l LESS cm)
    message(FATAL_ERROR "best settings (${keys} keys): learned ${metric} ${l} is not below linear ${lin} and Cohen-Massaro ${cm}")
  endif()
  message(STATUS "best, ${metric}: learned ${l}, linear ${lin}, Cohen-Massaro ${cm}")
endforeach()

# synth: CSV and JSON for the whole take at 60 fps (0 .. 51.0 s: 3061 frames)
execute_process(COMMAND ${COART} synth --model ${OUT}/best.coart --phones ${beat}.TextGrid -o ${OUT}/take.csv --json
                OUTPUT_VARIABLE s RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "coart synth failed: ${s}")
endif()
string(JSON frames GET "${s}" frames)
file(STRINGS ${OUT}/take.csv lines)
list(LENGTH lines n)
list(GET lines 0 header)
if(NOT frames EQUAL 3061 OR NOT n EQUAL 3062 OR NOT header MATCHES "^time,.*jawOpen.*mouthClose")
  message(FATAL_ERROR "synth CSV: ${frames} frames, ${n} lines, header ${header}")
endif()
execute_process(COMMAND ${COART} synth --model ${OUT}/best.coart --phones ${beat}.TextGrid -o ${OUT}/take.json
                        --fps 30 --gain PP=1.2 OUTPUT_QUIET RESULT_VARIABLE rc)
file(READ ${OUT}/take.json j)
string(JSON jn LENGTH "${j}" frames)
string(JSON wn LENGTH "${j}" weights)
string(JSON k0 GET "${j}" key_shapes 0)
if(rc OR NOT jn EQUAL 1531 OR NOT wn EQUAL 1531 OR NOT k0 STREQUAL "sil")
  message(FATAL_ERROR "synth JSON: rc ${rc}, ${jn} frames, ${wn} weight rows, first key ${k0}")
endif()

# bad input: a clear message naming the file, a failing exit code, no output file
file(WRITE ${OUT}/bad-keys.json "{\"keys\": {\"QQ\": {\"jawOpen\": 1}}}")
file(REMOVE ${OUT}/never.csv)
execute_process(COMMAND ${COART} synth --model ${OUT}/best.coart --phones ${beat}.TextGrid --keys ${OUT}/bad-keys.json
                        -o ${OUT}/never.csv ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0 OR NOT err MATCHES "bad-keys.json: keys.QQ" OR EXISTS ${OUT}/never.csv)
  message(FATAL_ERROR "bad key file: rc ${rc}, message '${err}'")
endif()
execute_process(COMMAND ${COART} synth --model ${OUT}/best.coart --phones ${beat}.TextGrid -o ${OUT}/never.fbx
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0 OR NOT err MATCHES "unknown output format")
  message(FATAL_ERROR "bad output name: rc ${rc}, message '${err}'")
endif()
message(STATUS "synth: ${frames} frames at 60 fps, ${jn} at 30 fps")
