find_package(benchmark REQUIRED)
# Google Benchmarks, one file per hot path, each beside a reference measured in the same run.
# Built with the build's flags: scripts/bench configures its own Release (-O3) tree; in the test
# build (-O1) they are only compiled, to keep them building.
file(GLOB COART_BENCHES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(bench_file IN LISTS COART_BENCHES)
  get_filename_component(name "${bench_file}" NAME_WE)
  if(name STREQUAL "audio" AND NOT TARGET coart::audio)
    continue()  # PocketSphinx and libsndfile not found
  endif()
  add_executable(bench_${name} ${bench_file})
  target_link_libraries(bench_${name} PRIVATE coart::coart benchmark::benchmark_main)
endforeach()
if(TARGET bench_audio)  # real speech from the bundled test data
  target_link_libraries(bench_audio PRIVATE coart::audio)
  target_compile_definitions(bench_audio PRIVATE COART_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")
endif()
