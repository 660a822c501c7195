# libFuzzer harnesses (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DCOART_BUILD_FUZZERS=ON.
# .ci/run builds them with ASan + UBSan and runs each for a bounded time over test/fuzz/corpus/<name>;
# every crash found becomes a file in test/fuzz/crashes/, which the replay test below keeps running.
set(COART_FUZZERS c3d est textgrid beat_json model gltf npy)
if(TARGET coart_npz)
  list(APPEND COART_FUZZERS npz)
endif()
foreach(name IN LISTS COART_FUZZERS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE coart::coart)
  if(name STREQUAL "npz")
    target_link_libraries(fuzz_${name} PRIVATE coart_npz)
  endif()
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
