# The tests/<area>/*_test.cc files of an area form one GoogleTest program; ctest runs each test case.
# A test links the library of its area (protocol -> vn_protocol, ...).
set(VN_TEST_LIBS_protocol vn_protocol)
set(VN_TEST_LIBS_sim vn_sim)
# nav tests may run vn-sim's physics in-process for truth (accuracy tests).
set(VN_TEST_LIBS_nav vn_nav vn_sim)
set(VN_TEST_LIBS_estimator vn_estimator vn_sim)
set(VN_TEST_LIBS_calib vn_calib vn_sim vn_driver)
set(VN_TEST_LIBS_ctl vn_ctl vn_sim)
set(VN_TEST_LIBS_report vn_report vn_sim)
set(VN_TEST_LIBS_ops vn_lcmtypes vn_protocol)
set(VN_TEST_LIBS_lcmtypes vn_lcmtypes vn_protocol)
set(VN_TEST_LIBS_driver vn_driver)
set(VN_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

file(GLOB test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
if(VN_TEST_AREAS)
  set(test_areas ${VN_TEST_AREAS})
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12's -O2 flow analysis reports std::string's own memcpy as out of
  # bounds in some tests (GCC bugs 105329, 105651: false positives inside
  # libstdc++).
  add_compile_options(-Wno-array-bounds -Wno-stringop-overflow -Wno-restrict)
endif()

# One precompiled header (GoogleTest, GoogleMock, Eigen) reused by every test
# program: parsing those headers was most of the suite's build time.
add_library(vn_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/test_pch.cc)
target_link_libraries(vn_test_pch PRIVATE GTest::gtest GTest::gmock Eigen3::Eigen)
# -pthread (it defines _REENTRANT) on the header and every test alike: LCM's
# flags bring it to some tests, and a PCH is only used under identical macros.
target_compile_options(vn_test_pch PRIVATE -pthread)
target_compile_definitions(vn_test_pch PRIVATE
  VN_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VN_BINARY_DIR="${CMAKE_BINARY_DIR}" VN_DATA_DIR="${VN_DATA_DIR}")
target_precompile_headers(vn_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>
  <Eigen/Dense> <string> <vector> <chrono> <thread> <filesystem>)

# Test support compiled once and linked into every test program: main()
# (support/test_main.cc: a <name>_test symlink runs only that file's tests)
# and the counting allocation functions of support/allocation_counter.h.
add_library(vn_test_support OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cc)
target_link_libraries(vn_test_support PRIVATE GTest::gtest GTest::gmock)
target_compile_options(vn_test_support PRIVATE -pthread)

# Programs the process tests of an area run (found at VN_BINARY_DIR).
set(VN_TEST_PROGRAMS vn-sim vn-driver vn-estimator vn-calib vnctl vn-report)
set(VN_TEST_PROGRAMS_sim vn-sim)
set(VN_TEST_PROGRAMS_lcmtypes vn_lcmtypes_jar)
foreach(area driver estimator calib ctl report ops)
  set(VN_TEST_PROGRAMS_${area} ${VN_TEST_PROGRAMS})
endforeach()
# tests/ops/lcm_spy_test.cc decodes with build/lcmtypes.jar (scripts/test runs
# the ops tests before the lcmtypes area is built).
list(APPEND VN_TEST_PROGRAMS_ops vn_lcmtypes_jar)

# One program per area: tests/<area>/*_test.cc all link into <area>_tests
# (108 links of the same static libraries were a third of the build).  The
# tests of one file do not rely on being alone in their program: ctest runs
# each test case in a process of its own, fixtures and helpers live in
# anonymous namespaces, and the shared pieces (ChildReaper in
# driver/sim_process.h, the allocation counter) are registered once per program.
# build/tests/<name>_test stays a way to run one file's tests (a symlink, see
# support/test_main.cc).  vn_tests builds every test program and what the
# tests run, and nothing else (scripts/test).
add_custom_target(vn_tests)
foreach(area ${test_areas})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area} OR area STREQUAL "bench" OR area STREQUAL "fuzz" OR area STREQUAL "data"
     OR area STREQUAL "support")
    continue()
  endif()
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cc)
  if(NOT tests)
    continue()
  endif()
  set(libs)
  foreach(lib ${VN_TEST_LIBS_${area}})
    if(TARGET ${lib})
      list(APPEND libs ${lib})
    endif()
  endforeach()
  set(program ${area}_tests)
  add_executable(${program} ${tests} $<TARGET_OBJECTS:vn_test_support>)
  target_link_libraries(${program} PRIVATE ${libs} GTest::gtest GTest::gmock)
  target_compile_options(${program} PRIVATE -pthread)
  target_precompile_headers(${program} REUSE_FROM vn_test_pch)
  target_compile_definitions(${program} PRIVATE
    VN_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VN_BINARY_DIR="${CMAKE_BINARY_DIR}" VN_DATA_DIR="${VN_DATA_DIR}")
  foreach(dependency ${VN_TEST_PROGRAMS_${area}})
    if(TARGET ${dependency})
      add_dependencies(${program} ${dependency})
    endif()
  endforeach()
  # `cmake --build build --target <name>_test` keeps working: it builds the
  # area's program.
  foreach(test_source ${tests})
    get_filename_component(name ${test_source} NAME_WE)
    add_custom_command(TARGET ${program} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E create_symlink ${program} ${CMAKE_CURRENT_BINARY_DIR}/${name}
      VERBATIM)
    add_custom_target(${name})
    add_dependencies(${name} ${program})
  endforeach()
  add_dependencies(vn_tests ${program})
  # NO_PRETTY_VALUES: a value-parameterized test keeps gtest's own name (`.../3`,
  # or its name generator's) instead of the printed value ("Hs 2 m, Tp 4 s, ...",
  # "24-byte object <...>"): ctest cannot record the time of a name with spaces
  # (CTestCostData.txt is space-separated), so it could not start those long
  # tests first.
  # LABELS: scripts/test runs the areas whose tests run programs in real time
  # while the other areas still compile (ctest -L / -LE).
  gtest_discover_tests(${program} DISCOVERY_TIMEOUT 30 NO_PRETTY_VALUES PROPERTIES TIMEOUT 300 LABELS ${area})
