# vn-sim's library: every source in vn/sim.
file(GLOB VN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/sim/*.cc)
add_library(vn_sim STATIC ${VN_SIM_SOURCES})
target_include_directories(vn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_nav: earth models (WGS-84, gravity, WMM, geoid, rotations) for the true motion;
# yaml-cpp: the sensor error models' configuration.
target_link_libraries(vn_sim PUBLIC vn_protocol vn_nav vn_lcmtypes Eigen3::Eigen yaml-cpp)

add_executable(vn-sim vn-sim/main.cc)
target_link_libraries(vn-sim PRIVATE vn_sim vn_lcmtypes CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(vn-sim PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")
