find_package(benchmark REQUIRED)
# Google Benchmarks, one file per hot path, each beside a reference measured in the same run.
file(GLOB COART_BENCHES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(bench_file IN LISTS COART_BENCHES)
  get_filename_component(name "${bench_file}" NAME_WE)
  add_executable(bench_${name} ${bench_file})
  target_link_libraries(bench_${name} PRIVATE coart::coart benchmark::benchmark_main)
  target_compile_options(bench_${name} PRIVATE -O3)
endforeach()