endforeach()

# Benchmarks are part of `all` (scripts/build) but not of vn_tests
# (scripts/test); vn_benchmarks builds just them.
if(VN_BENCHMARKS)
  add_custom_target(vn_benchmarks)
  file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  foreach(bench_source ${benches})
    get_filename_component(name ${bench_source} NAME_WE)
    add_executable(${name} ${bench_source})
    add_dependencies(vn_benchmarks ${name})
    # Every library a benchmark may measure (static: only what it uses is linked in).
    target_link_libraries(${name} PRIVATE vn_protocol vn_nav vn_sim benchmark::benchmark)
    foreach(lib vn_driver vn_estimator vn_calib)
      if(TARGET ${lib})
        target_link_libraries(${name} PRIVATE ${lib})
      endif()
    endforeach()
    target_compile_definitions(${name} PRIVATE VN_DATA_DIR="${VN_DATA_DIR}" VN_TEST_DATA_DIR="${VN_TEST_DATA_DIR}")
  endforeach()
endif()

# Fuzzers: tests/fuzz/<name>_fuzz.cc defines LLVMFuzzerTestOneInput and vnFuzzSeeds()
# (fuzz_runner.h).  Every build makes <name>_run - the target with fuzz_runner.cc's
# main, feeding the seeds and any files given - and runs it as the ctest
# <name>_seeds, so the targets never rot.  -DVN_FUZZ=ON (clang) also builds the
# libFuzzer binary <name>; scripts/fuzz runs those.
file(GLOB fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*_fuzz.cc)
foreach(fuzz_source ${fuzzers})
  get_filename_component(name ${fuzz_source} NAME_WE)
  add_executable(${name}_run ${fuzz_source} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_runner.cc)
  target_link_libraries(${name}_run PRIVATE vn_protocol)
  if(name STREQUAL "wmm_cof_fuzz")
    if(VN_TEST_AREAS)
      # A build of some test areas only (the sanitized CI half) would otherwise
      # compile all of vn_nav for the two files this target uses: under ASan
      # that was half of that build and kept CI waiting after the normal suite.
      target_sources(${name}_run PRIVATE ${CMAKE_SOURCE_DIR}/estimator/vn/nav/wmm.cc
        ${CMAKE_SOURCE_DIR}/estimator/vn/nav/wgs84.cc)
      target_include_directories(${name}_run PRIVATE ${CMAKE_SOURCE_DIR}/estimator)
      # (estimator/'s imported target is local to that directory)
      pkg_check_modules(VN_FUZZ_GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
      target_link_libraries(${name}_run PRIVATE Eigen3::Eigen PkgConfig::VN_FUZZ_GEOGRAPHICLIB)
    else()
      target_link_libraries(${name}_run PRIVATE vn_nav)
    endif()
  endif()
  target_include_directories(${name}_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_compile_definitions(${name}_run PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")
  add_dependencies(vn_tests ${name}_run)
  add_test(NAME ${name}_seeds COMMAND ${name}_run)
  set_tests_properties(${name}_seeds PROPERTIES TIMEOUT 300)
  if(VN_FUZZ)
    add_executable(${name} ${fuzz_source})
    # The code is instrumented by the global -fsanitize=fuzzer-no-link (top-level
    # CMakeLists.txt); only the fuzzer binary links libFuzzer and its main.
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
    target_compile_definitions(${name} PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")
    target_link_libraries(${name} PRIVATE vn_protocol vn_nav)
  endif()
endforeach()

# The jar test runs `jar tf`, java and scripts/lcm-spy against build/lcmtypes.jar.
if(TARGET lcmtypes_tests)
  target_compile_definitions(lcmtypes_tests PRIVATE
    VN_JAR_EXECUTABLE="${Java_JAR_EXECUTABLE}" VN_JAVA_EXECUTABLE="${Java_JAVA_EXECUTABLE}" VN_LCM_JAR="${LCM_JAR}")
endif()

# The driver latency benchmark runs vn-sim and vn-driver as processes.
if(TARGET driver_latency_bench)
  target_compile_definitions(driver_latency_bench PRIVATE VN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(driver_latency_bench vn-sim vn-driver)
endif()
