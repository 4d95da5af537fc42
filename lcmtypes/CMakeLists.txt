# Message types: C++ headers and a Java jar (for lcm-spy) generated at build time.
# Constants are int8_t/int16_t on purpose: with --cpp-std c++11 lcm-gen makes
# them `static constexpr` (usable by reference, e.g. in EXPECT_EQ or
# std::max), whereas int32_t constants become separate unnamed enums whose
# `A | B` is deprecated in C++20.
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java 17 COMPONENTS Development REQUIRED)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java REQUIRED)

file(GLOB VN_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
if(NOT VN_LCM_FILES)
  message(FATAL_ERROR "no .lcm message definitions in ${CMAKE_CURRENT_SOURCE_DIR}")
endif()
set(cpp_out ${CMAKE_BINARY_DIR}/lcmtypes/cpp)
set(java_out ${CMAKE_BINARY_DIR}/lcmtypes/java)

set(cpp_headers "")
set(java_sources "")
foreach(lcm_file ${VN_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND cpp_headers ${cpp_out}/vn/${type_name}.hpp)
  list(APPEND java_sources ${java_out}/vn/${type_name}.java)
endforeach()

add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_out}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${cpp_out} ${VN_LCM_FILES}
  DEPENDS ${VN_LCM_FILES}
  COMMENT "lcm-gen --cpp")
add_custom_target(vn_lcmtypes_cpp_gen DEPENDS ${cpp_headers})
add_library(vn_lcmtypes INTERFACE)
add_dependencies(vn_lcmtypes vn_lcmtypes_cpp_gen)
# SYSTEM: lcm-gen's code trips -Wconversion/-Wpedantic, and consumers build
# with -Werror; the generated code is not ours to fix.
target_include_directories(vn_lcmtypes SYSTEM INTERFACE ${cpp_out})
target_link_libraries(vn_lcmtypes INTERFACE PkgConfig::LCM)
# GCC 12 at -O2 reports lcm-gen's decode() hash read as maybe-uninitialized
# once inlined into a caller (system-header suppression does not reach
# inlined code); it is initialised by __int64_t_decode_array before use.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(vn_lcmtypes INTERFACE -Wno-maybe-uninitialized)
endif()

set(jar ${CMAKE_BINARY_DIR}/lcmtypes.jar)
add_custom_command(
  OUTPUT ${jar}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${java_out}/classes
  COMMAND ${LCM_GEN} --java --jpath ${java_out} ${VN_LCM_FILES}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${java_out}/classes ${java_sources}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${java_out}/classes .
  DEPENDS ${VN_LCM_FILES}
  COMMENT "lcm-gen --java and build/lcmtypes.jar")
add_custom_target(vn_lcmtypes_jar ALL DEPENDS ${jar})

# The one LCM log reader/writer (vn/lcm_log_io.h), for vn-estimator --log and
# vn-report: buffered, where lcm::LogFile reads byte by byte (issue 5).
add_library(vn_lcm_log STATIC ${CMAKE_CURRENT_SOURCE_DIR}/vn/lcm_log_io.cc)
target_include_directories(vn_lcm_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_protocol: Status/Result (vn/protocol/status.h) in the public header.
target_link_libraries(vn_lcm_log PUBLIC vn_protocol)
