find_package(doctest 2.4 REQUIRED)
find_package(tinyobjloader REQUIRED)

# --- Unit tests: one doctest file per header (test/<path>.cpp mirrors include/coart/<path>.hpp),
# linked into one runner; ctest runs each file's cases as its own test.
file(GLOB_RECURSE COART_UNIT_TESTS CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
     "${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp")
list(FILTER COART_UNIT_TESTS EXCLUDE REGEX "^(consumer|fuzz|data|audio)/|_not_a_|_compile_fail\\.cpp$")
if(NOT TARGET coart_npz)
  list(FILTER COART_UNIT_TESTS EXCLUDE REGEX "^io/npz\\.cpp$")
endif()
add_executable(coart_tests main.cpp ${COART_UNIT_TESTS})
# Unity batches: the test files of a folder instantiate the same templates (the readers, learning,
# EM-PCA, the model types); compiled together, each instantiation is compiled once per batch.
if(COART_UNITY_BUILD)
  set_target_properties(coart_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${COART_UNITY_BATCH})
endif()
target_link_libraries(coart_tests PRIVATE coart_dev_lib doctest::doctest tinyobjloader::tinyobjloader coart_dev_flags)
if(TARGET coart_npz)
  target_link_libraries(coart_tests PRIVATE coart_npz)
