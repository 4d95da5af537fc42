# The navigation library (earth models, gravity, magnetic model, geoid, rotations):
# every source in vn/nav is part of it.  Shared by vn-estimator, vn-sim and vn-calib.
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)

file(GLOB VN_NAV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/nav/*.cc)
add_library(vn_nav STATIC ${VN_NAV_SOURCES})
target_include_directories(vn_nav PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_protocol provides Status/Result (vn/protocol/status.h), used in the public headers.
target_link_libraries(vn_nav PUBLIC vn_protocol Eigen3::Eigen PRIVATE PkgConfig::GEOGRAPHICLIB)
# yaml-cpp: NavigatorOptions / HeaveOptions from the estimator's YAML config.
target_link_libraries(vn_nav PUBLIC yaml-cpp)

# The vn-estimator application library: LCM message <-> navigation types,
# log processing, the i2Nav/KF-GINS text formats.  The process is main.cc.
file(GLOB VN_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/estimator/*.cc)
if(VN_ESTIMATOR_SOURCES)
  add_library(vn_estimator STATIC ${VN_ESTIMATOR_SOURCES})
  target_include_directories(vn_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(vn_estimator PUBLIC vn_nav vn_lcmtypes vn_lcm_log PkgConfig::LCM yaml-cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vn-estimator/main.cc)
  add_executable(vn-estimator vn-estimator/main.cc)
  target_link_libraries(vn-estimator PRIVATE vn_estimator CLI11::CLI11 spdlog::spdlog)
  target_compile_definitions(vn-estimator PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")
endif()
