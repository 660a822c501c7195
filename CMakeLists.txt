cmake_minimum_required(VERSION 3.21)

# The version is written once, in include/coart/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/coart/version.hpp" _coart_version_lines
     REGEX "^#define COART_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _coart_version_lines)
  string(REGEX MATCH "COART_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)" _ "${_line}")
  set(_coart_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()
project(coart VERSION ${_coart_MAJOR}.${_coart_MINOR}.${_coart_PATCH}
        DESCRIPTION "Compact speech co-articulation models: learn from motion capture, synthesize speech animation"
        LANGUAGES CXX)

option(COART_BUILD_TESTS "Build coart's tests" ${PROJECT_IS_TOP_LEVEL})
option(COART_BUILD_EXAMPLES "Build coart's examples and the coart tool" ${PROJECT_IS_TOP_LEVEL})
option(COART_BUILD_BENCHMARKS "Build coart's Google Benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(COART_BUILD_FUZZERS "Build the libFuzzer harnesses (clang)" OFF)
option(COART_INSTALL "Generate coart's install rules" ${PROJECT_IS_TOP_LEVEL})
option(COART_UNITY_BUILD "Compile coart's tests and tool in unity batches (several sources a translation unit): a clean build with a third less CPU time" ON)
set(COART_UNITY_BATCH 6 CACHE STRING "Unit-test files per unity batch")
option(COART_HEADER_CHECKS "Compile each public header alone (a build-time check that it is self-contained; CI runs it)" OFF)
option(COART_PRECOMPILED "Build coart::precompiled, the static library of the pipeline's heavy functions (coart/core/precompiled.hpp); coart's own tool, tests and examples use it" ON)
option(COART_WITH_NPZ "The tool and tests read .npz motion (NumPy zip archives) with libzip" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

include(GNUInstallDirs)

add_library(coart INTERFACE)
add_library(coart::coart ALIAS coart)
target_include_directories(coart INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(coart INTERFACE cxx_std_20)
target_link_libraries(coart INTERFACE Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json)

# coart/io/npz.hpp needs libzip (Debian: libzip-dev); the library target does not. coart_npz is
# coart plus libzip, for the tool, tests and fuzzers (and any target that includes npz.hpp).
if(COART_WITH_NPZ AND (COART_BUILD_TESTS OR COART_BUILD_EXAMPLES OR COART_BUILD_FUZZERS))
  # by pkg-config: Debian's libzip CMake package fails without the zipcmp/zipmerge tools
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
  add_library(coart_npz INTERFACE)
  target_link_libraries(coart_npz INTERFACE coart PkgConfig::LIBZIP)
  target_compile_definitions(coart_npz INTERFACE COART_HAVE_NPZ=1)
endif()

# coart::audio: the headers in coart/audio/ (reading speech audio, aligning and recognizing its
# phones) and the C libraries they call: libsndfile, libsamplerate, PocketSphinx (pkg-config).
# Not part of coart::coart; coart's tool and tests need it.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COART_AUDIO_LIBS QUIET IMPORTED_TARGET sndfile samplerate pocketsphinx sphinxbase)
endif()
if(COART_AUDIO_LIBS_FOUND)
  add_library(coart_audio INTERFACE)
  add_library(coart::audio ALIAS coart_audio)
  target_link_libraries(coart_audio INTERFACE coart PkgConfig::COART_AUDIO_LIBS)
elseif(COART_BUILD_TESTS OR COART_BUILD_EXAMPLES)
  message(FATAL_ERROR "coart's tool and tests need libsndfile, libsamplerate and PocketSphinx "
                      "(pkg-config modules sndfile samplerate pocketsphinx sphinxbase): run scripts/setup")
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

# Flags for coart's own targets only (never on the interface). CI adds -Werror from the command line.
add_library(coart_dev_flags INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(coart_dev_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                   -Wno-sign-conversion)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 false positive on "literal" + std::string at -O3 (GCC bug 105651).
  target_compile_options(coart_dev_flags INTERFACE -Wno-restrict)
endif()

# Checks in coart's own programs: the library's preconditions (COART_ASSERT) are on.
target_compile_definitions(coart_dev_flags INTERFACE COART_ENABLE_ASSERTS)

# coart::precompiled (optional): coart with the pipeline's heavy functions compiled once, into a
# static library, and only declared in every translation unit that links it (libigl's
# IGL_STATIC_LIBRARY is the model; coart/core/precompiled.hpp says how). The sources are the
# bodies beside the headers, include/coart/<layer>/<name>.cpp, each with the instantiations it
# compiles. coart_dev_lib is what coart's own targets link.
if(COART_PRECOMPILED)
  file(GLOB COART_PRECOMPILED_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/include/coart/*/*.cpp")
  add_library(coart_precompiled STATIC ${COART_PRECOMPILED_SOURCES})
  add_library(coart::precompiled ALIAS coart_precompiled)
  set_target_properties(coart_precompiled PROPERTIES EXPORT_NAME precompiled)
  target_link_libraries(coart_precompiled PUBLIC coart PRIVATE $<BUILD_INTERFACE:coart_dev_flags>)
  target_compile_definitions(coart_precompiled PUBLIC COART_PRECOMPILED)
  # Its preconditions are checked (COART_ASSERT), and so in every program that links it: the two
  # must agree (core/error.hpp), so the setting is public, whatever the program's NDEBUG.
  target_compile_definitions(coart_precompiled PUBLIC COART_ENABLE_ASSERTS)
  if(NOT PROJECT_IS_TOP_LEVEL)  # built only for a target that links it
    set_target_properties(coart_precompiled PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
  add_library(coart_dev_lib ALIAS coart_precompiled)
else()
  add_library(coart_dev_lib ALIAS coart)
endif()

if(COART_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp" PATTERN "*.cpp")
  install(TARGETS coart EXPORT coartTargets)
  if(COART_PRECOMPILED AND PROJECT_IS_TOP_LEVEL)
    install(TARGETS coart_precompiled EXPORT coartTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  install(EXPORT coartTargets NAMESPACE coart:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/coart)
  # The package config: find coart's dependencies, then its exported target.
  file(WRITE "${PROJECT_BINARY_DIR}/coartConfig.cmake" [=[
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(Boost 1.74)
find_dependency(nlohmann_json 3.10)
include("${CMAKE_CURRENT_LIST_DIR}/coartTargets.cmake")
]=])
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/coartConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/coartConfig.cmake" "${PROJECT_BINARY_DIR}/coartConfigVersion.cmake"
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/coart)
endif()

if(COART_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(COART_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()
if(COART_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(COART_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