endif()
target_compile_definitions(coart_tests PRIVATE COART_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(test_file IN LISTS COART_UNIT_TESTS)
  string(REGEX REPLACE "\\.cpp$" "" test_name "${test_file}")
  add_test(NAME unit/${test_name} COMMAND coart_tests --source-file=*${test_file} --no-intro
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(unit/${test_name} PROPERTIES LABELS unit)
endforeach()
# ctest starts the longest tests first (COST; a fresh build has no timings of its own yet)
set_tests_properties(unit/learn/fit_blends PROPERTIES COST 20)

# --- coart/audio (libsndfile, libsamplerate, PocketSphinx): its own runner, so the rest of the unit
# tests do not link the C libraries.
file(GLOB COART_AUDIO_TESTS CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
     "${CMAKE_CURRENT_SOURCE_DIR}/audio/*.cpp")
add_executable(coart_audio_tests main.cpp ${COART_AUDIO_TESTS})
target_link_libraries(coart_audio_tests PRIVATE coart::audio coart_dev_lib doctest::doctest coart_dev_flags)
target_compile_definitions(coart_audio_tests PRIVATE COART_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           COART_MODEL="${PROJECT_SOURCE_DIR}/examples/assets/default.coart")
foreach(test_file IN LISTS COART_AUDIO_TESTS)
  string(REGEX REPLACE "\\.cpp$" "" test_name "${test_file}")
  add_test(NAME unit/${test_name} COMMAND coart_audio_tests --source-file=*${test_file} --no-intro
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(unit/${test_name} PROPERTIES LABELS "unit;audio")
endforeach()
set_tests_properties(unit/audio/sphinx PROPERTIES COST 15)

# --- Each public header compiles on its own (generated translation units; the build is the check).
if(COART_HEADER_CHECKS)
  file(GLOB_RECURSE COART_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include"
       "${PROJECT_SOURCE_DIR}/include/coart/*.hpp")
  # not detail headers, nor the umbrellas (coart/coart.hpp, coart/synth.hpp, ...), which only
  # include headers checked here (the consumer tests compile coart/coart.hpp, which includes them all)
  list(FILTER COART_PUBLIC_HEADERS EXCLUDE REGEX "/detail/|^coart/(coart|eval|io|learn|synth)\\.hpp$")
  if(NOT TARGET coart_npz)
    list(FILTER COART_PUBLIC_HEADERS EXCLUDE REGEX "/npz\\.hpp$")
  endif()
  set(COART_HEADER_TUS)
  set(COART_AUDIO_HEADER_TUS)
  foreach(header IN LISTS COART_PUBLIC_HEADERS)
    string(MAKE_C_IDENTIFIER "${header}" tu)
    set(tu_path "${CMAKE_CURRENT_BINARY_DIR}/headers/${tu}.cpp")
    file(CONFIGURE OUTPUT "${tu_path}" CONTENT "#include <${header}>\n#include <${header}>  // include guard\n")
    if(header MATCHES "^coart/audio/")
      list(APPEND COART_AUDIO_HEADER_TUS "${tu_path}")
    else()
      list(APPEND COART_HEADER_TUS "${tu_path}")
    endif()
  endforeach()
  add_library(coart_header_check OBJECT ${COART_HEADER_TUS})
  target_link_libraries(coart_header_check PRIVATE coart_dev_lib coart_dev_flags)
  if(TARGET coart_npz)
    target_link_libraries(coart_header_check PRIVATE coart_npz)
  endif()
  target_compile_options(coart_header_check PRIVATE -O0)
  add_library(coart_audio_header_check OBJECT ${COART_AUDIO_HEADER_TUS})
  target_link_libraries(coart_audio_header_check PRIVATE coart::audio coart_dev_lib coart_dev_flags)
  target_compile_options(coart_audio_header_check PRIVATE -O0)
endif()

# --- The folders of include/coart are layers: a header that includes one above its own fails
# (and coart/synth.hpp must not pull in learning or JSON).
add_test(NAME layers/include_order
         COMMAND ${CMAKE_COMMAND} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers/include_order PROPERTIES LABELS unit)

# --- Functions short enough to read: none over 80 lines in the library or the tool
# (scripts/long-functions lists them, longest first).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME style/long_functions
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/long-functions
                   ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/examples/coart)
  set_tests_properties(style/long_functions PROPERTIES LABELS unit)
endif()

# --- Compile-fail: misuse stops with coart's message.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
# coart_compile_fail(NAME SOURCE EXPECT [MAX_LINES N] [NO_SECOND_ERROR]): SOURCE must not compile
# and its errors must say EXPECT; MAX_LINES bounds the errors' length (compile_fail.cmake),
# NO_SECOND_ERROR requires the message to be the only error.
function(coart_compile_fail name source expect)
  cmake_parse_arguments(cf "NO_SECOND_ERROR" "MAX_LINES" "" ${ARGN})
  set(flags -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include -I${_eigen_inc}
            -I${Boost_INCLUDE_DIRS})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  if(cf_MAX_LINES)
    add_test(NAME compile_fail/${name}
             COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DFLAGS=${flags}" -DSOURCE=${src}
                     -DEXPECT=${expect} -DMAX_LINES=${cf_MAX_LINES}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail.cmake)
    set_tests_properties(compile_fail/${name} PROPERTIES LABELS unit)
    return()
  endif()
  add_test(NAME compile_fail/${name} COMMAND ${CMAKE_CXX_COMPILER} ${flags} ${src})
  set_tests_properties(compile_fail/${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}"
                       LABELS unit)
  if(cf_NO_SECOND_ERROR)
    set_tests_properties(compile_fail/${name} PROPERTIES FAIL_REGULAR_EXPRESSION "error:.*error:")
  endif()
endfunction()
coart_compile_fail(not_a_key_shape core/concepts_not_a_key_shape.cpp "coart: NOT_A_KEY_SHAPE")
coart_compile_fail(render_not_a_segment synth/render_not_a_segment.cpp "IS_NOT_A_SEGMENT")
coart_compile_fail(render_not_a_key_shape synth/render_not_a_key_shape.cpp IS_NOT_A_KEY_SHAPE
                   MAX_LINES 12)
coart_compile_fail(model_two_degrees model/model_two_degrees_compile_fail.cpp
                   "coart: MODEL_TAKES_ONE_DEGREE_OPTION" NO_SECOND_ERROR)
# No lifetime trap: a planner or a stream refuses a temporary it would keep a reference to.
coart_compile_fail(planner_temporary_model synth/planner_temporary_model_compile_fail.cpp
                   the_model_must_outlive_the_planner MAX_LINES 10)
coart_compile_fail(stream_temporary_keys synth/stream_temporary_keys_compile_fail.cpp
                   the_key_set_must_outlive_the_stream MAX_LINES 10)
# Concepts checked at the type, with coart's message and no cascade from inside.
coart_compile_fail(planner_diphone_policy synth/planner_diphone_policy_compile_fail.cpp
                   "IS_NOT_A_PLAN_POLICY (it needs a copy constructor" MAX_LINES 12)
coart_compile_fail(key_shape_no_default synth/key_shape_no_default_compile_fail.cpp
                   "IS_NOT_A_KEY_SHAPE: make K default-constructible" MAX_LINES 36)
# coart::precompiled and a program built with other assertion settings do not link together.
# (Built with this build's flags, so that a sanitizer build links its runtime as the library does.)
if(TARGET coart_precompiled)
  separate_arguments(_build_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS}")
  set(_other_asserts_flags -std=c++20 -O0 -DNDEBUG -DCOART_PRECOMPILED -I${PROJECT_SOURCE_DIR}/include
                           -I${_eigen_inc} -I${Boost_INCLUDE_DIRS} ${_build_flags}
                           -o ${CMAKE_CURRENT_BINARY_DIR}/precompiled_other_asserts)
  add_test(NAME compile_fail/precompiled_other_asserts
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DFLAGS=${_other_asserts_flags}"
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/core/precompiled_other_asserts_compile_fail.cpp
                   "-DLIBS=$<TARGET_FILE:coart_precompiled>" -DEXPECT=precompiled_built_without_asserts
                   -DMAX_LINES=12 -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail.cmake)
  set_tests_properties(compile_fail/precompiled_other_asserts PROPERTIES LABELS unit)
endif()

# --- Consumer builds: add_subdirectory, FetchContent from a local path, install + find_package.
# Release with this build's Release flags (scripts/test's -O1; CMake's -O3 by default).
set(_consumer_args -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
                   "-DCMAKE_CXX_FLAGS_RELEASE=${CMAKE_CXX_FLAGS_RELEASE}"
                   -DCOART_SOURCE_DIR=${PROJECT_SOURCE_DIR})
set(_consumer_bin "${CMAKE_CURRENT_BINARY_DIR}/consumer")
foreach(kind add_subdirectory fetchcontent)
  add_test(NAME consumer/${kind}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/${kind}
                   -DBINARY=${_consumer_bin}/${kind} "-DARGS=${_consumer_args}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/build_and_run.cmake)
  set_tests_properties(consumer/${kind} PROPERTIES LABELS consumer)
endforeach()
add_test(NAME consumer/install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_consumer_bin}/prefix)
set_tests_properties(consumer/install PROPERTIES FIXTURES_SETUP coart_installed LABELS consumer)
# find_package: the installed package; key_shapes: key shapes of the consumer's own types (a Hana
# struct, a non-Eigen mesh), from the bundled model; precompiled: the installed coart::precompiled.
set(_consumer_kinds find_package key_shapes)
if(COART_PRECOMPILED)
  list(APPEND _consumer_kinds precompiled)
endif()
foreach(kind IN LISTS _consumer_kinds)
  add_test(NAME consumer/${kind}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/${kind}
                   -DBINARY=${_consumer_bin}/${kind}
                   "-DARGS=${_consumer_args};-DCMAKE_PREFIX_PATH=${_consumer_bin}/prefix"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/build_and_run.cmake)
  set_tests_properties(consumer/${kind} PROPERTIES FIXTURES_REQUIRED coart_installed LABELS consumer
                                                   COST 20)
endforeach()
