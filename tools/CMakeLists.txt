# vn-sim's library: every source in vn/sim.
file(GLOB VN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/sim/*.cc)
add_library(vn_sim STATIC ${VN_SIM_SOURCES})
target_include_directories(vn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# vn_nav: earth models (WGS-84, gravity, WMM, geoid, rotations) for the true motion;
# yaml-cpp: the sensor error models' configuration.
# vn_estimator: the i2Nav/KF-GINS text formats of the --export-i2nav files.
target_link_libraries(vn_sim PUBLIC vn_protocol vn_nav vn_estimator vn_lcmtypes Eigen3::Eigen yaml-cpp)

add_executable(vn-sim vn-sim/main.cc)
target_link_libraries(vn-sim PRIVATE vn_sim vn_lcmtypes CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(vn-sim PRIVATE VN_DATA_DIR="${VN_DATA_DIR}")

# vnctl's library (register catalogue lookups, value validation, the
# LCM and direct-port transports, commands) and the program.
file(GLOB VN_CTL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/ctl/*.cc)
if(VN_CTL_SOURCES)
  add_library(vn_ctl STATIC ${VN_CTL_SOURCES})
  target_include_directories(vn_ctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(vn_ctl PUBLIC vn_driver vn_calib vn_protocol vn_lcmtypes PkgConfig::LCM yaml-cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vnctl/main.cc)
  add_executable(vnctl vnctl/main.cc)
  target_link_libraries(vnctl PRIVATE vn_ctl CLI11::CLI11 spdlog::spdlog)
endif()

# vn-report: an LCM log to one HTML page with gnuplot PNGs.
file(GLOB VN_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/report/*.cc)
if(VN_REPORT_SOURCES)
  add_library(vn_report STATIC ${VN_REPORT_SOURCES})
  target_include_directories(vn_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  # vn_estimator: the i2Nav .nav reader (--nav --truth).
  target_link_libraries(vn_report PUBLIC vn_lcmtypes vn_lcm_log vn_nav vn_estimator PkgConfig::LCM)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vn-report/main.cc)
  add_executable(vn-report vn-report/main.cc)
  target_link_libraries(vn-report PRIVATE vn_report CLI11::CLI11 spdlog::spdlog)
endif()
