find_package(CLI11 2.1 REQUIRED)
find_package(tinyobjloader REQUIRED)

# Small programs, one per concept; each is also a test (ctest runs it; it exits non-zero when its
# result is wrong). Docs pull their snippets from these files.
foreach(example polynomial_fit nnls_weights key_shapes phones)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE coart_dev_lib coart_dev_flags)
  if(COART_BUILD_TESTS)
    add_test(NAME example/${example} COMMAND example_${example})
    set_tests_properties(example/${example} PROPERTIES LABELS example)
  endif()
endforeach()
add_executable(example_synthesize synthesize.cpp)
target_link_libraries(example_synthesize PRIVATE coart_dev_lib coart_dev_flags)
if(COART_BUILD_TESTS)
  add_test(NAME example/synthesize COMMAND example_synthesize
           ${PROJECT_SOURCE_DIR}/test/data/beat-reamey-26-103/26_reamey_0_103_103_head)
  set_tests_properties(example/synthesize PROPERTIES LABELS example)
endif()

# The coart tool (examples/coart): main.cpp, the subcommands in commands/, the functions that take
# a model type in models/ (learning, evaluation and synthesis for every type, each in its own
# source), and the helpers the commands share in shared/, all declared in tool.hpp.
set(COART_TOOL_COMMANDS_A coart/main.cpp coart/commands/inspect.cpp coart/commands/learn.cpp
                          coart/shared/inputs.cpp coart/shared/options.cpp coart/shared/files.cpp)
set(COART_TOOL_COMMANDS_B coart/shared/dataset.cpp coart/shared/lag.cpp coart/commands/eval.cpp
                          coart/shared/terminal.cpp)
set(COART_TOOL_COMMANDS_C coart/commands/synth.cpp coart/commands/rig.cpp coart/commands/say.cpp
                          coart/shared/output.cpp)
set(COART_TOOL_COMMANDS_D coart/commands/report.cpp coart/commands/align.cpp
                          coart/commands/preview.cpp)
add_executable(coart_tool ${COART_TOOL_COMMANDS_A} ${COART_TOOL_COMMANDS_B} ${COART_TOOL_COMMANDS_C}
                          ${COART_TOOL_COMMANDS_D} coart/commands/live.cpp coart/models/learn.cpp
                          coart/models/eval.cpp coart/models/synth.cpp)
