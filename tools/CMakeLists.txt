# vn-sim's library: every source in vn/sim.
file(GLOB VN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/sim/*.cc)
add_library(vn_sim STATIC ${VN_SIM_SOURCES})
target_include_directories(vn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_nav: earth models (WGS-84, gravity, WMM, geoid, rotations) for the true motion;
# yaml-cpp: the sensor error models' configuration.
target_link_libraries(vn_sim PUBLIC vn_protocol vn_nav vn_lcmtypes Eigen3::Eigen yaml-cpp)
