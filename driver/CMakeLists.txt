# The VN-200 protocol library: every source in vn/protocol is part of it.
file(GLOB VN_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/protocol/*.cc)
add_library(vn_protocol STATIC ${VN_PROTOCOL_SOURCES})
target_include_directories(vn_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Binary outputs are Eigen fixed-size vectors (binary_output.h).
target_link_libraries(vn_protocol PUBLIC Eigen3::Eigen)

# The vn-driver library: serial session, configuration, register service,
# message building, clock offset, rate meters.
file(GLOB VN_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/driver/*.cc)
add_library(vn_driver STATIC ${VN_DRIVER_SOURCES})
target_include_directories(vn_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vn_driver PUBLIC vn_protocol vn_lcmtypes yaml-cpp)

add_executable(vn-driver vn-driver/main.cc)
target_link_libraries(vn-driver PRIVATE vn_driver vn_lcmtypes CLI11::CLI11 spdlog::spdlog)
