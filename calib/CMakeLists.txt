# The calibration library (Ceres): magnetometer hard/soft iron, accelerometer
# and gyro compensation, the result file; and the vn-calib process.
find_package(Ceres REQUIRED)
file(GLOB VN_CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/calib/*.cc)
add_library(vn_calib STATIC ${VN_CALIB_SOURCES})
target_include_directories(vn_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vn_calib PUBLIC vn_nav vn_protocol vn_lcmtypes Eigen3::Eigen yaml-cpp PRIVATE Ceres::ceres)

# vn-calib: main.cc plus one source per subcommand.
file(GLOB VN_CALIB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn-calib/*.cc)
if(VN_CALIB_APP_SOURCES)
  add_executable(vn-calib ${VN_CALIB_APP_SOURCES})
  target_include_directories(vn-calib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vn-calib)
  target_link_libraries(vn-calib PRIVATE vn_calib vn_driver vn_lcmtypes PkgConfig::LCM CLI11::CLI11 spdlog::spdlog)
  target_compile_definitions(vn-calib PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")
endif()