target_include_directories(coart_tool PRIVATE coart)
set_target_properties(coart_tool PROPERTIES OUTPUT_NAME coart)
# Unity groups: the command files in four translation units (they share the tool's headers); each
# models/<what>.cpp alone, and commands/live.cpp (a stream for every model type).
if(COART_UNITY_BUILD)
  set_target_properties(coart_tool PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(${COART_TOOL_COMMANDS_A} PROPERTIES UNITY_GROUP commands_a)
  set_source_files_properties(${COART_TOOL_COMMANDS_B} PROPERTIES UNITY_GROUP commands_b)
  set_source_files_properties(${COART_TOOL_COMMANDS_C} PROPERTIES UNITY_GROUP commands_c)
  set_source_files_properties(${COART_TOOL_COMMANDS_D} PROPERTIES UNITY_GROUP commands_d)
endif()
# The default model and rig: share/coart beside an installed tool (found from the executable, so
# a moved prefix works), the source tree's assets for the tool in its build tree.
target_compile_definitions(coart_tool PRIVATE COART_ASSET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets"
                                              COART_BUILD_BIN_DIR="$<TARGET_FILE_DIR:coart_tool>")
if(COART_INSTALL)
  install(TARGETS coart_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES assets/default.coart assets/ict-mouth.glb assets/ict-mouth.LICENSE
                assets/distinct-shapes.json
          DESTINATION ${CMAKE_INSTALL_DATADIR}/coart)
endif()
# The player of `coart preview`: examples/player/player.js with three.js and its GLTFLoader (from
# the npm registry, pinned; scripts/setup installs them and esbuild into .cache/node), bundled by
# esbuild into one script in the build tree's share/coart, where the tool finds it as it finds
# share/coart beside an installed tool.
set(COART_NODE_MODULES "${PROJECT_SOURCE_DIR}/.cache/node/node_modules" CACHE PATH
    "node_modules with three and esbuild (scripts/setup installs them)")
set(COART_PLAYER_JS "${PROJECT_BINARY_DIR}/share/coart/coart-player.js")
if(EXISTS "${COART_NODE_MODULES}/.bin/esbuild" AND EXISTS "${COART_NODE_MODULES}/three/package.json")
  add_custom_command(OUTPUT ${COART_PLAYER_JS}
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${COART_NODE_MODULES} ${COART_NODE_MODULES}/.bin/esbuild
            ${CMAKE_CURRENT_SOURCE_DIR}/player/player.js --bundle --minify --format=iife --target=es2020
            --log-level=warning --outfile=${COART_PLAYER_JS}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/player/player.js ${COART_NODE_MODULES}/three/package.json
    COMMENT "Bundling the player (three.js, GLTFLoader, player.js)" VERBATIM)
  add_custom_target(coart_player ALL DEPENDS ${COART_PLAYER_JS})
  add_dependencies(coart_tool coart_player)
  if(COART_INSTALL)
    install(FILES ${COART_PLAYER_JS} DESTINATION ${CMAKE_INSTALL_DATADIR}/coart)
  endif()
else()
  message(WARNING "three.js and esbuild are not in ${COART_NODE_MODULES}: run scripts/setup, then "
                  "cmake again; without them `coart preview` and `report --player` have no player")
endif()
target_link_libraries(coart_tool PRIVATE coart_dev_lib coart::audio CLI11::CLI11 tinyobjloader::tinyobjloader coart_dev_flags)
if(TARGET coart_npz)
  target_link_libraries(coart_tool PRIVATE coart_npz)
endif()
if(COART_BUILD_TESTS)
  add_test(NAME tool/version COMMAND coart_tool --version)
  set_tests_properties(tool/version PROPERTIES PASS_REGULAR_EXPRESSION "^coart ${PROJECT_VERSION}\n$"
                       LABELS tool)
  add_test(NAME tool/inspect_real_data
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -P ${PROJECT_SOURCE_DIR}/test/tool/check_inspect.cmake)
  add_test(NAME tool/inspect_bad_file COMMAND coart_tool inspect ${PROJECT_SOURCE_DIR}/test/tool/check_inspect.cmake)
  set_tests_properties(tool/inspect_bad_file PROPERTIES WILL_FAIL TRUE LABELS tool)
  set_tests_properties(tool/inspect_real_data PROPERTIES LABELS tool)
  add_test(NAME tool/learn_info_sweep
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/learn_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_learn.cmake)
  set_tests_properties(tool/learn_info_sweep PROPERTIES LABELS tool)
  add_test(NAME tool/eval_best_and_synth
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/synth_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_synth.cmake)
  set_tests_properties(tool/eval_best_and_synth PROPERTIES LABELS tool)
  if(TARGET coart_npz)
    add_test(NAME tool/flame_npz_learn_eval
             COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/flame_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_flame.cmake)
    set_tests_properties(tool/flame_npz_learn_eval PROPERTIES LABELS tool)
  endif()
  # the GRID claims on a bundled subset (learns from 200 sentences: not under the sanitizers)
  add_test(NAME tool/grid_claims
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/grid_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_grid.cmake)
  set_tests_properties(tool/grid_claims PROPERTIES LABELS "tool;claims" COST 30)
  add_test(NAME tool/align_animate_speech
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/align_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_align.cmake)
  set_tests_properties(tool/align_animate_speech PROPERTIES LABELS tool)
  add_test(NAME tool/align_batch
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/align_batch_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_align_batch.cmake)
  set_tests_properties(tool/align_batch PROPERTIES LABELS tool)
  # the test rigs and a spoiled model for the tool tests
  add_executable(coart_make_test_rigs ${PROJECT_SOURCE_DIR}/test/make_test_rigs.cpp)
  target_link_libraries(coart_make_test_rigs PRIVATE coart_dev_lib coart_dev_flags)
  add_test(NAME tool/hostile_input
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DMAKE_RIGS=$<TARGET_FILE:coart_make_test_rigs>
                   -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/hostile_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_hostile.cmake)
  set_tests_properties(tool/hostile_input PROPERTIES LABELS tool)
  add_test(NAME tool/hostile_bounds
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DMAKE_RIGS=$<TARGET_FILE:coart_make_test_rigs>
                   -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/hostile_bounds_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_hostile_bounds.cmake)
  set_tests_properties(tool/hostile_bounds PROPERTIES LABELS tool COST 10)
  find_program(COART_NODE node)
  find_program(COART_CHROMIUM NAMES chromium chromium-browser)
  add_test(NAME tool/outputs_glb_say_report
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/outputs_test -DNODE=${COART_NODE}
                   -DVALIDATE=${PROJECT_SOURCE_DIR}/scripts/gltf-validate.cjs -DCHROMIUM=${COART_CHROMIUM}
                   -DRIG=${CMAKE_CURRENT_SOURCE_DIR}/assets/ict-mouth.glb
                   -P ${PROJECT_SOURCE_DIR}/test/tool/check_outputs.cmake)
  set_tests_properties(tool/outputs_glb_say_report PROPERTIES LABELS tool COST 10)
  if(TARGET coart_player AND COART_NODE AND COART_CHROMIUM)
    add_test(NAME tool/preview_player
             COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                     -DSHEET=${PROJECT_SOURCE_DIR}/docs/images/contact-sheet.lab
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/preview_test -DNODE=${COART_NODE}
                     -DCHECK=${PROJECT_SOURCE_DIR}/test/tool/player_check.cjs -DCHROMIUM=${COART_CHROMIUM}
                     -DRIG=${CMAKE_CURRENT_SOURCE_DIR}/assets/ict-mouth.glb
                     -DMODEL=${CMAKE_CURRENT_SOURCE_DIR}/assets/default.coart
                     -P ${PROJECT_SOURCE_DIR}/test/tool/check_preview.cmake)
    # COST: ctest starts the longest tests first (a fresh build has no timings of its own yet), so
    # that none is left running alone at the end
    set_tests_properties(tool/preview_player PROPERTIES LABELS tool COST 30)
  endif()
  add_test(NAME tool/rig_targets_visemes_cues
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DMAKE_RIGS=$<TARGET_FILE:coart_make_test_rigs>
                   -DDATA=${PROJECT_SOURCE_DIR}/test/data -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rig_test
                   -DNODE=${COART_NODE} -DVALIDATE=${PROJECT_SOURCE_DIR}/scripts/gltf-validate.cjs
                   -P ${PROJECT_SOURCE_DIR}/test/tool/check_rig.cmake)
  set_tests_properties(tool/rig_targets_visemes_cues PROPERTIES LABELS tool)
  # distinct shapes measured on the bundled ICT FaceKit rig's geometry
  add_executable(coart_rig_geometry ${PROJECT_SOURCE_DIR}/test/rig_geometry.cpp)
  target_link_libraries(coart_rig_geometry PRIVATE coart_dev_lib tinyobjloader::tinyobjloader coart_dev_flags)
  add_test(NAME tool/distinct_shapes_geometry
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DGEOMETRY=$<TARGET_FILE:coart_rig_geometry>
                   -DDATA=${PROJECT_SOURCE_DIR}/test/data -DICT=${CMAKE_CURRENT_SOURCE_DIR}/assets/ict-facekit-mouth.tar.xz
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shapes_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_shapes.cmake)
  set_tests_properties(tool/distinct_shapes_geometry PROPERTIES LABELS tool)
  # Rhubarb XML and DAT, Live Link Face head motion (the SMPL-X part with libzip)
  add_test(NAME tool/exports_rhubarb_live_link
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/exports_test -DNPZ=$<TARGET_EXISTS:coart_npz>
                   -P ${PROJECT_SOURCE_DIR}/test/tool/check_exports.cmake)
  set_tests_properties(tool/exports_rhubarb_live_link PROPERTIES LABELS tool)
  # coart live: played and piped recordings -> frame lines; refusals (wall-clock latency bounded
  # unless the build is a sanitizer's)
  string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" _coart_sanitized)
  if(_coart_sanitized GREATER -1)
    set(_coart_live_build sanitized)
  else()
    set(_coart_live_build timed)
  endif()
  add_test(NAME tool/live
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DSANITIZED=$<STREQUAL:${_coart_live_build},sanitized>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/live_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_live.cmake)
  set_tests_properties(tool/live PROPERTIES LABELS tool COST 10)
  if(COART_NODE)  # at the pace of speech through a pipe, every line timed
    add_test(NAME tool/live_pipe
             COMMAND ${COART_NODE} ${PROJECT_SOURCE_DIR}/test/tool/live_pipe.cjs $<TARGET_FILE:coart_tool>
                     ${PROJECT_SOURCE_DIR}/test/data/mocha-fsew0-001/fsew0_001.wav ${_coart_live_build})
    set_tests_properties(tool/live_pipe PROPERTIES LABELS tool COST 5)
  endif()
  # option suggestions, audio where text is expected, summaries, say's voices
  add_test(NAME tool/cli_messages
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DDATA=${PROJECT_SOURCE_DIR}/test/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_cli.cmake)
  set_tests_properties(tool/cli_messages PROPERTIES LABELS tool)
  # a synthetic marker take with head motion, for learn --rigid
  add_executable(coart_make_marker_take ${PROJECT_SOURCE_DIR}/test/make_marker_take.cpp)
  target_link_libraries(coart_make_marker_take PRIVATE coart_dev_flags)
  add_test(NAME tool/learn_markers_rigid
           COMMAND ${CMAKE_COMMAND} -DCOART=$<TARGET_FILE:coart_tool> -DMAKE_TAKE=$<TARGET_FILE:coart_make_marker_take>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rigid_test -P ${PROJECT_SOURCE_DIR}/test/tool/check_rigid.cmake)
  set_tests_properties(tool/learn_markers_rigid PROPERTIES LABELS tool)
  add_test(NAME tool/installed_moved
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/install_test
                   -DDATA=${PROJECT_SOURCE_DIR}/test/data -P ${PROJECT_SOURCE_DIR}/test/tool/check_install.cmake)
  set_tests_properties(tool/installed_moved PROPERTIES LABELS tool)
endif()
