# The navigation library (earth models, gravity, magnetic model, geoid, rotations):
# every source in vn/nav is part of it.  Shared by vn-estimator, vn-sim and vn-calib.
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)

file(GLOB VN_NAV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/nav/*.cc)
add_library(vn_nav STATIC ${VN_NAV_SOURCES})
target_include_directories(vn_nav PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_protocol provides Status/Result (vn/protocol/status.h), used in the public headers.
target_link_libraries(vn_nav PUBLIC vn_protocol Eigen3::Eigen PRIVATE PkgConfig::GEOGRAPHICLIB)
