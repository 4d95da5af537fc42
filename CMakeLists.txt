cmake_minimum_required(VERSION 3.25)
project(vnstack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Release at -O2 by default: debug information was about a third of a test
# program's compile time (roundtrip_test: 27 s with -g, 19 s without), and CI
# builds everything on two cores.  Configure with
# -DCMAKE_BUILD_TYPE=RelWithDebInfo to debug.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags" FORCE)
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags" FORCE)

option(VN_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(VN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VN_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(VN_BENCHMARKS "Build Google Benchmark programs" ON)
# The test areas (folders of tests/) to build; empty = all.  The sanitized CI
# run uses "protocol" only: see scripts/test.
set(VN_TEST_AREAS "" CACHE STRING "Semicolon-separated test areas to build (empty: all)")

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(VN_WERROR)
  add_compile_options(-Werror)
endif()
if(VN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VN_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++ (see scripts/fuzz)")
  endif()
  # Everything gets coverage instrumentation and ASan/UBSan, so the fuzzers
  # see inside vn_protocol; only the fuzzer binaries link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
if(VN_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

set(VN_DATA_DIR "${CMAKE_SOURCE_DIR}/data" CACHE PATH "Where the shipped model data lives")

enable_testing()
include(GoogleTest)

add_subdirectory(lcmtypes)
add_subdirectory(driver)
add_subdirectory(estimator)
add_subdirectory(calib)
add_subdirectory(tools)
add_subdirectory(tests)
